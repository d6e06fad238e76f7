// Tests of central + J2 gravity vs the numerical gradient of the J2 potential; the nodal-drift formula value.
#include "models/gravity_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cs {
namespace {

double potential(const GravityModel& g, const Vec3& r) {
  const double rn = r.norm();
  const double s = r.z() / rn;
  double u = g.mu_m3_s2 / rn;
  if (g.j2_enabled) u -= g.mu_m3_s2 / rn * g.j2 * std::pow(g.r_e_m / rn, 2) * (3 * s * s - 1) / 2;
  return u;
}

TEST(Gravity, J2MatchesNumericalGradientOfPotential) {
  GravityModel g;
  for (const Vec3& r : {Vec3(6711e3, 0, 0), Vec3(3000e3, -4000e3, 4500e3), Vec3(100e3, 200e3, 7000e3),
                        Vec3(-5000e3, 2000e3, -4800e3)}) {
    const double h = 1.0;  // m; fourth-order central difference
    Vec3 num;
    for (int k = 0; k < 3; ++k) {
      Vec3 e = Vec3::Zero();
      e[k] = h;
      num[k] = (-potential(g, r + 2 * e) + 8 * potential(g, r + e) - 8 * potential(g, r - e) +
                potential(g, r - 2 * e)) /
               (12 * h);
    }
    const Vec3 a = gravity_accel_eci(g, r);
    GravityModel central = g;
    central.j2_enabled = false;
    const Vec3 a_j2 = a - gravity_accel_eci(central, r);
    EXPECT_GT(a_j2.norm(), 1e-4 * a.norm());  // the J2 term is really there (~1e-3 of central)
    // Compare the J2 part: the difference-quotient error (~1e-9 m/s² from rounding of U ~ 6e7) is far below
    // it.
    EXPECT_LT((a - num).norm(), 1e-4 * a_j2.norm()) << r.transpose();
    EXPECT_LT((gravity_accel_eci(central, r) + g.mu_m3_s2 * r / std::pow(r.norm(), 3)).norm(),
              1e-15 * a.norm());
  }
}

TEST(Gravity, J2DisabledIsCentral) {
  GravityModel g;
  g.j2_enabled = false;
  const Vec3 r(1e6, 2e6, 6e6);
  EXPECT_LT((gravity_accel_eci(g, r) + g.mu_m3_s2 * r / std::pow(r.norm(), 3)).norm(), 1e-15);
}

TEST(Gravity, NodalDriftFormula) {
  GravityModel g;
  // 6711 km, i = 51.7°, circular: −3/2 n J2 (R_E/a)² cos i = −5.167 °/day (by hand: n = 1.14838e-3 rad/s).
  const double rate = j2_nodal_drift_rad_s(g, 6711e3, 0, 51.7 * M_PI / 180);
  const double n = std::sqrt(g.mu_m3_s2 / std::pow(6711e3, 3));
  EXPECT_NEAR(rate, -1.5 * n * 1.0826e-3 * std::pow(6.378e6 / 6711e3, 2) * std::cos(51.7 * M_PI / 180),
              1e-20);
  EXPECT_NEAR(rate * 86400 * 180 / M_PI, -5.167, 0.002);
  EXPECT_NEAR(j2_nodal_drift_rad_s(g, 7000e3, 0, M_PI / 2), 0, 1e-20);
}

}  // namespace
}  // namespace cs
