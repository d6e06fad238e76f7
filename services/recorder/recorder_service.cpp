// Recorder: readiness (every writer of the run matched), progress confirmation, end of recording.
#include "recorder_service.h"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "ProcessStatusPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/service_node.h"
#include "dds/service_timing.h"
#include "dds/telemetry_window.h"
#include "dds/topic_names.h"
#include "process/exit_codes.h"
#include "process/shutdown_signal.h"
#include "recording_sink.h"
#include "run_tap.h"

namespace cs {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// After the end of the run the others flush their writers (ServiceNode waits up to 2 s for acknowledgements)
// and leave; the recorder records what they send last for this long at most — the lease duration, after
// which a peer that has not left counts as gone anyway.
constexpr std::chrono::seconds kDrainAfterRunEnd{10};
// Samples and statuses wake the recorder at once; besides, it looks again this often: more often while it
// waits to match every writer (it creates readers for the writers it discovers) and while the others leave.
constexpr std::chrono::milliseconds kPoll{250};
constexpr std::chrono::milliseconds kShortPoll{100};
// It confirms the step it holds (the supervisor's back-pressure) every recorder_lead_steps(N) / 4 steps, and
// at least this often while it advances.
constexpr std::chrono::milliseconds kProgressPeriod{200};

std::string utc_now_iso() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

recording::McapCompression compression_of(const std::string& name) {
  if (name == "lz4") return recording::McapCompression::kLz4;
  if (name == "none") return recording::McapCompression::kNone;
  return recording::McapCompression::kZstd;
}

class RecorderService {
 public:
  RecorderService(const Scenario& sc, const RecorderServiceOptions& o)
      : sc_(sc),
        opts_(o),
        node_(sc, {"recorder", constellation::ROLE_RECORDER, o.run_id, o.scenario_digest}) {
    RecordingSinkOptions so;
    so.path = o.out_file;
    so.mcap.profile = "";
    so.mcap.library = "constellation-recorder";
    so.mcap.compression = compression_of(sc.recording.compression);
    so.mcap.chunk_size_bytes = static_cast<std::size_t>(sc.recording.chunk_size_kib) * 1024;
    so.step_s = sc.step_s;
    so.chunk_max_wall_s = sc.recording.chunk_max_wall_s;
    for (const auto& s : sc.satellites) so.satellites.push_back(s.id);
    so.state_topic = dds::kSatelliteStateTopic;
    so.last_step = sc.steps();
    so.notify_every_steps = static_cast<std::uint64_t>(dds::recorder_lead_steps(sc.satellites.size()) / 4);
    // The environment's requests and its windows of samples: one per window (run.environment_window_steps).
    for (const char* t : {dds::kEnvironmentRequestTopic, dds::kEnvironmentSampleTopic})
      so.stride_steps[t] = static_cast<std::uint64_t>(sc.run.environment_window_steps);
    // The satellites' ADCS telemetry: one message per telemetry window (dds/telemetry_window.h).
    so.stride_steps[dds::kAdcsTelemetryTopic] =
        static_cast<std::uint64_t>(dds::adcs_telemetry_window_steps(sc));
    if (sc.formation) {
      // formation_period_steps (formation/formation_commander.h), without linking the controller here.
      const auto n = static_cast<std::uint64_t>(
          std::max(1LL, std::llround(sc.formation->controller_period_s / sc.step_s)));
      for (const char* t :
           {dds::kRelativeStateTopic, dds::kAttitudeCommandTopic, dds::kFormationTelemetryTopic})
        so.stride_steps[t] = n;
    }
    sink_ = std::make_unique<RecordingSink>(so);
    sink_->add_metadata("run", run_metadata());
    sink_->add_metadata("scenario", {{"file_name", sc.source_path}, {"yaml", read_file(o.scenario_path)}});

    auto& d = node_.dds();
    status_reader_ = d.reader(d.topic<constellation::ProcessStatusPubSubType>(dds::kProcessStatusTopic),
                              dds::latched_reader_qos(false, dds::status_instances(sc.satellites.size())));
    for (const auto& s : sc.satellites) expected_.insert(dds::satellite_process_name(s.id));
    expected_.insert("environment");
    expected_.insert("supervisor");

    dds::ParticipantOptions po;
    po.domain_id = sc.run.domain_id;
    po.transport = sc.run.transport;
    po.name = dds::participant_name("recorder-tap", o.run_id);
    dds::set_security(po, sc, "recorder");
    po.expected_participants = dds::expected_participants(sc.satellites.size());
    po.lease_duration_s = dds::lease_duration_s(sc.satellites.size());
    po.shm_port_queue_capacity = dds::kRecorderPortQueueCapacity;  // it hears every writer of the run
    po.discover_every_endpoint = true;  // it learns the topics from the writers it discovers
    std::set<std::string> run_processes = expected_;
    run_processes.insert("recorder");
    tap_ = std::make_unique<RunTap>(
        po, o.run_id, run_processes, sc.run.restart_on_failure,
        [this](const TappedTopic& t) { return sink_->add_topic(t); },
        [this](int ch, const std::vector<std::uint8_t>& b, bool from_run) {
          if (sink_->add_sample(ch, b, from_run))
            node_.trigger_wake();  // confirm progress at once (back-pressure)
        },
        [this](int ch, int count) { sink_->add_loss(ch, count); }, &node_.wake());

    waitset_.attach_condition(node_.wake());
    auto& sc_cond = status_reader_->get_statuscondition();
    sc_cond.set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(sc_cond);
    auto& rc = node_.run_control_reader()->get_statuscondition();
    rc.set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(rc);
  }

  void wake() { node_.trigger_wake(); }

  int run() {
    node_.publish_status(constellation::PROC_STARTING, 0, 0, opts_.out_file);
    std::cout << "recorder: recording run " << opts_.run_id << " to " << opts_.out_file << std::endl;
    const auto deadline = Clock::now() + dds::kReadinessDeadline;
    bool ready = false;
    std::uint64_t reported = UINT64_MAX;
    auto last_report = Clock::now();
    for (;;) {
      dds::wait_on(waitset_, ready ? kPoll : kShortPoll);
      node_.clear_wake();
      if (shutdown_requested())
        return finish("stopped by signal " + std::to_string(shutdown_signal_number()),
                      exit_code_of_signal(shutdown_signal_number()));
      tap_->create_pending_readers();
      drain_status();
      if (!node_.drain_run_control()) return fail("run control: " + node_.grants().error());
      if (const std::string e = recording_error(); !e.empty()) return fail(e);
      sink_->flush_if_older_than_limit();
      if (!ready) {
        if (all_writers_matched()) {
          ready = true;
          node_.publish_status(constellation::PROC_READY, 0, 0, opts_.out_file);
          std::cout << "recorder: matched every writer of " << expected_.size() << " processes" << std::endl;
        } else if (Clock::now() > deadline) {
          return fail("not matched with every writer of the run within " +
                      std::to_string(dds::kReadinessDeadline.count()) + " s");
        }
      }
      const std::uint64_t held = sink_->held_state_step();
      const bool advanced = reported == UINT64_MAX || held >= reported + sink_->notify_every_steps();
      if (ready && held != reported &&
          (advanced || held == sc_.steps() || Clock::now() - last_report > kProgressPeriod)) {
        publish_progress(constellation::PROC_RUNNING, held, "");
        reported = held;
        last_report = Clock::now();
      }
      if (node_.grants().finished() || node_.grants().aborted()) {
        drain_until_peers_left();
        return finish(node_.grants().finished() ? "completed" : "aborted: " + node_.grants().reason(),
                      kExitOk);
      }
      for (const auto& p : node_.lost_peers()) {
        if (p == "supervisor") return finish("supervisor lost (its participant disappeared)", kExitPeerLost);
      }
    }
  }

 private:
  std::map<std::string, std::string> run_metadata() const {
    char host[256] = {0};
    gethostname(host, sizeof host - 1);
    std::string sats;
    for (const auto& s : sc_.satellites) sats += (sats.empty() ? "" : ",") + s.id;
    std::ostringstream step, dur;
    step.precision(17);
    dur.precision(17);
    step << sc_.step_s;
    dur << sc_.duration_s;
    return {{"run_id", opts_.run_id},
            {"scenario_name", sc_.name},
            {"scenario_fingerprint", opts_.scenario_digest},
            {"epoch_utc", sc_.epoch_iso},
            {"step_s", step.str()},
            {"duration_s", dur.str()},
            {"steps", std::to_string(sc_.steps())},
            {"satellites", sats},
            {"log_time", "simulated time since the scenario epoch, ns"},
            {"wall_clock_start_utc", utc_now_iso()},
            {"host", host}};
  }

  void drain_status() {
    constellation::ProcessStatus st;
    fdds::SampleInfo info;
    while (status_reader_->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || st.run_id().to_string() != opts_.run_id) continue;
      status_[st.name().to_string()] = st;
    }
  }

  bool all_writers_matched() const {
    for (const auto& p : expected_) {
      auto it = status_.find(p);
      if (it == status_.end() || it->second.phase() < constellation::PROC_READY) {
        // The supervisor says READY as soon as its writers exist; the others once they are matched.
        if (!(p == "supervisor" && it != status_.end())) return false;
      }
      if (tap_->matched_writers_of(p) < it->second.writer_count()) return false;
    }
    return true;
  }

  std::string recording_error() const { return sink_->error(); }

  void publish_progress(constellation::ProcessPhase phase, std::uint64_t held, const std::string& detail) {
    constellation::ProcessStatus st;
    st.phase(phase);
    st.step(held);
    st.t_s(static_cast<double>(held) * sc_.step_s);
    st.detail(detail.substr(0, 255));
    node_.publish_status(st);
  }

  // After the end of the run the others flush their writers and leave; what they sent last is recorded then.
  void drain_until_peers_left() {
    const auto deadline = Clock::now() + kDrainAfterRunEnd;
    while (Clock::now() < deadline) {
      auto present = node_.present_peers();
      bool any = false;
      for (const auto& p : present) any = any || (expected_.count(p) && p != "supervisor");
      if (!any) return;
      dds::wait_on(waitset_, kShortPoll);
      node_.clear_wake();
      drain_status();  // take what triggered the conditions, or the wait returns at once
      node_.drain_run_control();
      tap_->create_pending_readers();
      if (shutdown_requested()) return;
    }
  }

  int finish(const std::string& outcome, int code) {
    std::map<std::string, std::string> end{{"outcome", outcome},
                                           {"wall_clock_end_utc", utc_now_iso()},
                                           {"messages", std::to_string(sink_->message_count())}};
    for (const auto& [topic, n] : sink_->tolerated_losses()) {
      end["superseded_before_delivery." + topic] =
          std::to_string(n);  // keep-last state: only the latest matters
    }
    end["samples_from_outside_the_run"] = std::to_string(sink_->foreign_samples());
    end["samples_repeated_after_restarts"] = std::to_string(sink_->repeated_samples());
    sink_->add_metadata("run_end", end);
    sink_->close();
    const std::uint64_t held = sink_->held_state_step();
    std::cout << "recorder: " << outcome << "; " << sink_->message_count() << " messages in "
              << opts_.out_file << std::endl;
    for (const auto& [topic, n] : sink_->counts_by_topic())
      std::cout << "recorder:   " << topic << ": " << n << std::endl;
    if (sink_->foreign_samples() > 0) {
      std::cout << "recorder:   of them from participants outside the run: " << sink_->foreign_samples()
                << std::endl;
    }
    publish_progress(code == 0 ? constellation::PROC_FINISHED : constellation::PROC_FAILED, held,
                     code == 0 ? opts_.out_file : outcome);
    return code;
  }

  int fail(const std::string& why) {
    std::cerr << "recorder: " << why << std::endl;
    return finish(why, kExitFailure);
  }

  const Scenario& sc_;
  RecorderServiceOptions opts_;
  dds::ServiceNode node_;
  std::unique_ptr<RecordingSink> sink_;
  std::unique_ptr<RunTap> tap_;
  fdds::DataReader* status_reader_ = nullptr;
  fdds::WaitSet waitset_;
  std::set<std::string> expected_;
  std::map<std::string, constellation::ProcessStatus> status_;
};

}  // namespace

int run_recorder_service(const Scenario& sc, const RecorderServiceOptions& opts) {
  RecorderService svc(sc, opts);
  start_shutdown_watch([&svc](int) { svc.wake(); });
  return svc.run();
}

}  // namespace cs
