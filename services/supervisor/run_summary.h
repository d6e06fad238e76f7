// summary.json of a run: steps, wall time, speed, the state digest and every satellite's final state.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "ProcessStatus.h"
#include "scenario/scenario.h"

namespace cs {

struct RunOutcome {
  std::string status;  // "completed" | "aborted"
  std::string reason;
  std::string run_id;
  double startup_wall_s = 0;  // launch of the supervisor -> first grant
  double wall_s = 0;          // first grant -> last satellite finished (the stepping time)
  std::uint64_t steps_done = 0;
  std::map<std::string, constellation::ProcessStatus> satellites;  // last status of each satellite
};

// Writes DIR/summary.json; returns the run digest (hex) it wrote ("" when not every satellite finished).
std::string write_run_summary(const Scenario& sc, const RunOutcome& out, const std::string& dir);

}  // namespace cs
