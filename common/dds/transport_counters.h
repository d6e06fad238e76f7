// Counts of the RTPS traffic a process handles, per transport: a Fast DDS ChainingTransport over each of a
// participant's transports that passes every send and receive through unchanged and counts the messages
// and their submessages (dds/rtps_census.h). On only when $CS_TRANSPORT_COUNTS_DIR names a folder (the
// benchmark's "DDS messages handled" table); the process then writes <dir>/<pid>.json at exit
// (dds/transport_counts_file.h). Unset (the default, and in every test): nothing changes.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <fastdds/rtps/transport/TransportDescriptorInterface.h>

#include "dds/rtps_census.h"

namespace cs::dds {

inline constexpr const char* kTransportCountsDirVariable = "CS_TRANSPORT_COUNTS_DIR";

// One direction of one transport: the messages received, or the send calls.
struct MessageCounts {
  // RTPS messages received (datagrams, SHM buffers), or handed to the transport for at least one
  // destination of its kind (a participant hands every message to each of its transports' senders)
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::uint64_t destinations = 0;  // sent only: the destinations (locators) of those messages
  std::uint64_t not_rtps = 0;      // buffers without an RTPS header (nothing in them counted)
  std::uint64_t failures = 0;      // sends the transport below reported failed (sent only)
  std::array<std::uint64_t, kSubmessageKinds> user{}, builtin{};
  std::uint64_t info = 0, secure = 0, other = 0, malformed = 0;
  MessageCounts& operator+=(const MessageCounts& o);
};

struct TransportCounts {
  MessageCounts received, sent;
  TransportCounts& operator+=(const TransportCounts& o);
};

// The benchmark's figures: received RTPS messages; user submessages received, each with its fragments'
// kind (DATA + DATA_FRAG, HEARTBEAT + HEARTBEAT_FRAG, ACKNACK + NACK_FRAG); every builtin submessage
// received (discovery, liveliness); sends and their destinations.
enum SummaryField : std::size_t {
  kRtpsMessages,
  kReceivedBytes,
  kDataUser,
  kHeartbeatUser,
  kAckNackUser,
  kGapUser,
  kBuiltin,
  kSends,
  kSendDestinations,
  kSentBytes,
  kSummaryFields
};
using CountsSummary = std::array<std::uint64_t, kSummaryFields>;
const char* summary_field_name(SummaryField f);  // "rtps_messages", "data_user", ...
CountsSummary summary_of(const TransportCounts& c);

bool transport_counting_on();  // $CS_TRANSPORT_COUNTS_DIR set and not empty

// LOW wrapped so that its transport counts when counting is on (starting the process's counts file on
// first use), else LOW itself. A shared-memory or UDP descriptor stays one: the wrapper is a copy of it
// whose transport counts. Fast DDS asks whether a participant has a SharedMemTransportDescriptor among its
// user transports before it accepts any remote shared-memory locator (2.9.1, RTPSParticipantImpl): a plain
// ChainingTransportDescriptor around SHM would quietly move all traffic to UDP, or stop it.
std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> counted(
    std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low);

// The process's counts so far, per transport that counted ("shm", "udpv4", ...).
std::map<std::string, TransportCounts> transport_counts();
TransportCounts total_of(const std::map<std::string, TransportCounts>& per_transport);

}  // namespace cs::dds
