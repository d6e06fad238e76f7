// What every process of a run shares: its participant (named "<process>@<run_id>"), a watch over the other
// processes' participants (a dead peer is noticed within the lease duration), its status and event writers,
// the run-control reader with its grant tracker, and one GuardCondition that wakes its WaitSet on any of it.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include "Event.h"
#include "ProcessStatus.h"
#include "RunControl.h"
#include "dds/grant_tracker.h"
#include "dds/participant_owners.h"
#include "dds/run_participant.h"
#include "scenario/scenario.h"

namespace cs::dds {

// DDS Security: the identity of a run's process in the run's PKI ("satellite/a" -> "sat-a"; the others keep
// their names), and the participant options of a process of a scenario with security on (nothing when off;
// throws when on without a PKI folder).
std::string security_identity_of(const std::string& process_name);
void set_security(ParticipantOptions& opts, const Scenario& sc, const std::string& process_name);

// Who a process is in its run.
struct ProcessIdentity {
  std::string process_name;  // "supervisor", "satellite/<id>", ...
  constellation::ProcessRole role;
  std::string run_id;
  std::string scenario_digest;
  int generation = 0;       // 0, or N for the N-th restart of a satellite (participant_owners.h)
  int participant_id = -1;  // ParticipantOptions::participant_id
  std::uint32_t shm_port_queue_capacity = 0;  // ParticipantOptions::shm_port_queue_capacity
};

class ServiceNode : public fdds::DomainParticipantListener {
 public:
  ServiceNode(const Scenario& sc, ProcessIdentity who);
  ~ServiceNode() override;

  RunParticipant& dds() { return *dds_; }
  const std::string& name() const { return name_; }
  const std::string& run_id() const { return run_id_; }
  const std::string& scenario_digest() const { return scenario_digest_; }

  // Woken on: a shutdown signal, a peer lost, and whatever the service attaches to it.
  fdds::GuardCondition& wake() { return wake_; }
  void trigger_wake() { wake_.set_trigger_value(true); }
  void clear_wake() { wake_.set_trigger_value(false); }

  // Peers (process names of this run) whose participant disappeared (lease expired or left) and has not
  // come back.
  std::vector<std::string> lost_peers();
  // With restart_on_failure: whether a satellite process is a restarted one (a new participant took its
  // name over once the previous had gone); its repeated samples of steps already used are expected.
  bool restarted(const std::string& process_name);
  std::set<std::string> present_peers();

  // Which process of this run wrote a sample: the process whose participant ("<process>@<run_id>") was
  // discovered first under that name; "" for anything else (another run's or a foreign participant, or a
  // second participant claiming a name already taken — an impostor, which is also never counted as a peer).
  std::string sender_of(const fdds::SampleInfo& info);
  // A received sample that failed its checks (wrong sender, step, satellite, non-finite values): never used;
  // reported as a "sample_rejected" warning event (the first kRejectionEvents, then counted only) and logged.
  void reject_sample(const std::string& topic, const std::string& reason, std::uint64_t step, double t_s);
  std::uint64_t rejected_samples() const { return rejected_; }
  static constexpr std::uint64_t kRejectionEvents = 20;

  void publish_status(constellation::ProcessStatus& s);  // fills name, role, run id, digest
  void publish_status(constellation::ProcessPhase phase, std::uint64_t step, double t_s,
                      const std::string& detail);
  void publish_event(constellation::Severity sev, const std::string& code, const std::string& message,
                     std::uint64_t step, double t_s);

  // Run control (grants): the reader's condition can be attached to a WaitSet; drain() feeds the tracker.
  fdds::DataReader* run_control_reader() { return run_control_reader_; }
  GrantTracker& grants() { return grants_; }
  // Takes every pending run-control sample; returns false on a protocol error (see grants().error()). One
  // thread only (each service's main thread): it takes into a member sample.
  bool drain_run_control();

  void on_participant_discovery(fdds::DomainParticipant* p,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  std::string name_;
  constellation::ProcessRole role_;
  std::string run_id_;
  std::string scenario_digest_;
  std::unique_ptr<RunParticipant> dds_;
  fdds::GuardCondition wake_;
  fdds::DataWriter* status_writer_ = nullptr;
  fdds::DataWriter* event_writer_ = nullptr;
  fdds::DataReader* run_control_reader_ = nullptr;
  GrantTracker grants_;
  constellation::RunControl run_control_msg_;  // drain_run_control's sample, reused
  std::mutex peers_mutex_;
  std::set<std::string> present_;
  std::vector<std::string> lost_;
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> foreign_;  // senders found to be outside the run
  ParticipantOwners owners_;                                  // which participant speaks for which process
  std::condition_variable peers_changed_;
  std::atomic<std::uint64_t> rejected_{0};
};

// Blocks on a WaitSet until one of its conditions triggers or the timeout passes.
void wait_on(fdds::WaitSet& ws, std::chrono::milliseconds timeout);

}  // namespace cs::dds
