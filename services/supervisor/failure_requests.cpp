// Failure requests over DDS: reliable reader of the request topic (the inject tool may join at any time),
// decisions and events written by the supervisor.
#include "failure_requests.h"

#include <iostream>

#include "FailureRequestPubSubTypes.h"
#include "dds/qos_profiles.h"
#include "dds/topic_names.h"

namespace cs {

namespace fdds = eprosima::fastdds::dds;

namespace {

FailureRequestFields fields_of(const constellation::FailureRequest& q) {
  FailureRequestFields r;
  r.requester = q.requester().to_string();
  r.request_id = q.request_id();
  r.sat_id = q.sat_id().to_string();
  r.wheel = q.wheel();
  r.mode = q.mode().to_string();
  r.magnitude = q.magnitude();
  r.now = q.now();
  r.at_t_s = q.at_t_s();
  return r;
}

}  // namespace

FailureRequestDesk::FailureRequestDesk(dds::ServiceNode& node, FailureSchedule& schedule)
    : node_(node), schedule_(schedule) {
  auto& d = node_.dds();
  request_reader_ = d.reader(d.topic<constellation::FailureRequestPubSubType>(dds::kFailureRequestTopic),
                             dds::latched_reader_qos(true, 1));
  decision_writer_ = d.writer(d.topic<constellation::FailureDecisionPubSubType>(dds::kFailureDecisionTopic),
                              dds::latched_writer_qos(true));
  condition().set_enabled_statuses(fdds::StatusMask::data_available());
}

fdds::StatusCondition& FailureRequestDesk::condition() { return request_reader_->get_statuscondition(); }

void FailureRequestDesk::drain() {
  constellation::FailureRequest q;
  fdds::SampleInfo info;
  while (request_reader_->take_next_sample(&q, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || !request_is_for_run(q.run_id().to_string(), node_.run_id())) continue;
    const FailureRequestFields r = fields_of(q);
    if (const auto v = schedule_.decide(r)) answer(r, *v);
  }
}

void FailureRequestDesk::answer(const FailureRequestFields& r, const FailureVerdict& v) {
  constellation::FailureDecision d;
  d.requester(r.requester.substr(0, 64));
  d.request_id(r.request_id);
  d.accepted(v.accepted);
  d.effective_step(v.effective_step);
  d.reason(v.reason.substr(0, 255));
  decision_writer_->write(&d);
  const std::string who = "request " + std::to_string(r.request_id) + " from " + r.requester;
  const std::uint64_t now = schedule_.first_ungranted_step();
  const double t = static_cast<double>(now) * schedule_.step_s();
  if (v.accepted) {
    node_.publish_event(constellation::SEVERITY_INFO, "failure_accepted", who + ": " + v.reason, now, t);
    std::cout << "supervisor: accepted " << who << ": " << v.reason << std::endl;
  } else {
    node_.publish_event(constellation::SEVERITY_WARNING, "failure_rejected",
                        who + " (wheel " + std::to_string(r.wheel) + " of '" + r.sat_id + "', mode '" +
                            r.mode + "') rejected: " + v.reason,
                        now, t);
    std::cout << "supervisor: rejected " << who << ": " << v.reason << std::endl;
  }
}

}  // namespace cs
