// Checks of received samples that the lock-step relies on (issue 7, "hostile DDS samples"): every field a
// service uses must be finite, the sample must come from the process that owns its key and carry the step
// the receiver expects. Each returns "" when the sample is acceptable, else why not (for the rejection
// event).
#pragma once
#include <cstdint>
#include <string>

#include "AttitudeCommand.h"
#include "EnvironmentSample.h"
#include "RelativeState.h"
#include "SatelliteState.h"

namespace cs::dds {

std::string non_finite_field(const constellation::SatelliteState& s);
std::string non_finite_field(const constellation::EnvironmentSample& s);
std::string non_finite_field(const constellation::RelativeState& s);
std::string non_finite_field(const constellation::AttitudeCommand& s);

// A window of environment samples (EnvironmentSampleWindow) as the environment sends it: its first step a
// multiple of `window_steps` (W), 1..W samples of its own satellite for steps step, step+1, ... in order,
// every field finite. "" when so, else why not ("sample 3 is of step 17, expected 13").
std::string malformed_window(const constellation::EnvironmentSampleWindow& w, std::uint64_t window_steps);

// The sender (a process name of the run, "" when foreign) must be `owner`.
std::string wrong_sender(const std::string& sender, const std::string& owner);

// A per-key stream of steps that must arrive exactly in order (0, s, 2s, ... for a stride s, 1 by default):
// "" and advances when `step` is the next, else "step N, expected M" (a replay, a duplicate or a skip).
class StepSequence {
 public:
  explicit StepSequence(std::uint64_t stride = 1) : stride_(stride < 1 ? 1 : stride) {}
  std::string accept(std::uint64_t step);
  std::uint64_t next() const { return next_; }

 private:
  std::uint64_t stride_;
  std::uint64_t next_ = 0;
};

}  // namespace cs::dds
