// Tests of elements <-> ECI and kepler_propagate against the classical E − e sin E = M path and invariants.
#include "math/kepler.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cs {
namespace {

constexpr double kMu = 3.986004418e14;

double angle_diff(double a, double b) { return std::remainder(a - b, 2 * M_PI); }

// Independent reference: elements, mean anomaly, E − e sin E = M by Newton, true anomaly, back to ECI.
StateVector propagate_by_mean_anomaly(const StateVector& s0, double dt) {
  KeplerElements el = eci_to_elements(s0, kMu);
  const double e = el.e;
  const double e0 = 2 * std::atan(std::sqrt((1 - e) / (1 + e)) * std::tan(el.true_anomaly_rad / 2));
  const double m0 = e0 - e * std::sin(e0);
  const double n = std::sqrt(kMu / (el.a_m * el.a_m * el.a_m));
  const double m = std::remainder(m0 + n * dt, 2 * M_PI);
  double ea = m;
  for (int k = 0; k < 50; ++k) ea -= (ea - e * std::sin(ea) - m) / (1 - e * std::cos(ea));
  el.true_anomaly_rad = 2 * std::atan(std::sqrt((1 + e) / (1 - e)) * std::tan(ea / 2));
  return elements_to_eci(el, kMu);
}

TEST(Kepler, ElementsRoundTrip) {
  const KeplerElements cases[] = {
      {7000e3, 0.01, 0.9, 0.3, 0.5, 0.1},
      {6711e3, 0.001, 51.7 * M_PI / 180, 2.0, 4.0, 5.5},
      {26560e3, 0.7, 1.1, 5.0, 3.0, 3.0},
      {42164e3, 0.2, 3.0, 1.0, 6.0, 2.0},
  };
  for (const auto& el : cases) {
    const KeplerElements back = eci_to_elements(elements_to_eci(el, kMu), kMu);
    EXPECT_NEAR(back.a_m / el.a_m, 1.0, 1e-12);
    EXPECT_NEAR(back.e, el.e, 1e-12);
    EXPECT_NEAR(back.i_rad, el.i_rad, 1e-12);
    EXPECT_NEAR(angle_diff(back.raan_rad, el.raan_rad), 0, 1e-12);
    EXPECT_NEAR(angle_diff(back.argp_rad, el.argp_rad), 0, 1e-9);
    EXPECT_NEAR(angle_diff(back.true_anomaly_rad, el.true_anomaly_rad), 0, 1e-9);
  }
}

TEST(Kepler, SingularOrbitsRoundTripThroughState) {
  // Circular and/or equatorial: the angles are conventional, the state must come back.
  const KeplerElements cases[] = {{7000e3, 0.0, 0.9, 0.3, 0.0, 1.0},
                                  {7000e3, 0.1, 0.0, 0.0, 0.7, 1.0},
                                  {7000e3, 0.0, 0.0, 0.0, 0.0, 2.0},
                                  {7000e3, 0.05, M_PI, 0.0, 0.3, 2.0}};
  for (const auto& el : cases) {
    const StateVector s = elements_to_eci(el, kMu);
    const StateVector back = elements_to_eci(eci_to_elements(s, kMu), kMu);
    EXPECT_LT((back.r_m - s.r_m).norm(), 1e-6);
    EXPECT_LT((back.v_m_s - s.v_m_s).norm(), 1e-9);
  }
}

TEST(Kepler, StateMatchesPerifocalGeometry) {
  // Periapsis of an orbit with Ω = ω = 0, i = 90°: along +X at a(1 − e), velocity along +Z.
  const StateVector s = elements_to_eci({7000e3, 0.1, M_PI / 2, 0, 0, 0}, kMu);
  EXPECT_NEAR(s.r_m.x(), 6300e3, 1e-6);
  EXPECT_NEAR(s.r_m.tail<2>().norm(), 0, 1e-6);
  EXPECT_NEAR(s.v_m_s.z(), std::sqrt(kMu / 7000e3 * 1.1 / 0.9), 1e-9);
  EXPECT_NEAR(s.v_m_s.head<2>().norm(), 0, 1e-9);
}

TEST(Kepler, PropagateAgainstMeanAnomalyPath) {
  const KeplerElements cases[] = {{7000e3, 0.01, 0.9, 0.3, 0.5, 0.1}, {26560e3, 0.7, 1.1, 5.0, 3.0, 3.0}};
  for (const auto& el : cases) {
    const StateVector s0 = elements_to_eci(el, kMu);
    const double period = 2 * M_PI * std::sqrt(el.a_m * el.a_m * el.a_m / kMu);
    for (double dt : {1.0, 100.0, 0.37 * period, 0.5 * period, 3.9 * period, 10.25 * period, -2.3 * period}) {
      const StateVector a = kepler_propagate(s0, dt, kMu);
      const StateVector b = propagate_by_mean_anomaly(s0, dt);
      EXPECT_LT((a.r_m - b.r_m).norm(), 1e-6 * el.a_m / 7e6) << dt;  // ~1e-13 relative
      EXPECT_LT((a.v_m_s - b.v_m_s).norm(), 1e-9) << dt;
    }
  }
}

TEST(Kepler, PropagateInvariantsAndComposition) {
  const StateVector s0 = elements_to_eci({7000e3, 0.01, 0.9, 0.3, 0.5, 0.1}, kMu);
  const double e0 = s0.v_m_s.squaredNorm() / 2 - kMu / s0.r_m.norm();
  const Vec3 h0 = s0.r_m.cross(s0.v_m_s);
  const double period = 2 * M_PI * std::sqrt(std::pow(7000e3, 3) / kMu);
  const StateVector one = kepler_propagate(s0, period, kMu);
  EXPECT_LT((one.r_m - s0.r_m).norm(), 1e-6);  // closes after one period
  const StateVector a = kepler_propagate(kepler_propagate(s0, 1234.5, kMu), 4321.0, kMu);
  const StateVector b = kepler_propagate(s0, 1234.5 + 4321.0, kMu);
  EXPECT_LT((a.r_m - b.r_m).norm(), 1e-6);
  EXPECT_LT((a.v_m_s - b.v_m_s).norm(), 1e-9);
  const double e1 = b.v_m_s.squaredNorm() / 2 - kMu / b.r_m.norm();
  EXPECT_NEAR(e1 / e0, 1.0, 1e-13);
  EXPECT_LT((b.r_m.cross(b.v_m_s) - h0).norm() / h0.norm(), 1e-13);
  EXPECT_EQ(kepler_propagate(s0, 0.0, kMu).r_m, s0.r_m);
}

TEST(Kepler, RejectsHyperbolic) {
  StateVector s;
  s.r_m = Vec3(7000e3, 0, 0);
  s.v_m_s = Vec3(0, 1.5 * std::sqrt(2 * kMu / 7000e3), 0);
  EXPECT_THROW(kepler_propagate(s, 10, kMu), std::invalid_argument);
}

}  // namespace
}  // namespace cs
