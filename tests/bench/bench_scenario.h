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
};

// Number of orbit planes used for n satellites: the largest divisor of n not above sqrt(n).
int plane_count(int n);

// The YAML text of the scenario (schema: docs/scenario-reference.md).
std::string bench_scenario_yaml(const BenchScenarioParams& p);

}  // namespace cs::bench
