// Finds the runs on a DDS domain for a tool that joins from outside (`constellation inject`): a run is there
// while its supervisor's participant, named "supervisor@<run_id>", is.
#pragma once
#include <mutex>
#include <set>
#include <string>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "dds/run_participant.h"

namespace cs {

class RunFinder : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // opts.name is this tool's participant name (without "@", so that no run takes it for one of its own).
  explicit RunFinder(const dds::ParticipantOptions& opts);
  ~RunFinder() override;

  dds::RunParticipant& dds() { return *dds_; }
  // Run ids whose supervisor is on the domain now.
  std::set<std::string> runs();
  // Triggered whenever the set of runs changes.
  eprosima::fastdds::dds::GuardCondition& changed() { return changed_; }

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* p,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;

 private:
  std::mutex mutex_;
  std::set<std::string> runs_;
  eprosima::fastdds::dds::GuardCondition changed_;
  std::unique_ptr<dds::RunParticipant> dds_;
};

}  // namespace cs
