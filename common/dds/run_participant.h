// One DDS participant of a run: transports (loopback SHM by default), liveliness lease, the run's partitions,
// topics registered once, and every entity deleted on destruction. Fast DDS usage follows its examples.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "scenario/scenario.h"

namespace cs::dds {

namespace fdds = eprosima::fastdds::dds;

struct ParticipantOptions {
  int domain_id = 0;
  TransportOptions transport;      // profile and its settings (scenario run.transport*)
  std::string name;                // participant name, e.g. "satellite/sat-1"
  int expected_participants = 16;  // sizes UDP initial-peer probing on loopback (docs/toolchain.md §9)
  // A dead process is noticed by its peers after this long; a run's processes take lease_duration_s(N)
  // (service_timing.h), 10 s and longer for large runs.
  double lease_duration_s = 10.0;
  // SHM: messages this participant's port queues before a sender must drop and repair (0 = Fast DDS's 512).
  // The recorder, which hears every writer, takes a deep one.
  std::uint32_t shm_port_queue_capacity = 0;
  // A tap that creates its readers for the writers it discovers (the recorder): with a discovery server, a
  // plain CLIENT hears only of endpoints matching its own, so this one is a SUPER_CLIENT and hears of all.
  bool discover_every_endpoint = false;
  // DDS Security (dds/security_qos.h): the run's PKI directory and this participant's identity in it.
  std::string security_dir;
  std::string security_identity;  // empty: no DDS Security
  // RTPS participant id (its ports: 7410 + 250 domain + 2 id ...); -1: the first free one. A restarted
  // satellite takes one no process of the run had: peers that sent to a dead participant keep its shared-
  // memory port mapped, and a successor opening the same port anew would never hear them.
  int participant_id = -1;
};

class RunParticipant {
 public:
  RunParticipant(const ParticipantOptions& opts, std::string run_id,
                 fdds::DomainParticipantListener* listener = nullptr,
                 const fdds::StatusMask& mask = fdds::StatusMask::none());
  ~RunParticipant();
  RunParticipant(const RunParticipant&) = delete;
  RunParticipant& operator=(const RunParticipant&) = delete;

  fdds::DomainParticipant* participant() const { return participant_; }
  const std::string& run_id() const { return run_id_; }
  const std::string& name() const { return name_; }

  // Registers the type (once) and creates the topic (once).
  template <class PubSubType>
  fdds::Topic* topic(const std::string& topic_name) {
    auto it = topics_.find(topic_name);
    if (it != topics_.end()) return it->second;
    fdds::TypeSupport ts(new PubSubType());
    return create_topic(topic_name, ts);
  }

  // Publisher / subscriber for one partition ("" = the run's partition), created once each.
  fdds::Publisher* publisher(const std::string& partition = "");
  fdds::Subscriber* subscriber(const std::string& partition = "");

  fdds::DataWriter* writer(fdds::Topic* t, const fdds::DataWriterQos& q, const std::string& partition = "",
                           fdds::DataWriterListener* l = nullptr);
  fdds::DataReader* reader(fdds::Topic* t, const fdds::DataReaderQos& q, const std::string& partition = "",
                           fdds::DataReaderListener* l = nullptr);
  // A subscriber that reads several partitions at once (patterns such as "cs.<run>.sat.*" allowed).
  fdds::Subscriber* subscriber_in(const std::vector<std::string>& partitions);
  // A publisher, and a writer, in several partitions at once (a chief's states: the run's partition and its
  // own, where its deputies read them).
  fdds::Publisher* publisher_in(const std::vector<std::string>& partitions);
  fdds::DataWriter* writer_in(fdds::Topic* t, const fdds::DataWriterQos& q,
                              const std::vector<std::string>& partitions,
                              fdds::DataWriterListener* l = nullptr);

  // User-data writers created so far: a process reports it so that a recorder knows when it matched them all.
  std::uint32_t writer_count() const { return static_cast<std::uint32_t>(writers_.size()); }
  // Waits (bounded) until every reliable reader acknowledged every sample written: called before leaving so
  // that the last samples reach the recorder.
  void wait_for_acknowledgments(double timeout_s);

 private:
  fdds::Topic* create_topic(const std::string& topic_name, fdds::TypeSupport& ts);

  std::string run_id_;
  std::string name_;
  fdds::DomainParticipant* participant_ = nullptr;
  std::map<std::string, fdds::Topic*> topics_;
  std::map<std::string, fdds::Publisher*> publishers_;
  std::map<std::string, fdds::Subscriber*> subscribers_;
  std::vector<fdds::DataWriter*> writers_;
};

// The discovery server's id (its GUID prefix) of every run: a run's server is told apart by its port.
inline constexpr int kDiscoveryServerId = 0;
// The port of the server the launcher starts for a run on this domain (discovery_server: auto).
inline int auto_discovery_server_port(int domain_id) { return 11811 + domain_id; }

// Participant QoS for a transport choice (exposed for tools and tests).
fdds::DomainParticipantQos participant_qos(const ParticipantOptions& opts);

}  // namespace cs::dds
