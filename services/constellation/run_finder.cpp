// Run discovery by participant name: "supervisor@<run_id>" appears and disappears with its run.
#include "run_finder.h"

namespace cs {

using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

namespace {
constexpr const char* kSupervisorPrefix = "supervisor@";
}

RunFinder::RunFinder(const dds::ParticipantOptions& opts) {
  // No run partition of its own: the tool names the run's partition explicitly once it knows the run.
  dds_ = std::make_unique<dds::RunParticipant>(opts, "", this, eprosima::fastdds::dds::StatusMask::none());
}

RunFinder::~RunFinder() { dds_.reset(); }  // entities first, while the listener (this) is alive

std::set<std::string> RunFinder::runs() {
  std::lock_guard<std::mutex> lock(mutex_);
  return runs_;
}

void RunFinder::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                         ParticipantDiscoveryInfo&& info) {
  const std::string name = info.info.m_participantName.to_string();
  const std::string prefix = kSupervisorPrefix;
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return;
  const std::string run_id = name.substr(prefix.size());
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
    runs_.insert(run_id);
  } else if (info.status == ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
             info.status == ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
    runs_.erase(run_id);
  }
  changed_.set_trigger_value(true);
}

}  // namespace cs
