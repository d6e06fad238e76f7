// Single-process propagation of a scenario with the models of the distributed run (see the header).
#include "sim/single_process_run.h"

#include <chrono>
#include <memory>
#include <vector>

#include "digest/state_digest.h"
#include "models/environment_models.h"
#include "scenario/scenario_loader.h"
#include "sim/satellite_model.h"

namespace cs {

namespace {
void digest_state(StateDigest& d, std::uint64_t k, const SatelliteModel& m) {
  const StateVector s = m.state();
  const Quat q = m.q_body_to_eci();
  const Vec3 w = m.omega_body_rad_s();
  const double r[3] = {s.r_m.x(), s.r_m.y(), s.r_m.z()};
  const double v[3] = {s.v_m_s.x(), s.v_m_s.y(), s.v_m_s.z()};
  const double qa[4] = {q.w(), q.x(), q.y(), q.z()};
  const double wa[3] = {w.x(), w.y(), w.z()};
  d.add(k, m.t_s(), r, v, qa, wa);
}
}  // namespace

SingleProcessResult run_single_process(const Scenario& sc, CouplingMode mode, const StateObserver& observe) {
  const auto start = std::chrono::steady_clock::now();
  EnvironmentModels env(sc.environment);
  std::vector<std::unique_ptr<SatelliteModel>> sats;
  std::vector<StateDigest> digests(sc.satellites.size());
  for (const auto& spec : sc.satellites)
    sats.push_back(std::make_unique<SatelliteModel>(sc, spec, sc.environment));
  const std::uint64_t K = sc.steps();
  for (std::size_t i = 0; i < sats.size(); ++i) {
    digest_state(digests[i], 0, *sats[i]);
    if (observe) observe(0, sc.satellites[i].id, sats[i]->state());
  }
  for (std::uint64_t k = 0; k < K; ++k) {
    const double t_next = static_cast<double>(k + 1) * sc.step_s;
    for (std::size_t i = 0; i < sats.size(); ++i) {
      auto& m = *sats[i];
      m.apply_scheduled_failures(sc, k);
      if (mode == CouplingMode::kLockStep) {
        m.advance(env.sample(m.state(), m.t_s()), t_next);
      } else {
        m.advance_continuous(env, t_next);
      }
      digest_state(digests[i], k + 1, m);
      if (observe) observe(k + 1, sc.satellites[i].id, m.state());
    }
  }
  SingleProcessResult r;
  std::map<std::string, Digest32> per_sat;
  for (std::size_t i = 0; i < sats.size(); ++i) {
    per_sat[sc.satellites[i].id] = digests[i].finish();
    r.final_eci[sc.satellites[i].id] = sats[i]->state();
    r.rhs_evaluations += sats[i]->rhs_evaluations();
  }
  r.state_digest = to_hex(combine_satellite_digests(per_sat));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace cs
