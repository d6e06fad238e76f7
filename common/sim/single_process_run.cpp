// Single-process propagation of a scenario with the models of the distributed run (see the header).
#include "sim/single_process_run.h"

#include <chrono>
#include <memory>
#include <stdexcept>
#include <vector>

#include "digest/state_digest.h"
#include "models/environment_models.h"
#include "models/windowed_sampling.h"
#include "sim/satellite_node.h"

namespace cs {

namespace {

std::size_t index_of(const Scenario& sc, const std::string& id) {
  for (std::size_t i = 0; i < sc.satellites.size(); ++i)
    if (sc.satellites[i].id == id) return i;
  throw std::logic_error("single-process run: no satellite '" + id + "'");
}

// Step k of every node, the formation's messages moved between them in memory as the processes send them
// over DDS: the chief's state of k to its deputies, each deputy's measurement to the chief, the chief's
// commands to the deputies; a node is integrated as soon as it holds its inputs.
void step_all(const Scenario& sc, std::vector<std::unique_ptr<SatelliteNode>>& nodes, std::uint64_t k,
              const FormationObserver& on_formation) {
  if (sc.formation) {
    const StateVector chief = nodes[index_of(sc, sc.formation->chief)]->model().state();
    for (const auto& d : sc.formation->deputies) nodes[index_of(sc, d.id)]->push_chief_state(k, chief);
  }
  std::vector<bool> stepped(nodes.size(), false);
  for (std::size_t left = nodes.size(); left > 0;) {
    bool progress = false;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (stepped[i]) continue;
      SatelliteNode& node = *nodes[i];
      FormationOutputs f = node.take_formation_outputs();
      progress = progress || !f.empty();
      if (f.measurement) nodes[index_of(sc, f.measurement->chief_id)]->push_relative_state(*f.measurement);
      for (const MemberAttitudeCommand& c : f.commands)
        nodes[index_of(sc, c.target_id)]->push_attitude_command(k, c);
      if (f.controller && on_formation)
        on_formation(k, f.controller->output, f.controller->delta_f_true_lvlh);
      if (node.ready()) {
        node.step();
        stepped[i] = true;
        --left;
        progress = true;
      }
    }
    if (!progress)
      throw std::logic_error("single-process run: step " + std::to_string(k) + " cannot complete");
  }
}

}  // namespace

SingleProcessResult run_single_process(const Scenario& sc, CouplingMode mode, const StateObserver& observe,
                                       const FormationObserver& on_formation) {
  const auto start = std::chrono::steady_clock::now();
  EnvironmentModels env(sc.environment);
  SatelliteNodeOptions options;
  if (mode == CouplingMode::kContinuous) options.continuous_environment = &env;
  std::vector<std::unique_ptr<SatelliteNode>> nodes;
  for (const auto& spec : sc.satellites) {
    nodes.push_back(std::make_unique<SatelliteNode>(sc, spec, options));
    nodes.back()->start(sc.environment);
  }
  const std::uint64_t K = sc.steps();
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (observe) observe(0, sc.satellites[i].id, nodes[i]->model().state());
  for (std::uint64_t k = 0; k < K; ++k) {
    if (mode == CouplingMode::kLockStep) {
      // What the environment service answers (docs/architecture.md "Coupling"): at the first step of each
      // window, the samples of the window along the satellite's predicted trajectory.
      const int w = sc.run.environment_window_steps;
      if (starts_window(k, w)) {
        for (auto& n : nodes) {
          const auto samples =
              sample_window(env, n->model().state(), n->model().t_s(), sc.step_s, window_length(k, w, K));
          for (std::size_t j = 0; j < samples.size(); ++j) n->push_environment_sample(k + j, samples[j]);
        }
      }
    } else if (sc.formation) {
      for (auto& n : nodes) n->push_environment_sample(k, env.sample(n->model().state(), n->model().t_s()));
    }
    for (std::size_t i = 0; i < nodes.size(); ++i)
      nodes[i]->push_failures(k, scheduled_failures(sc, sc.satellites[i].id, k));
    step_all(sc, nodes, k, on_formation);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (observe) observe(k + 1, sc.satellites[i].id, nodes[i]->model().state());
  }
  SingleProcessResult r;
  std::map<std::string, Digest32> per_sat;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    per_sat[sc.satellites[i].id] = nodes[i]->finish_digest();
    r.final_eci[sc.satellites[i].id] = nodes[i]->model().state();
    r.rhs_evaluations += nodes[i]->model().rhs_evaluations();
  }
  r.state_digest = to_hex(combine_satellite_digests(per_sat));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace cs
