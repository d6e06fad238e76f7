// Streaming MCAP v0 writer (MCAP specification, "File Structure" and "Records"): Schema, Channel and
// Metadata records go into the data section outside chunks; messages are batched into compressed Chunk
// records (zstd, lz4 frame or none), each followed by one Message Index record per channel. close() writes
// Data End, the Summary section (Schemas, Channels, Chunk Indexes, Metadata Indexes, Statistics), the Summary
// Offset section, the Footer and the closing magic.
//
// Crash safety: every record written outside a chunk, and every chunk once closed, reaches the OS (fflush)
// before the call returns, so a process killed at any moment leaves a file that is valid MCAP up to its last
// finished record (readable with McapReader, which reports the truncation).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "recording/mcap_format.h"

namespace cs::recording {

enum class McapCompression { kNone, kZstd, kLz4 };

struct McapWriterOptions {
  std::string profile;  // header profile ("" = none)
  std::string library = "constellation-recorder";
  std::size_t chunk_size_bytes = 1 << 20;  // a chunk is closed once its uncompressed records reach this
  McapCompression compression = McapCompression::kZstd;
  int zstd_level = 3;
};

class McapWriter {
 public:
  // Throws std::runtime_error naming the path; writes magic + Header and flushes.
  McapWriter(const std::string& path, McapWriterOptions opts = {});
  ~McapWriter();  // close() if still open (no throw)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids from 1; written at once in the data section (outside chunks), then flushed.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  // Ids from 1; schema_id 0 = no schema (otherwise it must come from add_schema). Outside chunks, flushed.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  // Into the open chunk (in the order given); closes the chunk when its uncompressed size reaches
  // chunk_size_bytes. Throws std::invalid_argument for an unknown channel.
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  // Closes the open chunk first, then writes a Metadata record outside chunks and flushes.
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& entries);
  // Closes the open chunk: Chunk record + one Message Index per channel in it, then fflush. After it, a kill
  // -9 of the process loses nothing written before. No-op (except the flush) when the chunk is empty.
  void flush_chunk();
  // flush_chunk, Data End, Summary, Summary Offsets, Footer, closing magic. Idempotent.
  void close();

  std::uint64_t message_count() const { return message_count_; }
  const std::map<std::uint16_t, std::uint64_t>& channel_message_counts() const { return channel_counts_; }
  std::uint64_t bytes_written() const { return offset_; }  // file offset

 private:
  void require_open(const char* what) const;
  void write_bytes(const void* p, std::size_t n);
  void write_record_header(mcap::Op op, std::uint64_t content_length);
  // Writes opcode + length + content; returns the record's file offset.
  std::uint64_t write_record(mcap::Op op, const std::vector<std::uint8_t>& content);
  template <typename R>
  std::uint64_t write(mcap::Op op, const R& record);
  void flush_file();
  void compress_chunk();  // chunk_ -> compressed_ (or leaves it for kNone)

  std::string path_;
  McapWriterOptions opts_;
  std::FILE* file_ = nullptr;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t crc_ = 0;  // running CRC-32 (data section, later summary section) while crc_on_
  bool crc_on_ = true;

  std::vector<mcap::SchemaRecord> schemas_;
  std::vector<mcap::ChannelRecord> channels_;
  std::vector<mcap::ChunkIndexRecord> chunk_indexes_;
  std::vector<mcap::MetadataIndexRecord> metadata_indexes_;

  // The open chunk: uncompressed Message records and, per channel, (log_time, offset) of each of them.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;
  std::vector<std::uint8_t> compressed_;
  std::vector<std::uint8_t> content_;  // scratch for record contents
  void* zstd_cctx_ = nullptr;          // ZSTD_CCtx*, kept out of this header

  std::uint64_t message_count_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_start_time_ = 0;
  std::uint64_t message_end_time_ = 0;
};

}  // namespace cs::recording
