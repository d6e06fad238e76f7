// Environment responder: the reply is computed in the reader's listener (no hand-off to another thread),
// which keeps one step of the lock-step loop close to one DDS round trip.
#include "environment_service.h"

#include <chrono>
#include <iostream>
#include <map>
#include <mutex>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "EnvironmentModelPubSubTypes.h"
#include "EnvironmentSamplePubSubTypes.h"
#include "SatelliteStatePubSubTypes.h"
#include "dds/message_conversions.h"
#include "dds/qos_profiles.h"
#include "dds/sample_checks.h"
#include "dds/service_node.h"
#include "dds/service_timing.h"
#include "dds/topic_names.h"
#include "models/environment_models.h"
#include "models/windowed_sampling.h"
#include "process/exit_codes.h"
#include "process/shutdown_signal.h"

namespace cs {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

// Matches, grants and signals wake the environment at once (its samples go out from its reader's listener);
// besides, it looks again this often.
constexpr std::chrono::milliseconds kPoll{1000};
// Every satellite's request of a window reaches the environment at about the same time, with the
// acknowledgements of its sample writers: at 256 satellites several hundred messages at once, more than
// Fast DDS's default shared-memory port of 512 holds without a sender dropping one and repairing it.
constexpr std::uint32_t kPortQueueCapacity = 8192;

class EnvironmentService : public fdds::DataReaderListener {
 public:
  EnvironmentService(const Scenario& sc, const EnvironmentServiceOptions& o)
      : sc_(sc),
        models_(sc.environment),
        node_(sc, {"environment", constellation::ROLE_ENVIRONMENT, o.run_id, o.scenario_digest, 0, -1,
                   kPortQueueCapacity}) {
    window_ = static_cast<std::uint64_t>(sc.run.environment_window_steps);
    auto& d = node_.dds();
    model_writer_ = d.writer(d.topic<constellation::EnvironmentModelPubSubType>(dds::kEnvironmentModelTopic),
                             dds::latched_writer_qos(false));
    auto* sample_topic =
        d.topic<constellation::EnvironmentSampleWindowPubSubType>(dds::kEnvironmentSampleTopic);
    for (const auto& s : sc.satellites) {
      sample_writers_[s.id] = d.writer(sample_topic, dds::window_writer_qos(sc.run.environment_window_steps),
                                       dds::satellite_partition(o.run_id, s.id));
    }
    const int n = static_cast<int>(sc.satellites.size());
    request_reader_ =
        d.reader(d.topic<constellation::SatelliteStatePubSubType>(dds::kEnvironmentRequestTopic),
                 dds::stream_reader_qos(n), "", this);
    waitset_.attach_condition(node_.wake());
    rc_cond_ = &node_.run_control_reader()->get_statuscondition();
    rc_cond_->set_enabled_statuses(fdds::StatusMask::data_available()
                                   << fdds::StatusMask::subscription_matched());
    waitset_.attach_condition(*rc_cond_);
    match_cond_ = &request_reader_->get_statuscondition();
    match_cond_->set_enabled_statuses(fdds::StatusMask::subscription_matched());
    waitset_.attach_condition(*match_cond_);
    for (auto& [id, w] : sample_writers_) {
      auto* c = &w->get_statuscondition();
      c->set_enabled_statuses(fdds::StatusMask::publication_matched());
      waitset_.attach_condition(*c);
      writer_conds_.push_back(c);
    }
  }

  void wake() { node_.trigger_wake(); }

  // The request reader's listener consumes its matching status: wake the start-up wait from here.
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus&) override {
    node_.trigger_wake();
  }

  // Reader listener: a satellite's request (its state of a window's first step) answered at once with the
  // window's samples, in one message.
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    constellation::SatelliteState st;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::string sat = st.sat_id().to_string();
      auto it = sample_writers_.find(sat);
      if (it == sample_writers_.end()) {
        node_.reject_sample(dds::kEnvironmentRequestTopic, "unknown satellite \"" + sat + "\"", st.step(),
                            st.t_s());
        continue;
      }
      // Each satellite's own states, each step once and in order, finite: anything else would change what
      // the satellite is sent (a duplicate or a forged state answered) or crash the models (NaN position).
      const std::string from = node_.sender_of(info);
      std::string why = dds::wrong_sender(from, dds::satellite_process_name(sat));
      if (why.empty()) why = dds::non_finite_field(st);
      // A restarted satellite sends its states since its checkpoint again: answered already (its reader has
      // the samples from this writer's history).
      dds::StepSequence& seq = steps_.try_emplace(sat, window_).first->second;
      if (why.empty() && st.step() < seq.next() && node_.restarted(from)) continue;
      if (why.empty()) why = seq.accept(st.step());  // advances only for a sample that is used
      if (!why.empty()) {
        node_.reject_sample(dds::kEnvironmentRequestTopic, sat + ": " + why, st.step(), st.t_s());
        continue;
      }
      if (st.step() >= sc_.steps()) continue;  // the final state needs no sample
      // The state of a window's first step is answered with the samples of the whole window, along the
      // satellite's predicted trajectory (docs/architecture.md "Coupling").
      const int w = sc_.run.environment_window_steps;
      const StateVector s{dds::to_vec3(st.r_eci_m()), dds::to_vec3(st.v_eci_m_s())};
      const auto samples =
          sample_window(models_, s, st.t_s(), sc_.step_s, window_length(st.step(), w, sc_.steps()));
      window_msg_.sat_id(st.sat_id());
      window_msg_.step(st.step());
      window_msg_.samples().resize(samples.size());
      for (std::size_t j = 0; j < samples.size(); ++j) {
        const std::uint64_t k = st.step() + j;
        constellation::EnvironmentSample& m = window_msg_.samples()[j];
        m.sat_id(st.sat_id());
        m.step(k);
        m.t_s(j == 0 ? st.t_s() : static_cast<double>(k) * sc_.step_s);
        dds::fill_sample(samples[j], &m);
      }
      it->second->write(&window_msg_);
      samples_written_ += samples.size();
    }
  }

  int run() {
    node_.publish_status(constellation::PROC_STARTING, 0, 0, "");
    auto model_msg = dds::to_msg(sc_.environment, node_.run_id());
    model_msg.description(models_.description().substr(0, 511));
    std::cout << "environment: " << models_.description() << std::endl;
    model_writer_->write(&model_msg);
    const auto deadline = Clock::now() + dds::kReadinessDeadline;
    bool ready = false;
    while (!node_.grants().finished()) {
      if (!ready && all_matched()) {
        ready = true;
        for (auto* c : writer_conds_) waitset_.detach_condition(*c);
        waitset_.detach_condition(*match_cond_);
        rc_cond_->set_enabled_statuses(fdds::StatusMask::data_available());
        node_.publish_status(constellation::PROC_READY, 0, 0, "");
      }
      if (!ready && Clock::now() > deadline)
        return fail("satellites not matched within " + std::to_string(dds::kReadinessDeadline.count()) + " s",
                    kExitFailure);
      dds::wait_on(waitset_, kPoll);
      node_.clear_wake();
      if (shutdown_requested()) return exit_code_of_signal(shutdown_signal_number());
      if (!node_.drain_run_control()) return fail("run control: " + node_.grants().error(), kExitProtocol);
      if (node_.grants().aborted()) return fail("run aborted: " + node_.grants().reason(), kExitPeerLost);
      if (node_.grants().finished()) break;
      for (const auto& p : node_.lost_peers()) {
        if (p == "supervisor") return fail("supervisor lost (its participant disappeared)", kExitPeerLost);
      }
    }
    node_.publish_status(constellation::PROC_FINISHED, sc_.steps(), sc_.duration_s,
                         std::to_string(samples_written_) + " samples");
    return kExitOk;
  }

 private:
  // Every status is read on every call, matched or not: a status left unread keeps its condition
  // triggered, and the start-up wait spun on it (taking the CPU the others' discovery needed).
  bool all_matched() {
    bool matched = true;
    fdds::SubscriptionMatchedStatus sm;
    request_reader_->get_subscription_matched_status(sm);
    if (sm.current_count < static_cast<int>(sc_.satellites.size())) matched = false;
    // Each satellite's samples are read by that satellite and, when recording, by the recorder: both must
    // be matched on this side before the first sample goes out. The streams are transient-local, so a
    // reader matched later would be sent the history, but only as deep as the writer keeps it
    // (kStreamDepth): the start of a run relies on no such repair.
    const int sample_readers = 1 + (sc_.recording.enabled ? 1 : 0);
    for (auto& [id, w] : sample_writers_) {
      fdds::PublicationMatchedStatus pm;
      w->get_publication_matched_status(pm);
      if (pm.current_count < sample_readers) matched = false;
    }
    fdds::SubscriptionMatchedStatus rcm;
    node_.run_control_reader()->get_subscription_matched_status(rcm);
    return matched && rcm.current_count >= 1;
  }

  int fail(const std::string& why, int code) {
    std::cerr << "environment: " << why << std::endl;
    node_.publish_status(constellation::PROC_FAILED, 0, 0, why);
    return code;
  }

  const Scenario& sc_;
  EnvironmentModels models_;
  dds::ServiceNode node_;
  fdds::DataWriter* model_writer_ = nullptr;
  std::map<std::string, fdds::DataWriter*> sample_writers_;
  std::uint64_t window_ = 1;  // run.environment_window_steps
  std::map<std::string, dds::StepSequence>
      steps_;                                   // per satellite: the next request expected (every window_)
  fdds::DataReader* request_reader_ = nullptr;  // cs/environment_request
  fdds::WaitSet waitset_;
  fdds::StatusCondition* rc_cond_ = nullptr;
  fdds::StatusCondition* match_cond_ = nullptr;
  std::vector<fdds::StatusCondition*> writer_conds_;
  std::mutex mutex_;
  constellation::EnvironmentSampleWindow window_msg_;
  std::uint64_t samples_written_ = 0;
};

}  // namespace

int run_environment_service(const Scenario& sc, const EnvironmentServiceOptions& opts) {
  EnvironmentService svc(sc, opts);
  start_shutdown_watch([&svc](int) { svc.wake(); });
  return svc.run();
}

}  // namespace cs
