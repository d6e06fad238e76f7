// The recorder's ear on the run: a DDS participant of its own that discovers every writer of the run (any
// topic, any type) and reads it with the pass-through type, so that no topic needs code here. It counts the
// writers it has matched per process, which is how the recorder knows it hears everything before the run
// starts (docs/toolchain.md §5 gives the matching rules this relies on).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "dds/participant_owners.h"
#include "dds/raw_payload_type.h"
#include "dds/run_participant.h"

namespace cs {

namespace fdds = eprosima::fastdds::dds;

// One topic of the run as discovered from its first writer.
struct TappedTopic {
  std::string topic;
  std::string type_name;
  bool keyed = false;
  std::map<std::string, std::string> qos;  // writer QoS, for the recording's channel metadata
};

class RunTap : public fdds::DomainParticipantListener {
 public:
  // on_topic runs on the caller of create_pending_readers() and returns the sink's channel id of the topic;
  // on_sample runs on DDS receive threads (concurrently for different topics).
  using TopicCallback = std::function<int(const TappedTopic&)>;
  // from_run: false when the writer's participant is not one of the run's processes (another name, or an
  // impostor: a second participant claiming a process's name). Such samples are recorded, never trusted.
  using SampleCallback =
      std::function<void(int channel, const std::vector<std::uint8_t>& bytes, bool from_run)>;
  // A reader was told samples are gone (a keep-last writer replaced them before they were acknowledged).
  using LossCallback = std::function<void(int channel, int count)>;

  // run_processes: the process names of the run whose writers are trusted (the first participant of each,
  // or a restarted satellite's when restarts_allowed: dds/participant_owners.h).
  RunTap(const dds::ParticipantOptions& opts, const std::string& run_id, std::set<std::string> run_processes,
         bool restarts_allowed, TopicCallback on_topic, SampleCallback on_sample, LossCallback on_loss,
         fdds::GuardCondition* wake);
  ~RunTap() override;

  // Creates the readers of topics discovered since the last call (not from the discovery callback: Fast DDS
  // must not be re-entered there). Call whenever *wake triggers.
  void create_pending_readers();
  // Writers of a process (participant "<process>@<run_id>") that a reader of the tap has matched.
  std::uint32_t matched_writers_of(const std::string& process) const;

  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  class TopicReader;
  bool in_run(const std::vector<std::string>& partitions) const;
  void matched(const std::string& topic, const fdds::SubscriptionMatchedStatus& s);
  bool from_run(const eprosima::fastrtps::rtps::GuidPrefix_t& writer) const;

  std::string run_id_;
  std::set<std::string> run_processes_;
  TopicCallback on_topic_;
  SampleCallback on_sample_;
  LossCallback on_loss_;
  fdds::GuardCondition* wake_;
  std::unique_ptr<dds::RunParticipant> dds_;
  mutable std::mutex mutex_;
  std::map<std::string, TappedTopic> pending_;  // discovered, no reader yet
  std::set<std::string> known_topics_;          // pending or read
  dds::ParticipantOwners owners_;  // which participant speaks for which process (impostors, restarts)
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> foreign_;  // participants that are not the run's
  // Per topic: the run's writers discovered, and those its reader has matched. A matched status carries the
  // handle of the last match only, and Fast DDS 2.9 updates it without a lock from more than one thread (a
  // reader created after its writers were discovered is matched on the creating thread while others match
  // on the receive thread), so a handle can be missed: when the reader's count of matched writers exceeds the
  // handles seen and equals the writers discovered, those are the matched ones.
  std::map<std::string, std::set<eprosima::fastrtps::rtps::GUID_t>> discovered_;
  std::map<std::string, std::set<eprosima::fastrtps::rtps::GUID_t>> matched_;
  std::vector<std::unique_ptr<TopicReader>> readers_;
};

}  // namespace cs
