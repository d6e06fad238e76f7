// Shared plumbing of every run process: participant, peer watch, status/event writers, grants.
#include "dds/service_node.h"

#include <algorithm>
#include <iostream>

#include "EventPubSubTypes.h"
#include "ProcessStatusPubSubTypes.h"
#include "RunControlPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/service_timing.h"
#include "dds/topic_names.h"
#include "process/shutdown_signal.h"
#include "security/run_pki.h"

namespace cs::dds {

using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

namespace {
// Before a process leaves, how long it waits for its readers to acknowledge its last samples: long enough for
// a few heartbeats (100 ms) of a loaded run to bring the final state to the recorder; when the run was
// aborted or the process is being stopped, a dead peer's readers may still count as matched until its lease
// expires, so it waits only briefly.
constexpr double kAcknowledgmentWaitOnLeave_s = 2.0;
constexpr double kAcknowledgmentWaitOnStop_s = 0.2;
}  // namespace

void wait_on(fdds::WaitSet& ws, std::chrono::milliseconds timeout) {
  fdds::ConditionSeq active;
  ws.wait(active, eprosima::fastrtps::Duration_t(static_cast<int32_t>(timeout.count() / 1000),
                                                 static_cast<uint32_t>((timeout.count() % 1000) * 1000000)));
}

std::string security_identity_of(const std::string& process_name) {
  if (is_satellite_process(process_name))
    return security::satellite_identity(satellite_id_of_process(process_name));
  return process_name;  // supervisor, environment, recorder: their identities have the same names
}

void set_security(ParticipantOptions& opts, const Scenario& sc, const std::string& process_name) {
  if (!sc.run.security) return;
  if (sc.run.security_dir.empty()) {
    throw std::runtime_error(
        "the scenario has security on: give the run's PKI with --security-dir (made by "
        "`constellation run --secure`)");
  }
  opts.security_dir = sc.run.security_dir;
  opts.security_identity = security_identity_of(process_name);
}

ServiceNode::ServiceNode(const Scenario& sc, ProcessIdentity who)
    : name_(std::move(who.process_name)),
      role_(who.role),
      run_id_(std::move(who.run_id)),
      scenario_digest_(std::move(who.scenario_digest)),
      grants_(run_id_),
      owners_(sc.run.restart_on_failure) {
  ParticipantOptions opts;
  opts.domain_id = sc.run.domain_id;
  opts.transport = sc.run.transport;
  opts.name = participant_name(name_, run_id_, who.generation);
  opts.participant_id = who.participant_id;
  opts.shm_port_queue_capacity = who.shm_port_queue_capacity;
  set_security(opts, sc, name_);
  opts.expected_participants = expected_participants(sc.satellites.size());
  opts.lease_duration_s = lease_duration_s(sc.satellites.size());
  // A restarted satellite (participant id from the top of the range) probes every id: two restarted ones
  // must find each other, and neither is in the others' range (UDP discovery on 127.0.0.1, docs/toolchain.md
  // §9).
  if (who.participant_id >= 0) opts.expected_participants = kParticipantIdsOfADomain;
  fdds::StatusMask mask = fdds::StatusMask::none();
  dds_ = std::make_unique<RunParticipant>(opts, run_id_, this, mask);
  status_writer_ = dds_->writer(dds_->topic<constellation::ProcessStatusPubSubType>(kProcessStatusTopic),
                                latched_writer_qos(false));
  event_writer_ = dds_->writer(dds_->topic<constellation::EventPubSubType>(kEventTopic), stream_writer_qos());
  run_control_reader_ = dds_->reader(dds_->topic<constellation::RunControlPubSubType>(kRunControlTopic),
                                     latched_reader_qos(true, 1));
}

ServiceNode::~ServiceNode() {
  // The last samples (final state, status, end of run) must reach the recorder before the writers go. When
  // the run was aborted or this process is being stopped, a dead peer's readers may still count as matched
  // (until its lease expires): do not wait for them long.
  const bool orderly = !shutdown_requested() && !grants_.aborted();
  dds_->wait_for_acknowledgments(orderly ? kAcknowledgmentWaitOnLeave_s : kAcknowledgmentWaitOnStop_s);
  dds_.reset();  // entities first, while the listener (this) is alive
}

void ServiceNode::on_participant_discovery(fdds::DomainParticipant*, ParticipantDiscoveryInfo&& info) {
  int generation = 0;
  const std::string proc =
      process_of_participant(info.info.m_participantName.to_string(), run_id_, &generation);
  if (proc.empty() || proc == name_) return;
  const auto& prefix = info.info.m_guid.guidPrefix;
  std::lock_guard<std::mutex> lock(peers_mutex_);
  if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
    switch (owners_.discovered(proc, generation, prefix)) {
      case ParticipantOwners::Claim::kImpostor:
        std::cerr << name_ << ": ignoring a second participant named " << proc << "@" << run_id_
                  << " (an impostor or a stale process)" << std::endl;
        return;
      case ParticipantOwners::Claim::kRestart:
        std::cerr << name_ << ": " << proc << " restarted (generation " << generation << ")" << std::endl;
        break;
      case ParticipantOwners::Claim::kOwner:
        break;
    }
    foreign_.erase(prefix);
    present_.insert(proc);
    lost_.erase(std::remove(lost_.begin(), lost_.end(), proc), lost_.end());  // back: no longer lost
    peers_changed_.notify_all();
  } else if (info.status == ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
             info.status == ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    // Its samples still in flight keep their sender. An impostor or a restarted process's predecessor
    // leaving loses nothing of the run.
    if (owners_.removed(prefix).empty()) return;
    present_.erase(proc);
    lost_.push_back(proc);
    wake_.set_trigger_value(true);
  }
}

std::string ServiceNode::sender_of(const fdds::SampleInfo& info) {
  const auto& prefix = info.sample_identity.writer_guid().guidPrefix;
  if (prefix == dds_->participant()->guid().guidPrefix) return name_;
  std::unique_lock<std::mutex> lock(peers_mutex_);
  if (owners_.impostor(prefix) || foreign_.count(prefix)) return "";
  if (std::string p = owners_.process_of(prefix); !p.empty()) return p;
  // A sample can in principle overtake the discovery callback of its participant (another thread): give the
  // callback a moment, once per unknown participant, before calling the sender foreign.
  peers_changed_.wait_for(lock, std::chrono::milliseconds(250),
                          [&] { return !owners_.process_of(prefix).empty() || owners_.impostor(prefix); });
  if (owners_.impostor(prefix)) return "";
  if (std::string p = owners_.process_of(prefix); !p.empty()) return p;
  foreign_.insert(prefix);
  return "";
}

void ServiceNode::reject_sample(const std::string& topic, const std::string& reason, std::uint64_t step,
                                double t_s) {
  const std::uint64_t n = ++rejected_;
  if (n > kRejectionEvents) return;
  std::string msg = topic + ": " + reason;
  if (n == kRejectionEvents) msg += " (further rejections are counted, not reported)";
  std::cerr << name_ << ": rejected a sample on " << msg << std::endl;
  publish_event(constellation::SEVERITY_WARNING, "sample_rejected", msg, step, t_s);
}

std::vector<std::string> ServiceNode::lost_peers() {
  std::lock_guard<std::mutex> lock(peers_mutex_);
  return lost_;
}

bool ServiceNode::restarted(const std::string& process_name) {
  std::lock_guard<std::mutex> lock(peers_mutex_);
  return owners_.restarted(process_name);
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
  constellation::RunControl& rc = run_control_msg_;
  fdds::SampleInfo info;
  bool ok = true;
  while (run_control_reader_->take_next_sample(&rc, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    if (rc.run_id().to_string() != run_id_) continue;
    const std::string from = sender_of(info);
    if (from !=
        "supervisor") {  // only the supervisor grants; anyone else's "grant" would stall or split the run
      reject_sample(kRunControlTopic, "run control from " + (from.empty() ? "a foreign participant" : from),
                    rc.first_step(), 0.0);
      continue;
    }
    if (!grants_.accept(rc)) ok = false;
  }
  return ok;
}

}  // namespace cs::dds
