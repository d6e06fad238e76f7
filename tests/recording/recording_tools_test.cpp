// The tools' view of a recording: CSV export (columns, units, exact values, growing sequences), the replay
// key hash against the generated getKey, the digest's field exclusion, and RecordingFile on a recording made
// from payloads serialized by the generated types.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "AdcsTelemetryPubSubTypes.h"
#include "EnvironmentModelPubSubTypes.h"
#include "EnvironmentSamplePubSubTypes.h"
#include "RelativeStatePubSubTypes.h"
#include "RunControlPubSubTypes.h"
#include "SatelliteStatePubSubTypes.h"
#include "embedded_idl.h"
#include "generated_payload.h"
#include "recording/csv_export.h"
#include "recording/key_hash.h"
#include "recording/mcap_writer.h"
#include "recording/recording_digest.h"
#include "recording/recording_file.h"

namespace cs::recording {
namespace {

using Bytes = std::vector<std::uint8_t>;

template <typename PubSub, typename T>
Bytes serialize(T& v) {
  return serialize_pubsub<PubSub>(v);
}

template <typename PubSub, typename T>
std::array<std::uint8_t, 16> generated_key(T& v) {
  PubSub ps;
  eprosima::fastrtps::rtps::InstanceHandle_t h;
  EXPECT_TRUE(ps.getKey(&v, &h, false));
  std::array<std::uint8_t, 16> out{};
  for (std::uint8_t i = 0; i < 16; ++i) out[i] = h.value[i];
  return out;
}

const IdlStruct& type_of(const std::string& name, std::vector<std::unique_ptr<IdlSchema>>& keep) {
  keep.push_back(std::make_unique<IdlSchema>(IdlSchema::parse(*idl_text_for_type(name))));
  return *keep.back()->find_struct(name);
}

constellation::SatelliteState state(const std::string& id, std::uint64_t k) {
  constellation::SatelliteState s;
  s.sat_id(id);
  s.step(k);
  s.t_s(static_cast<double>(k) * 0.5);
  s.r_eci_m({6771e3 + 0.1 * static_cast<double>(k), -1.0 / 3.0, 1e-300});
  s.v_eci_m_s({0, 7500.123456789012, -0.0});
  s.q_body_to_eci({1, 0, 0, 0});
  s.mass_kg(26);
  return s;
}

std::string temp(const std::string& name) {
  const auto p =
      std::filesystem::temp_directory_path() / ("cs-rec-tools-" + std::to_string(::getpid()) + name);
  std::filesystem::create_directories(p);
  return p.string();
}

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(KeyHash, EqualsTheGeneratedGetKeyForStringKeys) {
  std::vector<std::unique_ptr<IdlSchema>> keep;
  for (const std::string id : {"a", "chief", "sat-0123456789-abcdefghij-xyz"}) {
    auto s = state(id, 7);
    const Bytes b = serialize<constellation::SatelliteStatePubSubType>(s);
    const auto& t = type_of("constellation::SatelliteState", keep);
    EXPECT_EQ(key_hash(decode_cdr(t, b.data(), b.size())),
              generated_key<constellation::SatelliteStatePubSubType>(s))
        << id;
  }
  constellation::RelativeState r;
  r.chief_id("chief");
  r.deputy_id("deputy-2");
  const Bytes b = serialize<constellation::RelativeStatePubSubType>(r);
  const auto& t = type_of("constellation::RelativeState", keep);
  EXPECT_EQ(key_hash(decode_cdr(t, b.data(), b.size())),
            generated_key<constellation::RelativeStatePubSubType>(r));
  // Two keys in another order are another instance.
  constellation::RelativeState swapped;
  swapped.chief_id("deputy-2");
  swapped.deputy_id("chief");
  const Bytes c = serialize<constellation::RelativeStatePubSubType>(swapped);
  EXPECT_NE(key_hash(decode_cdr(t, c.data(), c.size())), key_hash(decode_cdr(t, b.data(), b.size())));
}

// A small recording: states of two satellites, ADCS telemetry whose wheel sequence grows, one model sample.
std::string make_recording(const std::string& dir) {
  const std::string path = dir + "/r.mcap";
  McapWriterOptions o;
  o.chunk_size_bytes = 512;
  McapWriter w(path, o);
  auto channel = [&](const std::string& type, const std::string& topic) {
    const auto s = w.add_schema(type, "omgidl", *idl_text_for_type(type));
    return w.add_channel(s, topic, "cdr", {{"dds.type_name", type}});
  };
  const auto st = channel("constellation::SatelliteState", "cs/satellite_state");
  const auto ad = channel("constellation::AdcsTelemetry", "cs/adcs_telemetry");
  const auto em = channel("constellation::EnvironmentModel", "cs/environment_model");
  std::uint32_t seq = 0;
  constellation::EnvironmentModel m;
  m.run_id("launch-1");
  m.mu_m3_s2(3.986004418e14);
  Bytes b = serialize<constellation::EnvironmentModelPubSubType>(m);
  w.write_message(em, seq++, 0, 0, b.data(), b.size());
  for (std::uint64_t k = 0; k < 20; ++k) {
    for (const std::string id : {"chief", "deputy"}) {
      auto s = state(id, k);
      b = serialize<constellation::SatelliteStatePubSubType>(s);
      w.write_message(st, seq++, k * 500000000ull, k * 500000000ull, b.data(), b.size());
    }
    constellation::AdcsTelemetry a;
    a.sat_id("chief");
    a.step(k);
    a.mode(k < 10 ? "4-wheel" : "3-wheel, \"degraded\"");
    for (std::uint64_t i = 0; i < (k < 10 ? 3u : 4u); ++i)
      a.wheel_momentum_Nms().push_back(0.001 * static_cast<double>(i + k));
    b = serialize<constellation::AdcsTelemetryPubSubType>(a);
    w.write_message(ad, seq++, k * 500000000ull, k * 500000000ull, b.data(), b.size());
  }
  w.close();
  return path;
}

TEST(CsvExport, ColumnsUnitsValuesAndGrowingSequences) {
  const std::string dir = temp("csv");
  const std::string rec = make_recording(dir);
  const CsvExportResult r = export_csv(rec, dir + "/csv");
  ASSERT_EQ(r.rows_of_topic.at("cs/satellite_state"), 40u);
  ASSERT_EQ(r.rows_of_topic.at("cs/adcs_telemetry"), 20u);
  const auto s = lines(dir + "/csv/" + csv_file_name("cs/satellite_state"));
  ASSERT_EQ(s.size(), 41u);
  EXPECT_EQ(s[0].substr(0, 80),
            std::string("log_time_ns,sat_id,step,t_s (s),r_eci_m[0] (m),r_eci_m[1] (m),r_eci_m[2] (m),v_eci")
                .substr(0, 80));
  // Doubles round-trip exactly.
  std::istringstream row(s[4]);  // header, chief 0, deputy 0, chief 1, deputy 1
  std::vector<std::string> cells;
  for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
  EXPECT_EQ(cells[0], "500000000");
  EXPECT_EQ(cells[1], "deputy");
  EXPECT_EQ(std::stod(cells[4]), 6771e3 + 0.1);
  EXPECT_EQ(std::stod(cells[5]), -1.0 / 3.0);
  EXPECT_EQ(std::stod(cells[6]), 1e-300);
  // The wheel sequence has 4 columns (its longest), empty in the rows with 3 wheels; quoted text stays one
  // cell.
  const auto a = lines(dir + "/csv/" + csv_file_name("cs/adcs_telemetry"));
  EXPECT_NE(a[0].find("wheel_momentum_Nms[3] (N*m*s)"), std::string::npos) << a[0];
  EXPECT_EQ(a[0].find("wheel_momentum_Nms[4]"), std::string::npos) << a[0];
  EXPECT_NE(a[1].find(",,"), std::string::npos) << a[1];
  EXPECT_NE(a[20].find("\"3-wheel, \"\"degraded\"\"\""), std::string::npos) << a[20];
  // Only the topics asked for.
  const CsvExportResult only = export_csv(rec, dir + "/only", {"cs/environment_model"});
  EXPECT_EQ(only.file_of_topic.size(), 1u);
  std::filesystem::remove_all(dir);
}

// A window of environment samples (one message, several steps) is exported a row per step with the sample's
// columns; a grant's sequence of failures (structs without a step) stays in its one row.
TEST(CsvExport, AWindowOfSamplesIsARowPerStep) {
  const std::string dir = temp("csv-window");
  const std::string path = dir + "/w.mcap";
  {
    McapWriter w(path, McapWriterOptions{});
    auto channel = [&](const std::string& type, const std::string& topic) {
      const auto s = w.add_schema(type, "omgidl", *idl_text_for_type(type));
      return w.add_channel(s, topic, "cdr", {{"dds.type_name", type}});
    };
    const auto es = channel("constellation::EnvironmentSampleWindow", "cs/environment_sample");
    const auto rc = channel("constellation::RunControl", "cs/run_control");
    std::uint32_t seq = 0;
    for (const std::uint64_t first : {0ull, 10ull}) {
      constellation::EnvironmentSampleWindow win;
      win.sat_id("a");
      win.step(first);
      for (std::uint64_t k = first; k < std::min<std::uint64_t>(first + 10, 13); ++k) {
        constellation::EnvironmentSample e;
        e.sat_id("a");
        e.step(k);
        e.density_kg_m3(1e-11 * static_cast<double>(k + 1));
        win.samples().push_back(e);
      }
      Bytes b = serialize<constellation::EnvironmentSampleWindowPubSubType>(win);
      w.write_message(es, seq++, first * 1000000000ull, first * 1000000000ull, b.data(), b.size());
    }
    constellation::RunControl g;
    g.failures().resize(2);
    g.failures()[1].sat_id("b");
    Bytes b = serialize<constellation::RunControlPubSubType>(g);
    w.write_message(rc, seq++, 0, 0, b.data(), b.size());
    w.close();
  }
  const CsvExportResult r = export_csv(path, dir + "/csv");
  EXPECT_EQ(r.rows_of_topic.at("cs/environment_sample"), 13u);
  const auto s = lines(dir + "/csv/" + csv_file_name("cs/environment_sample"));
  ASSERT_EQ(s.size(), 14u);
  EXPECT_EQ(s[0].substr(0, 42), "log_time_ns,sat_id,step,t_s (s),density_kg");
  EXPECT_EQ(s[0].find("samples"), std::string::npos) << s[0];
  std::vector<std::string> cells;
  std::istringstream row(s[12]);  // step 11: the second window's second sample, at that window's log time
  for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
  ASSERT_GE(cells.size(), 5u);
  EXPECT_EQ(cells[0], "10000000000");
  EXPECT_EQ(cells[1], "a");
  EXPECT_EQ(cells[2], "11");
  EXPECT_EQ(std::stod(cells[4]), 12e-11);
  EXPECT_EQ(r.rows_of_topic.at("cs/run_control"), 1u);
  const auto g = lines(dir + "/csv/" + csv_file_name("cs/run_control"));
  EXPECT_NE(g[0].find("failures[1].sat_id"), std::string::npos) << g[0];
  std::filesystem::remove_all(dir);
}

TEST(RecordingDigest, LaunchIdFieldsAreLeftOut) {
  std::vector<std::unique_ptr<IdlSchema>> keep;
  const auto& t = type_of("constellation::EnvironmentModel", keep);
  EXPECT_EQ(digest_excluded_fields(t), std::set<std::string>{"run_id"});
  constellation::EnvironmentModel a, b;
  a.run_id("launch-1");
  b.run_id("launch-2");
  const Bytes ba = serialize<constellation::EnvironmentModelPubSubType>(a);
  const Bytes bb = serialize<constellation::EnvironmentModelPubSubType>(b);
  RecordingDigest da, db, raw_a, raw_b;
  const auto ex = digest_excluded_fields(t);
  da.add("cs/environment_model", without_fields(decode_cdr(t, ba.data(), ba.size()), ex));
  db.add("cs/environment_model", without_fields(decode_cdr(t, bb.data(), bb.size()), ex));
  raw_a.add("cs/environment_model", decode_cdr(t, ba.data(), ba.size()));
  raw_b.add("cs/environment_model", decode_cdr(t, bb.data(), bb.size()));
  EXPECT_EQ(da.hex(), db.hex());
  EXPECT_NE(raw_a.hex(), raw_b.hex());
}

TEST(RecordingFile, TypesChannelsAndDecodesEveryMessage) {
  const std::string dir = temp("file");
  RecordingFile f(make_recording(dir));
  std::map<std::string, int> n;
  const McapReadReport r =
      f.for_each([&](const ChannelType& t, const McapMessageView&, const DecodedMessage* d) {
        ASSERT_NE(d, nullptr) << t.problem;
        ++n[t.channel->topic];
        if (t.channel->topic == "cs/satellite_state") {
          EXPECT_EQ(d->find("mass_kg")->d, 26.0);
        }
      });
  EXPECT_TRUE(r.has_footer);
  EXPECT_EQ(n["cs/satellite_state"], 40);
  EXPECT_EQ(n["cs/environment_model"], 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cs::recording
