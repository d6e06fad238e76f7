// The RTPS census of the transport counters (common/dds/rtps_census.h): submessages counted by kind and by
// user or builtin endpoint in either byte order, INFO_* not counted as messages, and malformed buffers
// counted without reading past their end; counting is off without $CS_TRANSPORT_COUNTS_DIR.
#include <array>
#include <cstdint>
#include <vector>

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <gtest/gtest.h>

#include "dds/rtps_census.h"
#include "dds/transport_counters.h"

namespace cs::dds {
namespace {

using Bytes = std::vector<std::uint8_t>;
using EntityId = std::array<std::uint8_t, 4>;

void append(Bytes& b, const EntityId& id) {
  for (std::uint8_t x : id) b.push_back(x);
}

Bytes header() {
  Bytes b{'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  b.resize(20, 0xab);  // GUID prefix
  return b;
}

void add_submessage(Bytes& m, std::uint8_t id, bool little_endian, const Bytes& body) {
  const auto n = static_cast<std::uint16_t>(body.size());
  m.push_back(id);
  m.push_back(little_endian ? 0x01 : 0x00);
  if (little_endian) {
    m.push_back(static_cast<std::uint8_t>(n & 0xff));
    m.push_back(static_cast<std::uint8_t>(n >> 8));
  } else {
    m.push_back(static_cast<std::uint8_t>(n >> 8));
    m.push_back(static_cast<std::uint8_t>(n & 0xff));
  }
  m.insert(m.end(), body.begin(), body.end());
}

const EntityId kUserWriter{0, 0, 1, 0x03};     // user writer, no key
const EntityId kUserReader{0, 0, 1, 0x04};     // user reader
const EntityId kUnknown{0, 0, 0, 0};           // ENTITYID_UNKNOWN
const EntityId kSpdpWriter{0, 1, 0, 0xc2};     // SPDP participant writer
const EntityId kSedpPubReader{0, 0, 3, 0xc7};  // SEDP publications reader

// DATA / DATA_FRAG body: extraFlags, octetsToInlineQos, readerId, writerId, writerSN, payload.
Bytes data_body(const EntityId& reader, const EntityId& writer) {
  Bytes b{0, 0, 16, 0};
  append(b, reader);
  append(b, writer);
  b.resize(b.size() + 8 + 24, 0);
  return b;
}

// HEARTBEAT / ACKNACK / GAP body: readerId, writerId, then the rest.
Bytes ids_body(const EntityId& reader, const EntityId& writer, std::size_t rest) {
  Bytes b;
  append(b, reader);
  append(b, writer);
  b.resize(b.size() + rest, 0);
  return b;
}

TEST(RtpsCensus, CountsSubmessagesByKindAndEndpointInEitherByteOrder) {
  Bytes m = header();
  add_submessage(m, 0x09, true, Bytes(8, 0));  // INFO_TS
  add_submessage(m, 0x15, true, data_body(kUnknown, kUserWriter));
  add_submessage(m, 0x15, false, data_body(kUnknown, kUserWriter));
  add_submessage(m, 0x16, true, data_body(kUnknown, kUserWriter));
  add_submessage(m, 0x07, true, ids_body(kUnknown, kUserWriter, 20));
  add_submessage(m, 0x06, false, ids_body(kUserReader, kUserWriter, 16));
  add_submessage(m, 0x08, true, ids_body(kUnknown, kUserWriter, 16));
  add_submessage(m, 0x15, true, data_body(kUnknown, kSpdpWriter));
  add_submessage(m, 0x06, true, ids_body(kSedpPubReader, EntityId{0, 0, 3, 0xc2}, 16));
  add_submessage(m, 0x0e, true, Bytes(12, 0));  // INFO_DST
  add_submessage(m, 0x7f, true, Bytes(4, 0));   // vendor-specific
  const RtpsCensus c = take_census(m.data(), m.size());
  EXPECT_TRUE(c.rtps);
  EXPECT_EQ(c.user[kData], 2u);
  EXPECT_EQ(c.user[kDataFrag], 1u);
  EXPECT_EQ(c.user[kHeartbeat], 1u);
  EXPECT_EQ(c.user[kAckNack], 1u);
  EXPECT_EQ(c.user[kGap], 1u);
  EXPECT_EQ(c.builtin[kData], 1u);
  EXPECT_EQ(c.builtin[kAckNack], 1u);
  EXPECT_EQ(c.info, 2u);
  EXPECT_EQ(c.other, 1u);
  EXPECT_EQ(c.malformed, 0u);
}

TEST(RtpsCensus, ABuiltinReaderIdMakesTheSubmessageBuiltin) {
  Bytes m = header();
  add_submessage(m, 0x07, true, ids_body(kSedpPubReader, kUnknown, 20));
  const RtpsCensus c = take_census(m.data(), m.size());
  EXPECT_EQ(c.builtin[kHeartbeat], 1u);
  EXPECT_EQ(c.user[kHeartbeat], 0u);
}

TEST(RtpsCensus, ZeroOctetsToNextHeaderRunsToTheEndOfTheMessage) {
  Bytes m = header();
  add_submessage(m, 0x09, true, {});  // INFO_TS with the invalidate flag: empty, and not "to the end"
  Bytes body = data_body(kUnknown, kUserWriter);
  add_submessage(m, 0x15, true, body);
  m[20 + 4 + 2] = 0;  // octetsToNextHeader of the DATA = 0
  m[20 + 4 + 3] = 0;
  const RtpsCensus c = take_census(m.data(), m.size());
  EXPECT_EQ(c.info, 1u);
  EXPECT_EQ(c.user[kData], 1u);
  EXPECT_EQ(c.malformed, 0u);
}

TEST(RtpsCensus, MalformedBuffersAreCountedNotRead) {
  EXPECT_FALSE(take_census(nullptr, 0).rtps);
  const Bytes not_rtps(64, 0);
  EXPECT_FALSE(take_census(not_rtps.data(), not_rtps.size()).rtps);
  Bytes short_header = header();
  short_header.resize(12);
  EXPECT_FALSE(take_census(short_header.data(), short_header.size()).rtps);

  Bytes past_end = header();
  add_submessage(past_end, 0x15, true, data_body(kUnknown, kUserWriter));
  past_end.resize(past_end.size() - 10);  // the DATA says more octets than there are
  const RtpsCensus a = take_census(past_end.data(), past_end.size());
  EXPECT_TRUE(a.rtps);
  EXPECT_EQ(a.malformed, 1u);
  EXPECT_EQ(a.user[kData], 0u);

  Bytes too_short = header();
  add_submessage(too_short, 0x07, true, Bytes(6, 0));  // a HEARTBEAT without room for its ids
  too_short.push_back(0x15);                           // and 1 byte of a next submessage header
  const RtpsCensus b = take_census(too_short.data(), too_short.size());
  EXPECT_EQ(b.malformed, 2u);
  EXPECT_EQ(b.user[kHeartbeat], 0u);
}

TEST(TransportCounters, OffWithoutTheVariable) {
  if (transport_counting_on()) GTEST_SKIP() << kTransportCountsDirVariable << " is set";
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  EXPECT_EQ(counted(shm), shm);
}

}  // namespace
}  // namespace cs::dds
