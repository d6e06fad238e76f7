// Tests of the LVLH frame and [AERO] eq. 23 relative state (round trip; velocity vs numerical derivative).
#include "math/frames.h"

#include <gtest/gtest.h>

#include "math/kepler.h"

namespace cs {
namespace {

constexpr double kMu = 3.986004418e14;

StateVector chief() { return elements_to_eci({6711e3, 0.002, 0.9023, 0.4, 1.2, 0.3}, kMu); }

TEST(Lvlh, AxesAndOrthonormality) {
  const StateVector c = chief();
  const Mat3 g = eci_to_lvlh(c.r_m, c.v_m_s);
  EXPECT_LT((g * g.transpose() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(g.determinant(), 1.0, 1e-15);
  EXPECT_LT((g * c.r_m.normalized() - Vec3::UnitZ()).norm(), 1e-15);                 // z radial
  EXPECT_LT((g * c.r_m.cross(c.v_m_s).normalized() - Vec3::UnitY()).norm(), 1e-15);  // y orbit normal
  EXPECT_GT((g * c.v_m_s).x(), 0.99 * c.v_m_s.norm());                               // x ≈ along-track
  const Vec3 w = lvlh_angular_velocity_eci(c.r_m, c.v_m_s);
  EXPECT_NEAR(w.norm(), c.r_m.cross(c.v_m_s).norm() / c.r_m.squaredNorm(), 1e-18);
}

TEST(RelativeState, RoundTrip) {
  const StateVector c = chief();
  StateVector d = elements_to_eci({6711.3e3, 0.0021, 0.9025, 0.4001, 1.2, 0.3002}, kMu);
  const StateVector back = deputy_state_eci(c, relative_state_lvlh(c, d));
  // 1e-9 of the separation (and so far below 1e-9 of the state itself).
  EXPECT_LT((back.r_m - d.r_m).norm(), 1e-9 * (d.r_m - c.r_m).norm());
  EXPECT_LT((back.v_m_s - d.v_m_s).norm(), 1e-9 * (d.v_m_s - c.v_m_s).norm());
  RelativeState rel;
  rel.r_lvlh_m = Vec3(120, -40, 75);
  rel.v_lvlh_m_s = Vec3(0.1, -0.02, 0.05);
  const RelativeState rel2 = relative_state_lvlh(c, deputy_state_eci(c, rel));
  EXPECT_LT((rel2.r_lvlh_m - rel.r_lvlh_m).norm(), 1e-9 * rel.r_lvlh_m.norm());
  EXPECT_LT((rel2.v_lvlh_m_s - rel.v_lvlh_m_s).norm(), 1e-9 * rel.v_lvlh_m_s.norm());
}

TEST(RelativeState, VelocityIsTheDerivativeInTheRotatingFrame) {
  const StateVector c0 = chief();
  RelativeState rel;
  rel.r_lvlh_m = Vec3(300, 50, -80);
  rel.v_lvlh_m_s = Vec3(0.2, 0.05, -0.1);
  const StateVector d0 = deputy_state_eci(c0, rel);
  auto r_lvlh_at = [&](double t) {
    const StateVector c = kepler_propagate(c0, t, kMu), d = kepler_propagate(d0, t, kMu);
    return Vec3(eci_to_lvlh(c.r_m, c.v_m_s) * (d.r_m - c.r_m));
  };
  for (double t : {0.0, 700.0, 2500.0}) {
    const double h = 0.5;
    const Vec3 numeric = (r_lvlh_at(t + h) - r_lvlh_at(t - h)) / (2 * h);
    const RelativeState rs = relative_state_lvlh(kepler_propagate(c0, t, kMu), kepler_propagate(d0, t, kMu));
    EXPECT_LT((numeric - rs.v_lvlh_m_s).norm(), 1e-6) << t;
  }
}

}  // namespace
}  // namespace cs
