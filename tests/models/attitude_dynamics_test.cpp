// Tests of [WHEELS] eq. 2–3 (rigid body + wheels), gravity-gradient and magnetorquer torques against
// conservation laws and closed forms (Euler's axisymmetric nutation, momentum exchange, spin-down,
// libration).
#include "models/attitude_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace cs {
namespace {

constexpr double kMu = 3.986004418e14;

WheelProperties frictionless(const Vec3& axis = Vec3::UnitX(), double jr = 0.01) {
  WheelProperties p;
  p.axis_body = axis;
  p.rotor_inertia_kgm2 = jr;
  p.dry_friction_Nm = 0;
  p.viscous_friction_Nms = 0;
  return p;
}

Mat3 tilted_inertia() {
  Mat3 j;
  j << 100, 2, -3, 2, 80, 1, -3, 1, 60;
  return j;
}

// Independent of the library: G_eci = R(Λ) (Jω + Σ a J_r Ω), T = ½ωᵀJω + Σ J_r (a·ω) Ω + ½ Σ J_r Ω².
Vec3 momentum_eci(const Mat3& j, const WheelCluster& c, const AttitudeState& s) {
  Vec3 g = j * s.omega_body_rad_s;
  for (int p = 0; p < c.size(); ++p)
    g += c.wheel(p).axis_body * c.wheel(p).rotor_inertia_kgm2 * s.wheel_speed_rad_s[p];
  return s.q_body_to_eci.toRotationMatrix() * g;
}
double energy(const Mat3& j, const WheelCluster& c, const AttitudeState& s) {
  const Vec3& w = s.omega_body_rad_s;
  double e = 0.5 * w.dot(j * w);
  for (int p = 0; p < c.size(); ++p) {
    const double jr = c.wheel(p).rotor_inertia_kgm2, om = s.wheel_speed_rad_s[p];
    e += jr * c.wheel(p).axis_body.dot(w) * om + 0.5 * jr * om * om;
  }
  return e;
}

AttitudeState state(const Vec3& w, const Eigen::VectorXd& speeds, const Quat& q = Quat::Identity()) {
  AttitudeState s;
  s.q_body_to_eci = q;
  s.omega_body_rad_s = w;
  s.wheel_speed_rad_s = speeds;
  return s;
}

TEST(AttitudeDynamics, TorqueFreeConservesMomentumEnergyAndNorm) {
  const Mat3 j = tilted_inertia();
  const WheelCluster c = WheelCluster::ge_pyramid(72 * M_PI / 180, frictionless());
  const AttitudeState s0 = state(Vec3(0.05, -0.1, 0.08), Eigen::Vector4d(100, -50, 30, 80),
                                 Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())));
  AttitudePropagator prop(AttitudeDynamics(j, c), 0, s0);
  const Vec3 g0 = momentum_eci(j, c, s0);
  const double e0 = energy(j, c, s0);
  double worst_norm = 0;
  for (int k = 1; k <= 100; ++k) {
    prop.advance_to(10.0 * k, {});
    worst_norm = std::max(worst_norm, std::abs(prop.state().q_body_to_eci.norm() - 1));
  }
  EXPECT_LT((momentum_eci(j, c, prop.state()) - g0).norm() / g0.norm(), 1e-9);
  EXPECT_LT(std::abs(energy(j, c, prop.state()) - e0) / e0, 1e-9);
  EXPECT_LT(worst_norm, 1e-12);
  EXPECT_GT((prop.state().wheel_speed_rad_s - s0.wheel_speed_rad_s).norm(), 1e-3);  // rotors did couple
  EXPECT_NEAR(prop.t_s(), 1000, 0);
}

TEST(AttitudeDynamics, QuaternionKinematicsDirection) {
  // Λ̇ = ½ Λ ∘ ω with ω = (0, 0, w) in body: the body x axis turns towards ECI +y.
  AttitudePropagator prop(AttitudeDynamics(Vec3(1, 2, 3).asDiagonal().toDenseMatrix(), WheelCluster()), 0,
                          state(Vec3(0, 0, 0.1), Eigen::VectorXd()), 0.05);
  prop.advance_to(5, {});
  const Vec3 x_eci = prop.state().q_body_to_eci * Vec3::UnitX();
  EXPECT_LT((x_eci - Vec3(std::cos(0.5), std::sin(0.5), 0)).norm(), 1e-12);
}

TEST(AttitudeDynamics, AxisymmetricNutationFrequency) {
  const double j1 = 50, j3 = 80, w3 = 0.2, wp = 0.01;
  const Mat3 j = Vec3(j1, j1, j3).asDiagonal();
  // Without wheels λ = (J3 − J1)/J1 ω3; with a z wheel of momentum h, λ = ((J3 − J1) ω3 + h)/J1.
  for (const double h : {0.0, 10.0}) {
    const WheelCluster c({frictionless(Vec3::UnitZ(), 0.05)});
    AttitudePropagator prop(AttitudeDynamics(j, c), 0,
                            state(Vec3(wp, 0, w3), Eigen::VectorXd::Constant(1, h / 0.05)));
    prop.advance_to(100, {});
    const double lambda = ((j3 - j1) * w3 + h) / j1, t = 100;
    const Vec3 w = prop.state().omega_body_rad_s;
    EXPECT_NEAR(w.x(), wp * std::cos(lambda * t), 1e-12) << h;
    EXPECT_NEAR(w.y(), wp * std::sin(lambda * t), 1e-12) << h;
    EXPECT_NEAR(w.z(), w3, 1e-14) << h;
  }
}

TEST(AttitudeDynamics, MomentumExchange) {
  const Mat3 j = Vec3(10, 12, 14).asDiagonal();
  const double jr = 0.01, m = 0.1, t = 20;
  const WheelCluster c({frictionless(Vec3::UnitX(), jr)});
  AttitudePropagator prop(AttitudeDynamics(j, c), 0, state(Vec3::Zero(), Eigen::VectorXd::Zero(1)));
  AttitudeInputs in;
  in.wheel_torque_command_Nm = Eigen::VectorXd::Constant(1, m);
  prop.advance_to(t, in);
  // J includes the rotor, so the platform that reacts has J_x − J_r about x.
  EXPECT_LT((prop.state().omega_body_rad_s - Vec3(-m * t / (10 - jr), 0, 0)).norm(), 1e-13);
  EXPECT_LT(momentum_eci(j, c, prop.state()).norm(), 1e-13);
  // Rotor's absolute spin momentum J_r (a·ω + Ω) = m t.
  EXPECT_NEAR(jr * (prop.state().omega_body_rad_s.x() + prop.state().wheel_speed_rad_s[0]), m * t, 1e-12);
}

TEST(AttitudeDynamics, ViscousSpinDownTimeConstant) {
  const double jx = 10, jr = 0.01, visc = 1e-4, w0 = 100;
  WheelProperties p = frictionless(Vec3::UnitX(), jr);
  p.viscous_friction_Nms = visc;
  const WheelCluster c({p});
  AttitudePropagator prop(AttitudeDynamics(Vec3(jx, 12, 14).asDiagonal(), c), 0,
                          state(Vec3::Zero(), Eigen::VectorXd::Constant(1, w0)));
  ASSERT_EQ(prop.apply_wheel_failure(1, WheelFailureMode::kOff), "");
  AttitudeInputs in;
  in.wheel_torque_command_Nm = Eigen::VectorXd::Constant(1, 0.2);  // ignored: wheel is off
  prop.advance_to(200, in);
  const double tau = jr * (1 - jr / jx) / visc;  // reduced inertia of the rotor against the free body
  EXPECT_NEAR(prop.state().wheel_speed_rad_s[0], w0 * std::exp(-200 / tau), 1e-8 * w0);
  EXPECT_NEAR(momentum_eci(Vec3(jx, 12, 14).asDiagonal(), c, prop.state()).x(), jr * w0, 1e-13);
}

TEST(AttitudeDynamics, CoulombSpinDownStopsOnTime) {
  const double jx = 10, jr = 0.01, dry = 2e-4, w0 = 20;
  WheelProperties p = frictionless(Vec3::UnitX(), jr);
  p.dry_friction_Nm = dry;
  const WheelCluster c({p});
  const Mat3 j = Vec3(jx, 12, 14).asDiagonal();
  AttitudePropagator prop(AttitudeDynamics(j, c), 0, state(Vec3::Zero(), Eigen::VectorXd::Constant(1, w0)));
  ASSERT_EQ(prop.apply_wheel_failure(1, WheelFailureMode::kOff), "");
  const double jeff = jr * (1 - jr / jx), t_stop = jeff * w0 / dry;  // ≈ J_r Ω0 / m^fm = 999 s
  prop.advance_to(t_stop / 2, {});
  EXPECT_NEAR(prop.state().wheel_speed_rad_s[0], w0 / 2, 1e-9 * w0);
  prop.advance_to(t_stop - 0.05, {});
  EXPECT_NEAR(prop.state().wheel_speed_rad_s[0], 0.05 * dry / jeff, 1e-9);
  prop.advance_to(t_stop + 0.2, {});  // stopped within 0.2 s (10 τ_f)
  EXPECT_LT(std::abs(prop.state().wheel_speed_rad_s[0]), 1e-6);
  EXPECT_GT(prop.state().wheel_speed_rad_s[0], -1e-12);  // no reversal
  prop.advance_to(t_stop + 100, {});
  EXPECT_LT(std::abs(prop.state().wheel_speed_rad_s[0]), 1e-12);
  EXPECT_NEAR(prop.state().omega_body_rad_s.x(), jr * w0 / jx, 1e-12);  // momentum went to the body
}

TEST(AttitudeDynamics, StuckWheelLocksAndBodyIsRigid) {
  const Mat3 j = tilted_inertia();
  WheelCluster c = WheelCluster::ge_pyramid(72 * M_PI / 180, frictionless());
  const AttitudeState s0 = state(Vec3(0.02, -0.01, 0.03), Eigen::Vector4d(100, 50, -30, 20));
  AttitudePropagator prop(AttitudeDynamics(j, c), 0, s0);
  const Vec3 g0 = momentum_eci(j, c, s0);
  ASSERT_EQ(prop.apply_wheel_failure(2, WheelFailureMode::kStuck), "");
  EXPECT_EQ(prop.state().wheel_speed_rad_s[1], 0);
  EXPECT_LT((momentum_eci(j, c, prop.state()) - g0).norm(), 1e-13);
  AttitudeInputs in;
  in.wheel_torque_command_Nm = Eigen::Vector4d(0.1, 0.1, -0.1, 0.05);
  for (int k = 1; k <= 20; ++k) {
    prop.advance_to(10.0 * k, in);
    ASSERT_EQ(prop.state().wheel_speed_rad_s[1], 0) << k;
  }
  EXPECT_LT((momentum_eci(j, c, prop.state()) - g0).norm() / g0.norm(), 1e-10);

  // All four stuck: identical to a rigid body of inertia J without wheels.
  for (int p = 1; p <= 4; ++p) ASSERT_EQ(prop.apply_wheel_failure(p, WheelFailureMode::kStuck), "");
  const AttitudeState locked = prop.state();
  EXPECT_LT((momentum_eci(j, c, locked) - g0).norm() / g0.norm(), 1e-10);
  AttitudePropagator rigid(AttitudeDynamics(j, WheelCluster()), 200,
                           state(locked.omega_body_rad_s, Eigen::VectorXd(), locked.q_body_to_eci));
  prop.advance_to(400, in);
  rigid.advance_to(400, {});
  EXPECT_LT((prop.state().omega_body_rad_s - rigid.state().omega_body_rad_s).norm(), 1e-13);
  EXPECT_LT(prop.state().q_body_to_eci.angularDistance(rigid.state().q_body_to_eci), 1e-12);
  EXPECT_EQ(prop.state().wheel_speed_rad_s, Eigen::Vector4d::Zero());
}

TEST(AttitudeDynamics, MomentumLimitRespected) {
  const double jr = 0.01;
  WheelProperties p;  // m^m 0.2, h^m 10, dry 2e-4
  p.rotor_inertia_kgm2 = jr;
  const WheelCluster c({p});
  AttitudePropagator prop(AttitudeDynamics(Vec3(10, 12, 14).asDiagonal(), c), 0,
                          state(Vec3::Zero(), Eigen::VectorXd::Zero(1)));
  AttitudeInputs in;
  in.wheel_torque_command_Nm = Eigen::VectorXd::Constant(1, 1.0);  // clamped to 0.2 N·m
  prop.advance_to(10, in);
  const double h10 = jr * prop.state().wheel_speed_rad_s[0];
  // Below h^m: torque limit only. Tolerance m^fm × one step: the step that crosses the friction kink at
  // Ω = 0 sees friction in 5 of its 6 RK4 weights (a fixed step has O(h) error at a kink).
  EXPECT_NEAR(h10, (0.2 - 2e-4) * 10 * 10 / (10 - jr), 2e-4 * 0.01);
  double worst = 0;
  for (int k = 1; k <= 100; ++k) {
    prop.advance_to(10 + k, in);
    worst = std::max(worst, jr * prop.state().wheel_speed_rad_s[0]);
  }
  EXPECT_LE(worst, 10.0);
  EXPECT_GT(worst, 10.0 - 1e-3);
}

TEST(AttitudeDynamics, GravityGradientTorque) {
  const Mat3 j = Vec3(1, 2, 3).asDiagonal();
  const double r = 7e6;
  for (const Vec3& u : std::vector<Vec3>{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), Vec3(0, 0, -1)})
    EXPECT_LT(gravity_gradient_torque_Nm(j, r * u, kMu).norm(), 1e-25) << u.transpose();
  // r_b = r (1,1,0)/√2: r × J r = r²/2 (1,1,0) × (1,2,0) = (0,0,r²/2) → 1.5 μ / r³ about z.
  const Vec3 t = gravity_gradient_torque_Nm(j, r * Vec3(1, 1, 0).normalized(), kMu);
  EXPECT_LT((t - Vec3(0, 0, 1.5 * kMu / (r * r * r))).norm(), 1e-20);
}

TEST(AttitudeDynamics, PitchLibrationFrequency) {
  // Body x along-track, y orbit normal, z radial: θ̈ = −3n² (J1 − J3)/J2 θ.
  const double r = 7e6, n = std::sqrt(kMu / (r * r * r)), theta0 = 0.01;
  const Vec3 jd(120, 100, 40);
  auto pos = [&](double t) { return Vec3(r * std::cos(n * t), r * std::sin(n * t), 0); };
  Mat3 lvlh0;
  lvlh0.col(0) = Vec3::UnitY();
  lvlh0.col(1) = Vec3::UnitZ();
  lvlh0.col(2) = Vec3::UnitX();
  const Quat q0(lvlh0 * Eigen::AngleAxisd(theta0, Vec3::UnitY()).toRotationMatrix());
  AttitudePropagator prop(AttitudeDynamics(jd.asDiagonal(), WheelCluster()), 0,
                          state(Vec3(0, n, 0), Eigen::VectorXd(), q0), 0.5);
  AttitudeInputs in;
  in.position_eci_m = pos;
  const double expected = n * std::sqrt(3 * (jd[0] - jd[2]) / jd[1]);
  std::vector<double> up;  // upward zero crossings of θ
  double prev = theta0, tprev = 0;
  for (double t = 5; t <= 3 * 2 * M_PI / expected; t += 5) {
    prop.advance_to(t, in);
    const Vec3 zr = pos(t).normalized(), yl = Vec3::UnitZ(), xl = yl.cross(zr);
    const Vec3 zb = prop.state().q_body_to_eci * Vec3::UnitZ();
    const double th = std::atan2(zb.dot(xl), zb.dot(zr));
    EXPECT_LT(std::abs(th), 1.01 * theta0);
    EXPECT_LT(std::abs((prop.state().q_body_to_eci * Vec3::UnitY()).z() - 1), 1e-9);  // stays in plane
    if (prev < 0 && th >= 0) up.push_back(tprev + (t - tprev) * (-prev) / (th - prev));
    prev = th;
    tprev = t;
  }
  ASSERT_GE(up.size(), 2u);
  const double period = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  EXPECT_NEAR(2 * M_PI / period, expected, 0.01 * expected);
  EXPECT_NEAR(2 * M_PI / period, expected, 1e-3 * expected);  // tighter than asked: small-angle theory
}

TEST(AttitudeDynamics, MagnetorquerSignConvention) {
  EXPECT_LT((magnetorquer_torque_Nm(Vec3::UnitX(), Vec3::UnitY()) - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT(magnetorquer_torque_Nm(Vec3(2, -1, 3), 1e-5 * Vec3(2, -1, 3)).norm(), 1e-20);
  // Through the dynamics: B is given in ECI and rotated into body axes.
  const AttitudeDynamics dyn(10 * Mat3::Identity(), WheelCluster());
  AttitudeInputs in;
  in.dipole_body_Am2 = Vec3(100, 0, 0);
  in.b_field_eci_T = Vec3(0, 3e-5, 0);
  Eigen::VectorXd dy = dyn.derivative(0, dyn.to_vector(state(Vec3::Zero(), Eigen::VectorXd())), in);
  EXPECT_LT((dy.segment<3>(4) - Vec3(0, 0, 3e-4)).norm(), 1e-18);
  // Body turned +90° about z: body x = ECI y, so L is along B and there is no torque.
  const Quat q(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  dy = dyn.derivative(0, dyn.to_vector(state(Vec3::Zero(), Eigen::VectorXd(), q)), in);
  EXPECT_LT(dy.segment<3>(4).norm(), 1e-18);
  // Body turned +90° about x: body z = −ECI y, so B_body = (0, 0, −B) and L × B = (0, 100 B, 0).
  const Quat qx(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()));
  dy = dyn.derivative(0, dyn.to_vector(state(Vec3::Zero(), Eigen::VectorXd(), qx)), in);
  EXPECT_LT((dy.segment<3>(4) - Vec3(0, 3e-4, 0)).norm(), 1e-18);
}

TEST(AttitudeDynamics, RejectsBadInputs) {
  const WheelCluster c({frictionless(Vec3::UnitX(), 1.0)});
  EXPECT_THROW(AttitudeDynamics(Mat3::Identity(), c), std::invalid_argument);  // J − J_r a aᵀ singular
  const AttitudeDynamics dyn(Mat3::Identity() * 10, c);
  EXPECT_THROW(dyn.to_vector(state(Vec3::Zero(), Eigen::VectorXd::Zero(2))), std::invalid_argument);
  EXPECT_THROW(AttitudePropagator(dyn, 0, state(Vec3::Zero(), Eigen::VectorXd::Zero(1)), 0.5),
               std::invalid_argument);  // step longer than the friction smoothing time
}

}  // namespace
}  // namespace cs

namespace cs {
namespace {

// Eq. 3 with flexible modes: a body with two undamped panel modes and spinning wheels conserves G_eci and the
// total energy T + V; one mode coupled about one principal axis oscillates at ω / √(1 − d²/(μ J)) (body free,
// the closed form of the 2-DOF system J ω̇ + d q̈ = 0, d ω̇ + μ q̈ = −μ ω² q); damping dissipates.
TEST(AttitudeDynamics, FlexibleModesConserveMomentumAndEnergy) {
  const Mat3 j = tilted_inertia();
  const WheelCluster c = WheelCluster::ge_pyramid(72 * M_PI / 180, frictionless());
  std::vector<FlexibleMode> modes(2);
  modes[0] = {5.0, 2 * M_PI * 0.4, 0.0, Vec3(0, 6, 1)};
  modes[1] = {3.0, 2 * M_PI * 1.1, 0.0, Vec3(2, 0, -3)};
  AttitudeState s0 = state(Vec3(0.02, -0.03, 0.01), Eigen::Vector4d(50, -20, 10, 30));
  s0.flex_q = Eigen::Vector2d(0.01, -0.02);
  s0.flex_rate = Eigen::Vector2d(0.0, 0.05);
  const AttitudeDynamics dyn(j, c, kMu, modes);
  AttitudePropagator prop(dyn, 0, s0, 0.002);
  const Vec3 g0 = dyn.angular_momentum_eci_Nms(s0);
  const double e0 = dyn.kinetic_energy_J(s0) + dyn.flexible_potential_energy_J(s0);
  prop.advance_to(200, {});
  const AttitudeState& s = prop.state();
  EXPECT_LT((dyn.angular_momentum_eci_Nms(s) - g0).norm() / g0.norm(), 1e-10);
  EXPECT_LT(std::abs(dyn.kinetic_energy_J(s) + dyn.flexible_potential_energy_J(s) - e0) / e0, 1e-9);
  EXPECT_GT(std::abs(s.flex_q[0] - s0.flex_q[0]), 1e-4);  // the panels did move
}

TEST(AttitudeDynamics, FlexibleModeCoupledFrequency) {
  const Mat3 j = Vec3(100, 80, 60).asDiagonal();
  const double mu = 4, w = 2 * M_PI * 0.5, d = 10;  // d²/(μ J_z) = 100 / 240
  const AttitudeDynamics dyn(j, WheelCluster(), kMu, {FlexibleMode{mu, w, 0.0, Vec3(0, 0, d)}});
  AttitudeState s0 = state(Vec3::Zero(), Eigen::VectorXd(0));
  s0.flex_q = Eigen::VectorXd::Constant(1, 0.01);
  s0.flex_rate = Eigen::VectorXd::Zero(1);
  AttitudePropagator prop(dyn, 0, s0, 0.002);
  // Zero crossings of q over 20 s give the period.
  std::vector<double> crossings;
  double prev = s0.flex_q[0], t = 0;
  for (int k = 1; k <= 20000; ++k) {
    prop.advance_to(k * 0.001, {});
    const double q = prop.state().flex_q[0];
    if ((prev > 0) != (q > 0)) crossings.push_back(t + 0.001 * prev / (prev - q));
    prev = q;
    t = k * 0.001;
  }
  ASSERT_GE(crossings.size(), 10u);
  const double period =
      2 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double expected = 2 * M_PI / (w / std::sqrt(1 - d * d / (mu * j(2, 2))));
  EXPECT_NEAR(period, expected, 1e-6 * expected);
  EXPECT_NEAR(prop.state().omega_body_rad_s.head<2>().norm(), 0, 1e-15);  // only the z axis moves
}

TEST(AttitudeDynamics, FlexibleModeDampingDissipates) {
  const Mat3 j = Vec3(100, 80, 60).asDiagonal();
  const AttitudeDynamics dyn(j, WheelCluster(), kMu, {FlexibleMode{4, 2 * M_PI * 0.5, 0.05, Vec3(0, 0, 10)}});
  AttitudeState s0 = state(Vec3::Zero(), Eigen::VectorXd(0));
  s0.flex_q = Eigen::VectorXd::Constant(1, 0.01);
  s0.flex_rate = Eigen::VectorXd::Zero(1);
  AttitudePropagator prop(dyn, 0, s0, 0.01);
  const double e0 = dyn.kinetic_energy_J(s0) + dyn.flexible_potential_energy_J(s0);
  prop.advance_to(30, {});
  const double e1 = dyn.kinetic_energy_J(prop.state()) + dyn.flexible_potential_energy_J(prop.state());
  EXPECT_LT(e1, 0.05 * e0);  // δ ω t ≈ 4.7 over 30 s
  EXPECT_NEAR(dyn.angular_momentum_body_Nms(prop.state()).norm(), 0, 1e-12);
  EXPECT_THROW(AttitudeDynamics(j, WheelCluster(), kMu, {FlexibleMode{1, 1, 0, Vec3(0, 0, 8)}}),
               std::invalid_argument);  // d²/μ = 64 > J_z = 60
}

}  // namespace
}  // namespace cs
