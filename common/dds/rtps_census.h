// The submessages of one RTPS message, counted by kind and by whose they are (user or builtin endpoints):
// what the transport counters (dds/transport_counters.h) add up. Plain byte parsing, no Fast DDS; a
// malformed buffer is counted, never read past its end.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

namespace cs::dds {

// The submessages counted as messages (RTPS 2.x §8.3.7); INFO_* and PAD only qualify the ones that follow.
enum SubmessageKind : std::size_t {
  kData,           // DATA 0x15
  kDataFrag,       // DATA_FRAG 0x16
  kHeartbeat,      // HEARTBEAT 0x07
  kHeartbeatFrag,  // HEARTBEAT_FRAG 0x13
  kAckNack,        // ACKNACK 0x06
  kNackFrag,       // NACK_FRAG 0x12
  kGap,            // GAP 0x08
  kSubmessageKinds
};

// "DATA", "DATA_FRAG", ... as in the RTPS specification.
const char* submessage_kind_name(SubmessageKind k);

struct RtpsCensus {
  bool rtps = false;  // the buffer starts with an RTPS header (else nothing else is counted)
  // Submessages of user endpoints, and of builtin ones (entityKind & 0xC0 == 0xC0 in the writer or reader
  // id: SPDP participant announcements, SEDP, liveliness, type lookup).
  std::array<std::uint32_t, kSubmessageKinds> user{}, builtin{};
  std::uint32_t info = 0;       // INFO_TS, INFO_DST, INFO_SRC, INFO_REPLY(_IP4), PAD
  std::uint32_t secure = 0;     // SEC_* / SRTPS_* (DDS Security: the counted ones are inside, encrypted)
  std::uint32_t other = 0;      // any other submessage id
  std::uint32_t malformed = 0;  // a submessage too short for its ids, or running past the buffer
};

RtpsCensus take_census(const std::uint8_t* data, std::size_t size);

}  // namespace cs::dds
