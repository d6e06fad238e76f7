// The supervisor's end of the failure-request topic: takes the requests meant for this run, lets the
// failure schedule decide on each, and answers each once with a FailureDecision and an Event
// ("failure_accepted" / "failure_rejected") — before the grant that carries an accepted failure.
#pragma once
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>

#include "dds/service_node.h"
#include "failure_schedule.h"

namespace cs {

class FailureRequestDesk {
 public:
  FailureRequestDesk(dds::ServiceNode& node, FailureSchedule& schedule);

  // Triggers when requests are waiting (attach it to the service's WaitSet).
  eprosima::fastdds::dds::StatusCondition& condition();
  // Answers every waiting request.
  void drain();

 private:
  void answer(const FailureRequestFields& r, const FailureVerdict& v);

  dds::ServiceNode& node_;
  FailureSchedule& schedule_;
  eprosima::fastdds::dds::DataReader* request_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* decision_writer_ = nullptr;
};

}  // namespace cs
