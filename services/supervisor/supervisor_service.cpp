// Supervisor: readiness barrier, grants (batch or paced) carrying the failures of their steps, failure
// requests, liveliness and status watch, end of run, summary.
#include "supervisor_service.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "ProcessStatusPubSubTypes.h"
#include "RunControlPubSubTypes.h"
#include "dds/message_conversions.h"
#include "dds/qos_profiles.h"
#include "dds/sample_checks.h"
#include "dds/service_node.h"
#include "dds/service_timing.h"
#include "dds/topic_names.h"
#include "failure_requests.h"
#include "failure_schedule.h"
#include "process/exit_codes.h"
#include "process/shutdown_signal.h"
#include "summary_json.h"

namespace cs {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// With restart_on_failure, how long the run waits for a dead satellite to be back (docs/deployment.md
// "Restart on failure"). The launcher sees the death at once (waitpid) and starts the next generation, which
// replays its journal in well under a second (measured: 6 250–9 900 steps in 0.09–0.17 s); what takes time is
// discovery: the supervisor may learn of the death only when the lease (10 s) runs out, and a new participant
// of a large run is matched within seconds to tens of seconds on 2 cores (docs/toolchain.md §9). 60 s covers
// that with a margin and still ends a run whose satellite never came back within a minute.
constexpr std::chrono::seconds kRestartGrace{60};
// The run ends only once the recorder holds the last step of every satellite. When the satellites finish it
// is at most 2 * recorder_lead_steps(N) steps behind (qos_profiles.h), which it writes in well under a
// second; 60 s, as for a restart, bounds a recorder that stalled without failing.
constexpr std::chrono::seconds kRecorderConfirmDeadline{60};
// The recorder closes its file once the others have left: it records what they send last for up to 10 s
// (its drain after the end of the run), then writes the file's summary and index. 30 s covers both; a
// recorder later than that is reported, and the run stays completed (every step was confirmed recorded).
constexpr std::chrono::seconds kRecorderCloseDeadline{30};
// After the end of the run the supervisor stays until the others have read it and left: they leave within
// a few heartbeats of the grant writer (100 ms, qos_profiles.cpp); one that does not within 5 s is the
// launcher's to stop.
constexpr std::chrono::seconds kPeersLeaveWait{5};
// Statuses, lost peers, failure requests and signals wake the supervisor's waits at once; besides, they look
// again this often (the grant loop, with nothing to release, every kGrantPoll).
constexpr std::chrono::milliseconds kPoll{200};
constexpr std::chrono::milliseconds kGrantPoll{500};
// The supervisor's progress (its log line, the ProcessStatus the launcher shows): once a wall second.
constexpr std::chrono::seconds kProgressReportPeriod{1};

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constellation::FailureCommand failure_command(const ScheduledFailure& f) {
  constellation::FailureCommand c;
  c.sat_id(f.satellite.substr(0, 32));
  c.wheel(static_cast<std::uint16_t>(f.wheel));
  c.mode(dds::to_msg(f.mode));
  c.magnitude(f.magnitude_Nm);
  c.effective_step(f.step);
  c.request_id(f.request_id);
  return c;
}

class SupervisorService {
 public:
  SupervisorService(const Scenario& sc, const SupervisorServiceOptions& o)
      : sc_(sc),
        opts_(o),
        node_(sc, {"supervisor", constellation::ROLE_SUPERVISOR, o.run_id, o.scenario_digest}),
        schedule_(sc, !(sc.run.realtime_factor > 0)),
        requests_(node_, schedule_) {
    auto& d = node_.dds();
    status_reader_ = d.reader(d.topic<constellation::ProcessStatusPubSubType>(dds::kProcessStatusTopic),
                              dds::latched_reader_qos(false, dds::status_instances(sc.satellites.size())));
    grant_writer_ = d.writer(d.topic<constellation::RunControlPubSubType>(dds::kRunControlTopic),
                             dds::latched_writer_qos(true));
    for (const auto& s : sc.satellites) expected_.insert(dds::satellite_process_name(s.id));
    expected_.insert("environment");
    if (sc.recording.enabled) expected_.insert("recorder");
    waitset_.attach_condition(node_.wake());
    auto& c = status_reader_->get_statuscondition();
    c.set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(c);
    waitset_.attach_condition(requests_.condition());
  }

  void wake() { node_.trigger_wake(); }

  int run() {
    launched_ = Clock::now();
    // READY at once: this process's writers exist (a recorder waits for that), it has nothing to match.
    node_.publish_status(constellation::PROC_READY, 0, 0, "");
    if (!schedule_.problem().empty())
      return abort_run("the failure schedule cannot be granted: " + schedule_.problem());
    if (!wait_ready()) return abort_run(stop_);
    started_ = Clock::now();
    outcome_.startup_wall_s = std::chrono::duration<double>(started_ - launched_).count();
    std::cout << "supervisor: all " << expected_.size() << " processes ready after "
              << outcome_.startup_wall_s << " s; running " << sc_.steps() << " steps" << std::endl;
    const std::uint64_t K = sc_.steps();
    const bool paced = sc_.run.realtime_factor > 0;
    const bool recording = expected_.count("recorder") > 0;
    std::uint64_t window = paced ? static_cast<std::uint64_t>(std::max(1, sc_.run.grant_window_steps)) : K;
    const auto lead = static_cast<std::uint64_t>(dds::recorder_lead_steps(sc_.satellites.size()));
    if (recording) window = std::min<std::uint64_t>(window, lead);
    // Back-pressure from the recorder: the next window opens only while the recorder keeps up.
    auto recorder_keeps_up = [&](std::uint64_t first) {
      if (!recording) return true;
      auto it = status_.find("recorder");
      const std::uint64_t held = it == status_.end() ? 0 : it->second.step();
      return first <= held + lead;
    };
    std::uint64_t next_first = 0;
    auto release_time = [&](std::uint64_t first) {
      return started_ +
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                 static_cast<double>(first) * sc_.step_s / std::max(sc_.run.realtime_factor, 1e-9)));
    };
    auto last_report = Clock::now();
    for (;;) {
      while (next_first < K && (!paced || Clock::now() >= release_time(next_first)) &&
             recorder_keeps_up(next_first)) {
        // A grant carries every failure of its steps: shortened when they would not fit in one.
        const std::uint64_t last = schedule_.grant_end(next_first, std::min(K - 1, next_first + window - 1));
        publish_grant(constellation::PHASE_RUNNING, next_first, last, "",
                      schedule_.in_range(next_first, last));
        schedule_.mark_granted_through(last);
        next_first = last + 1;
      }
      if (all_satellites_finished()) break;
      auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(kGrantPoll);
      if (paced && next_first < K) {
        auto until = release_time(next_first) - Clock::now();
        timeout = std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(until),
                             std::chrono::milliseconds(0), timeout);
      }
      if (!wait_once(timeout)) return abort_run(stop_);
      if (Clock::now() - last_report > kProgressReportPeriod) {
        report_progress();
        last_report = Clock::now();
      }
    }
    outcome_.wall_s = seconds_since(started_);
    // The run ends only once the recorder holds the last step of every satellite.
    if (expected_.count("recorder") && !wait_for_recorder(K)) return abort_run(stop_);
    outcome_.status = "completed";
    outcome_.steps_done = K;
    outcome_.run_id = node_.run_id();
    const std::string digest = write_run_summary(sc_, outcome_, opts_.out_dir);
    publish_grant(constellation::PHASE_FINISHED, K, K, "completed");
    const double speed = sc_.duration_s / std::max(outcome_.wall_s, 1e-9);
    std::cout << "supervisor: finished " << K << " steps in " << outcome_.wall_s << " s wall (" << speed
              << "x real time); state_digest " << digest << std::endl;
    node_.publish_status(constellation::PROC_FINISHED, K, sc_.duration_s, digest);
    if (expected_.count("recorder")) wait_for_recorder_to_close();
    wait_for_peers_to_leave();
    return kExitOk;
  }

 private:
  void publish_grant(constellation::RunPhase phase, std::uint64_t first, std::uint64_t last,
                     const std::string& reason, const std::vector<ScheduledFailure>& failures = {}) {
    constellation::RunControl rc;
    rc.run_id(node_.run_id());
    rc.grant_number(grant_number_++);
    rc.phase(phase);
    rc.first_step(first);
    rc.granted_through_step(last);
    rc.total_steps(sc_.steps());
    rc.step_s(sc_.step_s);
    rc.reason(reason.substr(0, 255));
    for (const auto& f : failures) rc.failures().push_back(failure_command(f));
    grant_writer_->write(&rc);
  }

  bool wait_once(std::chrono::milliseconds timeout) {
    dds::wait_on(waitset_, timeout);
    node_.clear_wake();
    if (shutdown_requested()) {
      stop_ = "supervisor stopped by signal " + std::to_string(shutdown_signal_number());
      return false;
    }
    drain_status();
    requests_.drain();
    std::set<std::string> down;  // satellites failed or lost, which a restart may bring back
    for (const auto& [name, st] : status_) {
      if (st.phase() == constellation::PROC_FAILED) {
        stop_ = name + " failed: " + st.detail().to_string();
        if (!restartable(name)) return false;
        down.insert(name);
      }
    }
    for (const auto& p : node_.lost_peers()) {
      if (expected_.count(p) && !finished(p)) {
        stop_ = p + " lost: its participant disappeared (process dead or unreachable)";
        if (!restartable(p)) return false;
        down.insert(p);
      }
    }
    return restart_grace_holds(down);
  }

  // With restart_on_failure a satellite that died is restarted by the launcher: the run waits for it (the
  // others are held by the lock-step anyway), for kRestartGrace at most.
  bool restartable(const std::string& name) const {
    return sc_.run.restart_on_failure && dds::is_satellite_process(name);
  }
  bool restart_grace_holds(const std::set<std::string>& down) {
    for (auto it = down_since_.begin(); it != down_since_.end();)
      it = down.count(it->first) ? std::next(it) : down_since_.erase(it);
    for (const auto& name : down) {
      const auto since = down_since_.emplace(name, Clock::now()).first->second;
      if (Clock::now() - since > kRestartGrace) {
        stop_ += " (and not restarted within " + std::to_string(kRestartGrace.count()) + " s)";
        return false;
      }
    }
    stop_.clear();
    return true;
  }

  void drain_status() {
    constellation::ProcessStatus st;
    fdds::SampleInfo info;
    while (status_reader_->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || st.run_id().to_string() != node_.run_id()) continue;
      const std::string name = st.name().to_string();
      if (!expected_.count(name)) continue;
      // A process reports only its own status: a forged "finished" or digest would end or falsify the run.
      if (const std::string why = dds::wrong_sender(node_.sender_of(info), name); !why.empty()) {
        node_.reject_sample(dds::kProcessStatusTopic, name + ": " + why, st.step(), st.t_s());
        continue;
      }
      if (st.scenario_digest().to_string() != node_.scenario_digest()) {
        mismatch_ = name + " loaded a different scenario (fingerprint " + st.scenario_digest().to_string() +
                    ", supervisor " + node_.scenario_digest() + ")";
      }
      status_[name] = st;
      if (st.role() == constellation::ROLE_SATELLITE) {
        outcome_.satellites[dds::satellite_id_of_process(name)] = st;
      }
    }
  }

  bool finished(const std::string& name) const {
    auto it = status_.find(name);
    return it != status_.end() && it->second.phase() == constellation::PROC_FINISHED;
  }

  bool all_satellites_finished() const {
    for (const auto& s : sc_.satellites) {
      if (!finished(dds::satellite_process_name(s.id))) return false;
    }
    return true;
  }

  bool wait_ready() {
    // Matching of the grant writer wakes this wait; detached once every process is ready.
    auto& match = grant_writer_->get_statuscondition();
    match.set_enabled_statuses(fdds::StatusMask::publication_matched());
    waitset_.attach_condition(match);
    const bool ok = wait_ready_matched();
    waitset_.detach_condition(match);
    return ok;
  }

  bool wait_ready_matched() {
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(opts_.start_timeout_s));
    for (;;) {
      std::vector<std::string> missing;
      for (const auto& p : expected_) {
        auto it = status_.find(p);
        if (it == status_.end() || it->second.phase() < constellation::PROC_READY) missing.push_back(p);
      }
      if (!mismatch_.empty()) {
        stop_ = mismatch_;
        return false;
      }
      fdds::PublicationMatchedStatus pm;
      grant_writer_->get_publication_matched_status(pm);
      if (missing.empty() && pm.current_count >= static_cast<int>(expected_.size())) return true;
      if (Clock::now() > deadline) {
        stop_ = "not every process became ready within " +
                std::to_string(static_cast<int>(opts_.start_timeout_s)) + " s; missing:";
        for (const auto& m : missing) stop_ += " " + m;
        return false;
      }
      if (!wait_once(kPoll)) return false;
    }
  }

  bool wait_for_recorder(std::uint64_t last_step) {
    const auto deadline = Clock::now() + kRecorderConfirmDeadline;
    for (;;) {
      auto it = status_.find("recorder");
      if (it != status_.end() && it->second.step() >= last_step) return true;
      if (Clock::now() > deadline) {
        stop_ = "the recorder did not confirm step " + std::to_string(last_step) + " within " +
                std::to_string(kRecorderConfirmDeadline.count()) + " s (it holds " +
                (it == status_.end() ? std::string("nothing") : std::to_string(it->second.step())) + ")";
        return false;
      }
      if (!wait_once(kPoll)) return false;
    }
  }

  // The recorder closes its file once the others have left; the supervisor stays until then (bounded).
  void wait_for_recorder_to_close() {
    const auto deadline = Clock::now() + kRecorderCloseDeadline;
    while (Clock::now() < deadline && !shutdown_requested()) {
      drain_status();
      requests_.drain();
      auto it = status_.find("recorder");
      if (it != status_.end() && it->second.phase() >= constellation::PROC_FINISHED) return;
      dds::wait_on(waitset_, kPoll);
      node_.clear_wake();
    }
    std::cerr << "supervisor: the recorder did not report its file closed within "
              << kRecorderCloseDeadline.count() << " s" << std::endl;
  }

  void report_progress() {
    std::uint64_t min_step = UINT64_MAX;
    for (const auto& s : sc_.satellites) {
      auto it = status_.find(dds::satellite_process_name(s.id));
      min_step = std::min<std::uint64_t>(min_step, it == status_.end() ? 0 : it->second.step());
    }
    const double t = static_cast<double>(min_step) * sc_.step_s;
    constellation::ProcessStatus st;
    st.phase(constellation::PROC_RUNNING);
    st.step(min_step);
    st.t_s(t);
    st.wall_s(seconds_since(started_));
    node_.publish_status(st);
    std::cout << "supervisor: t = " << t << " s of " << sc_.duration_s << " s, "
              << t / std::max(st.wall_s(), 1e-9) << "x real time" << std::endl;
  }

  int abort_run(const std::string& why) {
    std::cerr << "supervisor: aborting the run: " << why << std::endl;
    publish_grant(constellation::PHASE_ABORTED, 0, 0, why);
    node_.publish_status(constellation::PROC_FAILED, 0, 0, why);
    outcome_.status = "aborted";
    outcome_.reason = why;
    outcome_.run_id = node_.run_id();
    outcome_.wall_s = started_ == Clock::time_point{} ? 0 : seconds_since(started_);
    try {
      write_run_summary(sc_, outcome_, opts_.out_dir);
    } catch (const std::exception& e) {
      std::cerr << "supervisor: " << e.what() << std::endl;
    }
    return kExitFailure;
  }

  // Give the others the time to read the end of the run (they leave the domain when they have).
  void wait_for_peers_to_leave() {
    const auto deadline = Clock::now() + kPeersLeaveWait;
    while (Clock::now() < deadline) {
      auto present = node_.present_peers();
      bool any = std::any_of(present.begin(), present.end(),
                             [&](const std::string& p) { return expected_.count(p); });
      if (!any) return;
      dds::wait_on(waitset_, kPoll);
      node_.clear_wake();
      drain_status();  // else the status condition stays triggered and this loop spins
      requests_.drain();
      if (shutdown_requested()) return;
    }
  }

  const Scenario& sc_;
  SupervisorServiceOptions opts_;
  dds::ServiceNode node_;
  FailureSchedule schedule_;
  FailureRequestDesk requests_;
  fdds::DataReader* status_reader_ = nullptr;
  fdds::DataWriter* grant_writer_ = nullptr;
  fdds::WaitSet waitset_;
  std::set<std::string> expected_;
  std::map<std::string, constellation::ProcessStatus> status_;
  std::uint32_t grant_number_ = 0;
  Clock::time_point launched_, started_;
  RunOutcome outcome_;
  std::string stop_, mismatch_;
  std::map<std::string, Clock::time_point> down_since_;  // restart_on_failure: satellites awaited back
};

}  // namespace

int run_supervisor_service(const Scenario& sc, const SupervisorServiceOptions& opts) {
  SupervisorService svc(sc, opts);
  start_shutdown_watch([&svc](int) { svc.wake(); });
  return svc.run();
}

}  // namespace cs
