// MCAP v0 wire format shared by McapWriter and McapReader: magic, opcodes, the content of every record type
// and its little-endian encoding/decoding. Field orders follow the MCAP specification, sections "Records"
// (Header op=0x01 … Data End op=0x0F) and "Serialization" (String, Bytes, Tuple, Array, Map, Timestamp).
// Decoding is bounds-checked: a field that runs past its record throws McapFormatError naming the record and
// its file offset. Records "may be extended by adding new fields at the end" (spec, "Records"), so decoders
// ignore trailing bytes after the fields they know.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cs::recording {

// The file is not valid MCAP (bad magic, CRC mismatch, impossible lengths). Truncation is not an error.
class McapFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace mcap {

// "File Structure / Magic": 0x89 M C A P, major version '0', \r \n at the start and at the end of a file.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr std::size_t kMagicSize = sizeof(kMagic);
// Every record: opcode u8 + content length u64 + content.
inline constexpr std::size_t kRecordHeaderSize = 1 + 8;
// Footer content: summary_start u64, summary_offset_start u64, summary_crc u32 (never extended).
inline constexpr std::size_t kFooterContentSize = 8 + 8 + 4;

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

inline const char* op_name(std::uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::kHeader:
      return "Header";
    case Op::kFooter:
      return "Footer";
    case Op::kSchema:
      return "Schema";
    case Op::kChannel:
      return "Channel";
    case Op::kMessage:
      return "Message";
    case Op::kChunk:
      return "Chunk";
    case Op::kMessageIndex:
      return "MessageIndex";
    case Op::kChunkIndex:
      return "ChunkIndex";
    case Op::kAttachment:
      return "Attachment";
    case Op::kAttachmentIndex:
      return "AttachmentIndex";
    case Op::kStatistics:
      return "Statistics";
    case Op::kMetadata:
      return "Metadata";
    case Op::kMetadataIndex:
      return "MetadataIndex";
    case Op::kSummaryOffset:
      return "SummaryOffset";
    case Op::kDataEnd:
      return "DataEnd";
  }
  return "unknown";
}

using StringMap = std::map<std::string, std::string>;

// ---- Record contents, fields in specification order -------------------------------------------------------

struct HeaderRecord {  // op=0x01
  std::string profile;
  std::string library;
};

struct FooterRecord {  // op=0x02
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

struct SchemaRecord {  // op=0x03
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;  // uint32 length-prefixed Bytes
};

struct ChannelRecord {  // op=0x04
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  StringMap metadata;  // Map<string, string>
};

struct MessageRecord {  // op=0x05; data is the rest of the record
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  const std::uint8_t* data = nullptr;
  std::size_t data_size = 0;
};
inline constexpr std::size_t kMessageFixedSize = 2 + 4 + 8 + 8;

struct ChunkRecord {  // op=0x06; records is uint64 length-prefixed Bytes
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  const std::uint8_t* records = nullptr;
  std::uint64_t records_size = 0;
};

struct MessageIndexRecord {  // op=0x07; records: Array<Tuple<Timestamp, uint64>>
  std::uint16_t channel_id = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> records;  // (log_time, offset in uncompressed chunk)
};

struct ChunkIndexRecord {  // op=0x08
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;                                // including opcode and length prefix
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // Map<uint16, uint64>
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct StatisticsRecord {  // op=0x0B
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;  // Map<uint16, uint64>
};

struct MetadataRecord {  // op=0x0C
  std::string name;
  StringMap metadata;
};

struct MetadataIndexRecord {  // op=0x0D
  std::uint64_t offset = 0;
  std::uint64_t length = 0;  // including opcode and length prefix
  std::string name;
};

struct SummaryOffsetRecord {  // op=0x0E
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

struct DataEndRecord {  // op=0x0F
  std::uint32_t data_section_crc = 0;
};

// ---- Encoding
// -----------------------------------------------------------------------------------------------

// Appends little-endian fields to a byte buffer ("Serialization").
class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  void str(const std::string& s) {  // String and uint32 length-prefixed Bytes
    u32(checked_u32(s.size()));
    raw(s.data(), s.size());
  }
  void string_map(const StringMap& m) {  // Map<string, string>
    std::size_t bytes = 0;
    for (const auto& [k, v] : m) bytes += 4 + k.size() + 4 + v.size();
    u32(checked_u32(bytes));
    for (const auto& [k, v] : m) {
      str(k);
      str(v);
    }
  }
  void u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m) {  // Map<uint16, uint64>
    u32(checked_u32(m.size() * (2 + 8)));
    for (const auto& [k, v] : m) {
      u16(k);
      u64(v);
    }
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  static std::uint32_t checked_u32(std::size_t n) {
    if (n > 0xFFFFFFFFu) throw std::length_error("MCAP: field longer than 4 GiB cannot be encoded");
    return static_cast<std::uint32_t>(n);
  }
  std::vector<std::uint8_t>& out_;
};

inline void encode(const HeaderRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.str(r.profile);
  e.str(r.library);
}
inline void encode(const FooterRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u64(r.summary_start);
  e.u64(r.summary_offset_start);
  e.u32(r.summary_crc);
}
inline void encode(const SchemaRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u16(r.id);
  e.str(r.name);
  e.str(r.encoding);
  e.str(r.data);
}
inline void encode(const ChannelRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u16(r.id);
  e.u16(r.schema_id);
  e.str(r.topic);
  e.str(r.message_encoding);
  e.string_map(r.metadata);
}
inline void encode(const MessageRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u16(r.channel_id);
  e.u32(r.sequence);
  e.u64(r.log_time);
  e.u64(r.publish_time);
  e.raw(r.data, r.data_size);
}
// Everything of a Chunk record's content except the bytes of `records` (whose length r.records_size is
// written as the uint64 prefix); the caller appends those bytes.
inline void encode_chunk_head(const ChunkRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u64(r.message_start_time);
  e.u64(r.message_end_time);
  e.u64(r.uncompressed_size);
  e.u32(r.uncompressed_crc);
  e.str(r.compression);
  e.u64(r.records_size);
}
inline void encode(const MessageIndexRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u16(r.channel_id);
  if (r.records.size() > 0xFFFFFFFFu / 16) throw std::length_error("MCAP: MessageIndex too long");
  e.u32(static_cast<std::uint32_t>(r.records.size() * 16));
  for (const auto& [t, off] : r.records) {
    e.u64(t);
    e.u64(off);
  }
}
inline void encode(const ChunkIndexRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u64(r.message_start_time);
  e.u64(r.message_end_time);
  e.u64(r.chunk_start_offset);
  e.u64(r.chunk_length);
  e.u16_u64_map(r.message_index_offsets);
  e.u64(r.message_index_length);
  e.str(r.compression);
  e.u64(r.compressed_size);
  e.u64(r.uncompressed_size);
}
inline void encode(const StatisticsRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u64(r.message_count);
  e.u16(r.schema_count);
  e.u32(r.channel_count);
  e.u32(r.attachment_count);
  e.u32(r.metadata_count);
  e.u32(r.chunk_count);
  e.u64(r.message_start_time);
  e.u64(r.message_end_time);
  e.u16_u64_map(r.channel_message_counts);
}
inline void encode(const MetadataRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.str(r.name);
  e.string_map(r.metadata);
}
inline void encode(const MetadataIndexRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u64(r.offset);
  e.u64(r.length);
  e.str(r.name);
}
inline void encode(const SummaryOffsetRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u8(r.group_opcode);
  e.u64(r.group_start);
  e.u64(r.group_length);
}
inline void encode(const DataEndRecord& r, std::vector<std::uint8_t>& out) {
  Encoder e(out);
  e.u32(r.data_section_crc);
}

// Appends a whole record (opcode, length, content) to `out`.
template <typename R>
void append_record(Op op, const R& r, std::vector<std::uint8_t>& out) {
  std::vector<std::uint8_t> content;
  encode(r, content);
  Encoder e(out);
  e.u8(static_cast<std::uint8_t>(op));
  e.u64(content.size());
  e.raw(content.data(), content.size());
}

// ---- Decoding
// -----------------------------------------------------------------------------------------------

// Bounds-checked little-endian reader over one record's content. `record_offset` (file offset of the record's
// opcode, or of the record inside a decompressed chunk) and `what` only serve the error messages.
class Decoder {
 public:
  Decoder(const std::uint8_t* data, std::uint64_t size, std::uint8_t op, std::uint64_t record_offset,
          const char* where = "")
      : p_(data), n_(size), op_(op), record_offset_(record_offset), where_(where) {}

  std::uint8_t u8(const char* field) { return static_cast<std::uint8_t>(le(1, field)); }
  std::uint16_t u16(const char* field) { return static_cast<std::uint16_t>(le(2, field)); }
  std::uint32_t u32(const char* field) { return static_cast<std::uint32_t>(le(4, field)); }
  std::uint64_t u64(const char* field) { return le(8, field); }
  std::string str(const char* field) {
    const std::uint32_t len = u32(field);
    need(len, field);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  // A uint32 byte-length prefix for an Array/Map; returns the end position of its entries.
  std::uint64_t begin_sequence(const char* field) {
    const std::uint32_t len = u32(field);
    need(len, field);
    return pos_ + len;
  }
  StringMap string_map(const char* field) {
    const std::uint64_t end = begin_sequence(field);
    StringMap m;
    while (pos_ < end) {
      std::string k = str(field);
      std::string v = str(field);
      if (pos_ > end) fail(field, "entry runs past the map's byte length");
      m[std::move(k)] = std::move(v);
    }
    return m;
  }
  std::map<std::uint16_t, std::uint64_t> u16_u64_map(const char* field) {
    const std::uint64_t end = begin_sequence(field);
    if ((end - pos_) % 10 != 0) fail(field, "byte length is not a multiple of the entry size 10");
    std::map<std::uint16_t, std::uint64_t> m;
    while (pos_ < end) {
      const std::uint16_t k = u16(field);
      m[k] = u64(field);
    }
    return m;
  }
  // Skips `n` bytes and returns a pointer to them.
  const std::uint8_t* bytes(std::uint64_t n, const char* field) {
    need(n, field);
    const std::uint8_t* b = p_ + pos_;
    pos_ += n;
    return b;
  }
  std::uint64_t remaining() const { return n_ - pos_; }
  std::uint64_t position() const { return pos_; }

  [[noreturn]] void fail(const char* field, const std::string& why) const {
    throw McapFormatError("MCAP: " + std::string(op_name(op_)) + " record at offset " +
                          std::to_string(record_offset_) + where_ + ": field '" + field + "': " + why);
  }

 private:
  void need(std::uint64_t k, const char* field) const {
    if (k > n_ - pos_)
      fail(field, "needs " + std::to_string(k) + " bytes but only " + std::to_string(n_ - pos_) +
                      " remain in the record (impossible length)");
  }
  std::uint64_t le(int k, const char* field) {
    need(static_cast<std::uint64_t>(k), field);
    std::uint64_t v = 0;
    for (int i = 0; i < k; ++i) v |= static_cast<std::uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += k;
    return v;
  }

  const std::uint8_t* p_;
  std::uint64_t n_;
  std::uint64_t pos_ = 0;
  std::uint8_t op_;
  std::uint64_t record_offset_;
  const char* where_;
};

inline HeaderRecord decode_header(Decoder& d) {
  HeaderRecord r;
  r.profile = d.str("profile");
  r.library = d.str("library");
  return r;
}
inline FooterRecord decode_footer(Decoder& d) {
  FooterRecord r;
  r.summary_start = d.u64("summary_start");
  r.summary_offset_start = d.u64("summary_offset_start");
  r.summary_crc = d.u32("summary_crc");
  return r;
}
inline SchemaRecord decode_schema(Decoder& d) {
  SchemaRecord r;
  r.id = d.u16("id");
  r.name = d.str("name");
  r.encoding = d.str("encoding");
  r.data = d.str("data");
  return r;
}
inline ChannelRecord decode_channel(Decoder& d) {
  ChannelRecord r;
  r.id = d.u16("id");
  r.schema_id = d.u16("schema_id");
  r.topic = d.str("topic");
  r.message_encoding = d.str("message_encoding");
  r.metadata = d.string_map("metadata");
  return r;
}
inline MessageRecord decode_message(Decoder& d) {
  MessageRecord r;
  r.channel_id = d.u16("channel_id");
  r.sequence = d.u32("sequence");
  r.log_time = d.u64("log_time");
  r.publish_time = d.u64("publish_time");
  r.data_size = static_cast<std::size_t>(d.remaining());
  r.data = d.bytes(r.data_size, "data");
  return r;
}
inline ChunkRecord decode_chunk(Decoder& d) {
  ChunkRecord r;
  r.message_start_time = d.u64("message_start_time");
  r.message_end_time = d.u64("message_end_time");
  r.uncompressed_size = d.u64("uncompressed_size");
  r.uncompressed_crc = d.u32("uncompressed_crc");
  r.compression = d.str("compression");
  r.records_size = d.u64("records");
  r.records = d.bytes(r.records_size, "records");
  return r;
}
inline MessageIndexRecord decode_message_index(Decoder& d) {
  MessageIndexRecord r;
  r.channel_id = d.u16("channel_id");
  const std::uint64_t end = d.begin_sequence("records");
  if ((end - d.position()) % 16 != 0) d.fail("records", "byte length is not a multiple of 16");
  while (d.position() < end) {
    const std::uint64_t t = d.u64("records");
    r.records.emplace_back(t, d.u64("records"));
  }
  return r;
}
inline ChunkIndexRecord decode_chunk_index(Decoder& d) {
  ChunkIndexRecord r;
  r.message_start_time = d.u64("message_start_time");
  r.message_end_time = d.u64("message_end_time");
  r.chunk_start_offset = d.u64("chunk_start_offset");
  r.chunk_length = d.u64("chunk_length");
  r.message_index_offsets = d.u16_u64_map("message_index_offsets");
  r.message_index_length = d.u64("message_index_length");
  r.compression = d.str("compression");
  r.compressed_size = d.u64("compressed_size");
  r.uncompressed_size = d.u64("uncompressed_size");
  return r;
}
inline StatisticsRecord decode_statistics(Decoder& d) {
  StatisticsRecord r;
  r.message_count = d.u64("message_count");
  r.schema_count = d.u16("schema_count");
  r.channel_count = d.u32("channel_count");
  r.attachment_count = d.u32("attachment_count");
  r.metadata_count = d.u32("metadata_count");
  r.chunk_count = d.u32("chunk_count");
  r.message_start_time = d.u64("message_start_time");
  r.message_end_time = d.u64("message_end_time");
  r.channel_message_counts = d.u16_u64_map("channel_message_counts");
  return r;
}
inline MetadataRecord decode_metadata(Decoder& d) {
  MetadataRecord r;
  r.name = d.str("name");
  r.metadata = d.string_map("metadata");
  return r;
}
inline MetadataIndexRecord decode_metadata_index(Decoder& d) {
  MetadataIndexRecord r;
  r.offset = d.u64("offset");
  r.length = d.u64("length");
  r.name = d.str("name");
  return r;
}
inline SummaryOffsetRecord decode_summary_offset(Decoder& d) {
  SummaryOffsetRecord r;
  r.group_opcode = d.u8("group_opcode");
  r.group_start = d.u64("group_start");
  r.group_length = d.u64("group_length");
  return r;
}
inline DataEndRecord decode_data_end(Decoder& d) {
  DataEndRecord r;
  r.data_section_crc = d.u32("data_section_crc");
  return r;
}

}  // namespace mcap
}  // namespace cs::recording
