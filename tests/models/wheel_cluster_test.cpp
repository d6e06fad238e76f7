// Tests of the wheel cluster: GE layout of [WHEELS] eq. 1 / Fig. 1b, NASA 3+1, limits, friction, failures.
#include "models/wheel_cluster.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cs {
namespace {

constexpr double kGamma = 72 * M_PI / 180;

// max over |h_p| ≤ h^m of u · Σ a_p h_p, by enumerating the 2^n vertices of the box.
double support(const WheelAxes& a, const Vec3& u, double hm) {
  double best = -1e300;
  for (int mask = 0; mask < (1 << a.cols()); ++mask) {
    Vec3 h = Vec3::Zero();
    for (int p = 0; p < a.cols(); ++p) h += a.col(p) * ((mask >> p & 1) ? hm : -hm);
    best = std::max(best, u.dot(h));
  }
  return best;
}

TEST(WheelCluster, GeRotationOfEq1) {
  // [π/2]_2 [π/4]_1 written out: canonical x → body z, canonical y → (1,1,0)/√2, canonical z → (−1,1,0)/√2.
  const Mat3 m = WheelCluster::ge_body_from_canonical();
  const double r = 1 / std::sqrt(2.0);
  EXPECT_LT((m * Vec3::UnitX() - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((m * Vec3::UnitY() - Vec3(r, r, 0)).norm(), 1e-15);
  EXPECT_LT((m * Vec3::UnitZ() - Vec3(-r, r, 0)).norm(), 1e-15);
  const WheelCluster c = WheelCluster::ge_pyramid(kGamma);
  const double s = std::sin(kGamma) * r, cg = std::cos(kGamma);
  const Vec3 expected[4] = {{s, s, cg}, {-s, -s, cg}, {-s, s, cg}, {s, -s, cg}};
  for (int p = 0; p < 4; ++p) EXPECT_LT((c.wheel(p).axis_body - expected[p]).norm(), 1e-15) << p;
}

TEST(WheelCluster, GePyramidGeometryAndEnvelope) {
  const double hm = 10;
  WheelProperties props;
  props.max_momentum_Nms = hm;
  const WheelCluster c = WheelCluster::ge_pyramid(kGamma, props);
  ASSERT_EQ(c.size(), 4);
  const WheelAxes a = c.axes_body();
  for (int p = 0; p < 4; ++p) EXPECT_NEAR(a.col(p).norm(), 1.0, 1e-15);
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(a).rank(), 3);
  // Every triple is independent too (any single failure leaves full control).
  for (int drop = 0; drop < 4; ++drop) {
    Mat3 t;
    for (int p = 0, j = 0; p < 4; ++p)
      if (p != drop) t.col(j++) = a.col(p);
    EXPECT_GT(std::abs(t.determinant()), 0.1) << drop;
  }
  // Canonical frame: max |H·x_c| = 4 h^m Cγ (all four), max |H·y_c| = max |H·z_c| = 2 h^m Sγ (one pair).
  // Body z = x_c; body x = (y_c − z_c)/√2 and body y = (y_c + z_c)/√2 → each wheel contributes h^m Sγ/√2.
  EXPECT_NEAR(support(a, Vec3::UnitZ(), hm), 4 * hm * std::cos(kGamma), 1e-12);
  EXPECT_NEAR(support(a, Vec3::UnitX(), hm), 2 * std::sqrt(2.0) * hm * std::sin(kGamma), 1e-12);
  EXPECT_NEAR(support(a, Vec3::UnitY(), hm), 2 * std::sqrt(2.0) * hm * std::sin(kGamma), 1e-12);
  EXPECT_NEAR(support(a, -Vec3::UnitZ(), hm), 4 * hm * std::cos(kGamma), 1e-12);
  const Mat3 m = WheelCluster::ge_body_from_canonical();
  const WheelAxes ac = WheelCluster::ge_canonical_axes(kGamma);
  EXPECT_NEAR(support(a, m * Vec3::UnitY(), hm), 2 * hm * std::sin(kGamma), 1e-12);
  EXPECT_NEAR(support(ac, Vec3::UnitY(), hm), 2 * hm * std::sin(kGamma), 1e-12);
}

TEST(WheelCluster, Nasa3Plus1) {
  const WheelCluster c = WheelCluster::nasa_3_plus_1();
  const WheelAxes a = c.axes_body();
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(a).rank(), 3);
  EXPECT_LT((a.col(3) - Vec3(1, 1, 1) / std::sqrt(3.0)).norm(), 1e-15);
  EXPECT_EQ(a.leftCols<3>(), Mat3::Identity());
}

TEST(WheelCluster, MomentumAndBodyTorque) {
  WheelProperties props;
  props.rotor_inertia_kgm2 = 0.02;
  props.dry_friction_Nm = 0;
  const WheelCluster c = WheelCluster::nasa_3_plus_1(props);
  const Eigen::Vector4d speed(10, -20, 30, std::sqrt(3.0) * 5);
  EXPECT_LT((c.momentum_body_Nms(speed) - 0.02 * Vec3(15, -15, 35)).norm(), 1e-14);
  const Eigen::Vector4d m(0.1, 0, 0, 0.0);
  EXPECT_LT((c.torque_on_body_Nm(m, speed) - Vec3(-0.1, 0, 0)).norm(), 1e-15);
}

TEST(WheelCluster, TorqueAndMomentumLimits) {
  WheelProperties props;  // m^m 0.2 N·m, h^m 10 N·m·s, J_r 0.01
  WheelCluster c = WheelCluster::nasa_3_plus_1(props);
  const Eigen::Vector4d speed(0, 500, -999.99, 1000);  // h = 0, 5, −9.9999, 10 N·m·s
  const Eigen::VectorXd m = c.motor_torque_Nm(Eigen::Vector4d(1, -0.05, -1, 1), speed);
  EXPECT_DOUBLE_EQ(m[0], 0.2);                     // clamped to m^m
  EXPECT_DOUBLE_EQ(m[1], -0.05);                   // reducing |h|: not limited
  EXPECT_NEAR(m[2], -(10 - 9.9999) / 0.1, 1e-12);  // taper near h^m
  EXPECT_DOUBLE_EQ(m[3], 0);                       // at h^m: nothing outward
  EXPECT_DOUBLE_EQ(c.motor_torque_Nm(Eigen::Vector4d(0, 0, 0, -1), speed)[3], -0.2);  // inward is free
  EXPECT_EQ(c.apply_failure(1, WheelFailureMode::kTorqueLimitReduction, 0.05), "");
  EXPECT_DOUBLE_EQ(c.motor_torque_Nm(Eigen::Vector4d(-1, 0, 0, 0), speed)[0], -0.05);
  EXPECT_EQ(c.apply_failure(1, WheelFailureMode::kOff), "");
  EXPECT_DOUBLE_EQ(c.motor_torque_Nm(Eigen::Vector4d(-1, 0, 0, 0), speed)[0], 0);
  EXPECT_EQ(c.apply_failure(1, WheelFailureMode::kRecover), "");
  EXPECT_DOUBLE_EQ(c.motor_torque_Nm(Eigen::Vector4d(-1, 0, 0, 0), speed)[0], -0.2);
  EXPECT_EQ(c.apply_failure(2, WheelFailureMode::kStuck), "");
  EXPECT_DOUBLE_EQ(c.motor_torque_Nm(Eigen::Vector4d(0, 1, 0, 0), Eigen::Vector4d::Zero())[1], 0);
}

TEST(WheelCluster, FrictionModel) {
  WheelProperties props;
  props.dry_friction_Nm = 2e-4;
  props.viscous_friction_Nms = 1e-5;
  WheelCluster c({props});
  const double band = 2e-4 * 0.02 / 0.01;  // Ω_s = m^fm τ_f / J_r
  auto f = [&](double w) { return c.friction_torque_Nm(Eigen::VectorXd::Constant(1, w))[0]; };
  EXPECT_NEAR(f(100), 2e-4 + 1e-3, 1e-15);
  EXPECT_NEAR(f(-100), -2e-4 - 1e-3, 1e-15);
  EXPECT_NEAR(f(band / 2), 1e-4 + 1e-5 * band / 2, 1e-15);  // linear inside the band
  EXPECT_EQ(f(0), 0);
  ASSERT_EQ(c.apply_failure(1, WheelFailureMode::kFrictionIncrease, 3e-4), "");
  EXPECT_NEAR(f(100), 5e-4 + 1e-3, 1e-15);
  ASSERT_EQ(c.apply_failure(1, WheelFailureMode::kStuck), "");
  EXPECT_EQ(f(100), 0);
}

TEST(WheelCluster, FailuresRejectedWithReasons) {
  WheelCluster c = WheelCluster::ge_pyramid(kGamma);
  EXPECT_NE(c.apply_failure(0, WheelFailureMode::kOff).find("out of range 1..4"), std::string::npos);
  EXPECT_NE(c.apply_failure(5, WheelFailureMode::kStuck).find("out of range"), std::string::npos);
  EXPECT_NE(c.apply_failure(2, WheelFailureMode::kFrictionIncrease, -1e-4).find(">= 0"), std::string::npos);
  EXPECT_NE(c.apply_failure(2, WheelFailureMode::kTorqueLimitReduction, -0.1).find(">= 0"),
            std::string::npos);
  EXPECT_NE(c.apply_failure(2, WheelFailureMode::kTorqueLimitReduction, 0.3).find("exceeds"),
            std::string::npos);
  EXPECT_NE(c.apply_failure(2, WheelFailureMode::kFrictionIncrease, NAN), "");
  for (int p = 0; p < 4; ++p) {
    EXPECT_FALSE(c.health(p).off || c.health(p).stuck) << p;
    EXPECT_EQ(c.dry_friction_Nm(p), 2e-4);
    EXPECT_EQ(c.torque_limit_Nm(p), 0.2);
  }
  EXPECT_THROW(WheelCluster({WheelProperties{Vec3::Zero()}}), std::invalid_argument);
}

}  // namespace
}  // namespace cs
