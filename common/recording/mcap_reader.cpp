// McapReader: tolerant front-to-back MCAP v0 reader over an mmapped file (MCAP specification, "File
// Structure", "Records", "Serialization"). Checks: leading/trailing magic, the Header first, every length
// against its record, Chunk uncompressed_crc, Data End data_section_crc (CRC-32 of the bytes from the leading
// magic up to the Data End record), Footer summary_crc (summary start through the Footer's
// summary_offset_start field). A zero CRC field means "not available" and is not checked (spec).
#include "recording/mcap_reader.h"

#include <fcntl.h>
#include <lz4frame.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace cs::recording {

using mcap::Op;

namespace {

// No record can be longer than this (1 TiB): a longer length is corruption, not truncation.
constexpr std::uint64_t kMaxRecordLength = std::uint64_t{1} << 40;
// Largest decompressed chunk accepted (64 GiB).
constexpr std::uint64_t kMaxUncompressedChunk = std::uint64_t{1} << 36;

std::uint64_t le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

std::uint32_t crc32_of(const std::uint8_t* p, std::uint64_t n) {
  return static_cast<std::uint32_t>(::crc32_z(::crc32_z(0, nullptr, 0), p, static_cast<z_size_t>(n)));
}

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

std::string record_desc(std::uint8_t op, std::uint64_t offset) {
  std::string name = mcap::op_name(op);
  if (name == "unknown") name = "unknown (opcode " + std::to_string(op) + ")";
  return name + " record at offset " + std::to_string(offset);
}

}  // namespace

struct McapReader::Decompressors {
  ZSTD_DCtx* zstd = nullptr;
  LZ4F_dctx* lz4 = nullptr;
  ~Decompressors() {
    if (zstd) ZSTD_freeDCtx(zstd);
    if (lz4) LZ4F_freeDecompressionContext(lz4);
  }
};

McapReader::McapReader(const std::string& path) : path_(path), decompressors_(new Decompressors) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open MCAP file '" + path + "': " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error("cannot read MCAP file '" + path + "': not a regular file");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (m == MAP_FAILED) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error("cannot map MCAP file '" + path + "': " + std::strerror(err));
    }
    ::madvise(m, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const std::uint8_t*>(m);
  }
  ::close(fd);
  const std::size_t n = size_ < mcap::kMagicSize ? size_ : mcap::kMagicSize;
  if (n > 0 && std::memcmp(data_, mcap::kMagic, n) != 0) {
    ::munmap(const_cast<std::uint8_t*>(data_), size_);
    data_ = nullptr;
    throw McapFormatError("'" + path + "' is not an MCAP file: bad magic at offset 0");
  }
}

McapReader::~McapReader() {
  if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

void McapReader::add_schema(const mcap::SchemaRecord& s) {
  if (s.id == 0) return;  // "A Schema record with an id of zero is invalid and should be ignored by readers."
  schemas_.try_emplace(s.id, McapSchema{s.id, s.name, s.encoding, s.data});
}

void McapReader::add_channel(const mcap::ChannelRecord& c, std::uint64_t record_offset) {
  if (c.schema_id != 0 && schemas_.count(c.schema_id) == 0)
    throw McapFormatError("MCAP: Channel record at offset " + std::to_string(record_offset) + " ('" +
                          c.topic + "') refers to schema id " + std::to_string(c.schema_id) +
                          ", which no earlier Schema record defines");
  channels_.try_emplace(c.id, McapChannel{c.id, c.schema_id, c.topic, c.message_encoding, c.metadata});
}

void McapReader::deliver(const mcap::MessageRecord& m, std::uint64_t record_offset, const char* where,
                         const std::function<void(const McapMessageView&)>& on_message,
                         McapReadReport& report) {
  if (channels_.count(m.channel_id) == 0)
    throw McapFormatError("MCAP: Message record at offset " + std::to_string(record_offset) + where +
                          " is on channel id " + std::to_string(m.channel_id) +
                          ", which no earlier Channel record defines");
  ++report.messages;
  if (on_message)
    on_message(McapMessageView{m.channel_id, m.sequence, m.log_time, m.publish_time, m.data, m.data_size});
}

void McapReader::read_chunk(const std::uint8_t* content, std::uint64_t size, std::uint64_t record_offset,
                            const std::function<void(const McapMessageView&)>& on_message,
                            McapReadReport& report) {
  mcap::Decoder d(content, size, static_cast<std::uint8_t>(Op::kChunk), record_offset);
  const mcap::ChunkRecord c = mcap::decode_chunk(d);
  const std::string at = "MCAP: Chunk record at offset " + std::to_string(record_offset) + ": ";
  const std::uint64_t n = c.uncompressed_size;
  if (n > kMaxUncompressedChunk)
    throw McapFormatError(at + "impossible uncompressed_size " + std::to_string(n));

  const std::uint8_t* records = nullptr;
  if (c.compression.empty()) {
    if (c.records_size != n)
      throw McapFormatError(at + "uncompressed chunk has " + std::to_string(c.records_size) +
                            " record bytes but uncompressed_size " + std::to_string(n));
    records = c.records;
  } else if (c.compression == "zstd") {
    const unsigned long long frame_size = ZSTD_getFrameContentSize(c.records, c.records_size);
    if (frame_size == ZSTD_CONTENTSIZE_ERROR) throw McapFormatError(at + "records are not zstd data");
    chunk_buffer_.resize(n);
    if (!decompressors_->zstd) decompressors_->zstd = ZSTD_createDCtx();
    if (!decompressors_->zstd) throw std::runtime_error("cannot create a zstd context");
    const std::size_t r =
        ZSTD_decompressDCtx(decompressors_->zstd, chunk_buffer_.data(), n, c.records, c.records_size);
    if (ZSTD_isError(r)) throw McapFormatError(at + "zstd decompression failed: " + ZSTD_getErrorName(r));
    if (r != n)
      throw McapFormatError(at + "zstd data decompresses to " + std::to_string(r) +
                            " bytes, not uncompressed_size " + std::to_string(n));
    records = chunk_buffer_.data();
  } else if (c.compression == "lz4") {
    chunk_buffer_.resize(n);
    if (!decompressors_->lz4 &&
        LZ4F_isError(LZ4F_createDecompressionContext(&decompressors_->lz4, LZ4F_VERSION)))
      throw std::runtime_error("cannot create an lz4 context");
    LZ4F_resetDecompressionContext(decompressors_->lz4);
    std::size_t src_pos = 0, dst_pos = 0;
    while (src_pos < c.records_size) {  // one or more frames
      std::size_t src_n = c.records_size - src_pos, dst_n = n - dst_pos;
      const std::size_t r = LZ4F_decompress(decompressors_->lz4, chunk_buffer_.data() + dst_pos, &dst_n,
                                            c.records + src_pos, &src_n, nullptr);
      if (LZ4F_isError(r)) {
        LZ4F_resetDecompressionContext(decompressors_->lz4);
        throw McapFormatError(at + "lz4 decompression failed: " + LZ4F_getErrorName(r));
      }
      src_pos += src_n;
      dst_pos += dst_n;
      if (r != 0 && src_n == 0 && dst_n == 0) {
        LZ4F_resetDecompressionContext(decompressors_->lz4);
        throw McapFormatError(at + "lz4 data decompresses to more than uncompressed_size " +
                              std::to_string(n));
      }
      if (r != 0 && src_pos == c.records_size) {
        LZ4F_resetDecompressionContext(decompressors_->lz4);
        throw McapFormatError(at + "lz4 frame is incomplete");
      }
    }
    if (dst_pos != n)
      throw McapFormatError(at + "lz4 data decompresses to " + std::to_string(dst_pos) +
                            " bytes, not uncompressed_size " + std::to_string(n));
    records = chunk_buffer_.data();
  } else {
    throw McapFormatError(at + "unsupported compression '" + c.compression + "'");
  }

  if (c.uncompressed_crc != 0) {
    const std::uint32_t crc = crc32_of(records, n);
    if (crc != c.uncompressed_crc)
      throw McapFormatError(at + "uncompressed_crc " + hex32(c.uncompressed_crc) +
                            " does not match the records' CRC-32 " + hex32(crc));
  }

  const std::string where = " inside the Chunk record at file offset " + std::to_string(record_offset);
  std::uint64_t p = 0;
  while (p < n) {
    if (n - p < mcap::kRecordHeaderSize)
      throw McapFormatError(at + "record header at records offset " + std::to_string(p) +
                            " runs past the end of the chunk");
    const std::uint8_t op = records[p];
    const std::uint64_t len = le64(records + p + 1);
    if (len > n - p - mcap::kRecordHeaderSize)
      throw McapFormatError(at + record_desc(op, p) + " (records offset) has impossible length " +
                            std::to_string(len));
    mcap::Decoder inner(records + p + mcap::kRecordHeaderSize, len, op, p, where.c_str());
    if (!add_definition(op, inner, record_offset) && op == static_cast<std::uint8_t>(Op::kMessage))
      deliver(mcap::decode_message(inner), p, where.c_str(), on_message, report);
    // Other records are not allowed inside chunks by the spec; skipped like unknown records.
    p += mcap::kRecordHeaderSize + len;
  }
}

namespace {
McapStatistics statistics_of(const mcap::StatisticsRecord& s) {
  McapStatistics out;
  out.message_count = s.message_count;
  out.schema_count = s.schema_count;
  out.channel_count = s.channel_count;
  out.attachment_count = s.attachment_count;
  out.metadata_count = s.metadata_count;
  out.chunk_count = s.chunk_count;
  out.message_start_time = s.message_start_time;
  out.message_end_time = s.message_end_time;
  out.channel_message_counts = s.channel_message_counts;
  return out;
}
}  // namespace

bool McapReader::add_definition(std::uint8_t op, mcap::Decoder& d, std::uint64_t record_offset) {
  if (op == static_cast<std::uint8_t>(Op::kSchema)) {
    add_schema(mcap::decode_schema(d));
    return true;
  }
  if (op == static_cast<std::uint8_t>(Op::kChannel)) {
    add_channel(mcap::decode_channel(d), record_offset);
    return true;
  }
  return false;
}

std::optional<McapReadReport> McapReader::read_summary() {
  schemas_.clear();
  channels_.clear();
  metadata_.clear();
  const std::size_t footer_record = mcap::kRecordHeaderSize + mcap::kFooterContentSize;
  if (size_ < 2 * mcap::kMagicSize + footer_record) return std::nullopt;
  if (std::memcmp(data_ + size_ - mcap::kMagicSize, mcap::kMagic, mcap::kMagicSize) != 0) return std::nullopt;
  const std::uint64_t footer_at = size_ - mcap::kMagicSize - footer_record;
  if (data_[footer_at] != static_cast<std::uint8_t>(Op::kFooter) ||
      le64(data_ + footer_at + 1) != mcap::kFooterContentSize)
    return std::nullopt;
  mcap::Decoder fd(data_ + footer_at + mcap::kRecordHeaderSize, mcap::kFooterContentSize,
                   static_cast<std::uint8_t>(Op::kFooter), footer_at);
  const mcap::FooterRecord f = mcap::decode_footer(fd);
  if (f.summary_start < mcap::kMagicSize || f.summary_start >= footer_at) return std::nullopt;
  if (f.summary_crc != 0) {
    const std::uint64_t end = footer_at + mcap::kRecordHeaderSize + 8 + 8;  // through summary_offset_start
    const std::uint32_t crc = crc32_of(data_ + f.summary_start, end - f.summary_start);
    if (crc != f.summary_crc)
      throw McapFormatError("MCAP: Footer record at offset " + std::to_string(footer_at) + ": summary_crc " +
                            hex32(f.summary_crc) + " does not match the summary's CRC-32 " + hex32(crc));
  }
  McapReadReport report;
  for (std::uint64_t pos = f.summary_start; pos < footer_at;) {
    if (footer_at - pos < mcap::kRecordHeaderSize) return std::nullopt;
    const std::uint8_t op = data_[pos];
    const std::uint64_t len = le64(data_ + pos + 1);
    if (len > footer_at - pos - mcap::kRecordHeaderSize) return std::nullopt;
    mcap::Decoder d(data_ + pos + mcap::kRecordHeaderSize, len, op, pos);
    if (!add_definition(op, d, pos) && op == static_cast<std::uint8_t>(Op::kStatistics))
      report.statistics = statistics_of(mcap::decode_statistics(d));
    // Indexes, summary offsets and unknown records are skipped.
    pos += mcap::kRecordHeaderSize + len;
  }
  if (!report.statistics) return std::nullopt;
  report.has_data_end = report.has_summary = report.has_footer = true;
  report.valid_bytes = size_;
  report.messages = report.statistics->message_count;
  report.chunks = report.statistics->chunk_count;
  return report;
}

McapReadReport McapReader::read(const std::function<void(const McapMessageView&)>& on_message) {
  McapReadReport report;
  schemas_.clear();
  channels_.clear();
  metadata_.clear();

  if (size_ < mcap::kMagicSize) {
    report.truncated = true;
    report.truncation_detail = "file ends inside the leading magic at offset " + std::to_string(size_);
    return report;
  }
  std::uint64_t pos = mcap::kMagicSize;
  report.valid_bytes = pos;
  bool after_data_end = false;
  bool footer_seen = false;

  while (pos < size_) {
    const std::uint64_t avail = size_ - pos;
    if (avail < mcap::kRecordHeaderSize) {
      report.truncated = true;
      report.truncation_detail = "file ends inside a record header at offset " + std::to_string(pos);
      break;
    }
    const std::uint8_t op = data_[pos];
    const std::uint64_t len = le64(data_ + pos + 1);
    if (pos == mcap::kMagicSize && op != static_cast<std::uint8_t>(Op::kHeader))
      throw McapFormatError("MCAP: the first record (offset 8) is a " + record_desc(op, pos) +
                            ", not a Header record");
    if (len > kMaxRecordLength)
      throw McapFormatError("MCAP: " + record_desc(op, pos) + " has impossible length " +
                            std::to_string(len));
    if (len > avail - mcap::kRecordHeaderSize) {
      report.truncated = true;
      report.truncation_detail = "file ends inside a " + record_desc(op, pos) + " (content length " +
                                 std::to_string(len) + ", " +
                                 std::to_string(avail - mcap::kRecordHeaderSize) + " bytes present)";
      break;
    }
    const std::uint8_t* content = data_ + pos + mcap::kRecordHeaderSize;
    mcap::Decoder d(content, len, op, pos);
    auto data_only = [&] {
      if (after_data_end)
        throw McapFormatError("MCAP: " + record_desc(op, pos) + " comes after the Data End record");
    };
    switch (static_cast<Op>(op)) {
      case Op::kHeader: {
        if (pos != mcap::kMagicSize)
          throw McapFormatError("MCAP: second Header record at offset " + std::to_string(pos));
        const mcap::HeaderRecord h = mcap::decode_header(d);
        report.profile = h.profile;
        report.library = h.library;
        break;
      }
      case Op::kSchema:
        add_schema(mcap::decode_schema(d));
        break;
      case Op::kChannel:
        add_channel(mcap::decode_channel(d), pos);
        break;
      case Op::kMessage:
        data_only();
        deliver(mcap::decode_message(d), pos, "", on_message, report);
        break;
      case Op::kChunk:
        data_only();
        read_chunk(content, len, pos, on_message, report);
        ++report.chunks;
        break;
      case Op::kMetadata: {
        data_only();
        mcap::MetadataRecord m = mcap::decode_metadata(d);
        metadata_.push_back(McapMetadata{std::move(m.name), std::move(m.metadata)});
        break;
      }
      case Op::kStatistics:
        report.statistics = statistics_of(mcap::decode_statistics(d));
        break;
      case Op::kDataEnd: {
        data_only();
        const mcap::DataEndRecord de = mcap::decode_data_end(d);
        if (de.data_section_crc != 0) {
          const std::uint32_t crc = crc32_of(data_, pos);
          if (crc != de.data_section_crc)
            throw McapFormatError("MCAP: Data End record at offset " + std::to_string(pos) +
                                  ": data_section_crc " + hex32(de.data_section_crc) +
                                  " does not match the data section's CRC-32 " + hex32(crc));
        }
        report.has_data_end = true;
        after_data_end = true;
        break;
      }
      case Op::kFooter: {
        const mcap::FooterRecord f = mcap::decode_footer(d);
        if (f.summary_start > pos || (f.summary_start != 0 && f.summary_start < mcap::kMagicSize))
          throw McapFormatError("MCAP: Footer record at offset " + std::to_string(pos) +
                                ": impossible summary_start " + std::to_string(f.summary_start));
        if (f.summary_offset_start > pos ||
            (f.summary_offset_start != 0 && f.summary_offset_start < f.summary_start))
          throw McapFormatError("MCAP: Footer record at offset " + std::to_string(pos) +
                                ": impossible summary_offset_start " +
                                std::to_string(f.summary_offset_start));
        if (f.summary_crc != 0) {
          const std::uint64_t start = f.summary_start != 0 ? f.summary_start : pos;
          const std::uint64_t end = pos + mcap::kRecordHeaderSize + 8 + 8;  // through summary_offset_start
          const std::uint32_t crc = crc32_of(data_ + start, end - start);
          if (crc != f.summary_crc)
            throw McapFormatError("MCAP: Footer record at offset " + std::to_string(pos) + ": summary_crc " +
                                  hex32(f.summary_crc) + " does not match the summary's CRC-32 " +
                                  hex32(crc));
        }
        if (f.summary_start != 0) report.has_summary = true;
        report.has_footer = true;
        footer_seen = true;
        break;
      }
      default:
        break;  // Message Index, Chunk Index, Attachment(+Index), Metadata Index, Summary Offset, unknown
    }
    if (after_data_end && op != static_cast<std::uint8_t>(Op::kDataEnd) &&
        op != static_cast<std::uint8_t>(Op::kFooter))
      report.has_summary = true;
    pos += mcap::kRecordHeaderSize + len;
    report.valid_bytes = pos;
    if (footer_seen) break;
  }

  if (footer_seen) {
    const std::uint64_t avail = size_ - pos;
    const std::size_t n = avail < mcap::kMagicSize ? static_cast<std::size_t>(avail) : mcap::kMagicSize;
    if (std::memcmp(data_ + pos, mcap::kMagic, n) != 0)
      throw McapFormatError("MCAP: bad trailing magic at offset " + std::to_string(pos));
    if (n < mcap::kMagicSize) {
      report.truncated = true;
      report.truncation_detail = "file ends inside the trailing magic at offset " + std::to_string(pos);
    } else {
      report.valid_bytes = pos + mcap::kMagicSize;
    }
  }
  return report;
}

}  // namespace cs::recording
