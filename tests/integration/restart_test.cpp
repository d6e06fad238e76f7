// --restart-on-failure end to end (issue 7): a paced formation run with ADCS and wheel failures (one before,
// one after the first kill) has its deputy killed with -9 twice and its chief once, at steps read from the
// run; the launcher restarts each from its checkpoint journal, the run completes, and the state digest
// equals that of the same scenario run without any kill. The recording holds every state of every
// satellite (the repeats of the restarted ones counted, not gaps). The run is on transport local (what a run
// with restarts on shm uses, scenario.h effective_transport). DDS domains 125-126.
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "cli_process.h"
#include "dds/topic_names.h"
#include "recording/recording_file.h"
#include "run_watch.h"

namespace cs::test {
namespace {

const std::string kFormation = std::string(CS_SOURCE_DIR) + "/scenarios/formation-adcs-340km.yaml";
constexpr const char* kDuration = "2000";
constexpr std::uint64_t kSteps = 2000;

// The formation scenario with two wheel failures, one in the deputy's first stretch, one in the chief's.
std::string scenario_with_failures(const std::string& dir) {
  std::ifstream in(kFormation);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text +=
      "\nfailures:\n"
      "  - {at_s: 300, satellite: deputy, wheel: 1, mode: off}\n"
      "  - {at_s: 1300, satellite: chief, wheel: 2, mode: stuck}\n";
  const std::string path = dir + "/formation-failures.yaml";
  std::ofstream(path) << text;
  return path;
}

pid_t satellite_pid(pid_t launcher, const std::string& id) {
  for (pid_t p : children_of(launcher)) {
    std::ifstream cmd("/proc/" + std::to_string(p) + "/cmdline");
    const std::string argv((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (process_name(p) == "satellite" &&
        argv.find(std::string("--id") + '\0' + id + '\0') != std::string::npos)
      return p;
  }
  return -1;
}

TEST(RestartOnFailure, KilledSatellitesResumeFromCheckpointsWithTheSameDigest) {
  const std::string dir = temp_dir("restart-on-failure");
  const std::string scenario = scenario_with_failures(dir);

  const CliRun base = run_cli(
      {"run", scenario, "--out", dir + "/base", "--duration", kDuration, "--domain", "125", "--quiet"},
      dir + "/base.log", 120);
  ASSERT_EQ(base.exit_code, 0) << read_file(dir + "/base.log");
  const std::string expected = read_json(dir + "/base/summary.json").value("state_digest", "");
  ASSERT_FALSE(expected.empty());

  const int domain = 126;
  CliRun r = start_cli({"run", scenario, "--out", dir + "/run", "--duration", kDuration, "--realtime", "100",
                        "--domain", std::to_string(domain), "--restart-on-failure"},
                       dir + "/run.log");
  const CliStopper stopper{r};
  ASSERT_EQ(wait_for_children(r.pid, 5).size(), 5u) << read_file(dir + "/run.log");
  const std::string run_id = wait_for_run_id(dir + "/run.log", 15);
  // Kill at these steps (of the slowest satellite): the deputy, the chief, the deputy's restart.
  const std::vector<std::pair<std::uint64_t, std::string>> kills{
      {700, "deputy"}, {1200, "chief"}, {1650, "deputy"}};
  std::vector<pid_t> killed;
  for (const auto& [step, id] : kills) {
    ASSERT_GE(lowest_satellite_step(domain, 2, step, 60, run_id, Transport::kLocal), step)
        << read_file(dir + "/run.log");
    const pid_t victim = satellite_pid(r.pid, id);
    ASSERT_GT(victim, 0) << id;
    ASSERT_EQ(::kill(victim, SIGKILL), 0);
    killed.push_back(victim);
  }
  wait_cli(r, 120);
  const std::string log = read_file(dir + "/run.log");
  ASSERT_EQ(r.exit_code, 0) << log;
  for (pid_t p : killed) {
    EXPECT_NE(log.find("(pid " + std::to_string(p) + ") was killed by signal 9"), std::string::npos) << log;
  }
  const auto summary = read_json(dir + "/run/summary.json");
  EXPECT_EQ(summary.value("state_digest", ""), expected) << "the restarted run's history differs";
  ASSERT_EQ(summary["restarts"].size(), 3u) << summary.dump(2);
  EXPECT_EQ(summary["restarts"][2]["process"], "satellite/deputy");
  EXPECT_EQ(summary["restarts"][2]["generation"], 2);

  // Each restart resumed from a checkpoint mark after the start, and said so.
  const std::regex resumed("resuming from the checkpoint at step ([0-9]+)");
  for (const char* restart : {"satellite-deputy~1", "satellite-chief~1", "satellite-deputy~2"}) {
    const std::string text = read_file(dir + "/run/logs/" + restart + ".log");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, resumed)) << restart << ":\n" << text;
    EXPECT_GT(std::stoull(m[1].str()), 0u) << restart;
    EXPECT_NE(text.find("live from step"), std::string::npos) << text;
  }

  // The recording: every state of every satellite, and a "restarted" event per restart.
  std::map<std::string, std::set<std::uint64_t>> states;
  int restarted_events = 0;
  recording::RecordingFile f(dir + "/run/recording.mcap");
  f.for_each(
      [&](const recording::ChannelType& c, const recording::McapMessageView&,
          const recording::DecodedMessage* d) {
        if (d == nullptr) return;
        if (c.channel->topic == dds::kSatelliteStateTopic)
          states[d->find("sat_id")->s].insert(d->find("step")->u);
        if (c.channel->topic == dds::kEventTopic && d->find("code")->s == "restarted") ++restarted_events;
      },
      {dds::kSatelliteStateTopic, dds::kEventTopic});
  for (const char* sat : {"chief", "deputy"}) {
    EXPECT_EQ(states[sat].size(), kSteps + 1) << sat;
    EXPECT_EQ(*states[sat].rbegin(), kSteps) << sat;
  }
  EXPECT_EQ(restarted_events, 3);
}

}  // namespace
}  // namespace cs::test
