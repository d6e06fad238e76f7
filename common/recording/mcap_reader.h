// Tolerant front-to-back MCAP v0 reader (MCAP specification, "File Structure" and "Records"): reads the data
// section (messages inside and outside chunks; chunks decompressed and their uncompressed_crc checked; the
// Data End data_section_crc checked), then the summary section (Statistics; Footer summary_crc checked).
// A file that ends early — no Data End, summary or Footer, or cut inside a record as a killed writer leaves
// it — is read up to its last complete record and reported, not rejected. Corruption (bad magic, CRC
// mismatch, impossible lengths) throws McapFormatError naming the file offset. Unknown opcodes are skipped
// (spec, "Records"); Attachment, Message Index and index records are skipped.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "recording/mcap_format.h"  // McapFormatError

namespace cs::recording {

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct McapMessageView {  // data valid during the callback only
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time_ns, publish_time_ns;
  const std::uint8_t* data;
  std::size_t size;
};

struct McapMetadata {
  std::string name;
  std::map<std::string, std::string> entries;
};

struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct McapReadReport {
  std::string profile, library;
  bool has_data_end = false, has_summary = false, has_footer = false;
  bool truncated = false;  // the file ends inside a record (e.g. the writer was killed); all before was read
  std::string truncation_detail;  // e.g. "file ends inside a Chunk record at offset 123456"
  std::uint64_t valid_bytes = 0;  // offset up to which records were complete
  std::uint64_t messages = 0, chunks = 0;
  std::optional<McapStatistics> statistics;  // from the summary section when present
};

class McapReader {
 public:
  // Opens (throws std::runtime_error naming the path if it cannot be opened; McapFormatError if not MCAP).
  explicit McapReader(const std::string& path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // Reads the file front to back and calls on_message for every message in file order. Schemas, channels and
  // metadata are available through the accessors as soon as they have been read (also inside on_message).
  // Tolerates a file without Data End/summary/Footer and a truncated last record (report.truncated). Throws
  // McapFormatError on corruption, naming the offset.
  McapReadReport read(const std::function<void(const McapMessageView&)>& on_message);

  // Reads only the summary section of a closed file (located by its Footer; summary_crc checked): schemas,
  // channels and the Statistics record, message and chunk counts from the latter — O(summary), not O(file).
  // nullopt when the file has no such summary (not closed, or written without Statistics): read() it then.
  // Says nothing of the data section's integrity (read() checks every CRC).
  std::optional<McapReadReport> read_summary();

  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  const std::vector<McapMetadata>& metadata() const { return metadata_; }

 private:
  struct Decompressors;
  void read_chunk(const std::uint8_t* content, std::uint64_t size, std::uint64_t record_offset,
                  const std::function<void(const McapMessageView&)>& on_message, McapReadReport& report);
  void add_schema(const mcap::SchemaRecord& s);
  void add_channel(const mcap::ChannelRecord& c, std::uint64_t record_offset);
  // A Schema or Channel record (in the data section, a chunk or the summary): true if op was one of them.
  bool add_definition(std::uint8_t op, mcap::Decoder& d, std::uint64_t record_offset);
  void deliver(const mcap::MessageRecord& m, std::uint64_t record_offset, const char* where,
               const std::function<void(const McapMessageView&)>& on_message, McapReadReport& report);

  std::string path_;
  const std::uint8_t* data_ = nullptr;  // the whole file, mmapped
  std::size_t size_ = 0;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::vector<McapMetadata> metadata_;
  std::vector<std::uint8_t> chunk_buffer_;  // decompressed chunk records
  std::unique_ptr<Decompressors> decompressors_;
};

}  // namespace cs::recording
