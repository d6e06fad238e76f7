// Shared plumbing of every run process: participant, peer watch, status/event writers, grants.
#include "dds/service_node.h"

#include "EventPubSubTypes.h"
#include "ProcessStatusPubSubTypes.h"
#include "RunControlPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/topic_names.h"
#include "process/shutdown_signal.h"

namespace cs::dds {

using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

void wait_on(fdds::WaitSet& ws, std::chrono::milliseconds timeout) {
  fdds::ConditionSeq active;
  ws.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(timeout.count() / 1000),
                                                 static_cast<uint32_t>((timeout.count() % 1000) * 1000000)));
}

std::string participant_name(const std::string& process_name, const std::string& run_id) {
  return process_name + "@" + run_id;
}

std::string process_of_participant(const std::string& pname, const std::string& run_id) {
  const std::string suffix = "@" + run_id;
  if (pname.size() <= suffix.size() ||
      pname.compare(pname.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return "";
  }
  return pname.substr(0, pname.size() - suffix.size());
}

ServiceNode::ServiceNode(const Scenario& sc, std::string process_name, constellation::ProcessRole role,
                         std::string run_id, std::string scenario_digest)
    : name_(std::move(process_name)),
      role_(role),
      run_id_(std::move(run_id)),
      scenario_digest_(std::move(scenario_digest)),
      grants_(run_id_) {
  ParticipantOptions opts;
  opts.domain_id = sc.run.domain_id;
  opts.transport = sc.run.transport;
  opts.name = participant_name(name_, run_id_);
  opts.expected_participants = static_cast<int>(sc.satellites.size()) + 8;
  fdds::StatusMask mask = fdds::StatusMask::none();
  dds_ = std::make_unique<RunParticipant>(opts, run_id_, this, mask);
  const int n_proc = static_cast<int>(sc.satellites.size()) + 16;
  status_writer_ = dds_->writer(dds_->topic<constellation::ProcessStatusPubSubType>(kProcessStatusTopic),
                                latched_writer_qos(false));
  event_writer_ = dds_->writer(dds_->topic<constellation::EventPubSubType>(kEventTopic), stream_writer_qos());
  run_control_reader_ = dds_->reader(dds_->topic<constellation::RunControlPubSubType>(kRunControlTopic),
                                     latched_reader_qos(true, 1));
  (void)n_proc;
}

ServiceNode::~ServiceNode() {
  // The last samples (final state, status, end of run) must reach the recorder before the writers go. When
  // the run was aborted or this process is being stopped, a dead peer's readers may still count as matched
  // (until its lease expires): do not wait for them long.
  const bool orderly = !shutdown_requested() && !grants_.aborted();
  dds_->wait_for_acknowledgments(orderly ? 2.0 : 0.2);
  dds_.reset();  // entities first, while the listener (this) is alive
}

void ServiceNode::on_participant_discovery(fdds::DomainParticipant*, ParticipantDiscoveryInfo&& info) {
  const std::string proc = process_of_participant(info.info.m_participantName.to_string(), run_id_);
  if (proc.empty() || proc == name_) return;
  std::lock_guard<std::mutex> lock(peers_mutex_);
  if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
    present_.insert(proc);
  } else if (info.status == ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
             info.status == ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    present_.erase(proc);
    lost_.push_back(proc);
    wake_.set_trigger_value(true);
  }
}

std::vector<std::string> ServiceNode::lost_peers() {
  std::lock_guard<std::mutex> lock(peers_mutex_);
  return lost_;
}

std::set<std::string> ServiceNode::present_peers() {
  std::lock_guard<std::mutex> lock(peers_mutex_);
  return present_;
}

void ServiceNode::publish_status(constellation::ProcessStatus& s) {
  s.name(name_);
  s.role(role_);
  s.run_id(run_id_);
  s.scenario_digest(scenario_digest_);
  s.writer_count(dds_->writer_count());
  status_writer_->write(&s);
}

void ServiceNode::publish_status(constellation::ProcessPhase phase, std::uint64_t step, double t_s,
                                 const std::string& detail) {
  constellation::ProcessStatus s;
  s.phase(phase);
  s.step(step);
  s.t_s(t_s);
  s.detail(detail.substr(0, 255));
  publish_status(s);
}

void ServiceNode::publish_event(constellation::Severity sev, const std::string& code,
                                const std::string& message, std::uint64_t step, double t_s) {
  constellation::Event e;
  e.source(name_);
  e.step(step);
  e.t_s(t_s);
  e.severity(sev);
  e.code(code.substr(0, 63));
  e.message(message.substr(0, 511));
  event_writer_->write(&e);
}

bool ServiceNode::drain_run_control() {
  constellation::RunControl rc;
  fdds::SampleInfo info;
  bool ok = true;
  while (run_control_reader_->take_next_sample(&rc, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (rc.run_id().to_string() != run_id_) continue;
    if (!grants_.accept(rc)) ok = false;
  }
  return ok;
}

}  // namespace cs::dds
