// Windowed environment sampling — see windowed_sampling.h (docs/architecture.md "Coupling").
#include "models/windowed_sampling.h"

#include <algorithm>
#include <cmath>

namespace cs {

namespace {
struct Derivative {
  Vec3 dr;
  Vec3 dv;
};

Derivative rate(const GravityModel& g, const StateVector& s) {
  return {s.v_m_s, gravity_accel_eci(g, s.r_m)};
}

StateVector moved(const StateVector& s, const Derivative& d, double h) {
  return {s.r_m + h * d.dr, s.v_m_s + h * d.dv};
}

StateVector rk4_step(const GravityModel& g, const StateVector& s, double h) {
  const Derivative k1 = rate(g, s);
  const Derivative k2 = rate(g, moved(s, k1, h / 2));
  const Derivative k3 = rate(g, moved(s, k2, h / 2));
  const Derivative k4 = rate(g, moved(s, k3, h));
  return {s.r_m + (h / 6) * (k1.dr + 2 * k2.dr + 2 * k3.dr + k4.dr),
          s.v_m_s + (h / 6) * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv)};
}
}  // namespace

std::vector<StateVector> predict_states(const GravityModel& g, const StateVector& s0, double step_s,
                                        std::size_t count) {
  std::vector<StateVector> out;
  if (count == 0) return out;
  out.reserve(count);
  out.push_back(s0);
  const int substeps = std::max(1, static_cast<int>(std::ceil(step_s / kPredictionSubstepMaxS - 1e-9)));
  const double h = step_s / substeps;
  StateVector s = s0;
  for (std::size_t j = 1; j < count; ++j) {
    for (int i = 0; i < substeps; ++i) s = rk4_step(g, s, h);
    out.push_back(s);
  }
  return out;
}

std::vector<EnvironmentSampleData> sample_window(EnvironmentModels& env, const StateVector& s_k, double t_k_s,
                                                 double step_s, std::size_t count) {
  const std::vector<StateVector> path = predict_states(env.config().gravity, s_k, step_s, count);
  std::vector<EnvironmentSampleData> out;
  out.reserve(count);
  for (std::size_t j = 0; j < path.size(); ++j)
    out.push_back(env.sample(path[j], t_k_s + static_cast<double>(j) * step_s));
  return out;
}

}  // namespace cs
