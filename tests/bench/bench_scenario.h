// Scenarios of the benchmark: N satellites on Walker-like circular planes at 500 km, written as YAML.
#pragma once
#include <string>

namespace cs::bench {

struct BenchScenarioParams {
  int satellites = 1;
  double duration_s = 5700;  // about one orbit at 500 km (T = 5668 s)
  double step_s = 1;
  int domain_id = 40;
  bool recording = true;  // recording: {enabled: ...}; true is what `constellation run` does by default
  bool adcs = false;      // every satellite with the [WHEELS] survey satellite's wheels, sensors and ADCS
  // The full-models case (issue 16's comparison with a single-process simulator): 340 km, GOST density
  // (F10.7 = F81 = 125, Kp 2) co-rotating, IGRF to degree 10, conical shadow, and every satellite with four
  // wheels, magnetorquers and its ADCS at 10 Hz holding nadir (implies adcs).
  bool full_models = false;
  int environment_window_steps = 0;  // run.environment_window_steps; 0: the scenario default
};

// Number of orbit planes used for n satellites: the largest divisor of n not above sqrt(n).
int plane_count(int n);

// The YAML text of the scenario (schema: docs/scenario-reference.md).
std::string bench_scenario_yaml(const BenchScenarioParams& p);

}  // namespace cs::bench
