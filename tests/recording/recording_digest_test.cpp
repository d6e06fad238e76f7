// Tests of the recording digest (common/recording/recording_digest.h): the documented canonical encoding and
// order, independence from arrival order, sensitivity to one ulp, and the "@digest exclude" topics.
#include "recording/recording_digest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include "AdcsTelemetry.h"
#include "AdcsTelemetryPubSubTypes.h"
#include "Event.h"
#include "EventPubSubTypes.h"
#include "ProcessStatus.h"
#include "ProcessStatusPubSubTypes.h"
#include "RelativeState.h"
#include "RelativeStatePubSubTypes.h"
#include "SatelliteState.h"
#include "SatelliteStatePubSubTypes.h"
#include "digest/sha256_text.h"

namespace cs::recording {
namespace {

std::string read_text(const std::string& file) {
  std::ifstream in(std::filesystem::path(CS_SOURCE_DIR) / "idl" / file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <typename PubSub, typename T>
DecodedMessage roundtrip(const CdrDecoder& decoder, T& v) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&v)());
  EXPECT_TRUE(type.serialize(&v, &payload));
  return decoder.decode(payload.data, payload.length);
}

struct Message {
  std::string topic;
  DecodedMessage m;
};

std::string digest_of_messages(const std::vector<Message>& messages) {
  RecordingDigest d;
  for (const auto& m : messages) d.add(m.topic, m.m);
  return d.hex();
}

// Three topics of a small run: satellite states, relative states (two keys), events (several per step).
class RecordingDigestTest : public ::testing::Test {
 protected:
  RecordingDigestTest()
      : sat_schema_(IdlSchema::parse(read_text("SatelliteState.idl"))),
        rel_schema_(IdlSchema::parse(read_text("RelativeState.idl"))),
        ev_schema_(IdlSchema::parse(read_text("Event.idl"))),
        sat_(*sat_schema_.find_struct("constellation::SatelliteState")),
        rel_(*rel_schema_.find_struct("constellation::RelativeState")),
        ev_(*ev_schema_.find_struct("constellation::Event")) {
    for (std::uint64_t step = 0; step < 12; ++step) {
      for (const char* id : {"sat-1", "sat-2", "sat-10"}) {
        constellation::SatelliteState s;
        s.sat_id(id);
        s.step(step);
        s.t_s(10.0 * static_cast<double>(step));
        for (int k = 0; k < 3; ++k) s.r_eci_m()[k] = 6.9e6 * std::cos(0.001 * static_cast<double>(step) + k);
        s.mass_kg(3.5);
        messages_.push_back(
            {"constellation/SatelliteState", roundtrip<constellation::SatelliteStatePubSubType>(sat_, s)});
      }
      for (const char* deputy : {"sat-2", "sat-10"}) {
        constellation::RelativeState r;
        r.chief_id("sat-1");
        r.deputy_id(deputy);
        r.step(step);
        r.r_lvlh_m()[0] = static_cast<double>(step) * 0.25;
        messages_.push_back(
            {"constellation/RelativeState", roundtrip<constellation::RelativeStatePubSubType>(rel_, r)});
      }
      for (const char* code : {"mode_change", "failure_applied"}) {
        constellation::Event e;
        e.source("supervisor");
        e.step(step / 3);  // several events share a step and have no key: ordered by their contents
        e.code(code);
        e.message("step " + std::to_string(step));
        messages_.push_back({"constellation/Event", roundtrip<constellation::EventPubSubType>(ev_, e)});
      }
    }
  }

  static std::string digest_of(const std::vector<Message>& messages) {
    RecordingDigest d;
    for (const auto& m : messages) d.add(m.topic, m.m);
    EXPECT_EQ(d.message_count(), messages.size());
    return d.hex();
  }

  IdlSchema sat_schema_, rel_schema_, ev_schema_;
  CdrDecoder sat_, rel_, ev_;
  std::vector<Message> messages_;
};

TEST_F(RecordingDigestTest, ArrivalOrderDoesNotMatter) {
  const std::string reference = digest_of(messages_);
  EXPECT_EQ(reference.size(), 64u);
  std::mt19937 rng(12345);
  for (int round = 0; round < 5; ++round) {
    std::vector<Message> shuffled = messages_;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    EXPECT_EQ(digest_of(shuffled), reference) << round;
  }
  std::vector<Message> reversed(messages_.rbegin(), messages_.rend());
  EXPECT_EQ(digest_of(reversed), reference);
}

TEST_F(RecordingDigestTest, OneUlpOrOneCharacterChangesTheHex) {
  const std::string reference = digest_of(messages_);
  std::vector<Message> changed = messages_;
  FieldValue* r = nullptr;
  for (auto& f : changed[15].m.fields)
    if (f.path == "r_eci_m[1]") r = &f;
  ASSERT_NE(r, nullptr);
  r->d = std::nextafter(r->d, 1e300);
  EXPECT_NE(digest_of(changed), reference);

  changed = messages_;
  FieldValue* msg = nullptr;
  for (auto& m : changed)
    if (m.topic == "constellation/Event") {
      for (auto& f : m.m.fields)
        if (f.path == "message") msg = &f;
      break;
    }
  ASSERT_NE(msg, nullptr);
  msg->s.back() ^= 1;
  EXPECT_NE(digest_of(changed), reference);

  // Same messages under another topic name.
  changed = messages_;
  changed[0].topic = "constellation/SatelliteState2";
  EXPECT_NE(digest_of(changed), reference);

  // Duplicates are kept.
  changed = messages_;
  changed.push_back(messages_[5]);
  EXPECT_NE(digest_of(changed), reference);
  EXPECT_EQ(digest_of({}), sha256_hex(""));
}

TEST_F(RecordingDigestTest, ExcludedTopicsStayOut) {
  const IdlSchema ps = IdlSchema::parse(read_text("ProcessStatus.idl"));
  ASSERT_TRUE(ps.digest_excluded());
  ASSERT_TRUE(IdlSchema::parse(read_text("RunControl.idl")).digest_excluded());
  const CdrDecoder decoder(*ps.find_struct("constellation::ProcessStatus"));
  RecordingDigest with_status;
  std::uint64_t wall_clock = 0;
  for (const auto& m : messages_) {
    // A recording interleaves ProcessStatus messages whose contents depend on the wall clock.
    constellation::ProcessStatus p;
    p.name("satellite/sat-1");
    p.wall_s(0.001 * static_cast<double>(++wall_clock));
    EXPECT_FALSE(with_status.add("constellation/ProcessStatus", ps,
                                 roundtrip<constellation::ProcessStatusPubSubType>(decoder, p)));
    const IdlSchema& schema = m.topic == "constellation/Event"           ? ev_schema_
                              : m.topic == "constellation/RelativeState" ? rel_schema_
                                                                         : sat_schema_;
    EXPECT_TRUE(with_status.add(m.topic, schema, m.m));
  }
  EXPECT_EQ(with_status.message_count(), messages_.size());
  EXPECT_EQ(with_status.hex(), digest_of(messages_));
}

// The encoding and order documented in recording_digest.h, rebuilt by hand.
TEST(RecordingDigest, FormatMatchesTheDocumentation) {
  auto u32 = [](std::uint32_t v) {
    std::string s;
    for (int k = 0; k < 4; ++k) s.push_back(static_cast<char>(v >> (8 * k)));
    return s;
  };
  auto u64 = [](std::uint64_t v) {
    std::string s;
    for (int k = 0; k < 8; ++k) s.push_back(static_cast<char>(v >> (8 * k)));
    return s;
  };
  auto str = [&](const std::string& s) { return u32(static_cast<std::uint32_t>(s.size())) + s; };
  auto make = [](std::uint64_t step, const std::string& id, double x, std::int32_t n) {
    DecodedMessage m;
    FieldValue f;
    f.path = "id";
    f.kind = IdlKind::kString;
    f.s = id;
    f.key = true;
    m.fields.push_back(f);
    f = FieldValue();
    f.path = "step";
    f.kind = IdlKind::kUInt64;
    f.u = step;
    m.fields.push_back(f);
    f = FieldValue();
    f.path = "x";
    f.kind = IdlKind::kDouble;
    f.d = x;
    m.fields.push_back(f);
    f = FieldValue();
    f.path = "n";
    f.kind = IdlKind::kInt32;
    f.i = n;
    m.fields.push_back(f);
    f = FieldValue();
    f.path = "e";
    f.kind = IdlKind::kEnum;
    f.s = "B";
    f.enum_value = 1;
    m.fields.push_back(f);
    return m;
  };
  auto canonical = [&](std::uint64_t step, const std::string& id, double x, std::int32_t n) {
    std::uint64_t xb;
    std::memcpy(&xb, &x, 8);
    return str("id") + char(13) + str(id) + str("step") + char(10) + u64(step) + str("x") + char(12) +
           u64(xb) + str("n") + char(7) + u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(n))) +
           str("e") + char(14) + u32(1);
  };
  EXPECT_EQ(RecordingDigest::canonical_bytes(make(256, "b", 1.5, -2)), canonical(256, "b", 1.5, -2));
  EXPECT_EQ(RecordingDigest::canonical_bytes(make(256, "b", 1.5, -2), true), str("id") + char(13) + str("b"));

  // Added out of order: step 256 after step 1 (numerically, not by bytes), key "a" < "b", then contents.
  RecordingDigest d;
  d.add("T", make(256, "b", 1.5, -2));
  d.add("T", make(256, "a", 9.0, 0));
  d.add("T", make(1, "b", 0.5, 3));
  d.add("S", make(7, "z", 0.0, 1));
  d.add("T", make(256, "b", 1.25, -2));
  std::string expected;
  auto append = [&](const std::string& topic, const std::string& bytes) {
    expected += str(topic) + u32(static_cast<std::uint32_t>(bytes.size())) + bytes;
  };
  append("S", canonical(7, "z", 0.0, 1));
  append("T", canonical(1, "b", 0.5, 3));
  append("T", canonical(256, "a", 9.0, 0));
  append("T", canonical(256, "b", 1.25, -2));  // 1.25 < 1.5 in the bytes of x (same sign and exponent)
  append("T", canonical(256, "b", 1.5, -2));
  EXPECT_EQ(d.hex(), sha256_hex(expected));
  EXPECT_EQ(d.message_count(), 5u);
}

// The documented definition, implemented naively, on messages of one topic with different shapes (sequence
// lengths) that tie on step and key.
TEST(RecordingDigest, SameAsNaiveDefinitionWithMixedShapes) {
  const IdlSchema schema = IdlSchema::parse(read_text("AdcsTelemetry.idl"));
  const CdrDecoder decoder(*schema.find_struct("constellation::AdcsTelemetry"));
  std::mt19937 rng(7);
  std::vector<Message> messages;
  for (int k = 0; k < 400; ++k) {
    constellation::AdcsTelemetry a;
    a.sat_id(std::string(1 + rng() % 3, static_cast<char>('a' + rng() % 3)));
    a.step(rng() % 4);
    for (std::uint32_t w = rng() % 4; w > 0; --w)
      a.wheel_momentum_Nms().push_back(static_cast<double>(rng() % 3));
    a.mode(rng() % 2 ? "4-wheel" : "3");
    messages.push_back(
        {rng() % 5 ? "adcs" : "adcs-b", roundtrip<constellation::AdcsTelemetryPubSubType>(decoder, a)});
  }
  struct Row {
    std::string topic;
    std::uint64_t step;
    std::string key, all;
  };
  std::vector<Row> rows;
  for (const auto& m : messages)
    rows.push_back({m.topic, m.m.find("step")->u, RecordingDigest::canonical_bytes(m.m, true),
                    RecordingDigest::canonical_bytes(m.m)});
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return std::tie(a.topic, a.step, a.key, a.all) < std::tie(b.topic, b.step, b.key, b.all);
  });
  std::string stream;
  auto u32 = [](std::size_t v) {
    std::string s;
    for (int k = 0; k < 4; ++k) s.push_back(static_cast<char>(v >> (8 * k)));
    return s;
  };
  for (const auto& r : rows) stream += u32(r.topic.size()) + r.topic + u32(r.all.size()) + r.all;
  EXPECT_EQ(digest_of_messages(messages), sha256_hex(stream));
}

TEST(RecordingDigest, ManyMessages) {
  // Memory and time stay reasonable: 200k SatelliteState-like messages.
  const IdlSchema schema = IdlSchema::parse(read_text("SatelliteState.idl"));
  const CdrDecoder decoder(*schema.find_struct("constellation::SatelliteState"));
  constellation::SatelliteState s;
  RecordingDigest a, b;
  constexpr int kN = 200000;
  std::vector<DecodedMessage> some;
  for (int k = 0; k < kN; ++k) {
    s.sat_id("sat-" + std::to_string(k % 16));
    s.step(static_cast<std::uint64_t>(k / 16));
    s.t_s(k * 0.5);
    const DecodedMessage m = roundtrip<constellation::SatelliteStatePubSubType>(decoder, s);
    a.add("sat", m);
    if (k % 1000 == 0) some.push_back(m);
  }
  for (int k = kN; k-- > 0;) {
    s.sat_id("sat-" + std::to_string(k % 16));
    s.step(static_cast<std::uint64_t>(k / 16));
    s.t_s(k * 0.5);
    b.add("sat", roundtrip<constellation::SatelliteStatePubSubType>(decoder, s));
  }
  EXPECT_EQ(a.message_count(), static_cast<std::uint64_t>(kN));
  EXPECT_EQ(a.hex(), b.hex());
  EXPECT_EQ(a.hex(), a.hex());
  std::printf("canonical bytes of one SatelliteState: %zu\n",
              RecordingDigest::canonical_bytes(some[0]).size());
}

}  // namespace
}  // namespace cs::recording
