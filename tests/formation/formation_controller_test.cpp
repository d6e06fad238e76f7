// The [AERO] §3.2 manoeuvre in the linear model: the chief's controller (LQR with the paper's weights and
// plate allocation, attitude following at once as the paper assumes) takes the deputy from the HCW motion
// c = (0, 0, 200, 0, 20, 0) m to c̃ = (0, 0, 100, 0, 10, 0) m under ẋ = A x + B u_realised (exact zero-order
// hold over the controller's period), with constant density: the deviation converges below 1 m and 1 mm/s.
#include "formation/formation_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace cs {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// [AERO] §3.2: 340 km circular, ρ = 1e-11 kg/m³ constant, S = 0.6 m², m = 26 kg, target c̃ = (0, 0, 100, 0,
// 10, 0).
FormationControllerConfig paper_case() {
  const double mu = 3.986004418e14, a = 6371e3 + 340e3;
  FormationControllerConfig cfg;
  cfg.omega_rad_s = std::sqrt(mu / (a * a * a));
  cfg.k_m_s2 = 1e-11 * (mu / a) * 0.6 / 26;
  cfg.target = {0, 0, 100, 0, 10, 0};
  return cfg;
}

TEST(FormationController, Section32ManoeuvreConvergesInTheLinearModel) {
  const FormationControllerConfig cfg = paper_case();
  const FormationController ctl(cfg);
  const double period_s = 10, orbit_s = 2 * M_PI / cfg.omega_rad_s;
  // Exact discretisation of ẋ = A x + B u with u held: [Φ Γ] from exp([[A, B], [0, 0]] T).
  Eigen::Matrix<double, 9, 9> m = Eigen::Matrix<double, 9, 9>::Zero();
  m.topLeftCorner<6, 6>() = hcw_a(cfg.omega_rad_s);
  m.topRightCorner<6, 3>() = hcw_b();
  const Eigen::Matrix<double, 9, 9> e = (m * period_s).exp();
  const Mat6 phi = e.topLeftCorner<6, 6>();
  const Eigen::Matrix<double, 6, 3> gamma = e.topRightCorner<6, 3>();
  const RelativeState s0 = hcw_state({0, 0, 200, 0, 20, 0}, cfg.omega_rad_s, 0);
  Vec6 x;
  x << s0.r_lvlh_m, s0.v_lvlh_m_s;
  double converged_at = -1, saturated_s = 0;
  const int steps = static_cast<int>(30 * orbit_s / period_s);
  for (int k = 0; k < steps; ++k) {
    const double t = k * period_s;
    RelativeState s;
    s.r_lvlh_m = x.head<3>();
    s.v_lvlh_m_s = x.tail<3>();
    const FormationCommand c = ctl.command(t, s);
    if (c.plates.saturated) saturated_s += period_s;
    const bool inside = c.deviation.head<3>().norm() < 1.0 && c.deviation.tail<3>().norm() < 1e-3;
    if (inside && converged_at < 0) converged_at = t;
    if (!inside) converged_at = -1;  // must stay inside
    x = phi * x + gamma * c.u_realised_m_s2;
  }
  std::printf("converged below 1 m and 1 mm/s after %.1f orbits (%.0f s), saturated for %.0f s\n",
              converged_at / orbit_s, converged_at, saturated_s);
  ASSERT_GE(converged_at, 0) << "not converged in 30 orbits";
  EXPECT_LT(converged_at / orbit_s, 25);
}

TEST(FormationController, FeasibleCommandsAreRealisedExactly) {
  const FormationControllerConfig cfg = paper_case();
  const FormationController ctl(cfg);
  RelativeState s = hcw_state(cfg.target, cfg.omega_rad_s, 500);
  s.r_lvlh_m += Vec3(2, -1, 3);  // a small deviation: a small, feasible command
  const FormationCommand c = ctl.command(500, s);
  EXPECT_FALSE(c.plates.saturated);
  EXPECT_LT((c.u_realised_m_s2 - c.u_commanded_m_s2).norm(), 1e-9 * c.u_commanded_m_s2.norm());
  EXPECT_LT((c.u_commanded_m_s2 + ctl.lqr().K * c.deviation).norm(), 1e-18);
}

}  // namespace
}  // namespace cs
