// SatelliteNode (common/sim/satellite_node.h) driven without processes: what a step needs and gives, the
// formation's chief + deputy exchange in its two phases, equality with run_single_process whatever the order
// the nodes are driven in, and the restart rule — a node restarted from a checkpoint with the journaled
// inputs reproduces the same records bit for bit and emits nothing below the resume step.
#include "sim/satellite_node.h"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "models/environment_models.h"
#include "models/windowed_sampling.h"
#include "scenario/scenario_loader.h"
#include "sim/formation_setup.h"
#include "sim/journal_payloads.h"
#include "sim/single_process_run.h"

namespace cs {
namespace {

Scenario load(const std::string& file, double duration_s, const std::string& extra_yaml = "") {
  ScenarioOverrides o;
  o.duration_s = duration_s;
  const std::string path = std::string(CS_SOURCE_DIR) + "/" + file;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf() << "\n" << extra_yaml;
  return load_scenario_text(text.str(), path, o);
}

bool same_bits(const SatelliteStateRecord& a, const SatelliteStateRecord& b) {
  const std::vector<double> x = checkpoint_values(a), y = checkpoint_values(b);
  return a.step == b.step && x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * 8) == 0;
}

// What a driver saw of one node over a run.
struct NodeLog {
  std::vector<std::optional<StepOutputs>> steps;  // index k: the outputs of integrating step k
  std::vector<FormationOutputs> formation;        // index k
  std::map<std::uint64_t, EnvironmentSampleData> samples;
  std::map<std::uint64_t, StateVector> chief_states;
  std::map<std::uint64_t, MemberAttitudeCommand> commands;
  std::map<std::uint64_t, std::vector<DeputyMeasurement>> relatives;  // a chief's
  std::vector<JournalRecord> journal;
  std::string digest;
};

// Drives every node of a scenario through its K steps in memory, as the processes do over DDS, visiting the
// nodes in reverse order (the reference visits them in file order): the result may not depend on it.
std::map<std::string, NodeLog> run_nodes(const Scenario& sc,
                                         std::vector<std::unique_ptr<SatelliteNode>>& nodes,
                                         std::string* digest = nullptr) {
  EnvironmentModels env(sc.environment);
  std::map<std::string, NodeLog> logs;
  std::map<std::string, SatelliteNode*> by_id;
  for (auto& n : nodes) {
    by_id[n->sat_id()] = n.get();
  }
  for (std::uint64_t k = 0; k < sc.steps(); ++k) {
    for (auto& n : nodes) {
      NodeLog& log = logs[n->sat_id()];
      // As the environment service answers: the window's samples at its first step.
      const int w = sc.run.environment_window_steps;
      if (starts_window(k, w)) {
        const auto window = sample_window(env, n->model().state(), n->model().t_s(), sc.step_s,
                                          window_length(k, w, sc.steps()));
        for (std::size_t j = 0; j < window.size(); ++j) {
          log.samples[k + j] = window[j];
          n->push_environment_sample(k + j, window[j]);
        }
      }
      n->push_failures(k, scheduled_failures(sc, n->sat_id(), k));
      if (n->is_deputy()) {
        log.chief_states[k] = by_id.at(n->chief_id())->model().state();
        n->push_chief_state(k, log.chief_states[k]);
      }
    }
    std::size_t stepped = 0;
    for (int pass = 0; stepped < nodes.size(); ++pass) {
      if (pass >= 10) {
        ADD_FAILURE() << "step " << k << " does not complete";
        return logs;
      }
      for (auto it = nodes.rbegin(); it != nodes.rend(); ++it) {
        SatelliteNode& n = **it;
        NodeLog& log = logs[n.sat_id()];
        if (n.current_step() > k) continue;
        FormationOutputs f = n.take_formation_outputs();
        if (f.measurement) {
          logs[f.measurement->chief_id].relatives[k].push_back(*f.measurement);
          by_id.at(f.measurement->chief_id)->push_relative_state(*f.measurement);
        }
        for (const MemberAttitudeCommand& c : f.commands) {
          logs[c.target_id].commands[k] = c;
          by_id.at(c.target_id)->push_attitude_command(k, c);
        }
        if (!f.empty()) {
          log.formation.resize(k + 1);
          log.formation[k] = f;
        }
        if (!n.ready()) continue;
        log.steps.resize(k + 1);
        log.steps[k] = n.step();
        if (log.steps[k])
          log.journal.insert(log.journal.end(), log.steps[k]->journal.begin(), log.steps[k]->journal.end());
        ++stepped;
      }
    }
  }
  std::map<std::string, Digest32> per_sat;
  for (auto& n : nodes) {
    per_sat[n->sat_id()] = n->finish_digest();
    logs[n->sat_id()].digest = to_hex(per_sat[n->sat_id()]);
  }
  if (digest) *digest = to_hex(combine_satellite_digests(per_sat));
  return logs;
}

std::vector<std::unique_ptr<SatelliteNode>> nodes_of(const Scenario& sc, SatelliteNodeOptions o = {}) {
  std::vector<std::unique_ptr<SatelliteNode>> nodes;
  for (const auto& spec : sc.satellites) {
    nodes.push_back(std::make_unique<SatelliteNode>(sc, spec, o));
    nodes.back()->start(sc.environment);
  }
  return nodes;
}

const char* kFailures =
    "failures:\n"
    "  - {at_s: 5, satellite: survey, wheel: 1, mode: off}\n"
    "  - {at_s: 5, satellite: survey, wheel: 3, mode: stuck}\n";

TEST(SatelliteNode, AStepNeedsItsSampleAndFailuresAndGivesItsOutputs) {
  const Scenario sc = load("scenarios/wheels-survey-600km.yaml", 10, kFailures);
  SatelliteNode node(sc, sc.satellites[0]);
  EXPECT_TRUE(node.missing().model);
  EXPECT_FALSE(node.ready());
  const std::optional<StepOutputs> first = node.start(sc.environment);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->state.step, 0u);
  EXPECT_TRUE(first->telemetry);
  EXPECT_TRUE(first->events.empty());
  EXPECT_TRUE(node.missing().environment_sample);
  EXPECT_TRUE(node.missing().failures);
  EXPECT_THROW(node.step(), std::logic_error);

  EnvironmentModels env(sc.environment);
  for (std::uint64_t k = 0; k < sc.steps(); ++k) {
    node.push_failures(k, scheduled_failures(sc, "survey", k));
    EXPECT_TRUE(node.missing().environment_sample);
    EXPECT_EQ(node.verdict_on_environment_sample(k), InputVerdict::kNew);
    node.push_environment_sample(k, env.sample(node.model().state(), node.model().t_s()));
    EXPECT_EQ(node.verdict_on_environment_sample(k), InputVerdict::kRepeat);
    EXPECT_EQ(node.verdict_on_environment_sample(sc.steps()), InputVerdict::kBeyondEnd);
    ASSERT_TRUE(node.ready()) << node.missing().describe();
    EXPECT_TRUE(node.take_formation_outputs().empty());  // not a formation member
    const std::optional<StepOutputs> out = node.step();
    ASSERT_TRUE(out);
    EXPECT_EQ(out->state.step, k + 1);
    EXPECT_EQ(out->state.t_s, static_cast<double>(k + 1) * sc.step_s);
    EXPECT_TRUE(same_bits(out->state, node.state()));
    ASSERT_TRUE(out->telemetry);
    EXPECT_TRUE(out->journal.empty());  // not journaling
    EXPECT_EQ(node.verdict_on_environment_sample(k), InputVerdict::kIntegrated);
    std::vector<std::string> codes;
    for (const NodeEvent& e : out->events) codes.push_back(e.code);
    if (k == 5) {
      ASSERT_GE(codes.size(), 2u);
      EXPECT_EQ(codes[0], "failure_applied");
      EXPECT_EQ(out->events[0].message, "wheel 1 off at step 5");
      EXPECT_EQ(out->events[1].message, "wheel 3 stuck at step 5");
    } else {
      for (const std::string& c : codes) EXPECT_EQ(c, "mode_change") << "step " << k;
    }
  }
  EXPECT_TRUE(node.finished());
  EXPECT_FALSE(node.ready());
}

TEST(SatelliteNode, AFailureThatCannotBeAppliedIsAnEvent) {
  const Scenario sc = load("scenarios/wheels-survey-600km.yaml", 2);
  SatelliteNode node(sc, sc.satellites[0]);
  node.start(sc.environment);
  EnvironmentModels env(sc.environment);
  node.push_environment_sample(0, env.sample(node.model().state(), 0.0));
  node.push_failures(0, {StepFailure{9, WheelFailureMode::kOff, 0, 17}});
  const std::optional<StepOutputs> out = node.step();
  ASSERT_TRUE(out);
  ASSERT_FALSE(out->events.empty());
  EXPECT_EQ(out->events[0].code, "failure_not_applied");
  EXPECT_EQ(out->events[0].severity, EventSeverity::kError);
  EXPECT_EQ(out->events[0].message.rfind("wheel 9 off (request 17): ", 0), 0u) << out->events[0].message;
}

TEST(SatelliteNode, DeputyMeasuresBeforeItsCommandAndTheChiefWaitsForEveryMeasurement) {
  const Scenario sc = load("scenarios/formation-linear-340km.yaml", 30);
  SatelliteNode chief(sc, *sc.find("chief")), deputy(sc, *sc.find("deputy"));
  chief.start(sc.environment);
  deputy.start(sc.environment);
  ASSERT_TRUE(chief.is_chief());
  ASSERT_TRUE(deputy.is_deputy());
  EnvironmentModels env(sc.environment);
  const std::uint64_t period = formation_period_steps(sc);
  const std::uint64_t k = 0;  // a controller step
  chief.push_failures(k, {});
  deputy.push_failures(k, {});
  chief.push_environment_sample(k, env.sample(chief.model().state(), 0.0));
  deputy.push_environment_sample(k, env.sample(deputy.model().state(), 0.0));
  EXPECT_TRUE(deputy.missing().chief_state);
  EXPECT_TRUE(deputy.missing().attitude_command);
  EXPECT_TRUE(deputy.take_formation_outputs().empty());
  EXPECT_EQ(chief.missing().relative_states, std::vector<std::string>{"deputy"});
  EXPECT_TRUE(chief.take_formation_outputs().empty());

  EXPECT_EQ(deputy.verdict_on_chief_state(k + 1), period > 1 ? InputVerdict::kNotWanted : InputVerdict::kNew);
  deputy.push_chief_state(k, chief.model().state());
  EXPECT_EQ(deputy.verdict_on_chief_state(k), InputVerdict::kRepeat);
  EXPECT_TRUE(deputy.missing().formation_outputs);  // phase 1: its measurement must go out
  const FormationOutputs measured = deputy.take_formation_outputs();
  ASSERT_TRUE(measured.measurement);
  EXPECT_EQ(measured.measurement->deputy_id, "deputy");
  EXPECT_EQ(measured.measurement->step, k);
  EXPECT_TRUE(deputy.take_formation_outputs().empty());  // once
  EXPECT_FALSE(deputy.missing().formation_outputs);
  EXPECT_TRUE(deputy.missing().attitude_command);  // phase 2: the chief's command
  EXPECT_FALSE(deputy.ready());

  EXPECT_EQ(chief.verdict_on_relative_state(k, "intruder"), InputVerdict::kNotAMember);
  chief.push_relative_state(*measured.measurement);
  EXPECT_EQ(chief.verdict_on_relative_state(k, "deputy"), InputVerdict::kRepeat);
  EXPECT_FALSE(chief.ready());  // its commands go out first
  const FormationOutputs commanded = chief.take_formation_outputs();
  ASSERT_TRUE(commanded.controller);
  ASSERT_EQ(commanded.commands.size(), 1u);
  EXPECT_EQ(commanded.commands[0].target_id, "deputy");
  EXPECT_EQ(commanded.controller->output.reports.size(), 1u);
  EXPECT_EQ(commanded.controller->delta_f_true_lvlh.size(), 1u);
  EXPECT_EQ(chief.verdict_on_relative_state(k, "deputy"), InputVerdict::kIntegrated);
  ASSERT_TRUE(chief.ready()) << chief.missing().describe();
  ASSERT_TRUE(chief.step());

  deputy.push_attitude_command(k, commanded.commands[0]);
  ASSERT_TRUE(deputy.ready()) << deputy.missing().describe();
  ASSERT_TRUE(deputy.step());
  EXPECT_EQ(deputy.verdict_on_attitude_command(k), InputVerdict::kIntegrated);
  if (period > 1) {
    // Off the controller steps a member needs only its own inputs.
    deputy.push_failures(1, {});
    deputy.push_environment_sample(1, env.sample(deputy.model().state(), deputy.model().t_s()));
    EXPECT_TRUE(deputy.ready()) << deputy.missing().describe();
  }
}

// The nodes driven in another order give the reference's digest (which the distributed run must equal).
TEST(SatelliteNode, NodesInMemoryEqualTheSingleProcessReference) {
  for (const char* file :
       {"scenarios/formation-4-deputies-340km.yaml", "scenarios/formation-adcs-340km.yaml"}) {
    const Scenario sc = load(file, 60);
    auto nodes = nodes_of(sc);
    std::string digest;
    run_nodes(sc, nodes, &digest);
    EXPECT_EQ(digest, run_single_process(sc, CouplingMode::kLockStep).state_digest) << file;
  }
  const Scenario sc = load("scenarios/wheels-survey-600km.yaml", 30, kFailures);
  auto nodes = nodes_of(sc);
  std::string digest;
  run_nodes(sc, nodes, &digest);
  EXPECT_EQ(digest, run_single_process(sc, CouplingMode::kLockStep).state_digest);
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))).string();
}

// The journal of a first run up to `mark` (as the file a killed process leaves), read back as a restart does.
JournalReplay journal_up_to(const NodeLog& log, std::uint64_t mark, const std::string& sat) {
  const std::string path = temp_path("node-journal-" + sat);
  {
    StepJournal j(path, "run", sat);
    for (const JournalRecord& r : log.journal) {
      j.append(r);
      if (r.kind == JournalKind::kCheckpoint && r.step == mark) break;
    }
  }
  JournalReplay replay = read_journal(path, "run", sat);
  std::filesystem::remove(path);
  return replay;
}

// Restarts `sat` of the scenario from its checkpoint at `mark`: the new node is offered every input of every
// step again (as DDS histories would); it must take the journal's below the mark, send nothing below it, and
// reach the first run's states bit for bit.
void check_restart(const Scenario& sc, const std::string& sat, std::uint64_t mark) {
  SatelliteNodeOptions o;
  o.journal = true;
  auto nodes = nodes_of(sc, o);
  const std::map<std::string, NodeLog> logs = run_nodes(sc, nodes);
  const NodeLog& first = logs.at(sat);
  const JournalReplay replay = journal_up_to(first, mark, sat);
  ASSERT_EQ(replay.checkpoint_step, mark);

  SatelliteNode node(sc, *sc.find(sat), o);
  node.resume(replay);
  EXPECT_EQ(node.resume_step(), mark);
  EXPECT_FALSE(node.start(sc.environment));  // step 0 belongs to the predecessor
  for (std::uint64_t k = 0; k < sc.steps(); ++k) {
    const InputVerdict v = node.verdict_on_environment_sample(k);
    EXPECT_EQ(v, k < mark ? InputVerdict::kJournaled : InputVerdict::kNew) << k;
    node.push_environment_sample(k, first.samples.at(k));
    node.push_failures(k, scheduled_failures(sc, sat, k));
    if (node.is_deputy()) {
      if (const auto it = first.chief_states.find(k); it != first.chief_states.end())
        node.push_chief_state(k, it->second);
      if (const auto it = first.commands.find(k); it != first.commands.end())
        node.push_attitude_command(k, it->second);
    }
    if (const auto it = first.relatives.find(k); it != first.relatives.end())
      for (const DeputyMeasurement& m : it->second) node.push_relative_state(m);
    const FormationOutputs f = node.take_formation_outputs();
    if (k < mark) {
      EXPECT_TRUE(f.empty()) << "formation outputs below the resume step, step " << k;
    } else if (k < first.formation.size() && !first.formation[k].empty()) {
      if (first.formation[k].measurement) {
        ASSERT_TRUE(f.measurement) << k;
        EXPECT_EQ(journal_payload(*f.measurement), journal_payload(*first.formation[k].measurement)) << k;
      }
      ASSERT_EQ(f.commands.size(), first.formation[k].commands.size()) << k;
      for (std::size_t i = 0; i < f.commands.size(); ++i)
        EXPECT_EQ(journal_payload(f.commands[i]), journal_payload(first.formation[k].commands[i])) << k;
    }
    ASSERT_TRUE(node.ready()) << "step " << k << ": " << node.missing().describe();
    const std::optional<StepOutputs> out = node.step();
    if (k + 1 < mark) {
      EXPECT_FALSE(out) << "outputs below the resume step, step " << k;
      continue;
    }
    ASSERT_TRUE(out) << k;
    ASSERT_TRUE(first.steps[k]) << k;
    EXPECT_TRUE(same_bits(out->state, first.steps[k]->state)) << "step " << k + 1;
    EXPECT_EQ(out->resumed, k + 1 == mark);
    if (k + 1 == mark) {
      EXPECT_TRUE(out->events.empty());
      EXPECT_TRUE(out->journal.empty());  // the journal holds this mark
    } else {
      EXPECT_EQ(out->events.size(), first.steps[k]->events.size()) << k;
      ASSERT_EQ(out->journal.size(), first.steps[k]->journal.size()) << k;
      for (std::size_t i = 0; i < out->journal.size(); ++i)
        EXPECT_EQ(out->journal[i].payload, first.steps[k]->journal[i].payload) << k;
    }
  }
  // The restarted node's digest covers every step, the replayed ones too.
  EXPECT_EQ(to_hex(node.finish_digest()), first.digest);
}

TEST(SatelliteNode, RestartedFromACheckpointReproducesTheRecordsAndSendsNothingBelowIt) {
  Scenario sc = load("scenarios/wheels-survey-600km.yaml", 40, kFailures);
  sc.run.checkpoint_every_steps = 10;
  check_restart(sc, "survey", 20);
}

TEST(SatelliteNode, RestartedDeputyAndChiefReproduceTheirRecords) {
  Scenario sc = load("scenarios/formation-adcs-340km.yaml", 60);
  sc.run.checkpoint_every_steps = 10;
  check_restart(sc, "deputy", 30);
  check_restart(sc, "chief", 20);
}

TEST(SatelliteNode, ARestartThatReachesAnotherStateStops) {
  Scenario sc = load("scenarios/wheels-survey-600km.yaml", 20);
  sc.run.checkpoint_every_steps = 10;
  SatelliteNodeOptions o;
  o.journal = true;
  auto nodes = nodes_of(sc, o);
  const auto logs = run_nodes(sc, nodes);
  JournalReplay replay = journal_up_to(logs.at("survey"), 10, "survey");
  replay.checkpoint_state[1] += 1e-9;  // r_x of the mark
  SatelliteNode node(sc, sc.satellites[0], o);
  node.resume(replay);
  node.start(sc.environment);
  for (std::uint64_t k = 0; k < 9; ++k) {
    node.push_failures(k, {});
    ASSERT_FALSE(node.step());
  }
  node.push_failures(9, {});
  EXPECT_THROW(node.step(), RestartDiverged);
}

}  // namespace
}  // namespace cs
