// How many steps of a satellite's ADCS telemetry travel in one AdcsTelemetryWindow message
// (docs/architecture.md "ADCS telemetry windows"). The satellite publishes a window once its last step is
// integrated; the recorder tracks the topic with this stride. Both compute it from the scenario alone:
//  - it divides run.environment_window_steps (the windows of telemetry and of samples line up);
//  - with restarts on, it divides run.checkpoint_every_steps, so that a restarted satellite, which goes on
//    live from a checkpoint's step, starts a window there and sends again exactly the windows its
//    predecessor may not have sent (whole, the same as before: the recorder takes them as repeats);
//  - it is at most the recorder's lead, since the recorder holds a window only once it is published
//    (a larger one would stall the grants), and at most the IDL bound of the message (50).
#pragma once
#include <algorithm>
#include <cstdint>

#include "dds/qos_profiles.h"
#include "scenario/scenario.h"

namespace cs::dds {

inline constexpr int kMaxTelemetryWindowSteps = 50;  // sequence<AdcsTelemetry, 50> in AdcsTelemetry.idl

inline int adcs_telemetry_window_steps(const Scenario& sc) {
  const int bound = std::min({kMaxTelemetryWindowSteps, std::max(sc.run.environment_window_steps, 1),
                              recorder_lead_steps(sc.satellites.size())});
  for (int d = bound; d > 1; --d) {
    if (sc.run.environment_window_steps % d != 0) continue;
    if (sc.run.restart_on_failure && sc.run.checkpoint_every_steps % d != 0) continue;
    return d;
  }
  return 1;
}

// Whether the telemetry of step k closes its window (the last state, of step total_steps, closes the last).
inline bool closes_telemetry_window(std::uint64_t k, int window_steps, std::uint64_t total_steps) {
  return k >= total_steps || (k + 1) % static_cast<std::uint64_t>(std::max(window_steps, 1)) == 0;
}

}  // namespace cs::dds
