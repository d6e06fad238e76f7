// A satellite's formation topics over DDS — see formation_link.h.
#include "formation_link.h"

#include "AttitudeCommandPubSubTypes.h"
#include "FormationTelemetryPubSubTypes.h"
#include "RelativeStatePubSubTypes.h"
#include "SatelliteStatePubSubTypes.h"
#include "dds/matched_count.h"
#include "dds/message_conversions.h"
#include "dds/qos_profiles.h"
#include "dds/sample_checks.h"
#include "dds/topic_names.h"

namespace cs {
namespace {
namespace fdds = eprosima::fastdds::dds;
}  // namespace

FormationLink::FormationLink(const Scenario& sc, const SatelliteNode& node, dds::ServiceNode& service,
                             fdds::DataReaderListener* listener)
    : self_id_(node.sat_id()),
      chief_id_(node.chief_id()),
      deputies_(node.deputy_ids().size()),
      service_(service) {
  dds::RunParticipant& d = service.dds();
  const int n = static_cast<int>(sc.satellites.size());
  if (node.is_deputy()) {
    // The chief's states only: this reader sits in the chief's partition, where no other satellite's state
    // writer is (satellite_service.cpp). No listener: its status condition wakes the service's wait, outside
    // the step lock.
    chief_state_reader_ =
        d.reader(d.topic<constellation::SatelliteStatePubSubType>(dds::kSatelliteStateTopic),
                 dds::stream_reader_qos(1), dds::satellite_partition(service.run_id(), chief_id_), nullptr);
    command_reader_ = d.reader(d.topic<constellation::AttitudeCommandPubSubType>(dds::kAttitudeCommandTopic),
                               dds::stream_reader_qos(n), "", listener);
    relative_writer_ = d.writer(d.topic<constellation::RelativeStatePubSubType>(dds::kRelativeStateTopic),
                                dds::stream_writer_qos());
  } else if (node.is_chief()) {
    relative_reader_ = d.reader(d.topic<constellation::RelativeStatePubSubType>(dds::kRelativeStateTopic),
                                dds::stream_reader_qos(n), "", listener);
    command_writer_ = d.writer(d.topic<constellation::AttitudeCommandPubSubType>(dds::kAttitudeCommandTopic),
                               dds::stream_writer_qos());
    telemetry_writer_ =
        d.writer(d.topic<constellation::FormationTelemetryPubSubType>(dds::kFormationTelemetryTopic),
                 dds::stream_writer_qos());
  }
}

bool FormationLink::matched(int recorders) const {
  // Every count is read (no short circuit): reading a status resets its condition, which the start-up
  // wait would otherwise spin on.
  if (relative_writer_) {
    const int chief = dds::matched_count(chief_state_reader_), commands = dds::matched_count(command_reader_),
              relative = dds::matched_count(relative_writer_);
    return chief >= 1 && commands >= 1 && relative >= 1 + recorders;
  }
  if (command_writer_) {
    const int deputies = static_cast<int>(deputies_);
    const int relative = dds::matched_count(relative_reader_), commands = dds::matched_count(command_writer_),
              telemetry = dds::matched_count(telemetry_writer_);
    return relative >= deputies && commands >= deputies + recorders && telemetry >= recorders;
  }
  return true;
}

int FormationLink::extra_state_readers() const { return command_writer_ ? static_cast<int>(deputies_) : 0; }

fdds::StatusCondition* FormationLink::data_condition() const {
  if (!chief_state_reader_) return nullptr;
  fdds::StatusCondition& c = chief_state_reader_->get_statuscondition();
  c.set_enabled_statuses(fdds::StatusMask::data_available());
  return &c;
}

std::vector<fdds::DataWriter*> FormationLink::writers() const {
  std::vector<fdds::DataWriter*> w;
  for (fdds::DataWriter* x : {relative_writer_, command_writer_, telemetry_writer_})
    if (x) w.push_back(x);
  return w;
}

void FormationLink::drain(fdds::DataReader* reader, SatelliteNode& node) {
  if (!reader) return;
  fdds::SampleInfo info;
  // Only the owner's samples, finite, for a step not yet used: anything else is rejected with an event. A
  // step below a restart's resume step is the journal's (kJournaled); a repeat is expected only from a
  // restarted sender (it sends its steps since its checkpoint again).
  auto rejected = [&](const char* topic, std::string why, std::uint64_t step, double t_s) {
    if (why.empty()) return false;
    service_.reject_sample(topic, why, step, t_s);
    return true;
  };
  auto repeat = [&](InputVerdict v, const std::string& from, std::string* why, const char* what) {
    if (!why->empty() || v != InputVerdict::kRepeat) return false;
    if (service_.restarted(from)) return true;
    *why = what;
    return false;
  };
  if (reader == chief_state_reader_) {
    constellation::SatelliteState s;
    while (chief_state_reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || s.sat_id().to_string() != chief_id_) continue;
      const InputVerdict v = node.verdict_on_chief_state(s.step());
      if (v == InputVerdict::kNotWanted || v == InputVerdict::kJournaled) continue;
      const std::string from = service_.sender_of(info);
      std::string why = dds::wrong_sender(from, dds::satellite_process_name(chief_id_));
      if (why.empty()) why = dds::non_finite_field(s);
      if (repeat(v, from, &why, "a second chief state for this step")) continue;
      if (rejected(dds::kSatelliteStateTopic, why, s.step(), s.t_s())) continue;
      node.push_chief_state(s.step(), dds::chief_state_of(s));
    }
  } else if (reader == command_reader_) {
    constellation::AttitudeCommand c;
    while (command_reader_->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || c.target_sat_id().to_string() != self_id_) continue;
      const InputVerdict v = node.verdict_on_attitude_command(c.step());
      if (v == InputVerdict::kJournaled) continue;
      const std::string from = service_.sender_of(info);
      std::string why = dds::wrong_sender(from, dds::satellite_process_name(chief_id_));
      if (why.empty()) why = dds::non_finite_field(c);
      if (repeat(v, from, &why, "a second command for this step")) continue;
      if (rejected(dds::kAttitudeCommandTopic, why, c.step(), c.t_s())) continue;
      node.push_attitude_command(c.step(), dds::from_msg(c));
    }
  } else if (reader == relative_reader_) {
    constellation::RelativeState r;
    while (relative_reader_->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || r.chief_id().to_string() != self_id_) continue;
      const std::string dep = r.deputy_id().to_string();
      const InputVerdict v = node.verdict_on_relative_state(r.step(), dep);
      if (v == InputVerdict::kJournaled) continue;
      std::string why = v == InputVerdict::kNotAMember ? "unknown deputy \"" + dep + "\"" : "";
      const std::string from = why.empty() ? service_.sender_of(info) : "";
      if (why.empty()) why = dds::wrong_sender(from, dds::satellite_process_name(dep));
      if (why.empty()) why = dds::non_finite_field(r);
      if (repeat(v, from, &why, "a second relative state for this step")) continue;
      if (rejected(dds::kRelativeStateTopic, why, r.step(), r.t_s())) continue;
      node.push_relative_state(dds::from_msg(r));
    }
  }
}

void FormationLink::send(const FormationOutputs& out) {
  if (out.measurement) {
    constellation::RelativeState m = dds::to_msg(*out.measurement);
    relative_writer_->write(&m);
  }
  if (!out.controller) return;
  const ControllerStep& c = *out.controller;
  for (std::size_t i = 0; i < c.output.reports.size(); ++i) {
    constellation::FormationTelemetry tm = dds::to_msg(c, i, self_id_);
    telemetry_writer_->write(&tm);
  }
  for (const MemberAttitudeCommand& m : out.commands) {
    constellation::AttitudeCommand msg = dds::to_msg(m, self_id_, c.step, c.t_s);
    command_writer_->write(&msg);
  }
}

}  // namespace cs
