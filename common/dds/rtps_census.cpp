// RTPS message parsing for the transport counters: header, then submessage headers (id, flags with the
// endianness bit, octetsToNextHeader), and the writer/reader entity ids of the counted submessages.
#include "dds/rtps_census.h"

namespace cs::dds {

namespace {

constexpr std::size_t kHeaderBytes = 20;  // "RTPS", version, vendor id, GUID prefix
constexpr std::size_t kSubmessageHeaderBytes = 4;

// Where the reader id begins in the submessage body: DATA and DATA_FRAG start with extraFlags and
// octetsToInlineQos; the others with the reader id. The writer id follows the reader id.
struct IdsAt {
  SubmessageKind kind;
  std::size_t reader_id_offset;
};

bool counted_kind(std::uint8_t id, IdsAt& at) {
  switch (id) {
    case 0x15:
      at = {kData, 4};
      return true;
    case 0x16:
      at = {kDataFrag, 4};
      return true;
    case 0x07:
      at = {kHeartbeat, 0};
      return true;
    case 0x13:
      at = {kHeartbeatFrag, 0};
      return true;
    case 0x06:
      at = {kAckNack, 0};
      return true;
    case 0x12:
      at = {kNackFrag, 0};
      return true;
    case 0x08:
      at = {kGap, 0};
      return true;
    default:
      return false;
  }
}

bool info_kind(std::uint8_t id) {
  return id == 0x01 || id == 0x09 || id == 0x0c || id == 0x0d || id == 0x0e || id == 0x0f;
}

bool secure_kind(std::uint8_t id) { return id >= 0x30 && id <= 0x34; }

// The two most significant bits of entityKind (the 4th byte of an entity id): 11 = builtin.
bool builtin_entity(const std::uint8_t* entity_id) { return (entity_id[3] & 0xC0) == 0xC0; }

}  // namespace

const char* submessage_kind_name(SubmessageKind k) {
  switch (k) {
    case kData:
      return "DATA";
    case kDataFrag:
      return "DATA_FRAG";
    case kHeartbeat:
      return "HEARTBEAT";
    case kHeartbeatFrag:
      return "HEARTBEAT_FRAG";
    case kAckNack:
      return "ACKNACK";
    case kNackFrag:
      return "NACK_FRAG";
    case kGap:
      return "GAP";
    case kSubmessageKinds:
      break;
  }
  return "?";
}

RtpsCensus take_census(const std::uint8_t* data, std::size_t size) {
  RtpsCensus c;
  if (data == nullptr || size < kHeaderBytes || data[0] != 'R' || data[1] != 'T' || data[2] != 'P' ||
      data[3] != 'S') {
    return c;
  }
  c.rtps = true;
  std::size_t pos = kHeaderBytes;
  while (pos + kSubmessageHeaderBytes <= size) {
    const std::uint8_t id = data[pos];
    const bool little_endian = (data[pos + 1] & 0x01) != 0;
    const std::size_t octets =
        little_endian ? (data[pos + 2] | (data[pos + 3] << 8)) : ((data[pos + 2] << 8) | data[pos + 3]);
    const std::size_t body = pos + kSubmessageHeaderBytes;
    // 0: the submessage runs to the end of the message (except PAD and INFO_TS, which may be empty).
    const std::size_t length = (octets == 0 && id != 0x01 && id != 0x09) ? size - body : octets;
    if (length > size - body) {
      ++c.malformed;  // runs past the buffer: nothing after it can be read
      return c;
    }
    IdsAt at{};
    if (counted_kind(id, at)) {
      if (at.reader_id_offset + 8 > length) {
        ++c.malformed;
      } else {
        const std::uint8_t* reader_id = data + body + at.reader_id_offset;
        const std::uint8_t* writer_id = reader_id + 4;
        auto& counts = builtin_entity(writer_id) || builtin_entity(reader_id) ? c.builtin : c.user;
        ++counts[at.kind];
      }
    } else if (info_kind(id)) {
      ++c.info;
    } else if (secure_kind(id)) {
      ++c.secure;
    } else {
      ++c.other;
    }
    pos = body + length;
  }
  if (pos < size) ++c.malformed;  // trailing bytes shorter than a submessage header
  return c;
}

}  // namespace cs::dds
