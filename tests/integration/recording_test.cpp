// The recorder end to end: exact message counts of a 16-satellite orbit, a recording that survives the kill
// of a satellite and of the recorder itself, equal digests of two runs of one scenario, and a replay that a
// typed DDS reader receives sample for sample.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "SatelliteStatePubSubTypes.h"
#include "cli_process.h"
#include "dds/qos_profiles.h"
#include "dds/run_participant.h"
#include "dds/topic_names.h"
#include "recording/recording_file.h"
#include "scenario/scenario_loader.h"

namespace cs::test {
namespace {

const std::string kDefault = std::string(CS_SOURCE_DIR) + "/scenarios/default.yaml";
const std::string kSixteen = std::string(CS_SOURCE_DIR) + "/scenarios/constellation-16.yaml";

// What a recording holds, read back with the project's reader.
struct RecordingContent {
  std::map<std::string, std::uint64_t> per_topic;
  std::map<std::string, std::vector<std::uint64_t>> state_steps;  // satellite -> steps in arrival order
  std::map<std::string, std::vector<double>> last_r;              // satellite -> r_eci_m of its last state
  std::uint64_t environment_samples = 0;  // inside the windows of cs/environment_sample
  recording::McapReadReport report;
};

RecordingContent read_recording(const std::string& path) {
  RecordingContent c;
  recording::RecordingFile f(path);
  c.report = f.for_each([&](const recording::ChannelType& t, const recording::McapMessageView&,
                            const recording::DecodedMessage* d) {
    ASSERT_NE(t.channel, nullptr);
    ++c.per_topic[t.channel->topic];
    if (t.channel->topic == dds::kEnvironmentSampleTopic && d != nullptr) {
      for (std::uint64_t j = 0; d->find("samples[" + std::to_string(j) + "].step") != nullptr; ++j) {
        EXPECT_EQ(d->find("samples[" + std::to_string(j) + "].step")->u, d->find("step")->u + j);
        ++c.environment_samples;
      }
    }
    if (t.channel->topic != dds::kSatelliteStateTopic || d == nullptr) return;
    const std::string sat = d->find("sat_id")->s;
    c.state_steps[sat].push_back(d->find("step")->u);
    c.last_r[sat] = {d->find("r_eci_m[0]")->d, d->find("r_eci_m[1]")->d, d->find("r_eci_m[2]")->d};
  });
  for (const auto& [id, ch] : f.reader().channels()) c.per_topic.emplace(ch.topic, 0);
  return c;
}

// Every satellite's states are steps 0, 1, ..., m with no hole; returns m per satellite.
std::map<std::string, std::uint64_t> contiguous_prefixes(const RecordingContent& c) {
  std::map<std::string, std::uint64_t> last;
  for (const auto& [sat, steps] : c.state_steps) {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      EXPECT_EQ(steps[i], i) << sat << ": state " << i << " is step " << steps[i];
      if (steps[i] != i) break;
    }
    last[sat] = steps.empty() ? 0 : steps.back();
  }
  return last;
}

TEST(Recording, CountsAreExactFor16SatellitesOverOneOrbit) {
  const std::string out = temp_dir("rec16");
  CliRun r = run_cli({"run", kSixteen, "--out", out, "--quiet", "--domain", "68"}, out + "/cli.log", 280);
  ASSERT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  const auto summary = read_json(out + "/summary.json");
  const Scenario sc = load_scenario(kSixteen);
  const std::uint64_t n = sc.satellites.size(), k = sc.steps();
  ASSERT_EQ(summary["steps"].get<std::uint64_t>(), k);

  const RecordingContent c = read_recording(out + "/recording.mcap");
  EXPECT_TRUE(c.report.has_summary && c.report.has_footer && !c.report.truncated);
  EXPECT_EQ(c.per_topic.at(dds::kSatelliteStateTopic), n * (k + 1));  // steps 0..K
  const auto window = static_cast<std::uint64_t>(sc.run.environment_window_steps);
  EXPECT_EQ(c.environment_samples, n * k);  // one per integrated step
  // A request and a window of samples per window.
  EXPECT_EQ(c.per_topic.at(dds::kEnvironmentSampleTopic), n * ((k + window - 1) / window));
  EXPECT_EQ(c.per_topic.at(dds::kEnvironmentRequestTopic), n * ((k + window - 1) / window));
  EXPECT_EQ(c.per_topic.at(dds::kEnvironmentModelTopic), 1u);
  EXPECT_EQ(c.per_topic.at(dds::kEventTopic), 0u);
  // Grant windows of the recorder's lead, then the end of the run.
  const auto w = static_cast<std::uint64_t>(dds::recorder_lead_steps(n));
  EXPECT_EQ(c.per_topic.at(dds::kRunControlTopic), (k + w - 1) / w + 1);
  for (const auto& [sat, last] : contiguous_prefixes(c)) EXPECT_EQ(last, k) << sat;
  EXPECT_EQ(c.state_steps.size(), n);
  // The last recorded state is the final state the supervisor reported.
  for (const auto& f : summary["final_states"]) {
    const auto& last = c.last_r.at(f["id"].get<std::string>());
    for (int i = 0; i < 3; ++i) EXPECT_EQ(last[i], f["r_eci_m"][i].get<double>()) << f["id"];
  }
  // summary.json states what the file holds; the MCAP summary agrees.
  for (const auto& [topic, count] : c.per_topic) {
    EXPECT_EQ(summary["recording"]["messages_per_topic"][topic].get<std::uint64_t>(), count) << topic;
  }
  ASSERT_TRUE(c.report.statistics.has_value());
  std::uint64_t total = 0;
  for (const auto& [t, k2] : c.per_topic) total += k2;
  EXPECT_EQ(c.report.statistics->message_count, total);
  const double bytes = summary["recording"]["bytes"].get<double>();
  std::printf("16 satellites x %llu steps: %llu messages, %.0f bytes per satellite-step\n",
              static_cast<unsigned long long>(k), static_cast<unsigned long long>(total),
              bytes / static_cast<double>(n * k));
}

// Kills one process of a paced default run once it has recorded a few hundred steps; returns the recording's
// content and the launcher's log.
RecordingContent run_and_kill(const std::string& name, const std::string& victim_name,
                              const std::string& domain, std::string* log, std::string* out_dir) {
  const std::string out = temp_dir(name);
  CliRun r =
      start_cli({"run", kDefault, "--out", out, "--realtime", "300", "--domain", domain}, out + "/cli.log");
  auto kids = wait_for_children(r.pid, 6);
  EXPECT_EQ(kids.size(), 6u);
  // Kill once the recording holds a few hundred steps (written chunks), however long the start-up took.
  const std::string file = out + "/recording.mcap";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::error_code ec;
  while (std::chrono::steady_clock::now() < deadline &&
         (!std::filesystem::exists(file) || std::filesystem::file_size(file, ec) < 120000)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  pid_t victim = -1;
  for (pid_t p : kids) {
    if (process_name(p) == victim_name) victim = p;
  }
  EXPECT_GT(victim, 0);
  if (victim > 0) kill(victim, SIGKILL);
  wait_cli(r, 30);
  EXPECT_NE(r.exit_code, 0);
  for (pid_t p : kids) EXPECT_FALSE(alive(p)) << "left behind: " << p << " " << process_name(p);
  *log = read_file(out + "/cli.log");
  *out_dir = out;
  return read_recording(out + "/recording.mcap");
}

TEST(Recording, KilledSatelliteLeavesAClosedFileWithEveryStepBeforeTheKill) {
  std::string log, out;
  const RecordingContent c = run_and_kill("rec-kill-sat", "satellite", "69", &log, &out);
  EXPECT_NE(log.find("satellite/"), std::string::npos) << log;
  // The recorder outlives the satellite: it closes its file properly when the run is aborted.
  EXPECT_TRUE(c.report.has_footer) << log;
  const auto last = contiguous_prefixes(c);
  ASSERT_EQ(last.size(), 3u);
  // Several hundred steps recorded before the kill, none missing.
  for (const auto& [sat, k] : last) EXPECT_GT(k, 200u) << sat;
  EXPECT_TRUE(read_json(out + "/summary.json").contains("recording")) << log;
}

TEST(Recording, KilledRecorderLeavesAReadablePrefix) {
  std::string log, out;
  const RecordingContent c = run_and_kill("rec-kill-rec", "recorder", "70", &log, &out);
  EXPECT_NE(log.find("recorder"), std::string::npos) << log;
  EXPECT_FALSE(c.report.has_footer);  // killed: no summary, the readers take what was written
  const auto last = contiguous_prefixes(c);
  ASSERT_EQ(last.size(), 3u);
  // Chunks are written at least once per second (chunk_max_wall_s): what was flushed before the kill stays.
  for (const auto& [sat, k] : last) EXPECT_GT(k, 100u) << sat;
}

std::string digest_of(const std::string& out) {
  CliRun d = run_cli({"digest", out + "/recording.mcap"}, out + "/digest.log", 60);
  EXPECT_EQ(d.exit_code, 0) << read_file(out + "/digest.log");
  std::string text = read_file(out + "/digest.log");
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text.substr(text.rfind('\n') + 1);
}

TEST(Recording, DigestIsEqualForTwoRunsOfOneScenarioAndDiffersForAnother) {
  auto run = [](const std::string& name, std::vector<std::string> extra) {
    const std::string out = temp_dir(name);
    std::vector<std::string> args{"run", kDefault, "--out", out, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    CliRun r = run_cli(args, out + "/cli.log", 120);
    EXPECT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
    return digest_of(out);
  };
  const std::string a = run("rec-dig-a", {"--domain", "72", "--duration", "600"});
  const std::string b = run("rec-dig-b", {"--domain", "72", "--duration", "600", "--debug-publish-jitter-us",
                                          "300", "--start-order", "satellites-first", "--realtime", "2000"});
  const std::string c = run("rec-dig-c", {"--domain", "72", "--duration", "599"});
  EXPECT_EQ(a.size(), 64u) << a;
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Replay, TypedReaderReceivesEveryRecordedState) {
  const std::string out = temp_dir("replay");
  CliRun r = run_cli({"run", kDefault, "--out", out, "--quiet", "--duration", "300", "--domain", "73"},
                     out + "/cli.log", 120);
  ASSERT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  const auto summary = read_json(out + "/summary.json");
  const std::string run_id = "replayed";

  dds::ParticipantOptions po;
  po.domain_id = 74;
  po.name = "replay-test@" + run_id;
  dds::RunParticipant p(po, run_id);
  auto* reader = p.reader(p.topic<constellation::SatelliteStatePubSubType>(dds::kSatelliteStateTopic),
                          dds::latched_reader_qos(true, 8));
  CliRun rep = start_cli({"replay", out + "/recording.mcap", "--rate", "0", "--domain", "74", "--run-id",
                          run_id, "--wait-for-readers", "20", "--topics", dds::kSatelliteStateTopic},
                         out + "/replay.log");
  std::map<std::string, constellation::SatelliteState> last;
  std::size_t received = 0;
  const std::size_t expected = 3 * 301;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (received < expected && std::chrono::steady_clock::now() < deadline) {
    constellation::SatelliteState s;
    eprosima::fastdds::dds::SampleInfo info;
    if (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received;
      last[s.sat_id().to_string()] = s;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  wait_cli(rep, 30);
  EXPECT_EQ(rep.exit_code, 0) << read_file(out + "/replay.log");
  EXPECT_EQ(received, expected) << read_file(out + "/replay.log");
  // One instance per satellite (the key hash of the replay equals the typed writer's), final values exact.
  ASSERT_EQ(last.size(), 3u);
  for (const auto& f : summary["final_states"]) {
    const auto& s = last.at(f["id"].get<std::string>());
    EXPECT_EQ(s.step(), 300u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(s.r_eci_m()[i], f["r_eci_m"][i].get<double>());
  }
}

}  // namespace
}  // namespace cs::test

namespace cs::test {
namespace {

TEST(Replay, PacesAtTheRequestedRateAndStepwise) {
  const std::string out = temp_dir("replay-rate");
  CliRun r = run_cli({"run", kDefault, "--out", out, "--quiet", "--duration", "200", "--domain", "75"},
                     out + "/cli.log", 120);
  ASSERT_EQ(r.exit_code, 0) << read_file(out + "/cli.log");
  // 200 simulated seconds at 100x: about 2 s of wall time (the first sample goes at once).
  CliRun paced =
      run_cli({"replay", out + "/recording.mcap", "--rate", "100", "--domain", "75"}, out + "/paced.log", 60);
  EXPECT_EQ(paced.exit_code, 0) << read_file(out + "/paced.log");
  EXPECT_GT(paced.seconds, 1.9) << read_file(out + "/paced.log");
  EXPECT_LT(paced.seconds, 8.0) << read_file(out + "/paced.log");
  CliRun stepwise = run_cli({"replay", out + "/recording.mcap", "--step", "--rate", "0", "--domain", "75"},
                            out + "/step.log", 60);
  EXPECT_EQ(stepwise.exit_code, 0) << read_file(out + "/step.log");
  EXPECT_NE(read_file(out + "/step.log").find("200 steps"), std::string::npos)
      << read_file(out + "/step.log");
  // A topic the recording does not hold is refused.
  CliRun bad = run_cli({"replay", out + "/recording.mcap", "--topics", "cs/no_such_topic", "--domain", "75"},
                       out + "/bad.log", 30);
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(read_file(out + "/bad.log").find("no topic cs/no_such_topic"), std::string::npos);
}

}  // namespace
}  // namespace cs::test
