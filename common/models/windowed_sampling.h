// Windowed environment sampling (docs/architecture.md "Coupling"): the samples of W consecutive steps
// computed at once from a satellite's state at the window's first step, each at that satellite's predicted
// state of its step — central gravity + J2 (the satellite's own gravity, docs/models.md §2) integrated with
// classical RK4. The environment service and the single-process reference both call this, so their digests
// stay equal.
#pragma once
#include <cstdint>
#include <vector>

#include "math/vector_types.h"
#include "models/environment_models.h"
#include "models/gravity_model.h"

namespace cs {

// RK4 sub-steps are at most this long: the prediction error over a window of 100 one-second steps stays
// below a micrometre against the same gravity integrated adaptively
// (tests/models/windowed_sampling_test.cpp); the satellite's own trajectory departs from it by the drag it
// feels, micrometres to millimetres.
inline constexpr double kPredictionSubstepMaxS = 1.0;

// States at t_0 + j·step_s for j = 0 .. count−1 under gravity g alone; [0] is s0 itself.
std::vector<StateVector> predict_states(const GravityModel& g, const StateVector& s0, double step_s,
                                        std::size_t count);

// Is step k the first of a window of w steps?
inline bool starts_window(std::uint64_t k, int w) { return w <= 1 || k % static_cast<std::uint64_t>(w) == 0; }
// Steps of the window starting at k in a run of total_steps steps: w, shortened by the end of the run.
inline std::size_t window_length(std::uint64_t k, int w, std::uint64_t total_steps) {
  const std::uint64_t n = static_cast<std::uint64_t>(w < 1 ? 1 : w);
  return k >= total_steps ? 0 : static_cast<std::size_t>(std::min<std::uint64_t>(n, total_steps - k));
}

// The samples of steps k .. k+count−1 for a satellite whose state at t_k_s is s_k: sample j is evaluated at
// the predicted state of t_k + j·step_s (sample 0 at s_k itself, what a window of one gives).
std::vector<EnvironmentSampleData> sample_window(EnvironmentModels& env, const StateVector& s_k, double t_k_s,
                                                 double step_s, std::size_t count);

}  // namespace cs
