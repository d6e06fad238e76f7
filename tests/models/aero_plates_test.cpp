// Tests of [AERO] eq. 5–8: p, g extrema, k of the paper's case, eq. 5 in LVLH vs eq. 6–8, face flip, drag.
#include "models/aero_plates.h"

#include <gtest/gtest.h>

#include <cmath>

#include "math/frames.h"
#include "math/kepler.h"

namespace cs {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kMu = 3.986004418e14;

TEST(AeroPlates, PAndGExtremaForPaperCase) {
  double p_max = 0, p_arg = 0, g_max = 0, g_arg = 0;
  for (int k = 0; k <= 90000; ++k) {
    const double th = k * 1e-3 * kDeg;
    const double p = std::abs(aero_p(th, 0.1, 0.1)), g = std::abs(aero_g(th, 0.1, 0.1));
    if (p > p_max) p_max = p, p_arg = th;
    if (g > g_max) g_max = g, g_arg = th;
  }
  std::printf("[ measured ] |p| max = %.4f at %.2f deg; |g| max = %.4f at %.2f deg\n", p_max, p_arg / kDeg,
              g_max, g_arg / kDeg);
  EXPECT_NEAR(p_max, 1.19, 1e-12);
  EXPECT_NEAR(p_arg / kDeg, 90.0, 1e-9);
  EXPECT_NEAR(g_max, 0.120, 0.0005);
  EXPECT_NEAR(g_arg / kDeg, 52.0, 1.0);
  EXPECT_EQ(aero_p(0, 0.1, 0.1), 0.0);  // edge-on: no force
  EXPECT_EQ(aero_g(0, 0.1, 0.1), 0.0);
  EXPECT_NEAR(aero_g(M_PI / 2, 0.1, 0.1), 0.0, 1e-16);  // cos(π/2) ≈ 6e-17
  EXPECT_LT(aero_g(0.5, 0.1, 0.1), 0.0);
}

TEST(AeroPlates, PaperConstantK) {
  const double v = std::sqrt(kMu / (6371e3 + 340e3));
  const double k = 1e-11 * v * v * 0.6 / 26;
  std::printf("[ measured ] V = %.1f m/s, k = %.4e m/s^2\n", v, k);
  EXPECT_NEAR(k, 1.37e-5, 0.005e-5);
  // The same k through aero_accel_eci: one plate face-on, ε = 0, η = 0 gives f = −k e_v exactly.
  AeroProperties p;
  p.epsilon = 0;
  p.eta = 0;
  p.plates = {{Vec3::UnitX(), 0.6}};
  const Vec3 f = aero_accel_eci(p, 26, 1e-11, Vec3(v, 0, 0), Mat3::Identity());
  EXPECT_NEAR(f.x(), -k, 1e-18);
}

TEST(AeroPlates, Eq5InLvlhReproducesEq6To8) {
  // Chief on a circular orbit: v is along LVLH x, so e_v = (1,0,0) in LVLH; the body is aligned with LVLH.
  const StateVector c = elements_to_eci({6711e3, 0, 0.9, 0.4, 0, 0.3}, kMu);
  const Mat3 g = eci_to_lvlh(c.r_m, c.v_m_s);
  ASSERT_LT((g * c.v_m_s.normalized() - Vec3::UnitX()).norm(), 1e-14);
  const Mat3 body_to_eci = g.transpose();
  const double rho = 1e-11, m = 26, s = 0.6;
  const double k = rho * c.v_m_s.squaredNorm() * s / m;
  for (double th_deg : {0.0, 10.0, 30.0, 52.0, 75.0, 90.0}) {
    for (double ph_deg : {0.0, 45.0, 100.0, 180.0, 260.0, 359.0}) {
      const double th = th_deg * kDeg, ph = ph_deg * kDeg;
      const Vec3 n(std::sin(th), std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph));
      AeroProperties p;  // ε = η = 0.1
      p.plates = {{n, s}};
      const Vec3 f_lvlh = g * aero_accel_eci(p, m, rho, c.v_m_s, body_to_eci);
      const Vec3 expected = k * Vec3(aero_p(th, 0.1, 0.1), aero_g(th, 0.1, 0.1) * std::cos(ph),
                                     aero_g(th, 0.1, 0.1) * std::sin(ph));
      EXPECT_LT((f_lvlh - expected).norm(), 1e-12 * k) << th_deg << " " << ph_deg;
      // Face flip: the normal given from the other side meets the same flow.
      p.plates = {{-n, s}};
      const Vec3 f_flip = g * aero_accel_eci(p, m, rho, c.v_m_s, body_to_eci);
      EXPECT_LT((f_flip - f_lvlh).norm(), 1e-15 * k);
    }
  }
}

TEST(AeroPlates, BodyDragSumAndCovariance) {
  AeroProperties p;
  p.body_cd = 2.2;
  p.body_area_m2 = 0.1;
  const Vec3 v(7000, 1000, -500);
  const double rho = 2e-11, m = 26;
  const Vec3 f0 = aero_accel_eci(p, m, rho, v, Mat3::Identity());
  EXPECT_LT((f0 + 0.5 * 2.2 * rho * v.squaredNorm() * 0.1 / m * v.normalized()).norm(), 1e-15 * f0.norm());
  // Two plates sum; the result rotates with the frame.
  p.plates = {{Vec3(1, 2, 3).normalized(), 0.3}, {Vec3(-1, 0.5, 0.2).normalized(), 0.4}};
  const Mat3 b2e = Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vec3 f = aero_accel_eci(p, m, rho, v, b2e);
  AeroProperties a = p, b = p;
  a.plates = {p.plates[0]};
  b.plates = {p.plates[1]};
  b.body_area_m2 = 0;
  a.body_area_m2 = 0;
  EXPECT_LT((f - f0 - aero_accel_eci(a, m, rho, v, b2e) - aero_accel_eci(b, m, rho, v, b2e)).norm(),
            1e-15 * f.norm());
  const Mat3 rot = Eigen::AngleAxisd(-1.1, Vec3(0.3, 0.2, 1).normalized()).toRotationMatrix();
  EXPECT_LT((aero_accel_eci(p, m, rho, rot * v, rot * b2e) - rot * f).norm(), 1e-14 * f.norm());
  // Drag opposes the flow; zero density or zero velocity gives zero.
  EXPECT_LT(f.dot(v), 0);
  EXPECT_EQ(aero_accel_eci(p, m, 0, v, b2e), Vec3::Zero());
  EXPECT_EQ(aero_accel_eci(p, m, rho, Vec3::Zero(), b2e), Vec3::Zero());
}

}  // namespace
}  // namespace cs
