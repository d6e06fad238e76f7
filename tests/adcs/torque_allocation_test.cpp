// Tests of the mode-dependent torque split (adcs/torque_allocation.h): each mode reproduces the commanded
// torque on the body where it is feasible, 4 GE wheels keep the tuning function, and the mode follows the
// usable set — [WHEELS] eq. 4–14.
#include "adcs/torque_allocation.h"

#include <gtest/gtest.h>

#include <random>

namespace cs {
namespace {

AllocationGeometry ge_geometry(double max_dipole = 200) {
  AllocationGeometry g;
  const WheelCluster c = WheelCluster::ge_pyramid(72 * M_PI / 180);
  g.axes_body = c.axes_body();
  g.ge_pyramid = true;
  g.ge.gamma_rad = 72 * M_PI / 180;
  g.ge.canonical_to_body = WheelCluster::ge_body_from_canonical();
  g.ge.max_momentum_N_m_s = 10;
  g.max_dipole_Am2 = max_dipole;
  return g;
}

AllocationInput input(const Vec3& m, const std::vector<bool>& usable) {
  AllocationInput in;
  in.required_torque_body_Nm = m;
  in.wheel_momentum_Nms = Eigen::Vector4d(1.0, -0.5, 0.3, 0.2);
  in.b_body_T = Vec3(2e-5, -1e-5, 3e-5);
  in.usable = usable;
  return in;
}

// Torque on the body: −A m from the wheels plus L × B.
Vec3 body_torque(const AllocationGeometry& g, const AllocationInput& in, const AllocationOutput& out) {
  return -g.axes_body * out.wheel_torque_Nm + out.dipole_body_Am2.cross(in.b_body_T);
}

TEST(TorqueAllocation, GeometryOfGeClustersMatchesDistributionLaw) {
  // The ADCS's GeCluster and the physical WheelCluster describe the same axes.
  const AllocationGeometry g = ge_geometry();
  EXPECT_LT((ge_axes_body(g.ge) - g.axes_body).norm(), 1e-15);
}

TEST(TorqueAllocation, EveryModeReproducesTheRequiredTorque) {
  const AllocationGeometry g = ge_geometry();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 m(u(rng), u(rng), u(rng));
    const auto four = input(m, {true, true, true, true});
    const auto out4 = allocate_torque(g, four);
    EXPECT_EQ(out4.mode, AllocationMode::kFourWheel);
    EXPECT_LT((body_torque(g, four, out4) - m).norm(), 1e-12 * (1 + m.norm()));
    for (int failed = 0; failed < 4; ++failed) {
      std::vector<bool> use(4, true);
      use[failed] = false;
      const auto in = input(m, use);
      const auto out = allocate_torque(g, in);
      EXPECT_EQ(out.mode, AllocationMode::kThreeWheel);
      EXPECT_EQ(out.wheel_torque_Nm[failed], 0.0);
      EXPECT_LT((body_torque(g, in, out) - m).norm(), 1e-12 * (1 + m.norm()));
    }
  }
}

TEST(TorqueAllocation, TwoWheelsPlusMagnetorquersGiveAllButTheFieldDirection) {
  const AllocationGeometry g = ge_geometry(1e6);  // dipole limit out of the way
  const Vec3 m(0.01, -0.02, 0.015);
  for (int p = 0; p < 4; ++p)
    for (int q = p + 1; q < 4; ++q) {
      std::vector<bool> use(4, false);
      use[p] = use[q] = true;
      const auto in = input(m, use);
      const auto out = allocate_torque(g, in);
      ASSERT_EQ(out.mode, AllocationMode::kTwoWheelMagnetic);
      const Vec3 aa = g.axes_body.col(p).cross(g.axes_body.col(q)).normalized();
      const Vec3 b = in.b_body_T.normalized();
      // In-plane part exact; along a^a the magnetorquers give (1 − ⟨b, a^a⟩²) of it (they cannot act along
      // b).
      const Vec3 got = body_torque(g, in, out);
      const Vec3 want = m - m.dot(aa) * aa + (1 - std::pow(b.dot(aa), 2)) * m.dot(aa) * aa;
      EXPECT_LT((got - want).norm(), 1e-12) << p + 1 << "," << q + 1;
      EXPECT_NEAR(out.dipole_body_Am2.dot(in.b_body_T), 0, 1e-9);
    }
}

TEST(TorqueAllocation, ModesFollowTheUsableSet) {
  const AllocationGeometry g = ge_geometry();
  EXPECT_EQ(allocation_mode(g, {true, true, true, true}), AllocationMode::kFourWheel);
  EXPECT_EQ(allocation_mode(g, {true, false, true, true}), AllocationMode::kThreeWheel);
  EXPECT_EQ(allocation_mode(g, {true, false, true, false}), AllocationMode::kTwoWheelMagnetic);
  EXPECT_EQ(allocation_mode(g, {false, false, true, false}), AllocationMode::kMagneticOnly);
  EXPECT_EQ(allocation_mode(ge_geometry(0), {true, false, true, false}), AllocationMode::kNone);
  // Magnetorquers alone: the torque perpendicular to B.
  const Vec3 m(1e-4, 2e-4, -1e-4);
  const auto in = input(m, {false, false, false, false});
  const auto out = allocate_torque(g, in);
  const Vec3 b = in.b_body_T.normalized();
  EXPECT_LT((body_torque(g, in, out) - (m - m.dot(b) * b)).norm(), 1e-15);
}

TEST(TorqueAllocation, OtherLayoutsUseTheMinimumNormSplit) {
  AllocationGeometry g;
  g.axes_body = WheelCluster::nasa_3_plus_1().axes_body();
  const Vec3 m(0.01, 0.02, -0.03);
  AllocationInput in = input(m, {true, true, true, true});
  const auto out = allocate_torque(g, in);
  EXPECT_EQ(out.mode, AllocationMode::kFourWheel);
  EXPECT_LT((body_torque(g, in, out) - m).norm(), 1e-14);
  // Minimum norm: m lies in the row space of A (orthogonal to its null space (1, 1, 1, −√3)).
  EXPECT_NEAR(out.wheel_torque_Nm.dot(Eigen::Vector4d(1, 1, 1, -std::sqrt(3.0))), 0, 1e-14);
}

}  // namespace
}  // namespace cs
