// McapWriter: streaming MCAP v0 writer (MCAP specification, "File Structure", "Records", "Serialization").
// The data-section CRC (Data End, op=0x0F) is computed incrementally over every byte from the leading magic
// up to the Data End record; the summary CRC (Footer, op=0x02) over every byte from the summary start through
// the Footer's summary_offset_start field. CRC-32 is zlib's crc32(); compression is libzstd and the lz4 frame
// API.
#include "recording/mcap_writer.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace cs::recording {

using mcap::Op;

namespace {

const char* compression_name(McapCompression c) {
  switch (c) {
    case McapCompression::kNone:
      return "";
    case McapCompression::kZstd:
      return "zstd";
    case McapCompression::kLz4:
      return "lz4";
  }
  return "";
}

std::uint32_t crc32_update(std::uint32_t crc, const void* p, std::size_t n) {
  return static_cast<std::uint32_t>(::crc32_z(crc, static_cast<const Bytef*>(p), n));
}

}  // namespace

McapWriter::McapWriter(const std::string& path, McapWriterOptions opts)
    : path_(path), opts_(std::move(opts)) {
  if (opts_.chunk_size_bytes == 0) opts_.chunk_size_bytes = 1;
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) throw std::runtime_error("cannot create MCAP file '" + path + "': " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  if (opts_.compression == McapCompression::kZstd) {
    zstd_cctx_ = ZSTD_createCCtx();
    if (!zstd_cctx_) {
      std::fclose(file_);
      throw std::runtime_error("cannot create a zstd context for '" + path + "'");
    }
  }
  crc_ = crc32_update(0, nullptr, 0);
  try {
    write_bytes(mcap::kMagic, mcap::kMagicSize);
    write(Op::kHeader, mcap::HeaderRecord{opts_.profile, opts_.library});
    flush_file();
  } catch (...) {
    std::fclose(file_);
    if (zstd_cctx_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_cctx_));
    throw;
  }
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
  }
  if (file_) std::fclose(file_);
  if (zstd_cctx_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_cctx_));
}

void McapWriter::require_open(const char* what) const {
  if (closed_)
    throw std::logic_error(std::string("McapWriter::") + what + " after close() on '" + path_ + "'");
}

void McapWriter::write_bytes(const void* p, std::size_t n) {
  if (n == 0) return;
  if (std::fwrite(p, 1, n, file_) != n)
    throw std::runtime_error("write to MCAP file '" + path_ + "' failed: " + std::strerror(errno));
  if (crc_on_) crc_ = crc32_update(crc_, p, n);
  offset_ += n;
}

void McapWriter::write_record_header(Op op, std::uint64_t content_length) {
  std::uint8_t h[mcap::kRecordHeaderSize];
  h[0] = static_cast<std::uint8_t>(op);
  for (int i = 0; i < 8; ++i) h[1 + i] = static_cast<std::uint8_t>(content_length >> (8 * i));
  write_bytes(h, sizeof(h));
}

std::uint64_t McapWriter::write_record(Op op, const std::vector<std::uint8_t>& content) {
  const std::uint64_t at = offset_;
  write_record_header(op, content.size());
  write_bytes(content.data(), content.size());
  return at;
}

template <typename R>
std::uint64_t McapWriter::write(Op op, const R& record) {
  content_.clear();
  mcap::encode(record, content_);
  return write_record(op, content_);
}

void McapWriter::flush_file() {
  if (std::fflush(file_) != 0)
    throw std::runtime_error("flush of MCAP file '" + path_ + "' failed: " + std::strerror(errno));
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  require_open("add_schema");
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("MCAP: too many schemas in '" + path_ + "'");
  mcap::SchemaRecord s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  write(Op::kSchema, s);
  flush_file();
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  require_open("add_channel");
  if (schema_id > schemas_.size())
    throw std::invalid_argument("MCAP: channel '" + topic + "' refers to unknown schema id " +
                                std::to_string(schema_id));
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("MCAP: too many channels in '" + path_ + "'");
  mcap::ChannelRecord c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding,
                        metadata};
  write(Op::kChannel, c);
  flush_file();
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                               std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  require_open("write_message");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("MCAP: message on unknown channel id " + std::to_string(channel_id));
  if (size > 0 && data == nullptr) throw std::invalid_argument("MCAP: message data is null");

  const std::uint64_t record_offset = chunk_.size();
  mcap::Encoder e(chunk_);
  e.u8(static_cast<std::uint8_t>(Op::kMessage));
  e.u64(mcap::kMessageFixedSize + size);
  e.u16(channel_id);
  e.u32(sequence);
  e.u64(log_time_ns);
  e.u64(publish_time_ns);
  e.raw(data, size);
  chunk_message_index_[channel_id].emplace_back(log_time_ns, record_offset);

  if (record_offset == 0) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
  } else {
    chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
    chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  }
  if (message_count_ == 0) {
    message_start_time_ = message_end_time_ = log_time_ns;
  } else {
    message_start_time_ = std::min(message_start_time_, log_time_ns);
    message_end_time_ = std::max(message_end_time_, log_time_ns);
  }
  ++message_count_;
  ++channel_counts_[channel_id];

  if (chunk_.size() >= opts_.chunk_size_bytes) flush_chunk();
}

void McapWriter::compress_chunk() {
  compressed_.clear();
  switch (opts_.compression) {
    case McapCompression::kNone:
      return;
    case McapCompression::kZstd: {
      compressed_.resize(ZSTD_compressBound(chunk_.size()));
      const std::size_t n =
          ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_cctx_), compressed_.data(), compressed_.size(),
                            chunk_.data(), chunk_.size(), opts_.zstd_level);
      if (ZSTD_isError(n))
        throw std::runtime_error("zstd compression failed for '" + path_ + "': " + ZSTD_getErrorName(n));
      compressed_.resize(n);
      return;
    }
    case McapCompression::kLz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof(prefs));
      prefs.frameInfo.contentSize = chunk_.size();
      compressed_.resize(LZ4F_compressFrameBound(chunk_.size(), &prefs));
      const std::size_t n =
          LZ4F_compressFrame(compressed_.data(), compressed_.size(), chunk_.data(), chunk_.size(), &prefs);
      if (LZ4F_isError(n))
        throw std::runtime_error("lz4 compression failed for '" + path_ + "': " + LZ4F_getErrorName(n));
      compressed_.resize(n);
      return;
    }
  }
}

void McapWriter::flush_chunk() {
  if (closed_) return;
  if (chunk_.empty()) {
    flush_file();
    return;
  }
  compress_chunk();
  const bool raw = opts_.compression == McapCompression::kNone;
  const std::uint8_t* records = raw ? chunk_.data() : compressed_.data();
  const std::uint64_t records_size = raw ? chunk_.size() : compressed_.size();

  mcap::ChunkRecord chunk;
  chunk.message_start_time = chunk_start_time_;
  chunk.message_end_time = chunk_end_time_;
  chunk.uncompressed_size = chunk_.size();
  chunk.uncompressed_crc = crc32_update(crc32_update(0, nullptr, 0), chunk_.data(), chunk_.size());
  chunk.compression = compression_name(opts_.compression);
  chunk.records_size = records_size;

  content_.clear();
  mcap::encode_chunk_head(chunk, content_);
  mcap::ChunkIndexRecord index;
  index.message_start_time = chunk_start_time_;
  index.message_end_time = chunk_end_time_;
  index.chunk_start_offset = offset_;
  write_record_header(Op::kChunk, content_.size() + records_size);
  write_bytes(content_.data(), content_.size());
  write_bytes(records, records_size);
  index.chunk_length = offset_ - index.chunk_start_offset;

  // One Message Index per channel in the chunk, entries ordered by log time (stable: file order for ties).
  const std::uint64_t indexes_start = offset_;
  for (auto& [channel_id, entries] : chunk_message_index_) {
    if (!std::is_sorted(entries.begin(), entries.end(),
                        [](const auto& a, const auto& b) { return a.first < b.first; }))
      std::stable_sort(entries.begin(), entries.end(),
                       [](const auto& a, const auto& b) { return a.first < b.first; });
    mcap::MessageIndexRecord mi;
    mi.channel_id = channel_id;
    mi.records = std::move(entries);
    index.message_index_offsets[channel_id] = write(Op::kMessageIndex, mi);
  }
  index.message_index_length = offset_ - indexes_start;
  index.compression = chunk.compression;
  index.compressed_size = records_size;
  index.uncompressed_size = chunk.uncompressed_size;
  chunk_indexes_.push_back(std::move(index));

  chunk_.clear();
  chunk_message_index_.clear();
  if (chunk_.capacity() > 4 * opts_.chunk_size_bytes + (1 << 16))
    chunk_.shrink_to_fit();  // after a huge message
  flush_file();
}

void McapWriter::add_metadata(const std::string& name, const std::map<std::string, std::string>& entries) {
  require_open("add_metadata");
  flush_chunk();
  mcap::MetadataIndexRecord index;
  index.offset = write(Op::kMetadata, mcap::MetadataRecord{name, entries});
  index.length = offset_ - index.offset;
  index.name = name;
  metadata_indexes_.push_back(std::move(index));
  flush_file();
}

void McapWriter::close() {
  if (closed_) return;
  try {
    flush_chunk();
    closed_ = true;

    // Data End: the CRC covers everything written so far (leading magic through the last data record).
    const std::uint32_t data_crc = crc_;
    crc_on_ = false;
    write(Op::kDataEnd, mcap::DataEndRecord{data_crc});

    // Summary section, grouped by opcode, each group indexed by a Summary Offset record.
    const std::uint64_t summary_start = offset_;
    crc_ = crc32_update(0, nullptr, 0);
    crc_on_ = true;
    std::vector<mcap::SummaryOffsetRecord> groups;
    auto group = [&](Op op, const auto& records) {
      if (records.empty()) return;
      const std::uint64_t start = offset_;
      for (const auto& r : records) write(op, r);
      groups.push_back({static_cast<std::uint8_t>(op), start, offset_ - start});
    };
    group(Op::kSchema, schemas_);
    group(Op::kChannel, channels_);
    group(Op::kChunkIndex, chunk_indexes_);
    group(Op::kMetadataIndex, metadata_indexes_);
    mcap::StatisticsRecord stats;
    stats.message_count = message_count_;
    stats.schema_count = static_cast<std::uint16_t>(schemas_.size());
    stats.channel_count = static_cast<std::uint32_t>(channels_.size());
    stats.attachment_count = 0;
    stats.metadata_count = static_cast<std::uint32_t>(metadata_indexes_.size());
    stats.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
    stats.message_start_time = message_start_time_;
    stats.message_end_time = message_end_time_;
    stats.channel_message_counts = channel_counts_;
    group(Op::kStatistics, std::vector<mcap::StatisticsRecord>{stats});

    const std::uint64_t summary_offset_start = offset_;
    for (const auto& g : groups) write(Op::kSummaryOffset, g);

    // Footer: the summary CRC runs through the summary_offset_start field (opcode and length included).
    write_record_header(Op::kFooter, mcap::kFooterContentSize);
    content_.clear();
    mcap::Encoder e(content_);
    e.u64(summary_start);
    e.u64(summary_offset_start);
    write_bytes(content_.data(), content_.size());
    const std::uint32_t summary_crc = crc_;
    crc_on_ = false;
    content_.clear();
    e.u32(summary_crc);
    write_bytes(content_.data(), content_.size());
    write_bytes(mcap::kMagic, mcap::kMagicSize);

    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0)
      throw std::runtime_error("closing MCAP file '" + path_ + "' failed: " + std::strerror(errno));
  } catch (...) {
    closed_ = true;
    if (file_) {
      std::fclose(file_);
      file_ = nullptr;
    }
    throw;
  }
}

}  // namespace cs::recording
