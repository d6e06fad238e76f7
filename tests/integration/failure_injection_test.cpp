// Wheel failures over DDS end to end: `constellation inject` into a paced 4-satellite run (accepted ones at
// the announced step, bad ones rejected with their reason, the run finishes), the grants in the recording
// hold the schedule and `constellation schedule` prints it, the satellite's ADCS telemetry shows the wheel
// off from that step, and the same scenario rerun in batch mode with the printed schedule gives the same
// state digest (and another one without them). DDS domains 80-83.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "ProcessStatusPubSubTypes.h"
#include "cli_process.h"
#include "dds/qos_profiles.h"
#include "dds/run_participant.h"
#include "dds/topic_names.h"
#include "recording/recording_file.h"
#include "run_watch.h"

namespace cs::test {
namespace {

const std::string kScenario = std::string(CS_SOURCE_DIR) + "/tests/integration/failure-injection-4sat.yaml";
constexpr std::uint64_t kSteps = 300;

struct InjectResult {
  int exit_code = -1;
  std::string output;
};

InjectResult inject(const std::string& dir, const std::string& name, std::vector<std::string> args) {
  args.insert(args.begin(), "inject");
  CliRun r = run_cli(args, dir + "/" + name + ".log", 30);
  return {r.exit_code, read_file(r.output_path)};
}

// The step an accepted injection announced ("accepted: ... at step <k> (t = <t> s)").
std::uint64_t announced_step(const std::string& output) {
  std::smatch m;
  if (!std::regex_search(output, m, std::regex("accepted: .* at step ([0-9]+) \\(t = [-0-9.e+]+ s\\)"))) {
    ADD_FAILURE() << "no 'accepted: ... at step <k> (t = <t> s)' in: " << output;
    return 0;
  }
  return std::stoull(m[1].str());
}

struct GrantedFailure {
  std::string sat_id, mode;
  std::uint64_t wheel = 0, step = 0, first = 0, last = 0;  // [first, last]: the grant that carried it
  double magnitude = 0;
};

std::vector<GrantedFailure> granted_failures(const std::string& recording) {
  std::vector<GrantedFailure> out;
  recording::RecordingFile f(recording);
  f.for_each(
      [&](const recording::ChannelType&, const recording::McapMessageView&,
          const recording::DecodedMessage* d) {
        ASSERT_NE(d, nullptr);
        for (std::size_t i = 0; d->find("failures[" + std::to_string(i) + "].sat_id"); ++i) {
          const std::string p = "failures[" + std::to_string(i) + "].";
          out.push_back({d->find(p + "sat_id")->s, d->find(p + "mode")->s, d->find(p + "wheel")->u,
                         d->find(p + "effective_step")->u, d->find("first_step")->u,
                         d->find("granted_through_step")->u, d->find(p + "magnitude")->d});
        }
      },
      {dds::kRunControlTopic});
  return out;
}

// wheel_torque_Nm[wheel - 1] of one satellite's ADCS telemetry, by step.
std::map<std::uint64_t, double> wheel_torques(const std::string& recording, const std::string& sat,
                                              int wheel) {
  std::map<std::uint64_t, double> out;
  recording::RecordingFile f(recording);
  f.for_each(
      [&](const recording::ChannelType&, const recording::McapMessageView&,
          const recording::DecodedMessage* d) {
        ASSERT_NE(d, nullptr);
        if (d->find("sat_id")->s != sat) return;
        for (int j = 0; d->find("samples[" + std::to_string(j) + "].step") != nullptr; ++j) {  // a window
          const std::string e = "samples[" + std::to_string(j) + "].";
          const auto* t = d->find(e + "wheel_torque_Nm[" + std::to_string(wheel - 1) + "]");
          ASSERT_NE(t, nullptr) << "AdcsTelemetry of " << sat << " without wheel " << wheel;
          out[d->find(e + "step")->u] = t->d;
        }
      },
      {dds::kAdcsTelemetryTopic});
  return out;
}

std::string failure_lines(const std::string& schedule_output) {
  std::string out, line;
  std::istringstream in(schedule_output);
  while (std::getline(in, line)) {
    if (line.rfind("  - {", 0) == 0) out += line + "\n";
  }
  return out;
}

TEST(FailureInjection, InjectedIntoAPacedRunRecordedAndReproducedInBatch) {
  const std::string out = temp_dir("inject");
  const std::string run_dir = out + "/paced";
  CliRun run =
      start_cli({"run", kScenario, "--out", run_dir, "--realtime", "20", "--domain", "80", "--quiet"},
                out + "/run.log");
  ASSERT_GE(lowest_satellite_step(80, 4, 20, 30), 20u) << "the run did not reach step 20:\n"
                                                       << read_file(out + "/run.log");

  // A valid injection while it runs: accepted at a step beyond the grants given (so past step 20).
  const InjectResult off =
      inject(out, "off", {"--sat", "bravo", "--wheel", "2", "--mode", "off", "--domain", "80"});
  EXPECT_EQ(off.exit_code, 0) << off.output;
  const std::uint64_t k = announced_step(off.output);
  EXPECT_GT(k, 20u);
  EXPECT_LT(k, kSteps);
  EXPECT_NE(off.output.find("bravo wheel 2 off"), std::string::npos) << off.output;
  // Two more at given times, with magnitudes.
  const InjectResult friction = inject(out, "friction",
                                       {"--sat", "alpha", "--wheel", "1", "--mode", "friction", "--magnitude",
                                        "0.001", "--at", "200", "--domain", "80"});
  EXPECT_EQ(friction.exit_code, 0) << friction.output;
  EXPECT_EQ(announced_step(friction.output), 200u);
  const InjectResult limit = inject(out, "limit",
                                    {"--sat", "delta", "--wheel", "4", "--mode", "torque-limit",
                                     "--magnitude", "0.004", "--at", "250.5", "--domain", "80"});
  EXPECT_EQ(limit.exit_code, 0) << limit.output;
  EXPECT_EQ(announced_step(limit.output), 251u);
  EXPECT_NE(limit.output.find("(t = 251 s)"), std::string::npos) << limit.output;

  // Bad ones: rejected with their reason, exit code 2.
  const std::vector<std::pair<std::vector<std::string>, std::string>> bad = {
      {{"--sat", "echo", "--wheel", "1", "--mode", "off"}, "unknown satellite 'echo'"},
      {{"--sat", "bravo", "--wheel", "99", "--mode", "off"}, "wheel 99"},
      {{"--sat", "bravo", "--wheel", "1", "--mode", "off", "--at", "0"}, "already granted"},
      {{"--sat", "bravo", "--wheel", "1", "--mode", "broken"}, "unknown mode 'broken'"},
      {{"--sat", "bravo", "--wheel", "1", "--mode", "torque-limit", "--magnitude", "0.5"}, "max_torque_Nm"},
      {{"--sat", "bravo", "--wheel", "1", "--mode", "off", "--at", "1e6"}, "beyond the end of the run"},
  };
  int i = 0;
  for (auto [args, reason] : bad) {
    args.insert(args.end(), {"--domain", "80"});
    const InjectResult r = inject(out, "bad-" + std::to_string(i++), args);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("rejected: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << "expected '" << reason << "' in: " << r.output;
  }
  // --at and --now together: a usage error before anything is sent.
  const InjectResult both =
      inject(out, "both",
             {"--sat", "bravo", "--wheel", "1", "--mode", "off", "--now", "--at", "100", "--domain", "80"});
  EXPECT_NE(both.exit_code, 0) << both.output;

  wait_cli(run, 120);
  ASSERT_EQ(run.exit_code, 0) << read_file(out + "/run.log");
  const auto summary = read_json(run_dir + "/summary.json");
  ASSERT_EQ(summary["steps"].get<std::uint64_t>(), kSteps);

  // The grants carried the accepted failures, each in the grant covering its step.
  const std::string recording = run_dir + "/recording.mcap";
  const auto failures = granted_failures(recording);
  ASSERT_EQ(failures.size(), 3u);
  std::map<std::string, GrantedFailure> by_sat;
  for (const auto& f : failures) {
    EXPECT_LE(f.first, f.step);
    EXPECT_GE(f.last, f.step);
    by_sat[f.sat_id] = f;
  }
  EXPECT_EQ(by_sat["bravo"].step, k);
  EXPECT_EQ(by_sat["bravo"].wheel, 2u);
  EXPECT_EQ(by_sat["bravo"].mode, "FAILURE_OFF");
  EXPECT_EQ(by_sat["alpha"].step, 200u);
  EXPECT_EQ(by_sat["alpha"].mode, "FAILURE_FRICTION");
  EXPECT_EQ(by_sat["alpha"].magnitude, 0.001);
  EXPECT_EQ(by_sat["delta"].step, 251u);
  EXPECT_EQ(by_sat["delta"].mode, "FAILURE_TORQUE_LIMIT");

  // `constellation schedule` prints them as a scenario block.
  CliRun sched = run_cli({"schedule", recording}, out + "/schedule.txt", 30);
  ASSERT_EQ(sched.exit_code, 0) << read_file(sched.output_path);
  const std::string block = read_file(sched.output_path);
  EXPECT_NE(block.find("  - {at_s: " + std::to_string(k) + ", satellite: \"bravo\", wheel: 2, mode: off}"),
            std::string::npos)
      << block;
  EXPECT_NE(
      block.find("  - {at_s: 200, satellite: \"alpha\", wheel: 1, mode: friction, magnitude_Nm: 0.001}"),
      std::string::npos)
      << block;
  EXPECT_NE(
      block.find("  - {at_s: 251, satellite: \"delta\", wheel: 4, mode: torque-limit, magnitude_Nm: 0.004}"),
      std::string::npos)
      << block;

  // The satellite applied it: wheel 2 of bravo produces no torque from step k on. A telemetry sample of step
  // s is the satellite at t_s, published with its state before the failures of step s apply, so the torque
  // produced during steps k, k+1, ... shows in the samples of steps k+1 .. K.
  const auto torque = wheel_torques(recording, "bravo", 2);
  std::size_t after = 0, working_before = 0;
  for (const auto& [step, t] : torque) {
    if (step <= k) {
      working_before += t != 0.0;
      continue;
    }
    ++after;
    EXPECT_EQ(t, 0.0) << "wheel 2 of bravo at step " << step << " (failed at step " << k << ")";
  }
  EXPECT_EQ(after, kSteps - k) << "AdcsTelemetry of bravo after step " << k;
  EXPECT_GT(working_before, 0u) << "wheel 2 of bravo never gave torque before it failed";

  // Each decision was also an event of the supervisor's, with the reason.
  std::map<std::string, std::vector<std::string>> events;
  recording::RecordingFile(recording).for_each(
      [&](const recording::ChannelType&, const recording::McapMessageView&,
          const recording::DecodedMessage* d) {
        ASSERT_NE(d, nullptr);
        if (d->find("source")->s == "supervisor") events[d->find("code")->s].push_back(d->find("message")->s);
      },
      {dds::kEventTopic});
  EXPECT_EQ(events["failure_accepted"].size(), 3u);
  ASSERT_EQ(events["failure_rejected"].size(), bad.size());
  EXPECT_NE(events["failure_rejected"][0].find("unknown satellite 'echo'"), std::string::npos)
      << events["failure_rejected"][0];

  // The same scenario in batch mode with the printed schedule: the same history.
  const std::string replay_dir = out + "/batch";
  std::filesystem::create_directories(replay_dir);
  const std::string replay_scenario = replay_dir + "/scenario.yaml";
  std::ofstream(replay_scenario) << read_file(kScenario) << "\n" << block;
  CliRun batch = run_cli({"run", replay_scenario, "--out", replay_dir, "--domain", "81", "--quiet"},
                         out + "/batch.log", 120);
  ASSERT_EQ(batch.exit_code, 0) << read_file(out + "/batch.log");
  const auto batch_summary = read_json(replay_dir + "/summary.json");
  EXPECT_EQ(batch_summary["state_digest"], summary["state_digest"]);
  // Its grants hold the same schedule, now as the scenario's.
  CliRun sched2 = run_cli({"schedule", replay_dir + "/recording.mcap"}, out + "/schedule2.txt", 30);
  ASSERT_EQ(sched2.exit_code, 0);
  const std::string again = read_file(sched2.output_path);
  EXPECT_EQ(std::regex_replace(failure_lines(again), std::regex("  # .*"), ""),
            std::regex_replace(failure_lines(block), std::regex("  # .*"), ""));
  // ... where they come from the scenario.
  EXPECT_NE(again.find(", scenario"), std::string::npos) << again;
  // And the failures made a difference: without them the history is another.
  const std::string plain_dir = out + "/plain";
  CliRun plain =
      run_cli({"run", kScenario, "--out", plain_dir, "--domain", "83", "--quiet"}, out + "/plain.log", 120);
  ASSERT_EQ(plain.exit_code, 0) << read_file(out + "/plain.log");
  EXPECT_NE(read_json(plain_dir + "/summary.json")["state_digest"], summary["state_digest"]);
}

TEST(FailureInjection, NoRunOnTheDomainExits3) {
  const std::string out = temp_dir("inject-none");
  const InjectResult r = inject(
      out, "none", {"--sat", "a", "--wheel", "1", "--mode", "off", "--domain", "82", "--timeout", "1.5"});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no run"), std::string::npos) << r.output;
}

TEST(FailureInjection, HelpDescribesTheTool) {
  const std::string out = temp_dir("inject-help");
  CliRun r = run_cli({"inject", "--help"}, out + "/help.txt", 10);
  EXPECT_EQ(r.exit_code, 0);
  const std::string text = read_file(r.output_path);
  for (const char* s : {"--sat", "--wheel", "--mode", "--at", "--now", "--magnitude", "--domain", "--run-id",
                        "--timeout", "torque-limit"}) {
    EXPECT_NE(text.find(s), std::string::npos) << s << " not in:\n" << text;
  }
}

}  // namespace
}  // namespace cs::test
