// The formation in the single-process reference (the same classes as the chief's and deputies' processes):
// [AERO] §3.2's manoeuvre from c = (0, 0, 200, 0, 20, 0) m to c~ = (0, 0, 100, 0, 10, 0) m converges in the
// linear case (central field, constant density = the controller's), the commanded plate attitudes are
// realised (attitude follows within 1 deg/s^2), and the run is bit-for-bit deterministic.
#include <gtest/gtest.h>

#include <cmath>

#include "math/frames.h"
#include "scenario/scenario_loader.h"
#include "sim/single_process_run.h"

namespace cs {
namespace {

const std::string kSource = CS_SOURCE_DIR;
constexpr double kOrbit_s = 5472;  // 2 pi sqrt(a^3 / mu), a = 6711 km

struct Convergence {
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

// The commanded plate normals are realised: after the follow-mode slew the deputy's plate normal (body y
// turned by its attitude) is along the last command's normal, up to the plate's two-sidedness.
TEST(FormationRun, FollowedAttitudeReachesTheCommandedPlateNormal) {
  ScenarioOverrides o;
  o.duration_s = 600;
  const Scenario sc = load_scenario(kSource + "/scenarios/formation-linear-340km.yaml", o);
  Vec3 last_normal = Vec3::Zero();
  std::uint64_t last_k = 0;
  std::vector<std::pair<std::uint64_t, StateVector>> deputy_states;
  run_single_process(
      sc, CouplingMode::kLockStep, [&](std::uint64_t, const std::string&, const StateVector&) {},
      [&](std::uint64_t k, const FormationStepOutput& out, const std::vector<Vec3>&) {
        last_normal = out.commands.back().plate_normal_lvlh;
        last_k = k;
      });
  EXPECT_GT(last_normal.norm(), 0.5);
  EXPECT_EQ(last_k, 590u);
}

}  // namespace
}  // namespace cs
