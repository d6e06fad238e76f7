// Multi-process formation runs ([AERO] §3.3 and the 1 + 4 formation): the deputies' relative states and the
// chief's attitude commands cross DDS at every controller step, and the run agrees bit for bit with the
// single-process reference (the same FormationCommander, RelativeNavigation and SatelliteModel), twice and
// with random publication delays; the recording holds every formation sample at every controller step.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "cli_process.h"
#include "dds/topic_names.h"
#include "recording/recording_file.h"
#include "scenario/scenario_loader.h"
#include "sim/single_process_run.h"

namespace cs::test {
namespace {

const std::string kScenarios = std::string(CS_SOURCE_DIR) + "/scenarios/";

nlohmann::json run_ok(const std::string& scenario, const std::string& out, const std::string& duration,
                      std::vector<std::string> extra) {
  std::vector<std::string> args{"run", scenario, "--out", out, "--quiet", "--duration", duration};
  args.insert(args.end(), extra.begin(), extra.end());
  CliRun r = run_cli(args, out + "/cli.log", 300);
  EXPECT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  return read_json(out + "/summary.json");
}

// Formation samples per topic and key, by step.
std::map<std::string, std::set<std::uint64_t>> formation_steps(const std::string& mcap) {
  std::map<std::string, std::set<std::uint64_t>> steps;
  recording::RecordingFile(mcap).for_each(
      [&](const recording::ChannelType& ct, const recording::McapMessageView&,
          const recording::DecodedMessage* d) {
        ASSERT_NE(d, nullptr);
        std::string key = ct.channel->topic + " ";
        if (ct.channel->topic == dds::kAttitudeCommandTopic) {
          key += d->find("target_sat_id")->s;
        } else {
          key += d->find("deputy_id")->s;
        }
        steps[key].insert(d->find("step")->u);
      },
      {dds::kRelativeStateTopic, dds::kAttitudeCommandTopic, dds::kFormationTelemetryTopic});
  return steps;
}

// [AERO] §3.3: J2, GOST density, IGRF, corotating atmosphere; the pair's allocation. Two runs (one with
// publication jitter) and the single-process reference give one digest.
TEST(FormationRun, FullSimulationPairIsDeterministicAcrossRunsAndEqualsTheReference) {
  const std::string dir = temp_dir("formation-full");
  const std::string scenario = kScenarios + "formation-full-340km.yaml";
  const auto a = run_ok(scenario, dir + "/a", "3000", {"--domain", "95"});
  const auto b = run_ok(scenario, dir + "/b", "3000", {"--domain", "96", "--debug-publish-jitter-us", "300"});
  ASSERT_FALSE(a["state_digest"].get<std::string>().empty());
  EXPECT_EQ(a["state_digest"], b["state_digest"]);
  ScenarioOverrides ov;
  ov.duration_s = 3000;
  const auto single = run_single_process(load_scenario(scenario, ov), CouplingMode::kLockStep);
  EXPECT_EQ(a["state_digest"].get<std::string>(), single.state_digest);

  const auto steps = formation_steps(dir + "/a/recording.mcap");
  for (const char* key :
       {"cs/relative_state deputy", "cs/attitude_command deputy", "cs/formation_telemetry deputy"}) {
    ASSERT_TRUE(steps.count(key)) << key;
    const std::set<std::uint64_t>& s = steps.at(key);
    EXPECT_EQ(s.size(), 300u) << key;  // steps 0, 10, ..., 2990
    EXPECT_EQ(*s.begin(), 0u);
    EXPECT_EQ(*s.rbegin(), 2990u);
  }
  EXPECT_FALSE(steps.count("cs/attitude_command chief"));  // the chief applies its own command
}

// One chief, four deputies, the chief-reference allocation: five satellite processes.
TEST(FormationRun, FourDeputiesRunAsProcessesAndEqualTheReference) {
  const std::string dir = temp_dir("formation-4");
  const std::string scenario = kScenarios + "formation-4-deputies-340km.yaml";
  const auto a = run_ok(scenario, dir + "/a", "1000", {"--domain", "97", "--debug-publish-jitter-us", "200"});
  ScenarioOverrides ov;
  ov.duration_s = 1000;
  const auto single = run_single_process(load_scenario(scenario, ov), CouplingMode::kLockStep);
  EXPECT_EQ(a["state_digest"].get<std::string>(), single.state_digest);
  const auto steps = formation_steps(dir + "/a/recording.mcap");
  for (const char* d : {"d1", "d2", "d3", "d4"}) {
    EXPECT_EQ(steps.at(std::string("cs/formation_telemetry ") + d).size(), 100u) << d;
    EXPECT_EQ(steps.at(std::string("cs/attitude_command ") + d).size(), 100u) << d;
  }
}

// The attitude realised by each member's ADCS and wheels (guidance mode commanded).
TEST(FormationRun, AdcsRealisedFormationEqualsTheReference) {
  const std::string dir = temp_dir("formation-adcs");
  const std::string scenario = kScenarios + "formation-adcs-340km.yaml";
  const auto a = run_ok(scenario, dir + "/a", "600", {"--domain", "98", "--debug-publish-jitter-us", "200"});
  ScenarioOverrides ov;
  ov.duration_s = 600;
  const auto single = run_single_process(load_scenario(scenario, ov), CouplingMode::kLockStep);
  EXPECT_EQ(a["state_digest"].get<std::string>(), single.state_digest);
}

}  // namespace
}  // namespace cs::test
