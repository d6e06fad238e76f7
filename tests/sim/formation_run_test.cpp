// The formation in the single-process reference (the same classes as the chief's and deputies' processes):
// [AERO] §3.2's manoeuvre from c = (0, 0, 200, 0, 20, 0) m to c~ = (0, 0, 100, 0, 10, 0) m converges in the
// linear case (central field, constant density = the controller's), the commanded plate attitudes are
// realised (attitude follows within 1 deg/s^2), and the run is bit-for-bit deterministic.
#include <gtest/gtest.h>

#include <cmath>

#include "formation/plate_allocation.h"
#include "formation/plate_attitude.h"
#include "math/frames.h"
#include "models/environment_models.h"
#include "scenario/scenario_loader.h"
#include "sim/satellite_model.h"
#include "sim/single_process_run.h"

namespace cs {
namespace {

const std::string kSource = CS_SOURCE_DIR;
constexpr double kOrbit_s = 5472;
constexpr double kDeg = 3.14159265358979323846 / 180.0;  // 2 pi sqrt(a^3 / mu), a = 6711 km

struct Convergence {
  std::vector<double> peak_r_per_orbit;  // max |e_r| over each orbit
  double settle_s = -1;  // first controller time after which |e_r| < 1 m and |e_v| < 1 mm/s for good
  double final_r_m = 0, final_v_m_s = 0;
  double max_u = 0;
  int saturated = 0, steps = 0;
};

Convergence run_and_measure(const Scenario& sc, std::string* digest = nullptr) {
  Convergence c;
  double last_bad_s = 0;
  const auto res =
      run_single_process(sc, CouplingMode::kLockStep, {},
                         [&](std::uint64_t k, const FormationStepOutput& out, const std::vector<Vec3>&) {
                           const auto& e = out.reports.front().command.deviation;
                           const double er = e.head<3>().norm(), ev = e.tail<3>().norm();
                           const double t = static_cast<double>(k) * sc.step_s;
                           if (er >= 1.0 || ev >= 1e-3) last_bad_s = t;
                           const auto orbit = static_cast<std::size_t>(t / kOrbit_s);
                           if (c.peak_r_per_orbit.size() <= orbit) c.peak_r_per_orbit.resize(orbit + 1, 0.0);
                           c.peak_r_per_orbit[orbit] = std::max(c.peak_r_per_orbit[orbit], er);
                           c.final_r_m = er;
                           c.final_v_m_s = ev;
                           c.max_u = std::max(c.max_u, out.reports.front().command.u_commanded_m_s2.norm());
                           c.saturated += out.reports.front().command.plates.saturated ? 1 : 0;
                           ++c.steps;
                         });
  c.settle_s = last_bad_s;
  if (digest) *digest = res.state_digest;
  return c;
}

TEST(FormationRun, LinearCaseManoeuvreConvergesWithinTwentyFiveOrbits) {
  const Scenario sc = load_scenario(kSource + "/scenarios/formation-linear-340km.yaml");
  const Convergence c = run_and_measure(sc);
  std::printf(
      "linear case: settled (|e_r| < 1 m, |e_v| < 1 mm/s) after %.0f s = %.1f orbits; final %.3g m, "
      "%.3g m/s; max |u| %.3g m/s^2; saturated %d of %d controller steps\n",
      c.settle_s, c.settle_s / kOrbit_s, c.final_r_m, c.final_v_m_s, c.max_u, c.saturated, c.steps);
  EXPECT_LT(c.final_r_m, 1.0);
  EXPECT_LT(c.final_v_m_s, 1e-3);
  EXPECT_LT(c.settle_s, 25 * kOrbit_s);
}

// [AERO] §3.3: with J2, GOST density (x1.5 along the orbit against the controller's 1e-11), IGRF and a
// corotating atmosphere the same linear controller still converges, slower than in the linear case. Without
// J2 it gets below 1 m within 40 orbits; J2's differential perturbation of the pair is a persistent periodic
// disturbance for the HCW-based LQR, which leaves a bounded residual of a few metres (docs/formation.md).
TEST(FormationRun, FullSimulationConvergesSlowerThanTheLinearCase) {
  Scenario sc = load_scenario(kSource + "/scenarios/formation-full-340km.yaml");
  const Convergence c = run_and_measure(sc);
  auto print = [](const char* what, const Convergence& x) {
    std::printf(
        "%s: final |e_r| %.3g m, |e_v| %.3g m/s; max |u| %.3g m/s^2; saturated %d of %d; peak |e_r| per "
        "orbit (m):",
        what, x.final_r_m, x.final_v_m_s, x.max_u, x.saturated, x.steps);
    for (std::size_t i = 0; i < x.peak_r_per_orbit.size(); i += 4)
      std::printf(" %zu:%.3g", i, x.peak_r_per_orbit[i]);
    std::printf("\n");
  };
  print("full simulation", c);
  ASSERT_EQ(c.peak_r_per_orbit.size(), 40u);
  EXPECT_GT(c.peak_r_per_orbit.front(), 150.0);
  EXPECT_LT(c.peak_r_per_orbit[24], 6.0);
  EXPECT_LT(c.peak_r_per_orbit.back(), 6.0);

  sc.environment.gravity.j2_enabled = false;
  const Convergence no_j2 = run_and_measure(sc);
  print("full simulation without J2", no_j2);
  EXPECT_LT(no_j2.peak_r_per_orbit.back(), 1.0);
  EXPECT_GT(no_j2.settle_s, 25 * kOrbit_s);  // slower than the linear case's 20.5 orbits
}

// One chief and four deputies with the chief-reference allocation: each deputy's manoeuvre converges.
TEST(FormationRun, FourDeputiesConvergeWithTheChiefReference) {
  const Scenario sc = load_scenario(kSource + "/scenarios/formation-4-deputies-340km.yaml");
  std::vector<double> last_bad(4, 0), final_r(4, 0), final_v(4, 0);
  std::vector<int> sat(4, 0);
  run_single_process(sc, CouplingMode::kLockStep, {},
                     [&](std::uint64_t k, const FormationStepOutput& out, const std::vector<Vec3>&) {
                       for (std::size_t i = 0; i < 4; ++i) {
                         const auto& e = out.reports[i].command.deviation;
                         final_r[i] = e.head<3>().norm();
                         final_v[i] = e.tail<3>().norm();
                         if (final_r[i] >= 1.0 || final_v[i] >= 1e-3) last_bad[i] = static_cast<double>(k);
                         sat[i] += out.reports[i].command.plates.saturated ? 1 : 0;
                       }
                     });
  for (std::size_t i = 0; i < 4; ++i) {
    std::printf(
        "deputy d%zu: |e_r| < 1 m, |e_v| < 1 mm/s for good after %.1f orbits; final %.3g m, %.3g m/s; "
        "command off the reachable surface in %d controller steps\n",
        i + 1, last_bad[i] / kOrbit_s, final_r[i], final_v[i], sat[i]);
    // From ~100 m to a residual of ≈0.5-1 m: the deputy's plate reaches only a surface of Δf.
    EXPECT_LT(final_r[i], 2.0) << i;
    EXPECT_LT(final_v[i], 2e-3) << i;
  }
}

TEST(FormationRun, SameScenarioGivesTheSameDigestAndNoiseChangesIt) {
  ScenarioOverrides o;
  o.duration_s = 2000;
  Scenario sc = load_scenario(kSource + "/scenarios/formation-linear-340km.yaml", o);
  std::string d1, d2, d3;
  run_and_measure(sc, &d1);
  run_and_measure(sc, &d2);
  EXPECT_EQ(d1, d2);
  sc.formation->position_noise_m = 0.1;
  run_and_measure(sc, &d3);
  EXPECT_NE(d1, d3);
}

// The follow mode realises a commanded plate normal within the formation's limits (1 deg/s^2, 5 deg/s): the
// deputy's attitude reaches the command and the published body rate never changes faster than allowed.
TEST(FormationRun, FollowedAttitudeReachesTheCommandedPlateNormalWithinItsLimits) {
  const Scenario sc = load_scenario(kSource + "/scenarios/formation-linear-340km.yaml");
  SatelliteModel m(sc, *sc.find("deputy"), sc.environment);
  EnvironmentModels env(sc.environment);
  const Vec3 n = plate_normal_lvlh(60 * kDeg, 30 * kDeg);
  const Quat target = plate_attitude_in_lvlh(Quat::Identity(), Vec3::UnitY(), n);
  m.command_attitude(0.0, target);
  Vec3 w_prev = m.omega_body_rad_s();
  double max_rate = 0, max_dw = 0;
  for (int k = 0; k < 120; ++k) {
    m.advance(env.sample(m.state(), m.t_s()), k + 1.0);
    // LVLH turns about its +y (the orbit normal) at |r × v| / r².
    const double n_lvlh = lvlh_angular_velocity_eci(m.state().r_m, m.state().v_m_s).norm();
    const Vec3 w_rel = m.omega_body_rad_s() - m.q_body_to_lvlh().conjugate() * Vec3(0, n_lvlh, 0);
    max_rate = std::max(max_rate, w_rel.norm());
    max_dw = std::max(max_dw, (m.omega_body_rad_s() - w_prev).norm());
    w_prev = m.omega_body_rad_s();
  }
  const Vec3 got = m.q_body_to_lvlh() * Vec3::UnitY();
  EXPECT_LT(std::acos(std::min(1.0, got.dot(n))), 1e-8);
  EXPECT_LE(max_rate, 5 * kDeg * (1 + 1e-9));
  EXPECT_LE(max_dw, 1 * kDeg * 1.0 + 1e-6);  // |Δω| over 1 s ≤ ε_max · 1 s (+ the LVLH rate's turn)
  EXPECT_GT(max_rate, 1 * kDeg);             // it did turn
}

// Realisation by the ADCS (formation-adcs-340km.yaml): a plate attitude 60 deg away is reached by the
// wheels within the guidance's 1 deg/s^2, and the formation's first orbits are the same as with the
// paper's assumed attitude (follow) to a small fraction: the wheels realise the commanded plates.
TEST(FormationRun, AdcsRealisesThePlateCommandsAsTheFollowModeDoes) {
  const Scenario sc = load_scenario(kSource + "/scenarios/formation-adcs-340km.yaml");
  {
    SatelliteModel m(sc, *sc.find("deputy"), sc.environment);
    EnvironmentModels env(sc.environment);
    const Vec3 n = plate_normal_lvlh(60 * kDeg, 30 * kDeg);
    m.command_attitude(0.0, plate_attitude_in_lvlh(Quat::Identity(), Vec3::UnitY(), n));
    double peak_momentum = 0;
    for (int k = 0; k < 200; ++k) {
      m.advance(env.sample(m.state(), m.t_s()), k + 1.0);
      peak_momentum = std::max(peak_momentum, m.telemetry()->cluster_momentum_body_Nms.norm());
    }
    const Vec3 got = m.q_body_to_lvlh() * Vec3::UnitY();
    std::printf("ADCS: 60 deg plate turn, error after 200 s %.3g deg, peak |H| %.3g N m s, mode %s\n",
                std::acos(std::min(1.0, got.dot(n))) / kDeg, peak_momentum, m.telemetry()->mode.c_str());
    EXPECT_LT(std::acos(std::min(1.0, got.dot(n))), 0.01 * kDeg);
    EXPECT_LT(peak_momentum, 0.2);
    EXPECT_EQ(m.telemetry()->mode, "4-wheel");
  }
  ScenarioOverrides o;
  o.duration_s = 2 * 5472;
  Scenario adcs = load_scenario(kSource + "/scenarios/formation-adcs-340km.yaml", o);
  Scenario follow = load_scenario(kSource + "/scenarios/formation-linear-340km.yaml", o);
  const Convergence a = run_and_measure(adcs), f = run_and_measure(follow);
  std::printf("after 2 orbits: |e_r| %.6g m (ADCS) vs %.6g m (follow)\n", a.final_r_m, f.final_r_m);
  EXPECT_NEAR(a.final_r_m, f.final_r_m, 0.01 * f.final_r_m);
  EXPECT_NE(a.final_r_m, f.final_r_m);  // really another attitude history
}

}  // namespace
}  // namespace cs
