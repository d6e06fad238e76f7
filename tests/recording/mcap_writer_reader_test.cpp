// Unit tests of the MCAP writer and reader (common/recording/mcap_*): round trips of every record type for
// each chunk compression, the byte layout checked against the MCAP specification's field orders by parsing
// the raw file ("Records", "Serialization"), the summary's offsets and CRCs recomputed with zlib, crash
// tolerance (a copy of the open file, a writer killed with SIGKILL, a file cut at every byte) and corruption
// detection.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "recording/mcap_reader.h"
#include "recording/mcap_writer.h"

namespace cs::recording {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    dir_ = fs::temp_directory_path() / ("mcap_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

 private:
  fs::path dir_;
};

Bytes read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const Bytes& b, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}
void write_bytes(const std::string& path, const Bytes& b) { write_bytes(path, b, b.size()); }

std::uint64_t le(const Bytes& b, std::size_t off, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b.at(off + i)) << (8 * i);
  return v;
}
std::uint64_t le64(const Bytes& b, std::size_t off) { return le(b, off, 8); }
std::uint32_t le32(const Bytes& b, std::size_t off) { return static_cast<std::uint32_t>(le(b, off, 4)); }
std::uint16_t le16(const Bytes& b, std::size_t off) { return static_cast<std::uint16_t>(le(b, off, 2)); }
std::string str_at(const Bytes& b, std::size_t off) {  // MCAP String at off
  const std::uint32_t n = le32(b, off);
  return std::string(b.begin() + off + 4, b.begin() + off + 4 + n);
}

struct RawRecord {
  std::uint64_t offset = 0;  // of the opcode
  std::uint8_t op = 0;
  std::uint64_t len = 0;  // content length
  std::uint64_t content() const { return offset + 9; }
  std::uint64_t end() const { return offset + 9 + len; }
};

// Records laid end to end in [begin, end) of b; stops at the first one that does not fit.
std::vector<RawRecord> scan_records(const Bytes& b, std::uint64_t begin, std::uint64_t end) {
  std::vector<RawRecord> out;
  std::uint64_t pos = begin;
  while (pos + 9 <= end) {
    RawRecord r{pos, b[pos], le64(b, pos + 1)};
    if (r.len > end - pos - 9) break;
    out.push_back(r);
    pos = r.end();
  }
  return out;
}

struct Msg {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  Bytes data;
  bool operator==(const Msg& o) const {
    return channel == o.channel && sequence == o.sequence && log_time == o.log_time &&
           publish_time == o.publish_time && data == o.data;
  }
};

struct ReadResult {
  McapReadReport report;
  std::vector<Msg> msgs;
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<McapMetadata> metadata;
};

ReadResult read_mcap(const std::string& path) {
  McapReader reader(path);
  ReadResult r;
  r.report = reader.read([&](const McapMessageView& v) {
    r.msgs.push_back(
        Msg{v.channel_id, v.sequence, v.log_time_ns, v.publish_time_ns, Bytes(v.data, v.data + v.size)});
  });
  r.schemas = reader.schemas();
  r.channels = reader.channels();
  r.metadata = reader.metadata();
  return r;
}

constexpr char kBinarySchema[] = "module cs {\0\x01\xff struct T { long x; }; };";

// What write_sample() wrote.
struct Sample {
  std::string profile = "x-constellation-test";
  std::string library = "mcap-test-writer 1.0";
  std::vector<McapSchema> schemas;
  std::vector<McapChannel> channels;
  std::vector<Msg> msgs;
  std::vector<McapMetadata> metadata;
  std::map<std::uint16_t, std::uint64_t> counts;  // writer's channel_message_counts()
  std::uint64_t message_count = 0;                // writer's message_count()
  std::uint64_t bytes_written = 0;
};

// Two schemas (one with binary data, one empty), three channels (one without schema, added while a chunk is
// open), `n` messages with random payloads (some empty, one larger than the chunk size) on out-of-order log
// times, a Metadata record mid-way and one after most messages.
Sample write_sample(const std::string& path, McapCompression compression, std::size_t chunk_size,
                    int n = 120) {
  Sample s;
  McapWriterOptions o;
  o.profile = s.profile;
  o.library = s.library;
  o.chunk_size_bytes = chunk_size;
  o.compression = compression;
  McapWriter w(path, o);
  auto schema = [&](const std::string& name, const std::string& enc, const std::string& data) {
    const std::uint16_t id = w.add_schema(name, enc, data);
    s.schemas.push_back(McapSchema{id, name, enc, data});
    return id;
  };
  auto channel = [&](std::uint16_t sid, const std::string& topic, const std::string& enc,
                     const std::map<std::string, std::string>& md) {
    const std::uint16_t id = w.add_channel(sid, topic, enc, md);
    s.channels.push_back(McapChannel{id, sid, topic, enc, md});
    return id;
  };
  auto metadata = [&](const std::string& name, const std::map<std::string, std::string>& e) {
    w.add_metadata(name, e);
    s.metadata.push_back(McapMetadata{name, e});
  };
  const std::uint16_t s1 =
      schema("cs::msg::Telemetry", "ros2idl", std::string(kBinarySchema, sizeof(kBinarySchema) - 1));
  const std::uint16_t s2 = schema("cs::msg::Empty", "", "");
  std::vector<std::uint16_t> chans;
  chans.push_back(channel(s1, "/sat1/telemetry", "cdr", {{"qos", "reliable"}, {"satellite", "sat1"}}));
  chans.push_back(channel(s2, "/sat2/telemetry", "cdr", {}));

  std::mt19937 rng(12345);
  for (int i = 0; i < n; ++i) {
    if (i == n / 3) chans.push_back(channel(0, "/events", "json", {{"empty", ""}}));
    if (i == n / 2) metadata("run", {{"run_id", "abc"}, {"seed", "42"}});
    if (i == n - 3) metadata("end", {{"status", "ok"}});
    Msg m;
    m.channel = chans[static_cast<std::size_t>(i) % chans.size()];
    m.sequence = static_cast<std::uint32_t>(i * 3 + 1);
    m.log_time = 1'000'000 + static_cast<std::uint64_t>(i) * 1000 - (i % 4 == 1 ? 1500 : 0);
    m.publish_time = m.log_time - 7;
    std::size_t size = rng() % 120;
    if (i % 17 == 5) size = 0;
    if (i == 2 * n / 3) size = 3 * chunk_size + 17;
    m.data.resize(size);
    for (auto& byte : m.data) byte = static_cast<std::uint8_t>(rng() % 7 == 0 ? 0 : rng());  // compressible
    w.write_message(m.channel, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
    s.msgs.push_back(std::move(m));
  }
  w.close();
  s.counts = w.channel_message_counts();
  s.message_count = w.message_count();
  s.bytes_written = w.bytes_written();
  return s;
}

const char* compression_string(McapCompression c) {
  return c == McapCompression::kZstd ? "zstd" : c == McapCompression::kLz4 ? "lz4" : "";
}
std::string compression_label(McapCompression c) {
  return c == McapCompression::kZstd ? "Zstd" : c == McapCompression::kLz4 ? "Lz4" : "None";
}

std::uint32_t zcrc(const Bytes& b, std::uint64_t begin, std::uint64_t end) {
  return static_cast<std::uint32_t>(
      ::crc32(::crc32(0, nullptr, 0), b.data() + begin, static_cast<uInt>(end - begin)));
}

void expect_same_contents(const Sample& s, const ReadResult& r) {
  EXPECT_EQ(r.report.profile, s.profile);
  EXPECT_EQ(r.report.library, s.library);
  ASSERT_EQ(r.schemas.size(), s.schemas.size());
  for (const auto& want : s.schemas) {
    ASSERT_TRUE(r.schemas.count(want.id)) << want.id;
    const McapSchema& got = r.schemas.at(want.id);
    EXPECT_EQ(got.id, want.id);
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.encoding, want.encoding);
    EXPECT_EQ(got.data, want.data);
  }
  ASSERT_EQ(r.channels.size(), s.channels.size());
  for (const auto& want : s.channels) {
    ASSERT_TRUE(r.channels.count(want.id)) << want.id;
    const McapChannel& got = r.channels.at(want.id);
    EXPECT_EQ(got.schema_id, want.schema_id);
    EXPECT_EQ(got.topic, want.topic);
    EXPECT_EQ(got.message_encoding, want.message_encoding);
    EXPECT_EQ(got.metadata, want.metadata);
  }
  ASSERT_EQ(r.metadata.size(), s.metadata.size());
  for (std::size_t i = 0; i < s.metadata.size(); ++i) {
    EXPECT_EQ(r.metadata[i].name, s.metadata[i].name);
    EXPECT_EQ(r.metadata[i].entries, s.metadata[i].entries);
  }
  ASSERT_EQ(r.msgs.size(), s.msgs.size());
  for (std::size_t i = 0; i < s.msgs.size(); ++i) EXPECT_TRUE(r.msgs[i] == s.msgs[i]) << "message " << i;
}

// Per Chunk record in the data section: its record and the number of Message Index entries after it.
struct RawChunk {
  RawRecord rec;
  std::uint64_t indexed_messages = 0;
};
std::vector<RawChunk> raw_chunks(const Bytes& b) {
  std::vector<RawChunk> out;
  for (const RawRecord& r : scan_records(b, 8, b.size())) {
    if (r.op == 0x06) out.push_back({r, 0});
    if (r.op == 0x07 && !out.empty()) out.back().indexed_messages += le32(b, r.content() + 2) / 16;
    if (r.op == 0x0F) break;
  }
  return out;
}

// ---- Round trip -------------------------------------------------------------------------------------------

class McapRoundTrip : public ::testing::TestWithParam<std::tuple<McapCompression, std::size_t>> {};

TEST_P(McapRoundTrip, EveryRecordTypeSurvives) {
  const auto [compression, chunk_size] = GetParam();
  TempDir tmp;
  const std::string path = tmp.file("a.mcap");
  const Sample s = write_sample(path, compression, chunk_size);
  const Bytes b = read_bytes(path);
  EXPECT_EQ(s.bytes_written, b.size());

  const ReadResult r = read_mcap(path);
  expect_same_contents(s, r);
  EXPECT_TRUE(r.report.has_data_end);
  EXPECT_TRUE(r.report.has_summary);
  EXPECT_TRUE(r.report.has_footer);
  EXPECT_FALSE(r.report.truncated) << r.report.truncation_detail;
  EXPECT_EQ(r.report.valid_bytes, b.size());
  EXPECT_EQ(r.report.messages, s.msgs.size());

  const std::vector<RawChunk> chunks = raw_chunks(b);
  EXPECT_EQ(r.report.chunks, chunks.size());
  if (chunk_size < 1000) {
    EXPECT_GT(chunks.size(), 20u);
  } else {
    EXPECT_EQ(chunks.size(), 4u);  // split only by the two Metadata records and the 3 MiB message
  }
  for (const RawChunk& c : chunks) {
    EXPECT_EQ(str_at(b, c.rec.content() + 28), compression_string(compression));
    EXPECT_GT(c.indexed_messages, 0u);
  }
  // Nothing but messages inside chunks: Schema and Channel records are all at top level.
  std::size_t top_schemas = 0, top_channels = 0;
  for (const RawRecord& rec : scan_records(b, 8, b.size())) {
    if (rec.op == 0x0F) break;
    top_schemas += rec.op == 0x03;
    top_channels += rec.op == 0x04;
    EXPECT_NE(rec.op, 0x05) << "message outside a chunk at " << rec.offset;
  }
  EXPECT_EQ(top_schemas, s.schemas.size());
  EXPECT_EQ(top_channels, s.channels.size());
}

INSTANTIATE_TEST_SUITE_P(McapCompressions, McapRoundTrip,
                         ::testing::Combine(::testing::Values(McapCompression::kNone, McapCompression::kZstd,
                                                              McapCompression::kLz4),
                                            ::testing::Values(std::size_t{256}, std::size_t{1} << 20)),
                         [](const auto& info) {
                           return compression_label(std::get<0>(info.param)) + "_chunk" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(McapRoundTripSingle, MessageLargerThanChunkGetsItsOwnChunk) {
  TempDir tmp;
  const std::string path = tmp.file("big.mcap");
  McapWriterOptions o;
  o.chunk_size_bytes = 1000;
  Bytes big(50'000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<std::uint8_t>(i * 7919 % 251);
  {
    McapWriter w(path, o);
    const std::uint16_t ch = w.add_channel(0, "/big", "raw", {});
    const std::uint8_t small[3] = {1, 2, 3};
    w.write_message(ch, 1, 10, 10, small, 3);
    w.write_message(ch, 2, 20, 20, big.data(), big.size());  // closes the chunk holding both
    w.write_message(ch, 3, 30, 30, big.data(), big.size());  // a chunk of its own
    w.write_message(ch, 4, 40, 40, small, 3);                // left open, closed by close()
  }
  const ReadResult r = read_mcap(path);
  ASSERT_EQ(r.msgs.size(), 4u);
  EXPECT_EQ(r.msgs[1].data, big);
  EXPECT_EQ(r.msgs[2].data, big);
  EXPECT_EQ(r.msgs[3].sequence, 4u);
  const std::vector<RawChunk> chunks = raw_chunks(read_bytes(path));
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(chunks[0].indexed_messages, 2u);
  EXPECT_EQ(chunks[1].indexed_messages, 1u);
  EXPECT_EQ(chunks[2].indexed_messages, 1u);
}

TEST(McapRoundTripSingle, EmptyRecordingIsValid) {
  TempDir tmp;
  const std::string path = tmp.file("empty.mcap");
  { McapWriter w(path); }  // destructor closes
  const ReadResult r = read_mcap(path);
  EXPECT_TRUE(r.msgs.empty());
  EXPECT_TRUE(r.report.has_footer);
  EXPECT_FALSE(r.report.truncated);
  EXPECT_EQ(r.report.library, "constellation-recorder");
  EXPECT_EQ(r.report.profile, "");
  ASSERT_TRUE(r.report.statistics.has_value());
  EXPECT_EQ(r.report.statistics->message_count, 0u);
  EXPECT_EQ(r.report.statistics->chunk_count, 0u);
  EXPECT_EQ(r.report.statistics->message_start_time, 0u);
  EXPECT_EQ(r.report.statistics->message_end_time, 0u);
  EXPECT_TRUE(r.report.statistics->channel_message_counts.empty());
}

// ---- Writer API
// ---------------------------------------------------------------------------------------------

TEST(McapWriterApi, IdsCountsErrorsAndIdempotentClose) {
  TempDir tmp;
  const std::string path = tmp.file("api.mcap");
  McapWriter w(path, McapWriterOptions{});
  EXPECT_EQ(w.add_schema("a", "x", "1"), 1);
  EXPECT_EQ(w.add_schema("b", "x", "2"), 2);
  EXPECT_EQ(w.add_channel(2, "/t1", "cdr", {}), 1);
  EXPECT_EQ(w.add_channel(0, "/t2", "json", {}), 2);
  EXPECT_THROW(w.add_channel(3, "/t3", "cdr", {}), std::invalid_argument);
  const std::uint8_t d[2] = {9, 8};
  EXPECT_THROW(w.write_message(3, 0, 1, 1, d, 2), std::invalid_argument);
  EXPECT_THROW(w.write_message(0, 0, 1, 1, d, 2), std::invalid_argument);
  w.write_message(1, 0, 5, 5, d, 2);
  w.write_message(1, 1, 6, 6, d, 2);
  w.write_message(2, 2, 4, 4, nullptr, 0);
  EXPECT_EQ(w.message_count(), 3u);
  EXPECT_EQ(w.channel_message_counts(), (std::map<std::uint16_t, std::uint64_t>{{1, 2}, {2, 1}}));
  // Everything outside chunks is on disk already: the file size equals the offset after flush_chunk().
  w.flush_chunk();
  EXPECT_EQ(read_bytes(path).size(), w.bytes_written());
  w.close();
  const std::uint64_t size = w.bytes_written();
  EXPECT_EQ(read_bytes(path).size(), size);
  w.close();
  EXPECT_EQ(w.bytes_written(), size);
  EXPECT_THROW(w.write_message(1, 0, 1, 1, d, 2), std::logic_error);
  const ReadResult r = read_mcap(path);
  ASSERT_TRUE(r.report.statistics.has_value());
  EXPECT_EQ(r.report.statistics->message_start_time, 4u);
  EXPECT_EQ(r.report.statistics->message_end_time, 6u);
}

TEST(McapWriterApi, UncreatableFileNamesThePath) {
  const std::string path = "/nonexistent-dir-for-mcap-test/x.mcap";
  try {
    McapWriter w(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// ---- Summary and byte layout
// ---------------------------------------------------------------------------------

class McapLayout : public ::testing::TestWithParam<McapCompression> {};

TEST_P(McapLayout, StatisticsMatchWhatWasWritten) {
  TempDir tmp;
  const std::string path = tmp.file("s.mcap");
  const Sample s = write_sample(path, GetParam(), 256);
  const ReadResult r = read_mcap(path);
  ASSERT_TRUE(r.report.statistics.has_value());
  const McapStatistics& st = *r.report.statistics;
  EXPECT_EQ(st.message_count, s.msgs.size());
  EXPECT_EQ(st.message_count, s.message_count);
  EXPECT_EQ(st.schema_count, s.schemas.size());
  EXPECT_EQ(st.channel_count, s.channels.size());
  EXPECT_EQ(st.attachment_count, 0u);
  EXPECT_EQ(st.metadata_count, s.metadata.size());
  EXPECT_EQ(st.chunk_count, raw_chunks(read_bytes(path)).size());
  EXPECT_EQ(st.chunk_count, r.report.chunks);
  std::map<std::uint16_t, std::uint64_t> counted;
  std::uint64_t lo = ~std::uint64_t{0}, hi = 0;
  for (const Msg& m : s.msgs) {
    ++counted[m.channel];
    lo = std::min(lo, m.log_time);
    hi = std::max(hi, m.log_time);
  }
  EXPECT_EQ(st.channel_message_counts, counted);
  EXPECT_EQ(st.channel_message_counts, s.counts);
  EXPECT_EQ(st.message_start_time, lo);
  EXPECT_EQ(st.message_end_time, hi);
}

// The summary-only read gives what the full read gives (schemas, channels, statistics, counts), for a closed
// file; a file cut anywhere before its end has no summary to read (nullopt: the caller reads it through).
TEST_P(McapLayout, SummaryReadEqualsTheFullRead) {
  TempDir tmp;
  const std::string path = tmp.file("s.mcap"), cut_path = tmp.file("cut.mcap");
  const Sample s = write_sample(path, GetParam(), 256);
  const ReadResult full = read_mcap(path);
  McapReader reader(path);
  const std::optional<McapReadReport> r = reader.read_summary();
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->statistics.has_value());
  EXPECT_EQ(r->statistics->channel_message_counts, s.counts);
  EXPECT_EQ(r->statistics->message_count, full.report.statistics->message_count);
  EXPECT_EQ(r->messages, full.report.messages);
  EXPECT_EQ(r->chunks, full.report.chunks);
  EXPECT_TRUE(r->has_summary && r->has_footer && !r->truncated);
  EXPECT_EQ(reader.channels().size(), s.channels.size());
  EXPECT_EQ(reader.schemas().size(), s.schemas.size());
  for (const auto& [id, ch] : reader.channels()) EXPECT_EQ(ch.topic, full.channels.at(id).topic) << id;
  const Bytes b = read_bytes(path);
  for (std::size_t cut : {b.size() - 1, b.size() - 8, b.size() / 2, std::size_t{100}}) {
    write_bytes(cut_path, b, cut);
    McapReader cut_reader(cut_path);
    EXPECT_FALSE(cut_reader.read_summary().has_value()) << "cut at " << cut;
  }
}

// Parses the raw bytes (independently of McapReader) and checks every offset, length and CRC of the summary.
TEST_P(McapLayout, FooterSummaryOffsetsIndexesAndCrcs) {
  TempDir tmp;
  const std::string path = tmp.file("l.mcap");
  const Sample s = write_sample(path, GetParam(), 256);
  const Bytes b = read_bytes(path);
  const Bytes magic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  ASSERT_GT(b.size(), 8u + 29u + 8u);
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), b.begin()));
  EXPECT_TRUE(std::equal(magic.begin(), magic.end(), b.end() - 8));

  // The whole file is one run of records from offset 8 up to the closing magic, ending with the Footer.
  const std::vector<RawRecord> all = scan_records(b, 8, b.size() - 8);
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.back().end(), b.size() - 8);
  EXPECT_EQ(all.front().op, 0x01);
  const RawRecord footer = all.back();
  ASSERT_EQ(footer.op, 0x02);
  ASSERT_EQ(footer.len, 20u);
  const std::uint64_t summary_start = le64(b, footer.content());
  const std::uint64_t summary_offset_start = le64(b, footer.content() + 8);
  const std::uint32_t summary_crc = le32(b, footer.content() + 16);

  // Data End is the record just before the summary; its CRC covers the magic through the last data record.
  const auto de = std::find_if(all.begin(), all.end(), [](const RawRecord& r) { return r.op == 0x0F; });
  ASSERT_NE(de, all.end());
  EXPECT_EQ(de->len, 4u);
  EXPECT_EQ(de->end(), summary_start);
  EXPECT_EQ(le32(b, de->content()), zcrc(b, 0, de->offset));
  EXPECT_NE(le32(b, de->content()), 0u);
  // Summary CRC: summary start through the Footer's summary_offset_start field.
  EXPECT_EQ(summary_crc, zcrc(b, summary_start, footer.content() + 16));

  // Summary Offset records: contiguous groups covering the summary exactly, one opcode each.
  const std::vector<RawRecord> offsets = scan_records(b, summary_offset_start, footer.offset);
  ASSERT_FALSE(offsets.empty());
  EXPECT_EQ(offsets.back().end(), footer.offset);
  std::uint64_t expect_start = summary_start;
  std::set<std::uint8_t> group_ops;
  std::map<std::uint8_t, std::vector<RawRecord>> groups;
  for (const RawRecord& so : offsets) {
    ASSERT_EQ(so.op, 0x0E);
    ASSERT_EQ(so.len, 17u);
    const std::uint8_t op = b[so.content()];
    const std::uint64_t start = le64(b, so.content() + 1), length = le64(b, so.content() + 9);
    EXPECT_EQ(start, expect_start);
    EXPECT_TRUE(group_ops.insert(op).second) << "opcode " << int(op) << " in two groups";
    const std::vector<RawRecord> recs = scan_records(b, start, start + length);
    ASSERT_FALSE(recs.empty());
    EXPECT_EQ(recs.back().end(), start + length);
    for (const RawRecord& r : recs) EXPECT_EQ(r.op, op) << "at " << r.offset;
    groups[op] = recs;
    expect_start = start + length;
  }
  EXPECT_EQ(expect_start, summary_offset_start);
  EXPECT_EQ(group_ops, (std::set<std::uint8_t>{0x03, 0x04, 0x08, 0x0B, 0x0D}));

  // Schema and Channel copies in the summary are byte-identical to the data-section records.
  for (std::uint8_t op : {std::uint8_t{0x03}, std::uint8_t{0x04}}) {
    std::vector<Bytes> data_copies, summary_copies;
    for (const RawRecord& r : all)
      if (r.op == op && r.offset < de->offset)
        data_copies.emplace_back(b.begin() + r.offset, b.begin() + r.end());
    for (const RawRecord& r : groups[op])
      summary_copies.emplace_back(b.begin() + r.offset, b.begin() + r.end());
    EXPECT_EQ(data_copies, summary_copies) << "opcode " << int(op);
  }

  // Chunk Index: one per Chunk record, pointing at it and at the Message Index records right after it.
  std::vector<std::uint64_t> chunk_offsets;
  for (const RawRecord& r : all)
    if (r.op == 0x06) chunk_offsets.push_back(r.offset);
  ASSERT_EQ(groups[0x08].size(), chunk_offsets.size());
  std::uint64_t indexed_total = 0;
  for (std::size_t i = 0; i < groups[0x08].size(); ++i) {
    std::size_t p = groups[0x08][i].content();
    const std::uint64_t start_time = le64(b, p), end_time = le64(b, p + 8);
    const std::uint64_t chunk_start = le64(b, p + 16), chunk_length = le64(b, p + 24);
    p += 32;
    const std::uint32_t map_len = le32(b, p);
    ASSERT_EQ(map_len % 10, 0u);
    std::map<std::uint16_t, std::uint64_t> mi_offsets;
    for (std::size_t q = p + 4; q < p + 4 + map_len; q += 10) mi_offsets[le16(b, q)] = le64(b, q + 2);
    p += 4 + map_len;
    const std::uint64_t mi_length = le64(b, p);
    const std::string compression = str_at(b, p + 8);
    p += 8 + 4 + compression.size();
    const std::uint64_t compressed_size = le64(b, p), uncompressed_size = le64(b, p + 8);
    EXPECT_EQ(p + 16, groups[0x08][i].end());

    EXPECT_EQ(chunk_start, chunk_offsets[i]);
    ASSERT_EQ(b[chunk_start], 0x06);
    EXPECT_EQ(chunk_length, 9 + le64(b, chunk_start + 1));
    const std::size_t c = chunk_start + 9;  // the Chunk record's own fields
    EXPECT_EQ(le64(b, c), start_time);
    EXPECT_EQ(le64(b, c + 8), end_time);
    EXPECT_LE(start_time, end_time);
    EXPECT_EQ(le64(b, c + 16), uncompressed_size);
    EXPECT_EQ(str_at(b, c + 28), compression);
    EXPECT_EQ(compression, compression_string(GetParam()));
    const std::size_t records_len_at = c + 28 + 4 + compression.size();
    EXPECT_EQ(le64(b, records_len_at), compressed_size);
    EXPECT_EQ(records_len_at + 8 + compressed_size, chunk_start + chunk_length);

    // The Message Index records directly follow the chunk and fill message_index_length exactly.
    const std::vector<RawRecord> mis =
        scan_records(b, chunk_start + chunk_length, chunk_start + chunk_length + mi_length);
    ASSERT_FALSE(mis.empty());
    EXPECT_EQ(mis.back().end(), chunk_start + chunk_length + mi_length);
    EXPECT_NE(b[chunk_start + chunk_length + mi_length], 0x07);
    ASSERT_EQ(mis.size(), mi_offsets.size());
    for (const RawRecord& mi : mis) {
      ASSERT_EQ(mi.op, 0x07);
      const std::uint16_t ch = le16(b, mi.content());
      ASSERT_TRUE(mi_offsets.count(ch));
      EXPECT_EQ(mi_offsets[ch], mi.offset);
      const std::uint32_t n = le32(b, mi.content() + 2);
      EXPECT_EQ(mi.len, 2u + 4u + n);
      indexed_total += n / 16;
    }
  }
  EXPECT_EQ(indexed_total, s.msgs.size());

  // Metadata Index: points at each Metadata record, with its full length and name.
  std::vector<RawRecord> metas;
  for (const RawRecord& r : all)
    if (r.op == 0x0C) metas.push_back(r);
  ASSERT_EQ(groups[0x0D].size(), metas.size());
  ASSERT_EQ(metas.size(), s.metadata.size());
  for (std::size_t i = 0; i < metas.size(); ++i) {
    const std::size_t p = groups[0x0D][i].content();
    EXPECT_EQ(le64(b, p), metas[i].offset);
    EXPECT_EQ(le64(b, p + 8), metas[i].end() - metas[i].offset);
    EXPECT_EQ(str_at(b, p + 16), s.metadata[i].name);
    EXPECT_EQ(str_at(b, metas[i].content()), s.metadata[i].name);
  }

  // Statistics, parsed by hand: field order message_count u64, schema_count u16, channel/attachment/metadata/
  // chunk counts u32, start/end u64, Map<u16,u64>.
  ASSERT_EQ(groups[0x0B].size(), 1u);
  const std::size_t p = groups[0x0B][0].content();
  EXPECT_EQ(le64(b, p), s.msgs.size());
  EXPECT_EQ(le16(b, p + 8), s.schemas.size());
  EXPECT_EQ(le32(b, p + 10), s.channels.size());
  EXPECT_EQ(le32(b, p + 14), 0u);
  EXPECT_EQ(le32(b, p + 18), s.metadata.size());
  EXPECT_EQ(le32(b, p + 22), chunk_offsets.size());
  EXPECT_EQ(le32(b, p + 42), s.counts.size() * 10);
  std::map<std::uint16_t, std::uint64_t> counts;
  for (std::size_t q = p + 46; q < p + 46 + s.counts.size() * 10; q += 10)
    counts[le16(b, q)] = le64(b, q + 2);
  EXPECT_EQ(counts, s.counts);
}

INSTANTIATE_TEST_SUITE_P(McapCompressions, McapLayout,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd,
                                           McapCompression::kLz4),
                         [](const auto& info) { return compression_label(info.param); });

// Uncompressed chunks: every Message Index entry points at the Message record with that channel and log time,
// entries are sorted by log time, chunk start/end times are the min/max, and uncompressed_crc is right.
TEST(McapLayoutRaw, MessageIndexEntriesPointAtMessages) {
  TempDir tmp;
  const std::string path = tmp.file("mi.mcap");
  const Sample s = write_sample(path, McapCompression::kNone, 256);
  const Bytes b = read_bytes(path);
  std::size_t checked = 0;
  for (const RawChunk& c : raw_chunks(b)) {
    const std::size_t f = c.rec.content();
    ASSERT_EQ(le32(b, f + 28), 0u);  // compression ""
    const std::uint64_t records_size = le64(b, f + 32);
    const std::uint64_t r0 = f + 40;
    EXPECT_EQ(le64(b, f + 16), records_size);
    EXPECT_EQ(le32(b, f + 24), zcrc(b, r0, r0 + records_size));
    std::map<std::uint16_t, std::set<std::uint64_t>> msg_offsets;
    std::uint64_t lo = ~std::uint64_t{0}, hi = 0;
    for (const RawRecord& m : scan_records(b, r0, r0 + records_size)) {
      ASSERT_EQ(m.op, 0x05);
      msg_offsets[le16(b, m.content())].insert(m.offset - r0);
      lo = std::min(lo, le64(b, m.content() + 6));
      hi = std::max(hi, le64(b, m.content() + 6));
    }
    EXPECT_EQ(le64(b, f), lo);
    EXPECT_EQ(le64(b, f + 8), hi);
    for (const RawRecord& mi : scan_records(b, c.rec.end(), b.size())) {
      if (mi.op != 0x07) break;
      const std::uint16_t ch = le16(b, mi.content());
      const std::uint32_t n = le32(b, mi.content() + 2);
      std::set<std::uint64_t> seen;
      std::uint64_t prev_time = 0;
      for (std::size_t q = mi.content() + 6; q < mi.content() + 6 + n; q += 16) {
        const std::uint64_t t = le64(b, q), off = le64(b, q + 8);
        EXPECT_GE(t, prev_time);
        prev_time = t;
        ASSERT_LT(off, records_size);
        EXPECT_EQ(b[r0 + off], 0x05);
        EXPECT_EQ(le16(b, r0 + off + 9), ch);
        EXPECT_EQ(le64(b, r0 + off + 9 + 6), t);
        seen.insert(off);
        ++checked;
      }
      EXPECT_EQ(seen, msg_offsets[ch]) << "channel " << ch;
      msg_offsets.erase(ch);
    }
    EXPECT_TRUE(msg_offsets.empty()) << "a channel in the chunk has no Message Index";
  }
  EXPECT_EQ(checked, s.msgs.size());
}

// The first records, byte for byte, built from the specification tables by hand.
TEST(McapLayoutRaw, HeaderSchemaChannelMessageBytesFollowSpecFieldOrder) {
  TempDir tmp;
  const std::string path = tmp.file("g.mcap");
  McapWriterOptions o;
  o.profile = "x-p";
  o.library = "lib";
  o.compression = McapCompression::kNone;
  {
    McapWriter w(path, o);
    w.add_schema("S", "enc", std::string("\x01\x02", 2));
    w.add_channel(1, "/t", "cdr", {{"k", "v"}});
    const std::uint8_t payload[3] = {0xAA, 0xBB, 0xCC};
    w.write_message(1, 7, 0x0102030405060708ull, 0x1112131415161718ull, payload, 3);
  }
  Bytes want = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  auto u = [&](std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) want.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  auto s = [&](const std::string& x) {
    u(x.size(), 4);
    want.insert(want.end(), x.begin(), x.end());
  };
  want.push_back(0x01), u(4 + 3 + 4 + 3, 8), s("x-p"), s("lib");                        // Header
  want.push_back(0x03), u(2 + 5 + 7 + 6, 8), u(1, 2), s("S"), s("enc"), s("\x01\x02");  // Schema
  want.push_back(0x04), u(2 + 2 + 6 + 7 + 14, 8), u(1, 2), u(1, 2), s("/t"), s("cdr"), u(10, 4), s("k"),
      s("v");
  const std::size_t chunk_at = want.size();
  const std::uint64_t msg_len = 2 + 4 + 8 + 8 + 3;
  want.push_back(0x06), u(8 + 8 + 8 + 4 + 4 + 8 + 9 + msg_len, 8);  // Chunk
  u(0x0102030405060708ull, 8), u(0x0102030405060708ull, 8), u(9 + msg_len, 8);
  const std::size_t crc_at = want.size();
  u(0, 4), s(""), u(9 + msg_len, 8);
  const std::size_t records_at = want.size();
  want.push_back(0x05), u(msg_len, 8), u(1, 2), u(7, 4), u(0x0102030405060708ull, 8),
      u(0x1112131415161718ull, 8);
  want.push_back(0xAA), want.push_back(0xBB), want.push_back(0xCC);
  const std::uint32_t rcrc = zcrc(want, records_at, want.size());
  for (int i = 0; i < 4; ++i) want[crc_at + i] = static_cast<std::uint8_t>(rcrc >> (8 * i));
  const std::size_t mi_at = want.size();
  want.push_back(0x07), u(2 + 4 + 16, 8), u(1, 2), u(16, 4), u(0x0102030405060708ull, 8),
      u(0, 8);  // MessageIndex
  const std::uint32_t data_crc = zcrc(want, 0, want.size());
  want.push_back(0x0F), u(4, 8), u(data_crc, 4);  // DataEnd

  const Bytes b = read_bytes(path);
  ASSERT_GE(b.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    ASSERT_EQ(b[i], want[i]) << "byte " << i << " (chunk at " << chunk_at << ", message index at " << mi_at
                             << ")";
}

// ---- Crash tolerance
// ------------------------------------------------------------------------------------------

// The state a kill -9 leaves: the bytes on disk before close(). Everything up to the last flush_chunk() is
// there.
TEST(McapCrash, CopyOfOpenFileAfterFlushChunkHasEveryFlushedMessage) {
  TempDir tmp;
  const std::string path = tmp.file("live.mcap"), copy = tmp.file("copy.mcap");
  McapWriterOptions o;
  o.chunk_size_bytes = 1 << 20;  // nothing closes the chunk but flush_chunk()
  McapWriter w(path, o);
  const std::uint16_t sch = w.add_schema("T", "ros2idl", "struct T {};");
  const std::uint16_t ch = w.add_channel(sch, "/a", "cdr", {{"x", "y"}});
  std::vector<Msg> written;
  auto put = [&](std::uint32_t i) {
    Msg m{ch, i, 100 + i, 100 + i, Bytes(40, static_cast<std::uint8_t>(i))};
    w.write_message(m.channel, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
    written.push_back(m);
  };
  for (std::uint32_t i = 0; i < 50; ++i) put(i);
  w.flush_chunk();
  for (std::uint32_t i = 50; i < 80; ++i) put(i);                   // in the open chunk, in memory only
  const std::uint16_t ch2 = w.add_channel(0, "/late", "json", {});  // outside chunks: on disk at once

  write_bytes(copy, read_bytes(path));
  const ReadResult r = read_mcap(copy);
  ASSERT_EQ(r.msgs.size(), 50u);
  for (std::size_t i = 0; i < 50; ++i) EXPECT_TRUE(r.msgs[i] == written[i]) << i;
  EXPECT_FALSE(r.report.has_footer);
  EXPECT_FALSE(r.report.has_data_end);
  EXPECT_FALSE(r.report.has_summary);
  EXPECT_FALSE(r.report.truncated) << r.report.truncation_detail;
  EXPECT_EQ(r.report.valid_bytes, read_bytes(copy).size());
  EXPECT_EQ(r.report.chunks, 1u);
  EXPECT_TRUE(r.channels.count(ch2));
  EXPECT_FALSE(r.report.statistics.has_value());

  w.close();
  EXPECT_EQ(read_mcap(path).msgs.size(), 80u);
}

// A real kill -9 at an arbitrary moment while a child process writes: the file reads without an error, and
// holds at least every message the child had flushed (reported through a pipe), as a prefix.
TEST(McapCrash, WriterKilledMidWriteLeavesReadablePrefix) {
  TempDir tmp;
  const std::string path = tmp.file("killed.mcap");
  auto message = [](std::uint32_t i) {
    Bytes d(50 + (i * 37) % 700);
    for (std::size_t k = 0; k < d.size(); ++k) d[k] = static_cast<std::uint8_t>(i + k * 13);
    return Msg{static_cast<std::uint16_t>(1 + i % 2), i, 1000ull * i, 1000ull * i + 1, d};
  };
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    McapWriterOptions o;
    o.chunk_size_bytes = 8 * 1024;
    McapWriter w(path, o);
    w.add_channel(0, "/one", "raw", {});
    w.add_channel(0, "/two", "raw", {});
    for (std::uint32_t i = 0;; ++i) {
      const Msg m = message(i);
      w.write_message(m.channel, m.sequence, m.log_time, m.publish_time, m.data.data(), m.data.size());
      if ((i + 1) % 40 == 0) {
        w.flush_chunk();
        const std::uint64_t n = i + 1;
        if (::write(fds[1], &n, sizeof(n)) != sizeof(n)) ::_exit(3);
      }
    }
  }
  ::close(fds[1]);
  std::uint64_t flushed = 0, n = 0;
  for (int reports = 0; reports < 25 && ::read(fds[0], &n, sizeof(n)) == sizeof(n); ++reports) flushed = n;
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  while (::read(fds[0], &n, sizeof(n)) == sizeof(n)) flushed = n;  // reports sent before it died
  ::close(fds[0]);
  ASSERT_GE(flushed, 25u * 40u);

  ReadResult r;
  ASSERT_NO_THROW(r = read_mcap(path));
  EXPECT_FALSE(r.report.has_footer);
  EXPECT_GE(r.msgs.size(), flushed);
  for (std::size_t i = 0; i < r.msgs.size(); ++i)
    ASSERT_TRUE(r.msgs[i] == message(static_cast<std::uint32_t>(i))) << i;
  EXPECT_EQ(r.report.truncated, r.report.valid_bytes != fs::file_size(path)) << r.report.truncation_detail;
}

// Cut a complete file at every byte offset: never an exception, always a prefix of the messages, exactly the
// messages of the complete chunks before the cut, and `truncated` exactly when the cut is inside a record.
class McapTruncation : public ::testing::TestWithParam<McapCompression> {};

TEST_P(McapTruncation, EveryByteOffset) {
  TempDir tmp;
  const std::string path = tmp.file("full.mcap"), cut_path = tmp.file("cut.mcap");
  const Sample s = write_sample(path, GetParam(), 200, 40);
  const Bytes b = read_bytes(path);
  const std::vector<RawRecord> all = scan_records(b, 8, b.size() - 8);
  ASSERT_EQ(all.back().op, 0x02);
  const std::uint64_t footer_end = all.back().end();
  std::uint64_t data_end_end = 0;
  std::set<std::uint64_t> boundaries = {8};
  for (const RawRecord& r : all) {
    boundaries.insert(r.end());
    if (r.op == 0x0F) data_end_end = r.end();
  }
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chunk_ends;  // (end offset, messages in it)
  for (const RawChunk& c : raw_chunks(b)) chunk_ends.emplace_back(c.rec.end(), c.indexed_messages);

  // Shrinking one file with truncate() from the end is much cheaper than rewriting it 10,000 times.
  write_bytes(cut_path, b);
  for (std::uint64_t cut = b.size(); cut-- > 0;) {
    ASSERT_EQ(::truncate(cut_path.c_str(), static_cast<off_t>(cut)), 0);
    SCOPED_TRACE("cut at " + std::to_string(cut) + " of " + std::to_string(b.size()));
    ReadResult r;
    ASSERT_NO_THROW(r = read_mcap(cut_path));
    std::uint64_t expect_msgs = 0;
    for (const auto& [end, count] : chunk_ends)
      if (end <= cut) expect_msgs += count;
    ASSERT_EQ(r.msgs.size(), expect_msgs);
    for (std::size_t i = 0; i < r.msgs.size(); ++i) ASSERT_TRUE(r.msgs[i] == s.msgs[i]) << i;
    const bool at_boundary = cut >= 8 && boundaries.count(cut) && cut != footer_end;
    ASSERT_EQ(r.report.truncated, !at_boundary) << r.report.truncation_detail;
    ASSERT_EQ(r.report.truncation_detail.empty(), !r.report.truncated);
    ASSERT_EQ(r.report.has_footer, cut >= footer_end);
    ASSERT_EQ(r.report.has_data_end, cut >= data_end_end);
    ASSERT_LE(r.report.valid_bytes, cut);
    if (cut >= 8) {
      ASSERT_TRUE(boundaries.count(r.report.valid_bytes));
    }
    if (cut >= all.front().end()) {
      ASSERT_EQ(r.report.profile, s.profile);
    }
  }
  const ReadResult full = read_mcap(path);
  EXPECT_FALSE(full.report.truncated);
  EXPECT_EQ(full.msgs.size(), s.msgs.size());
}

INSTANTIATE_TEST_SUITE_P(McapCompressions, McapTruncation,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd,
                                           McapCompression::kLz4),
                         [](const auto& info) { return compression_label(info.param); });

// ---- Corruption
// ------------------------------------------------------------------------------------------------

template <typename F>
std::string format_error_of(F&& f) {
  try {
    f();
  } catch (const McapFormatError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG EXCEPTION TYPE: ") + e.what();
  }
  return "NO EXCEPTION";
}

class McapCorruption : public ::testing::TestWithParam<McapCompression> {};

TEST_P(McapCorruption, FlippedByteInsideChunkIsDetected) {
  TempDir tmp;
  const std::string path = tmp.file("c.mcap"), bad = tmp.file("bad.mcap");
  write_sample(path, GetParam(), 4096);
  const Bytes b = read_bytes(path);
  const std::vector<RawChunk> chunks = raw_chunks(b);
  ASSERT_FALSE(chunks.empty());
  const RawRecord c = chunks.front().rec;
  const std::size_t records_at = c.content() + 28 + 4 + le32(b, c.content() + 28) + 8;
  const std::uint64_t records_size = le64(b, records_at - 8);
  ASSERT_GT(records_size, 100u);
  for (std::uint64_t where : {records_size / 2, records_size / 3, records_size - 1}) {
    Bytes x = b;
    x[records_at + where] ^= 0x20;
    write_bytes(bad, x);
    const std::string err = format_error_of([&] { read_mcap(bad); });
    EXPECT_NE(err.find("Chunk record at offset " + std::to_string(c.offset)), std::string::npos) << err;
  }
  // A wrong uncompressed_crc with intact records.
  Bytes x = b;
  x[c.content() + 24] ^= 0x01;
  write_bytes(bad, x);
  const std::string err = format_error_of([&] { read_mcap(bad); });
  EXPECT_NE(err.find("uncompressed_crc"), std::string::npos) << err;
}

INSTANTIATE_TEST_SUITE_P(McapCompressions, McapCorruption,
                         ::testing::Values(McapCompression::kNone, McapCompression::kZstd,
                                           McapCompression::kLz4),
                         [](const auto& info) { return compression_label(info.param); });

TEST(McapCorruptionFile, BadMagicAndNonMcapFiles) {
  TempDir tmp;
  const std::string path = tmp.file("m.mcap"), bad = tmp.file("bad.mcap");
  write_sample(path, McapCompression::kZstd, 1024, 20);
  Bytes x = read_bytes(path);
  x[3] = 'X';
  write_bytes(bad, x);
  EXPECT_THROW(McapReader{bad}, McapFormatError);

  x = read_bytes(path);
  x[x.size() - 2] ^= 0xFF;  // closing magic
  write_bytes(bad, x);
  EXPECT_NE(format_error_of([&] { read_mcap(bad); }).find("trailing magic"), std::string::npos);

  write_bytes(bad, Bytes{'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'});
  EXPECT_THROW(McapReader{bad}, McapFormatError);

  const std::string missing = tmp.file("missing.mcap");
  try {
    McapReader reader(missing);
    FAIL() << "no exception";
  } catch (const McapFormatError&) {
    FAIL() << "a missing file is not a format error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(McapCorruptionFile, DataSectionAndSummaryCrcsAreChecked) {
  TempDir tmp;
  const std::string path = tmp.file("crc.mcap"), bad = tmp.file("bad.mcap");
  write_sample(path, McapCompression::kZstd, 1024, 30);
  const Bytes b = read_bytes(path);
  const std::vector<RawRecord> all = scan_records(b, 8, b.size() - 8);
  const auto first_schema =
      std::find_if(all.begin(), all.end(), [](const RawRecord& r) { return r.op == 0x03; });
  ASSERT_NE(first_schema, all.end());
  Bytes x = b;
  x[first_schema->content() + 2 + 4] ^= 0x01;  // first letter of the schema name
  write_bytes(bad, x);
  std::string err = format_error_of([&] { read_mcap(bad); });
  EXPECT_NE(err.find("data_section_crc"), std::string::npos) << err;

  const RawRecord footer = all.back();
  const std::uint64_t summary_start = le64(b, footer.content());
  x = b;
  x[summary_start + 9 + 2 + 4] ^= 0x01;  // inside the summary's first Schema copy
  write_bytes(bad, x);
  err = format_error_of([&] { read_mcap(bad); });
  EXPECT_NE(err.find("summary_crc"), std::string::npos) << err;
}

TEST(McapCorruptionFile, ImpossibleLengthsAreFormatErrors) {
  TempDir tmp;
  const std::string path = tmp.file("len.mcap"), bad = tmp.file("bad.mcap");
  write_sample(path, McapCompression::kLz4, 1024, 30);
  const Bytes b = read_bytes(path);
  const std::vector<RawRecord> all = scan_records(b, 8, b.size() - 8);
  auto first = [&](std::uint8_t op) {
    return *std::find_if(all.begin(), all.end(), [op](const RawRecord& r) { return r.op == op; });
  };
  auto set_u32 = [](Bytes& x, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) x[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  };
  // A Channel topic longer than its record.
  Bytes x = b;
  set_u32(x, first(0x04).content() + 4, 0x00FFFFF0u);
  write_bytes(bad, x);
  std::string err = format_error_of([&] { read_mcap(bad); });
  EXPECT_NE(err.find("Channel record at offset " + std::to_string(first(0x04).offset)), std::string::npos)
      << err;
  // A Chunk's records field longer than the Chunk record.
  const RawRecord c = first(0x06);
  x = b;
  x[c.content() + 28 + 4 + 3 + 4] = 0x7F;  // high byte of the records length prefix (compression "lz4")
  write_bytes(bad, x);
  err = format_error_of([&] { read_mcap(bad); });
  EXPECT_NE(err.find("Chunk record at offset " + std::to_string(c.offset)), std::string::npos) << err;
  // A record length beyond any possible file.
  x = b;
  x[c.offset + 1 + 7] = 0x40;
  write_bytes(bad, x);
  err = format_error_of([&] { read_mcap(bad); });
  EXPECT_NE(err.find("impossible length"), std::string::npos) << err;
}

// ---- Files from other writers
// ------------------------------------------------------------------------------------

TEST(McapReaderCompat, MessagesOutsideChunksUnknownOpcodesAttachmentsChannelsInsideChunks) {
  using namespace mcap;
  Bytes f(kMagic, kMagic + kMagicSize);
  append_record(Op::kHeader, HeaderRecord{"", "other-writer"}, f);
  append_record(Op::kSchema, SchemaRecord{1, "S", "jsonschema", "{}"}, f);
  append_record(Op::kSchema, SchemaRecord{0, "ignored", "x", ""}, f);  // id 0: ignored by readers
  append_record(Op::kChannel, ChannelRecord{5, 1, "/out", "json", {}}, f);
  const Bytes p1 = {'{', '}'};
  append_record(Op::kMessage, MessageRecord{5, 1, 10, 9, p1.data(), p1.size()}, f);
  // An application-extension record and an Attachment, both skipped.
  f.push_back(0x80);
  Encoder(f).u64(3);
  f.insert(f.end(), {1, 2, 3});
  {
    Bytes a;
    Encoder e(a);
    e.u64(1), e.u64(2), e.str("file.txt"), e.str("text/plain"), e.u64(2), e.raw("hi", 2), e.u32(0);
    f.push_back(static_cast<std::uint8_t>(Op::kAttachment));
    Encoder(f).u64(a.size());
    f.insert(f.end(), a.begin(), a.end());
  }
  // An uncompressed chunk that defines its own channel, with CRC 0 (not checked).
  Bytes records;
  append_record(Op::kChannel, ChannelRecord{6, 0, "/in", "raw", {{"a", "b"}}}, records);
  const Bytes p2 = {7, 7, 7};
  append_record(Op::kMessage, MessageRecord{6, 2, 20, 20, p2.data(), p2.size()}, records);
  append_record(Op::kMessage, MessageRecord{5, 3, 15, 15, p1.data(), p1.size()}, records);
  {
    Bytes chunk;
    ChunkRecord c;
    c.message_start_time = 15;
    c.message_end_time = 20;
    c.uncompressed_size = records.size();
    c.records_size = records.size();
    encode_chunk_head(c, chunk);
    chunk.insert(chunk.end(), records.begin(), records.end());
    chunk.insert(chunk.end(), {0xEE, 0xEE});  // unknown trailing fields: ignored
    f.push_back(static_cast<std::uint8_t>(Op::kChunk));
    Encoder(f).u64(chunk.size());
    f.insert(f.end(), chunk.begin(), chunk.end());
  }
  append_record(Op::kMessage, MessageRecord{6, 4, 30, 30, nullptr, 0}, f);
  append_record(Op::kDataEnd, DataEndRecord{0}, f);  // CRC 0: not available
  append_record(Op::kFooter, FooterRecord{0, 0, 0}, f);
  f.insert(f.end(), kMagic, kMagic + kMagicSize);

  TempDir tmp;
  const std::string path = tmp.file("other.mcap");
  write_bytes(path, f);
  McapReader reader(path);
  std::vector<std::string> topics;
  const McapReadReport rep = reader.read([&](const McapMessageView& v) {
    // The channel of every message is known by the time it is delivered.
    ASSERT_TRUE(reader.channels().count(v.channel_id));
    topics.push_back(reader.channels().at(v.channel_id).topic + ":" + std::to_string(v.sequence));
  });
  EXPECT_EQ(topics, (std::vector<std::string>{"/out:1", "/in:2", "/out:3", "/in:4"}));
  EXPECT_EQ(rep.library, "other-writer");
  EXPECT_EQ(rep.messages, 4u);
  EXPECT_EQ(rep.chunks, 1u);
  EXPECT_TRUE(rep.has_data_end);
  EXPECT_TRUE(rep.has_footer);
  EXPECT_FALSE(rep.has_summary);
  EXPECT_FALSE(rep.truncated);
  EXPECT_EQ(rep.valid_bytes, f.size());
  EXPECT_EQ(reader.schemas().size(), 1u);
  EXPECT_EQ(reader.channels().at(6).metadata, (std::map<std::string, std::string>{{"a", "b"}}));
}

TEST(McapReaderCompat, FileWithoutDataEndOrFooter) {
  using namespace mcap;
  Bytes f(kMagic, kMagic + kMagicSize);
  append_record(Op::kHeader, HeaderRecord{"ros2", "x"}, f);
  append_record(Op::kChannel, ChannelRecord{1, 0, "/a", "raw", {}}, f);
  const Bytes p = {1};
  append_record(Op::kMessage, MessageRecord{1, 0, 1, 1, p.data(), p.size()}, f);
  TempDir tmp;
  const std::string path = tmp.file("nofooter.mcap");
  write_bytes(path, f);
  const ReadResult r = read_mcap(path);
  EXPECT_EQ(r.msgs.size(), 1u);
  EXPECT_EQ(r.report.profile, "ros2");
  EXPECT_FALSE(r.report.has_data_end);
  EXPECT_FALSE(r.report.has_footer);
  EXPECT_FALSE(r.report.truncated);
  EXPECT_EQ(r.report.valid_bytes, f.size());
}

}  // namespace
}  // namespace cs::recording
