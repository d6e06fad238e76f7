// Lock-step loop of one satellite over DDS (docs/architecture.md "Time"): readers -> checks -> node ->
// conversions -> writers. The step, its outputs and the restart rule are the SatelliteNode's
// (sim/satellite_node.h, no DDS); here are the topics, the checks of what is read, the grants (the failures
// of step k come inside the grant covering k), the checkpoint journal's file, progress and the exit codes.
#include "satellite_service.h"

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <random>

#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "AdcsTelemetryPubSubTypes.h"
#include "EnvironmentModelPubSubTypes.h"
#include "EnvironmentSamplePubSubTypes.h"
#include "SatelliteStatePubSubTypes.h"
#include "dds/matched_count.h"
#include "dds/message_conversions.h"
#include "dds/qos_profiles.h"
#include "dds/sample_checks.h"
#include "dds/service_node.h"
#include "dds/service_timing.h"
#include "dds/telemetry_window.h"
#include "dds/topic_names.h"
#include "digest/state_digest.h"
#include "formation_link.h"
#include "models/windowed_sampling.h"
#include "process/exit_codes.h"
#include "process/shutdown_signal.h"
#include "sim/satellite_node.h"
#include "sim/step_journal.h"

namespace cs {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using constellation::ProcessPhase;

// The longest one wait on the WaitSet blocks: data, grants, matching and signals wake it at once; this bounds
// how late the clock-driven checks (deadline, reports, peers lost) run when nothing arrives.
constexpr std::chrono::milliseconds kWaitSlice{1000};
// Progress (ProcessStatus RUNNING) once a wall second: the launcher's progress line and the tools' view of
// the run's pace. Each status goes to four readers and costs a heartbeat and an acknowledgement per reader;
// five a second were a tenth of a 64-satellite run's messages (docs/benchmark.md "Scale").
constexpr std::chrono::milliseconds kProgressPeriod{1000};
// A step held this long is reported with what it waits for (a peer down, or a bug).
constexpr std::chrono::seconds kStallReport{10};

// Debug-only delay before a publication (determinism tests): a timed wait, not a wait for data.
class PublishJitter {
 public:
  PublishJitter(int max_us, std::uint64_t seed) : max_us_(max_us), rng_(seed) {}
  void inject() {
    if (max_us_ <= 0) return;
    std::uniform_int_distribution<int> d(0, max_us_);
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait_until(lock, Clock::now() + std::chrono::microseconds(d(rng_)), [] { return false; });
  }

 private:
  int max_us_;
  std::mt19937_64 rng_;
  std::mutex m_;
  std::condition_variable cv_;
};

class SatelliteService : public fdds::DataReaderListener {
 public:
  SatelliteService(const Scenario& sc, const SatelliteServiceOptions& o)
      : sc_(sc),
        spec_(*sc.find(o.sat_id)),
        dds_(sc, {dds::satellite_process_name(o.sat_id), constellation::ROLE_SATELLITE, o.run_id,
                  o.scenario_digest, o.generation, o.participant_id, dds::kSatellitePortQueueCapacity}),
        node_(sc, spec_, node_options(sc, o)),
        jitter_(sc.run.debug_publish_jitter_us,
                sc.run.seed ^ std::hash<std::string>{}(o.sat_id) ^
                    static_cast<std::uint64_t>(Clock::now().time_since_epoch().count())) {
    auto& d = dds_.dds();
    auto* state_topic = d.topic<constellation::SatelliteStatePubSubType>(dds::kSatelliteStateTopic);
    // A chief's states also go to its own partition, where its deputies read them (and no other state).
    std::vector<std::string> state_partitions = {dds::run_partition(o.run_id)};
    if (node_.is_chief()) state_partitions.push_back(dds::satellite_partition(o.run_id, o.sat_id));
    state_writer_ = d.writer_in(state_topic, dds::stream_writer_qos(), state_partitions);
    request_writer_ =
        d.writer(d.topic<constellation::SatelliteStatePubSubType>(dds::kEnvironmentRequestTopic),
                 dds::stream_writer_qos());
    if (spec_.inertia_kg_m2) {
      telemetry_writer_ =
          d.writer(d.topic<constellation::AdcsTelemetryWindowPubSubType>(dds::kAdcsTelemetryTopic),
                   dds::window_writer_qos(telemetry_window_steps_));
      telemetry_window_.sat_id(o.sat_id);
    }
    sample_reader_ =
        d.reader(d.topic<constellation::EnvironmentSampleWindowPubSubType>(dds::kEnvironmentSampleTopic),
                 dds::window_reader_qos(1), dds::satellite_partition(o.run_id, o.sat_id), this);
    formation_ = std::make_unique<FormationLink>(sc, node_, dds_, this);
    if (node_options(sc, o).journal) open_journal(o);
    model_reader_ = d.reader(d.topic<constellation::EnvironmentModelPubSubType>(dds::kEnvironmentModelTopic),
                             dds::latched_reader_qos(false, 1));
    waitset_.attach_condition(dds_.wake());
    rc_cond_ = &dds_.run_control_reader()->get_statuscondition();
    // Matching wakes the start-up wait too (reset to data only once ready, see wait_until_ready).
    rc_cond_->set_enabled_statuses(fdds::StatusMask::data_available()
                                   << fdds::StatusMask::subscription_matched());
    waitset_.attach_condition(*rc_cond_);
    model_cond_ = &model_reader_->get_statuscondition();
    model_cond_->set_enabled_statuses(fdds::StatusMask::data_available()
                                      << fdds::StatusMask::subscription_matched());
    waitset_.attach_condition(*model_cond_);
    for (fdds::DataWriter* w : {state_writer_, request_writer_}) {
      fdds::StatusCondition& c = w->get_statuscondition();
      c.set_enabled_statuses(fdds::StatusMask::publication_matched());
      waitset_.attach_condition(c);
    }
    if (fdds::StatusCondition* c = formation_->data_condition()) waitset_.attach_condition(*c);
    for (fdds::DataWriter* w : formation_->writers()) {
      fdds::StatusCondition& c = w->get_statuscondition();
      c.set_enabled_statuses(fdds::StatusMask::publication_matched());
      waitset_.attach_condition(c);
    }
  }

  void wake() { dds_.trigger_wake(); }

  // The samples are consumed in the readers' listeners, and the steps they complete are integrated right
  // there: no hand-off to another thread on the hot path. The main thread only handles grants, peers and
  // signals. The sample reader's listener consumes its matching status: wake the start-up wait from here.
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus&) override {
    dds_.trigger_wake();
  }

  // Each listener takes from its own reader only (formation_link.h, drain).
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(step_mutex_);
    if (reader == sample_reader_) {
      drain_samples();
    } else {
      formation_->drain(reader, node_);
    }
    if (stepping_) advance_while_possible();
  }

  int run() {
    dds_.publish_status(constellation::PROC_STARTING, 0, 0, "");
    if (int rc = wait_until_ready(); rc != 0) return rc;
    dds_.publish_status(constellation::PROC_READY, 0, 0, "");
    if (int rc = wait_for_first_grant(); rc != 0) return rc;
    if (node_.resume_step() > 0)
      std::cout << dds_.name() << ": matched and granted; integrating again" << std::endl;
    return step_loop();
  }

 private:
  static SatelliteNodeOptions node_options(const Scenario& sc, const SatelliteServiceOptions& o) {
    SatelliteNodeOptions n;
    n.journal = sc.run.restart_on_failure && !o.checkpoint_dir.empty();
    return n;
  }

  // Restart on failure: the journal of this satellite (<dir>/<sat>.journal). A restart hands what it read
  // to the node (its restart rule, satellite_node.h) and continues the file from the last mark.
  void open_journal(const SatelliteServiceOptions& o) {
    const std::string path = o.checkpoint_dir + "/" + spec_.id + ".journal";
    long offset = -1;
    if (o.generation > 0) {
      const JournalReplay r = read_journal(path, o.run_id, spec_.id);
      {
        std::lock_guard<std::mutex> lock(step_mutex_);
        node_.resume(r);
      }
      offset = r.checkpoint_offset;
      std::cout << dds_.name() << ": restart " << o.generation << ": resuming from the checkpoint at step "
                << r.checkpoint_step << " (" << r.inputs.size() << " journaled inputs)" << std::endl;
    }
    journal_ = std::make_unique<StepJournal>(path, o.run_id, spec_.id, offset);
  }

  // Blocks on the WaitSet (never polls); returns false when a stop condition holds (message in stop_).
  bool wait_once(std::chrono::milliseconds timeout) {
    dds::wait_on(waitset_, timeout);
    dds_.clear_wake();
    if (shutdown_requested()) {
      stop_ = "stopped by signal " + std::to_string(shutdown_signal_number());
      exit_code_ = kExitSignalBase + shutdown_signal_number();
      return false;
    }
    std::lock_guard<std::mutex> lock(step_mutex_);
    if (!diverged_.empty()) {
      stop_ = diverged_;
      exit_code_ = kExitDiverged;
      return false;
    }
    if (!dds_.drain_run_control()) {
      stop_ = "run control: " + dds_.grants().error();
      exit_code_ = kExitProtocol;
      return false;
    }
    if (dds_.grants().aborted()) {
      stop_ = "run aborted by the supervisor: " + dds_.grants().reason();
      exit_code_ = kExitPeerLost;
      return false;
    }
    if (dds_.grants().finished()) return true;  // peers may leave now
    for (const auto& p : dds_.lost_peers()) {
      // Once every step is integrated the environment may leave (it does on the end of the run, which this
      // process may not have read yet); only the supervisor still matters then.
      if (p == "supervisor" || (p == "environment" && !finished_)) {
        stop_ = p + " lost (its participant disappeared)";
        exit_code_ = kExitPeerLost;
        return false;
      }
    }
    drain_model();
    formation_->drain_polled(node_);
    if (stepping_) advance_while_possible();
    return true;
  }

  // The environment's sample for this satellite, once per step not yet integrated, finite: a forged or
  // repeated one would change the physics, a NaN would poison the state.
  // A window's samples arrive in one message: it is taken whole or rejected whole.
  void drain_samples() {
    fdds::SampleInfo info;
    while (sample_reader_->take_next_sample(&window_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto& samples = window_.samples();
      std::string why = dds::wrong_sender(dds_.sender_of(info), "environment");
      if (why.empty() && window_.sat_id().to_string() != spec_.id)
        why = "for satellite \"" + window_.sat_id().to_string() + "\"";
      if (why.empty()) why = dds::malformed_window(window_, window_steps_);
      bool any_new = false;
      for (std::size_t j = 0; why.empty() && j < samples.size(); ++j) {
        const std::string step = std::to_string(samples[j].step());
        switch (node_.verdict_on_environment_sample(samples[j].step())) {
          case InputVerdict::kNew:
            any_new = true;
            break;
          case InputVerdict::kJournaled:  // a restart: the journal holds the steps before its mark
            break;
          case InputVerdict::kIntegrated:
            why = "step " + step + " already integrated";
            break;
          case InputVerdict::kBeyondEnd:
            why = "step " + step + " past the end";
            break;
          default:
            why = "a second sample for step " + step;
            break;
        }
      }
      if (why.empty() && !any_new) continue;  // a restart: every step of the window is journaled
      if (!why.empty()) {
        dds_.reject_sample(dds::kEnvironmentSampleTopic, why, window_.step(),
                           samples.empty() ? 0.0 : samples.front().t_s());
        continue;
      }
      for (const auto& s : samples)
        node_.push_environment_sample(s.step(), dds::from_msg(s));  // new ones only
    }
  }

  void drain_model() {
    constellation::EnvironmentModel& m = model_msg_;
    fdds::SampleInfo info;
    while (model_reader_->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || m.run_id().to_string() != dds_.run_id()) continue;
      if (const std::string why = dds::wrong_sender(dds_.sender_of(info), "environment"); !why.empty()) {
        dds_.reject_sample(dds::kEnvironmentModelTopic, why, node_.current_step(), 0.0);
        continue;
      }
      env_ = dds::from_msg(m);
      have_model_ = true;
    }
  }

  int fail(const std::string& why) {
    std::cerr << dds_.name() << ": " << why << std::endl;
    const std::uint64_t k = node_.current_step();
    dds_.publish_status(constellation::PROC_FAILED, k, static_cast<double>(k) * sc_.step_s, why);
    return exit_code_ != 0 ? exit_code_ : kExitFailure;
  }

  int wait_until_ready() {
    const auto deadline = Clock::now() + dds::kReadinessDeadline;
    auto next_report = Clock::now() + dds::kWaitReportPeriod;
    for (;;) {
      fdds::PublicationMatchedStatus pm, rm;
      state_writer_->get_publication_matched_status(pm);
      request_writer_->get_publication_matched_status(rm);
      fdds::SubscriptionMatchedStatus sm;
      sample_reader_->get_subscription_matched_status(sm);
      fdds::SubscriptionMatchedStatus rcm;
      dds_.run_control_reader()->get_subscription_matched_status(rcm);
      // Read to reset its trigger too: a matched status left unread keeps the WaitSet awake, and the
      // start-up wait spun on it, taking the CPU the discovery of the other processes needed.
      dds::matched_count(model_reader_);
      // The requests are read by the environment and, when recording, by the recorder; the states by the
      // recorder: each writer must see its readers before step 0 goes out. The streams are transient-local,
      // so a reader matched later would be sent the history, but only as deep as the writer keeps it
      // (kStreamDepth): the start of a run relies on no such repair. A formation chief's state is read by its
      // deputies too, and the formation's own writers and readers must be matched the same way
      // (formation_link.h).
      const int recorders = sc_.recording.enabled ? 1 : 0;
      const int state_readers = recorders + formation_->extra_state_readers();
      const int request_readers = 1 + recorders;
      const bool formation_matched = formation_->matched(recorders);  // read every time (as above)
      if (have_model_ && pm.current_count >= state_readers && rm.current_count >= request_readers &&
          sm.current_count >= 1 && rcm.current_count >= 1 && formation_matched) {
        // Matching is done: from now on only data and grants wake the loop.
        waitset_.detach_condition(state_writer_->get_statuscondition());
        waitset_.detach_condition(request_writer_->get_statuscondition());
        waitset_.detach_condition(*model_cond_);
        for (fdds::DataWriter* w : formation_->writers()) waitset_.detach_condition(w->get_statuscondition());
        rc_cond_->set_enabled_statuses(fdds::StatusMask::data_available());
        return 0;
      }
      if (Clock::now() > deadline) {
        return fail("not matched with the environment and the supervisor within " +
                    std::to_string(dds::kReadinessDeadline.count()) + " s");
      }
      if (Clock::now() > next_report) {  // what it waits for, every kWaitReportPeriod
        std::cout << dds_.name() << ": waiting to be matched: environment model "
                  << (have_model_ ? "held" : "missing") << ", state readers " << pm.current_count << " of "
                  << state_readers << ", request readers " << rm.current_count << " of " << request_readers
                  << ", sample writers " << sm.current_count << ", grant writers " << rcm.current_count
                  << ", formation " << (formation_matched ? "matched" : "not matched") << std::endl;
        next_report = Clock::now() + dds::kWaitReportPeriod;
      }
      if (!wait_once(kWaitSlice)) return fail(stop_);
    }
  }

  int wait_for_first_grant() {
    while (!dds_.grants().has_grant()) {
      if (!wait_once(kWaitSlice)) return fail(stop_);
    }
    if (dds_.grants().total_steps() != sc_.steps()) {
      return fail("the supervisor runs " + std::to_string(dds_.grants().total_steps()) +
                  " steps, this scenario " + std::to_string(sc_.steps()));
    }
    return 0;
  }

  // A state (and the ADCS telemetry of its step) out to the environment, the partners and the recorder.
  void publish_state(const StepOutputs& out) {
    constellation::SatelliteState state = dds::to_msg(out.state);
    if (!out.resumed) jitter_.inject();
    state_writer_->write(&state);
    // The first state of each window is the environment's request for the window's samples.
    if (out.state.step < sc_.steps() && starts_window(out.state.step, sc_.run.environment_window_steps))
      request_writer_->write(&state);
    if (telemetry_writer_ && out.telemetry) publish_telemetry(dds::to_msg(*out.telemetry, out.state));
  }

  // The telemetry of a step into its window; the window out once its last step is in (telemetry_window.h).
  // A restart goes on live from a checkpoint's step, a window's first step: its window starts empty.
  void publish_telemetry(constellation::AdcsTelemetry&& tm) {
    const std::uint64_t k = tm.step();
    if (telemetry_window_.samples().empty()) telemetry_window_.step(k);
    telemetry_window_.samples().push_back(std::move(tm));
    if (dds::closes_telemetry_window(k, telemetry_window_steps_, sc_.steps())) {
      telemetry_writer_->write(&telemetry_window_);
      telemetry_window_.samples().clear();
    }
  }

  void publish_progress(ProcessPhase phase, bool final_state) {
    const SatelliteStateRecord& s = node_.state();
    constellation::ProcessStatus st;
    st.phase(phase);
    st.step(s.step);
    st.t_s(node_.model().t_s());
    st.wall_s(std::chrono::duration<double>(Clock::now() - start_).count());
    st.rhs_evaluations(static_cast<unsigned long long>(node_.model().rhs_evaluations()));
    if (final_state) {
      st.r_eci_m(s.r_eci_m);
      st.v_eci_m_s(s.v_eci_m_s);
      st.q_body_to_eci(s.q_body_to_eci);
      st.omega_body_rad_s(s.omega_body_rad_s);
      st.state_digest(final_digest_);
    }
    dds_.publish_status(st);
    last_progress_ = Clock::now();
  }

  // What one step of the node gives, out: its journal records, the events, the state and telemetry.
  void emit(const StepOutputs& out) {
    if (journal_)
      for (const JournalRecord& r : out.journal) journal_->append(r);
    if (out.resumed) report_resumed();
    for (const NodeEvent& e : out.events)
      dds_.publish_event(dds::to_msg(e.severity), e.code, e.message, e.step, e.t_s);
    publish_state(out);
    if (out.resumed || Clock::now() - last_progress_ > kProgressPeriod)
      publish_progress(constellation::PROC_RUNNING, false);
  }

  // The checkpoint's step is reached again with the mark's state: live from here (the node checked it).
  void report_resumed() {
    const std::uint64_t k = node_.current_step();
    const double took = std::chrono::duration<double>(Clock::now() - start_).count();
    std::cout << dds_.name() << ": replayed " << k << " steps in " << took << " s; live from step " << k
              << std::endl;
    dds_.publish_event(constellation::SEVERITY_WARNING, "restarted",
                       "restarted from the checkpoint at step " + std::to_string(k) + " (" +
                           std::to_string(k) + " steps integrated again in " + std::to_string(took) + " s)",
                       k, node_.model().t_s());
  }

  // Integrates every step whose inputs are held (called with step_mutex_ held): the grant covering k gives
  // the failures of k; a formation member's outputs of k go out before it waits for the rest.
  void advance_while_possible() {
    while (!node_.finished() && diverged_.empty()) {
      const std::uint64_t k = node_.current_step();
      if (node_.missing().failures && dds_.grants().granted(k))
        node_.push_failures(k, dds::from_msg(dds_.grants().failures_at(k, spec_.id)));
      formation_->send(node_.take_formation_outputs());
      if (!node_.ready()) break;
      try {
        if (const std::optional<StepOutputs> out = node_.step()) emit(*out);
      } catch (const RestartDiverged& e) {
        // Never expected (the models are deterministic): stop rather than carry on with another history.
        diverged_ = e.what();
        dds_.trigger_wake();
      }
    }
    if (node_.finished() && !finished_) {
      finished_ = true;
      dds_.trigger_wake();
    }
  }

  int step_loop() {
    {
      std::lock_guard<std::mutex> lock(step_mutex_);
      const std::optional<StepOutputs> first = node_.start(env_);
      start_ = Clock::now();
      last_progress_ = start_;
      if (first) {
        publish_state(*first);
        publish_progress(constellation::PROC_RUNNING, false);
      }
      stepping_ = true;
      advance_while_possible();
    }
    std::uint64_t seen = UINT64_MAX;
    auto since = Clock::now();
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(step_mutex_);
        if (finished_) break;
        const std::uint64_t k = node_.current_step();
        if (k != seen) {
          seen = k;
          since = Clock::now();
        } else if (Clock::now() - since > kStallReport) {
          std::cout << dds_.name() << ": step " << k << " waits " << kStallReport.count()
                    << " s for: " << node_.missing().describe() << " (granted through "
                    << dds_.grants().granted_through() << ")"
                    << (k < node_.resume_step() ? ", integrating again up to the checkpoint's step" : "")
                    << std::endl;
          since = Clock::now();
        }
      }
      if (!wait_once(kWaitSlice)) return fail(stop_);
    }
    {
      std::lock_guard<std::mutex> lock(step_mutex_);
      stepping_ = false;
      final_digest_ = node_.finish_digest();
      publish_progress(constellation::PROC_FINISHED, true);
    }
    // Stay on the domain until the supervisor ends the run (it has then read the final status).
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(step_mutex_);
        if (dds_.grants().finished()) break;
      }
      if (!wait_once(kWaitSlice)) {
        if (exit_code_ == kExitSignalBase + SIGTERM || exit_code_ == kExitSignalBase + SIGINT)
          return exit_code_;
        return fail(stop_);
      }
    }
    return kExitOk;
  }

  const Scenario& sc_;
  const SatelliteSpec& spec_;
  dds::ServiceNode dds_;
  SatelliteNode node_;  // the step; guarded by step_mutex_
  PublishJitter jitter_;
  fdds::DataWriter* state_writer_ = nullptr;
  fdds::DataWriter* request_writer_ =
      nullptr;  // the states the environment answers (kEnvironmentRequestTopic)
  fdds::DataWriter* telemetry_writer_ = nullptr;
  const int telemetry_window_steps_ = dds::adcs_telemetry_window_steps(sc_);
  constellation::AdcsTelemetryWindow telemetry_window_;  // the steps of the open window (publish_telemetry)
  fdds::DataReader* sample_reader_ = nullptr;
  constellation::EnvironmentSampleWindow window_;  // the last window taken (drain_samples)
  const std::uint64_t window_steps_ = static_cast<std::uint64_t>(sc_.run.environment_window_steps);
  fdds::DataReader* model_reader_ = nullptr;
  // Taken into by drain_model (main thread): one constructed on every wake-up showed in start-up profiles.
  constellation::EnvironmentModel model_msg_;
  std::unique_ptr<FormationLink> formation_;
  fdds::WaitSet waitset_;
  fdds::StatusCondition* rc_cond_ = nullptr;
  fdds::StatusCondition* model_cond_ = nullptr;
  EnvironmentConfig env_;
  bool have_model_ = false;
  Digest32 final_digest_{};
  std::unique_ptr<StepJournal> journal_;  // restart_on_failure
  std::string diverged_;
  std::mutex step_mutex_;  // guards the step state: node_, grants
  bool stepping_ = false;
  bool finished_ = false;
  Clock::time_point start_, last_progress_;
  std::string stop_;
  int exit_code_ = 0;
};

}  // namespace

int run_satellite_service(const Scenario& sc, const SatelliteServiceOptions& opts) {
  SatelliteService svc(sc, opts);
  start_shutdown_watch([&svc](int) { svc.wake(); });
  return svc.run();
}

}  // namespace cs
