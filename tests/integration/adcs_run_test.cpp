// Multi-process runs with attitude dynamics and ADCS: the [WHEELS] survey satellite with a scheduled failure
// agrees bit for bit with the single-process reference (same SatelliteModel, same failures at the same
// steps), also with random publication delays; the recording shows the failure applied at its step, the ADCS
// reconfigured in the telemetry and the events saying so.
#include <gtest/gtest.h>

#include <map>

#include "cli_process.h"
#include "dds/topic_names.h"
#include "recording/recording_file.h"
#include "scenario/scenario_loader.h"
#include "sim/single_process_run.h"

namespace cs::test {
namespace {

const std::string kSurvey = std::string(CS_SOURCE_DIR) + "/scenarios/wheels-survey-600km.yaml";

// The survey scenario over its first route, with wheel 1 off at 300 s and wheel 3 stuck at 700 s.
std::string scenario_with_failures(const std::string& dir) {
  const std::string path = dir + "/scenario.yaml";
  std::string text = read_file(kSurvey);
  text +=
      "\nfailures:\n"
      "  - {at_s: 300, satellite: survey, wheel: 1, mode: off}\n"
      "  - {at_s: 700, satellite: survey, wheel: 3, mode: stuck}\n";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

nlohmann::json run_ok(const std::string& scenario, const std::string& out, std::vector<std::string> extra) {
  std::vector<std::string> args{"run", scenario, "--out", out, "--quiet", "--duration", "1000"};
  args.insert(args.end(), extra.begin(), extra.end());
  CliRun r = run_cli(args, out + "/cli.log", 240);
  EXPECT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  return read_json(out + "/summary.json");
}

TEST(AdcsRun, ScheduledFailuresReconfigureTheAdcsAndMatchTheSingleProcessReference) {
  const std::string dir = temp_dir("adcs-run");
  const std::string scenario = scenario_with_failures(dir);
  const auto a = run_ok(scenario, dir + "/a", {"--domain", "77"});
  const auto b = run_ok(scenario, dir + "/b", {"--domain", "78", "--debug-publish-jitter-us", "300"});
  ASSERT_FALSE(a["state_digest"].get<std::string>().empty());
  EXPECT_EQ(a["state_digest"], b["state_digest"]);

  ScenarioOverrides ov;
  ov.duration_s = 1000;
  const auto single = run_single_process(load_scenario(scenario, ov), CouplingMode::kLockStep);
  EXPECT_EQ(a["state_digest"].get<std::string>(), single.state_digest);

  // Telemetry: 4 wheels until step 300, 3 from 300 (wheel 1 no torque), 2 + magnetorquers from 700.
  std::map<std::uint64_t, std::string> mode;
  std::map<std::uint64_t, double> torque1, torque3;
  std::map<std::string, int> events;
  recording::RecordingFile(dir + "/a/recording.mcap")
      .for_each(
          [&](const recording::ChannelType& ct, const recording::McapMessageView&,
              const recording::DecodedMessage* d) {
            ASSERT_NE(d, nullptr);
            if (ct.channel->topic == dds::kAdcsTelemetryTopic) {  // a window of steps' telemetry
              for (int j = 0; d->find("samples[" + std::to_string(j) + "].step") != nullptr; ++j) {
                const std::string e = "samples[" + std::to_string(j) + "].";
                const std::uint64_t k = d->find(e + "step")->u;
                EXPECT_EQ(k, d->find("step")->u + static_cast<std::uint64_t>(j));
                EXPECT_EQ(mode.count(k), 0u) << "telemetry of step " << k << " twice";
                mode[k] = d->find(e + "mode")->s;
                torque1[k] = d->find(e + "wheel_torque_Nm[0]")->d;
                torque3[k] = d->find(e + "wheel_torque_Nm[2]")->d;
              }
            } else {
              events[d->find("code")->s]++;
            }
          },
          {dds::kAdcsTelemetryTopic, dds::kEventTopic});
  ASSERT_EQ(mode.size(), 1001u);
  EXPECT_EQ(mode[299], "4-wheel");
  EXPECT_EQ(mode[302], "3-wheel");
  EXPECT_EQ(mode[699], "3-wheel");
  EXPECT_EQ(mode[702], "2-wheel+mtq");
  EXPECT_NE(torque1[299], 0.0);
  for (std::uint64_t k = 301; k <= 1000; ++k) ASSERT_EQ(torque1[k], 0.0) << k;
  for (std::uint64_t k = 701; k <= 1000; ++k) ASSERT_EQ(torque3[k], 0.0) << k;
  EXPECT_EQ(events["failure_applied"], 2);
  EXPECT_GE(events["mode_change"], 2);
}

// `constellation sweep` runs the failure cases as parallel processes and tabulates them: with the paper's
// geometry the pair (2, 3) that survives the loss of 1 and 4 flies the routes, the pair (3, 4) does not.
TEST(AdcsRun, SweepTabulatesFailureCasesRunAsParallelProcesses) {
  const std::string out = temp_dir("adcs-sweep");
  CliRun r =
      run_cli({"sweep", kSurvey, "--out", out, "--cases", "nominal,fail-1-2,fail-1-4", "--domain-base", "84"},
              out + "/sweep.log", 300);
  ASSERT_EQ(r.exit_code, 0) << read_file(out + "/sweep.log");
  const std::string table = read_file(out + "/table.md");
  auto row = [&table](const std::string& name) {
    const auto at = table.find("| " + name + " |");
    EXPECT_NE(at, std::string::npos) << name << "\n" << table;
    return at == std::string::npos ? std::string() : table.substr(at, table.find('\n', at) - at);
  };
  EXPECT_NE(row("nominal").find("| yes | 4-wheel"), std::string::npos) << row("nominal");
  EXPECT_NE(row("fail-1-4").find("| yes | 2-wheel+mtq"), std::string::npos) << row("fail-1-4");
  EXPECT_NE(row("fail-1-2").find("| **no** |"), std::string::npos) << row("fail-1-2");
  const auto summary = read_json(out + "/summary.json");
  EXPECT_FALSE(summary.empty());
}

}  // namespace
}  // namespace cs::test
