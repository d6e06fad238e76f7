// DDS participant of a run: loopback-only transports by default (docs/toolchain.md §2, §9), partitions,
// topics.
#include "dds/run_participant.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "dds/network_interface.h"
#include "dds/security_qos.h"
#include "dds/service_timing.h"
#include "dds/topic_names.h"
#include "dds/transport_counters.h"

namespace cs::dds {

using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {
Duration_t seconds(double s) {
  int whole = static_cast<int>(s);
  return Duration_t(whole, static_cast<uint32_t>((s - whole) * 1e9));
}

Locator_t udp_locator(const std::string& address, int port) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(l, address);
  l.port = static_cast<uint32_t>(port);
  return l;
}

// The shared-memory segment of every participant: a sample that finds the segment full is dropped and must
// be repaired, and repairs were what made the recorder run at 100 % CPU at 16 satellites (docs/benchmark.md).
// 8 MiB instead of Fast DDS's 0.5 MiB: fewer drops to repair.
constexpr std::uint32_t kShmSegmentBytes = 8 * 1024 * 1024;

void add_shm(fdds::DomainParticipantQos& q, const ParticipantOptions& opts) {
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(kShmSegmentBytes);
  if (opts.shm_port_queue_capacity > 0) shm->port_queue_capacity(opts.shm_port_queue_capacity);
  q.transport().user_transports.push_back(counted(shm));
}

// UDPv4 bound to one address; initial_peers_range > 0 sizes the unicast peer probing (docs/toolchain.md §9).
void add_udp(fdds::DomainParticipantQos& q, const std::string& address, int initial_peers_range) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back(address);
  // Fast DDS sends to a peer on this host's own address through loopback: without 127.0.0.1 allowed too,
  // processes on one host bound to a network address never reach each other (measured, 2.9.1).
  if (address != "127.0.0.1") udp->interfaceWhiteList.push_back("127.0.0.1");
  if (initial_peers_range > 0) udp->maxInitialPeersRange = static_cast<uint32_t>(initial_peers_range);
  q.transport().user_transports.push_back(counted(udp));
}

// Discovery traffic on unicast address:auto-port only (no multicast listener); with peers, the same address
// is the initial peer list (SIMPLE discovery over unicast).
void unicast_discovery_on(fdds::DomainParticipantQos& q, const std::string& address, bool peers) {
  auto& b = q.wire_protocol().builtin;
  b.metatrafficUnicastLocatorList.clear();
  b.metatrafficUnicastLocatorList.push_back(udp_locator(address, 0));
  b.initialPeersList.clear();
  if (peers) b.initialPeersList.push_back(udp_locator(address, 0));
}
}  // namespace

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& opts) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  factory->load_profiles();  // honour FASTRTPS_DEFAULT_PROFILES_FILE for explicit multi-host setups
  fdds::DomainParticipantQos q;
  factory->get_default_participant_qos(q);
  q.name(opts.name.c_str());
  if (opts.participant_id >= 0) q.wire_protocol().participant_id = opts.participant_id;
  // A participant without an explicit id takes the first free one: Fast DDS tries the next ports up to
  // mutation_tries times (100 by default), so the 101st participant of a host would get no port at all. The
  // run's size sets the number of tries (docs/toolchain.md §9).
  q.wire_protocol().builtin.mutation_tries =
      std::max(100u, static_cast<std::uint32_t>(opts.expected_participants + kInitialPeersMargin));
  auto& disc = q.wire_protocol().builtin.discovery_config;
  disc.leaseDuration = seconds(opts.lease_duration_s);
  disc.leaseDuration_announcementperiod = seconds(opts.lease_duration_s / 5.0);

  const TransportOptions& t = opts.transport;
  if (t.kind != Transport::kUdp) {
    // These profiles are defined here in full: nothing of a default XML profile's transports or servers.
    q.transport().user_transports.clear();
    disc.m_DiscoveryServers.clear();
  }
  switch (t.kind) {
    case Transport::kShm:
      // Shared memory only: no UDP socket at all; discovery goes through the SHM port (docs/toolchain.md §9).
      q.transport().use_builtin_transports = false;
      add_shm(q, opts);
      break;
    case Transport::kUdpLocalhost:
      // UDPv4 on 127.0.0.1 only, unicast discovery (no multicast), initial peers sized to the run.
      q.transport().use_builtin_transports = false;
      add_udp(q, "127.0.0.1", opts.expected_participants + kInitialPeersMargin);
      unicast_discovery_on(q, "127.0.0.1", true);
      break;
    case Transport::kLocal:
      // SHM for the data, UDPv4 on 127.0.0.1 for discovery and for tools without SHM; no multicast anywhere.
      q.transport().use_builtin_transports = false;
      add_shm(q, opts);
      add_udp(q, "127.0.0.1", opts.expected_participants + kInitialPeersMargin);
      unicast_discovery_on(q, "127.0.0.1", true);
      break;
    case Transport::kLan: {
      // UDPv4 on one interface with Fast DDS's multicast discovery (239.255.0.1) on that interface only.
      q.transport().use_builtin_transports = false;
      if (t.shared_memory) add_shm(q, opts);
      add_udp(q, ipv4_of_interface(t.interface), 0);
      break;
    }
    case Transport::kDiscoveryServer: {
      // No multicast: every participant is a client of the run's discovery server (docs/toolchain.md §3).
      if (t.discovery_server == "auto") {
        throw std::runtime_error(
            "transport discovery-server with discovery_server auto: the launcher resolves it; started by "
            "hand, "
            "give --discovery-server IPV4:PORT");
      }
      const std::string self = ipv4_of_interface(t.interface);
      q.transport().use_builtin_transports = false;
      if (t.shared_memory) add_shm(q, opts);
      add_udp(q, self, 0);
      unicast_discovery_on(q, self, false);
      const Ipv4Endpoint server = parse_ipv4_endpoint(t.discovery_server);
      auto& disc_cfg = q.wire_protocol().builtin.discovery_config;
      disc_cfg.discoveryProtocol = opts.discover_every_endpoint
                                       ? eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                       : eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
      eprosima::fastrtps::rtps::RemoteServerAttributes srv;
      eprosima::fastrtps::rtps::get_server_client_default_guidPrefix(kDiscoveryServerId, srv.guidPrefix);
      srv.metatrafficUnicastLocatorList.push_back(udp_locator(server.address, server.port));
      disc_cfg.m_DiscoveryServers.push_back(srv);
      break;
    }
    case Transport::kUdp:
      // The user's explicit multi-host choice: Fast DDS defaults or the XML profile they load.
      break;
  }
  if (!opts.security_dir.empty()) apply_security(q, opts.security_dir, opts.security_identity);
  return q;
}

RunParticipant::RunParticipant(const ParticipantOptions& opts, std::string run_id,
                               fdds::DomainParticipantListener* listener, const fdds::StatusMask& mask)
    : run_id_(std::move(run_id)), name_(opts.name) {
  auto q = participant_qos(opts);
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(opts.domain_id), q, listener, mask);
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(opts.domain_id));
  }
}

RunParticipant::~RunParticipant() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

fdds::Topic* RunParticipant::create_topic(const std::string& topic_name, fdds::TypeSupport& ts) {
  if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    // Already registered by another topic of the same type: fine.
  }
  fdds::Topic* t = participant_->create_topic(topic_name, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("cannot create topic " + topic_name);
  topics_[topic_name] = t;
  return t;
}

fdds::Publisher* RunParticipant::publisher(const std::string& partition) {
  return publisher_in({partition.empty() ? run_partition(run_id_) : partition});
}

fdds::Publisher* RunParticipant::publisher_in(const std::vector<std::string>& partitions) {
  std::string key;
  for (const auto& p : partitions) key += p + "|";
  auto it = publishers_.find(key);
  if (it != publishers_.end()) return it->second;
  fdds::PublisherQos q = fdds::PUBLISHER_QOS_DEFAULT;
  for (const auto& p : partitions) q.partition().push_back(p.c_str());
  fdds::Publisher* pub = participant_->create_publisher(q);
  if (pub == nullptr) throw std::runtime_error("cannot create a publisher in partitions " + key);
  publishers_[key] = pub;
  return pub;
}

fdds::Subscriber* RunParticipant::subscriber(const std::string& partition) {
  const std::string p = partition.empty() ? run_partition(run_id_) : partition;
  auto it = subscribers_.find(p);
  if (it != subscribers_.end()) return it->second;
  fdds::SubscriberQos q = fdds::SUBSCRIBER_QOS_DEFAULT;
  q.partition().push_back(p.c_str());
  fdds::Subscriber* sub = participant_->create_subscriber(q);
  if (sub == nullptr) throw std::runtime_error("cannot create a subscriber in partition " + p);
  subscribers_[p] = sub;
  return sub;
}

fdds::DataWriter* RunParticipant::writer(fdds::Topic* t, const fdds::DataWriterQos& q,
                                         const std::string& partition, fdds::DataWriterListener* l) {
  return writer_in(t, q, {partition.empty() ? run_partition(run_id_) : partition}, l);
}

fdds::DataWriter* RunParticipant::writer_in(fdds::Topic* t, const fdds::DataWriterQos& q,
                                            const std::vector<std::string>& partitions,
                                            fdds::DataWriterListener* l) {
  fdds::DataWriter* w = publisher_in(partitions)->create_datawriter(t, q, l);
  if (w == nullptr) throw std::runtime_error("cannot create a writer on " + t->get_name());
  writers_.push_back(w);
  return w;
}

fdds::Subscriber* RunParticipant::subscriber_in(const std::vector<std::string>& partitions) {
  std::string key;
  for (const auto& p : partitions) key += p + "|";
  auto it = subscribers_.find(key);
  if (it != subscribers_.end()) return it->second;
  fdds::SubscriberQos q = fdds::SUBSCRIBER_QOS_DEFAULT;
  for (const auto& p : partitions) q.partition().push_back(p.c_str());
  fdds::Subscriber* sub = participant_->create_subscriber(q);
  if (sub == nullptr) throw std::runtime_error("cannot create a subscriber in partitions " + key);
  subscribers_[key] = sub;
  return sub;
}

void RunParticipant::wait_for_acknowledgments(double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(timeout_s));
  for (auto* w : writers_) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) return;
    w->wait_for_acknowledgments(seconds(left));
  }
}

fdds::DataReader* RunParticipant::reader(fdds::Topic* t, const fdds::DataReaderQos& q,
                                         const std::string& partition, fdds::DataReaderListener* l) {
  fdds::DataReader* r = subscriber(partition)->create_datareader(t, q, l);
  if (r == nullptr) throw std::runtime_error("cannot create a reader on " + t->get_name());
  return r;
}

}  // namespace cs::dds
