// Malformed and hostile DDS samples on a running run's topics (issue 7, "Bad input"): a foreign participant
// and impostors named like the run's own processes publish states of an unknown satellite, states with the
// wrong step, NaN states, duplicates of a real satellite's key, environment samples into a satellite's
// partition, forged grants and a forged "finished" status. Every one is rejected with a "sample_rejected"
// event by the process that reads it, no process crashes, the impostors leaving is not taken for a lost
// process, and the digest equals that of an undisturbed run. DDS domains 120-121.
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "EnvironmentSamplePubSubTypes.h"
#include "ProcessStatusPubSubTypes.h"
#include "RunControlPubSubTypes.h"
#include "SatelliteStatePubSubTypes.h"
#include "cli_process.h"
#include "dds/qos_profiles.h"
#include "dds/run_participant.h"
#include "dds/service_node.h"
#include "dds/topic_names.h"
#include "recording/recording_file.h"
#include "run_watch.h"

namespace cs::test {
namespace {

const std::string kScenario = std::string(CS_SOURCE_DIR) + "/tests/integration/failure-injection-4sat.yaml";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One hostile participant: writers on the run's topics (and alpha's sample partition) with the services' QoS.
struct Rogue {
  Rogue(int domain, const std::string& process, const std::string& run_id) {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.transport = Transport::kShm;
    o.name = dds::participant_name(process, run_id);
    p = std::make_unique<dds::RunParticipant>(o, run_id);
    // States where the environment reads them: its requests (a state of a window's first step).
    state = p->writer(p->topic<constellation::SatelliteStatePubSubType>(dds::kEnvironmentRequestTopic),
                      dds::stream_writer_qos());
    sample =
        p->writer(p->topic<constellation::EnvironmentSampleWindowPubSubType>(dds::kEnvironmentSampleTopic),
                  dds::window_writer_qos(10), dds::satellite_partition(run_id, "alpha"));
    grant = p->writer(p->topic<constellation::RunControlPubSubType>(dds::kRunControlTopic),
                      dds::latched_writer_qos(true));
    status = p->writer(p->topic<constellation::ProcessStatusPubSubType>(dds::kProcessStatusTopic),
                       dds::latched_writer_qos(false));
  }
  std::unique_ptr<dds::RunParticipant> p;
  eprosima::fastdds::dds::DataWriter *state, *sample, *grant, *status;
};

constellation::SatelliteState state_of(const std::string& sat, std::uint64_t step, double x) {
  constellation::SatelliteState s;
  s.sat_id(sat);
  s.step(step);
  s.t_s(static_cast<double>(step));
  s.r_eci_m({x, 0, 0});
  s.v_eci_m_s({0, 7600, 0});
  s.q_body_to_eci({1, 0, 0, 0});
  s.mass_kg(20);
  return s;
}

// Everything hostile one rogue sends, for steps around `k` (the run's progress).
void attack(Rogue& r, const std::string& run_id, std::uint64_t k) {
  auto st = state_of("echo", k, 6.9e6);  // unknown satellite
  r.state->write(&st);
  st = state_of("alpha", k + 1000, 6.9e6);  // a step far ahead
  r.state->write(&st);
  st = state_of("alpha", k, kNaN);  // NaN position
  r.state->write(&st);
  st = state_of("alpha", k + 1, 7.2e6);  // alpha's key, a plausible next step: a forged state
  r.state->write(&st);
  // Windows of samples (W = 10): two alpha does not have yet (a thousand times the real density; a NaN in
  // one sample), one it has used, and one that does not start at a window's first step.
  const std::uint64_t w = k / 10 * 10;
  for (std::uint64_t first : {w + 10, w + 20, w - 10, w + 3}) {
    constellation::EnvironmentSampleWindow win;
    win.sat_id("alpha");
    win.step(first);
    for (std::uint64_t s = first; s < first + 10; ++s) {
      constellation::EnvironmentSample e;
      e.sat_id("alpha");
      e.step(s);
      e.t_s(static_cast<double>(s));
      e.density_kg_m3(first == w + 20 && s == first + 4 ? kNaN : 1e-3);
      e.sun_dir_eci({1, 0, 0});
      win.samples().push_back(e);
    }
    r.sample->write(&win);
  }
  constellation::RunControl g;  // a grant of everything at once, with the next numbers
  g.run_id(run_id);
  g.grant_number(1000000);
  g.first_step(0);
  g.granted_through_step(1000000);
  r.grant->write(&g);
  constellation::ProcessStatus done;  // "alpha finished" with a forged digest
  done.name("satellite/alpha");
  done.role(constellation::ROLE_SATELLITE);
  done.run_id(run_id);
  done.phase(constellation::PROC_FINISHED);
  done.step(300);
  r.status->write(&done);
}

TEST(HostileSamples, AreRejectedWithEventsAndChangeNothing) {
  const std::string out = temp_dir("hostile");
  CliRun run = start_cli({"run", kScenario, "--out", out + "/run", "--realtime", "10", "--domain", "120"},
                         out + "/run.log");
  const std::string run_id = wait_for_run_id(out + "/run.log", 15);
  ASSERT_FALSE(run_id.empty()) << read_file(out + "/run.log");
  std::this_thread::sleep_for(std::chrono::seconds(6));  // the run is stepping (about 10 steps a second)
  {
    // A participant outside the run, and impostors with the names of the run's processes.
    Rogue foreign(120, "rogue", run_id);
    Rogue alpha(120, "satellite/alpha", run_id);
    Rogue env(120, "environment", run_id);
    Rogue sup(120, "supervisor", run_id);
    std::this_thread::sleep_for(std::chrono::seconds(2));  // matched
    for (int round = 0; round < 3; ++round) {
      const std::uint64_t k = 80 + 20 * static_cast<std::uint64_t>(round);
      for (Rogue* r : {&foreign, &alpha, &env, &sup}) attack(*r, run_id, k);
      std::this_thread::sleep_for(std::chrono::seconds(2));
    }
  }  // the impostors leave while the run goes on
  wait_cli(run, 120);
  ASSERT_EQ(run.exit_code, 0) << read_file(out + "/run.log");
  const auto summary = read_json(out + "/run/summary.json");
  EXPECT_EQ(summary.value("status", ""), "completed");

  // Each reader said what it turned down.
  std::map<std::string, std::vector<std::string>> rejected;  // by source
  recording::RecordingFile(out + "/run/recording.mcap")
      .for_each(
          [&](const recording::ChannelType&, const recording::McapMessageView&,
              const recording::DecodedMessage* d) {
            ASSERT_NE(d, nullptr);
            if (d->find("code")->s == "sample_rejected") {
              rejected[d->find("source")->s].push_back(d->find("message")->s);
            }
          },
          {dds::kEventTopic});
  for (const char* who : {"environment", "supervisor", "satellite/alpha", "satellite/bravo"}) {
    EXPECT_FALSE(rejected[who].empty()) << who << " reported no rejection";
  }
  auto any_of = [&](const std::string& who, const std::string& what) {
    for (const auto& m : rejected[who])
      if (m.find(what) != std::string::npos) return true;
    return false;
  };
  // A state of the unknown satellite "echo" never reaches the environment's code: its reader holds as many
  // instances as the run has satellites (resource limits), so Fast DDS drops a new key itself.
  EXPECT_TRUE(any_of("environment", "not by satellite/alpha"));
  EXPECT_TRUE(any_of("satellite/alpha", "cs/environment_sample"));
  EXPECT_TRUE(any_of("satellite/alpha", "cs/run_control"));
  EXPECT_TRUE(any_of("supervisor", "cs/process_status"));

  CliRun ref =
      run_cli({"run", kScenario, "--out", out + "/ref", "--domain", "121", "--quiet"}, out + "/ref.log", 200);
  ASSERT_EQ(ref.exit_code, 0) << read_file(out + "/ref.log");
  EXPECT_EQ(summary.value("state_digest", "a"),
            read_json(out + "/ref/summary.json").value("state_digest", "b"));
}

}  // namespace
}  // namespace cs::test
