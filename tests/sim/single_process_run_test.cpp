// The single-process reference: deterministic, and its lock-step coupling error against a continuously
// evaluated environment is small and shrinks with the macro step (docs/architecture.md "Coupling").
#include "sim/single_process_run.h"

#include <gtest/gtest.h>

#include "scenario/scenario_loader.h"

namespace cs {
namespace {

std::string pair_yaml(double step_s, double duration_s, int window_steps = 1) {
  return R"(
run: {environment_window_steps: )" +
         std::to_string(window_steps) + R"(}
name: coupling
epoch: "2012-01-01T00:00:00Z"
step_s: )" +
         std::to_string(step_s) +
         R"(
duration_s: )" +
         std::to_string(duration_s) +
         R"(
environment:
  atmosphere: {model: exponential}
satellites:
  - id: a
    mass_kg: 26
    aero:
      body_area_m2: 0.1
      plates: [{normal_body: [0, 1, 0], area_m2: 0.6}]
    orbit: {elements: {altitude_m: 340000, e: 0, i_deg: 51.7, raan_deg: 0, argp_deg: 0, true_anomaly_deg: 0}}
  - id: b
    mass_kg: 26
    aero:
      body_area_m2: 0.1
      plates: [{normal_body: [1, 0, 0], area_m2: 0.6}]
    orbit: {hcw: {chief: a, c_m: [0, 0, 200, 0, 20, 0]}}
)";
}

TEST(SingleProcessRun, SameScenarioGivesBitIdenticalDigest) {
  const Scenario sc = load_scenario_text(pair_yaml(1.0, 600), "inline");
  const auto r1 = run_single_process(sc, CouplingMode::kLockStep);
  const auto r2 = run_single_process(sc, CouplingMode::kLockStep);
  EXPECT_EQ(r1.state_digest, r2.state_digest);
  EXPECT_EQ(r1.state_digest.size(), 64u);
}

// Lock-step (sample held over the step) against continuous evaluation over one orbit: the position difference
// is the coupling error. With the scale-height correction it is far below the drag displacement itself.
TEST(SingleProcessRun, CouplingErrorIsSmallAndShrinksWithStep) {
  double err[2];
  const double steps[2] = {10.0, 1.0};
  for (int i = 0; i < 2; ++i) {
    const Scenario sc = load_scenario_text(pair_yaml(steps[i], 5500), "inline");
    const auto lock = run_single_process(sc, CouplingMode::kLockStep);
    const auto cont = run_single_process(sc, CouplingMode::kContinuous);
    err[i] = (lock.final_eci.at("b").r_m - cont.final_eci.at("b").r_m).norm();
  }
  RecordProperty("coupling_error_dt10_m", std::to_string(err[0]));
  RecordProperty("coupling_error_dt1_m", std::to_string(err[1]));
  std::printf("coupling error after one orbit: dt=10 s: %.3e m, dt=1 s: %.3e m\n", err[0], err[1]);
  EXPECT_LT(err[1], 1e-2);  // 1 cm after an orbit at 340 km with dt = 1 s
  EXPECT_LT(err[1], err[0]);
}

// Windowed sampling (W steps answered at once along the predicted trajectory) against continuous evaluation:
// the prediction ignores only the drag over the window, so the coupling error stays that of the per-step
// exchange, and the windows' own contribution (against W = 1) is orders of magnitude below it. (Here it is
// nil: the prediction misses a millimetre of drag over the window, and the satellite's scale-height
// correction of the sampled density along its own altitude cancels that to below the last bit of its state.)
TEST(SingleProcessRun, WindowedSamplingAddsAlmostNothingToTheCouplingError) {
  const Scenario one = load_scenario_text(pair_yaml(1.0, 5500), "inline");
  const auto cont = run_single_process(one, CouplingMode::kContinuous);
  const auto lock = run_single_process(one, CouplingMode::kLockStep);
  const double err_1 = (lock.final_eci.at("b").r_m - cont.final_eci.at("b").r_m).norm();
  for (int w : {10, 100}) {
    const Scenario sc = load_scenario_text(pair_yaml(1.0, 5500, w), "inline");
    const auto win = run_single_process(sc, CouplingMode::kLockStep);
    const double err_w = (win.final_eci.at("b").r_m - cont.final_eci.at("b").r_m).norm();
    const double from_window = (win.final_eci.at("b").r_m - lock.final_eci.at("b").r_m).norm();
    RecordProperty("coupling_error_w" + std::to_string(w) + "_m", std::to_string(err_w));
    std::printf("one orbit, dt = 1 s: coupling error W = 1: %.3e m, W = %d: %.3e m (window alone %.3e m)\n",
                err_1, w, err_w, from_window);
    EXPECT_LT(from_window, 1e-6);
    EXPECT_LT(err_w, 1e-2);
  }
}

// A satellite with magnetometers and magnetorquers (the wheels survey): the field it is sent is evaluated at
// the predicted position, a millimetre from its own at most: the attitude differs in its last bits (the
// digests differ), the orbit not measurably (0 m here).
TEST(SingleProcessRun, WindowedSamplingOfAnAdcsSatelliteStaysWithinMicrometres) {
  ScenarioOverrides o;
  o.duration_s = 3000;
  Scenario sc = load_scenario(std::string(CS_SOURCE_DIR) + "/scenarios/wheels-survey-600km.yaml", o);
  ASSERT_EQ(sc.run.environment_window_steps, 10);
  const auto windowed = run_single_process(sc, CouplingMode::kLockStep);
  sc.run.environment_window_steps = 1;
  const auto per_step = run_single_process(sc, CouplingMode::kLockStep);
  const auto& a = windowed.final_eci.begin()->second;
  const auto& b = per_step.final_eci.begin()->second;
  const double dr = (a.r_m - b.r_m).norm();
  RecordProperty("window_10_vs_1_adcs_m", std::to_string(dr));
  std::printf("wheels survey, 3000 s: windowed (W = 10) against per-step sampling: %.3e m\n", dr);
  EXPECT_NE(windowed.state_digest, per_step.state_digest);  // the field does differ in the last bits
  EXPECT_LT(dr, 1e-6);
}

}  // namespace
}  // namespace cs
