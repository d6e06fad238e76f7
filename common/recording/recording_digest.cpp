// Recording digest (see recording_digest.h): canonical byte strings kept in per-topic arenas, sorted and hashed
// with OpenSSL EVP SHA-256 when hex() is asked.
#include "recording/recording_digest.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace cs::recording {
namespace {

constexpr std::size_t kChunkBytes = 4u << 20;

void put_u32(std::string& out, std::uint32_t v) {
  char b[4];
  for (int k = 0; k < 4; ++k) b[k] = static_cast<char>(v >> (8 * k));
  out.append(b, 4);
}

void put_u64(std::string& out, std::uint64_t v) {
  char b[8];
  for (int k = 0; k < 8; ++k) b[k] = static_cast<char>(v >> (8 * k));
  out.append(b, 8);
}

void put_bytes(std::string& out, const std::string& s) {
  if (s.size() > 0xffffffffu) throw std::length_error("RecordingDigest: string longer than 4 GiB");
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}

void put_field(std::string& out, const FieldValue& f) {
  put_bytes(out, f.path);
  out.push_back(static_cast<char>(static_cast<std::uint8_t>(f.kind)));
  switch (f.kind) {
    case IdlKind::kInt8:
    case IdlKind::kInt16:
    case IdlKind::kInt32:
    case IdlKind::kInt64: put_u64(out, static_cast<std::uint64_t>(f.i)); break;
    case IdlKind::kFloat:
    case IdlKind::kDouble: {
      std::uint64_t bits = 0;
      static_assert(sizeof bits == sizeof f.d, "IEEE-754 binary64 expected");
      std::memcpy(&bits, &f.d, sizeof bits);
      put_u64(out, bits);
      break;
    }
    case IdlKind::kString: put_bytes(out, f.s); break;
    case IdlKind::kEnum: put_u32(out, f.enum_value); break;
    default: put_u64(out, f.u); break;  // bool, octet, char, unsigned
  }
}

std::uint64_t step_of(const DecodedMessage& m) {
  for (const auto& f : m.fields) {
    if (f.path != "step") continue;
    switch (f.kind) {
      case IdlKind::kInt8:
      case IdlKind::kInt16:
      case IdlKind::kInt32:
      case IdlKind::kInt64: return static_cast<std::uint64_t>(f.i);
      case IdlKind::kUInt8:
      case IdlKind::kUInt16:
      case IdlKind::kUInt32:
      case IdlKind::kUInt64:
      case IdlKind::kOctet: return f.u;
      default: return 0;
    }
  }
  return 0;
}

class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new()) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_, EVP_sha256(), nullptr) != 1) {
      EVP_MD_CTX_free(ctx_);
      throw std::runtime_error("RecordingDigest: SHA-256 initialisation failed");
    }
  }
  ~Sha256() { EVP_MD_CTX_free(ctx_); }
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, std::size_t n) {
    if (EVP_DigestUpdate(ctx_, data, n) != 1) throw std::runtime_error("RecordingDigest: SHA-256 update failed");
  }
  void update_u32(std::uint32_t v) {
    std::uint8_t b[4];
    for (int k = 0; k < 4; ++k) b[k] = static_cast<std::uint8_t>(v >> (8 * k));
    update(b, 4);
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    if (EVP_DigestFinal_ex(ctx_, md, &len) != 1) throw std::runtime_error("RecordingDigest: SHA-256 final failed");
    static const char kHex[] = "0123456789abcdef";
    std::string out;
    for (unsigned int k = 0; k < len; ++k) {
      out.push_back(kHex[md[k] >> 4]);
      out.push_back(kHex[md[k] & 15]);
    }
    return out;
  }

 private:
  EVP_MD_CTX* ctx_;
};

}  // namespace

std::string RecordingDigest::canonical_bytes(const DecodedMessage& m, bool key_only) {
  std::string out;
  for (const auto& f : m.fields)
    if (!key_only || f.key) put_field(out, f);
  return out;
}

void RecordingDigest::add(const std::string& topic, const DecodedMessage& m) {
  thread_local std::string bytes;
  bytes.clear();
  for (const auto& f : m.fields)
    if (f.key) put_field(bytes, f);
  const std::size_t key_size = bytes.size();
  for (const auto& f : m.fields) put_field(bytes, f);
  if (bytes.size() > 0xffffffffu) throw std::length_error("RecordingDigest: message larger than 4 GiB");

  Topic& t = topics_[topic];
  if (t.chunks.empty() || t.chunks.back().size() + bytes.size() > t.chunks.back().capacity()) {
    t.chunks.emplace_back();
    t.chunks.back().reserve(std::max(kChunkBytes, bytes.size()));
  }
  std::string& chunk = t.chunks.back();
  t.entries.push_back({step_of(m), static_cast<std::uint32_t>(t.chunks.size() - 1),
                       static_cast<std::uint32_t>(chunk.size()), static_cast<std::uint32_t>(key_size),
                       static_cast<std::uint32_t>(bytes.size())});
  chunk.append(bytes);
  ++count_;
}

bool RecordingDigest::add(const std::string& topic, const IdlSchema& schema, const DecodedMessage& m) {
  if (schema.digest_excluded()) return false;
  add(topic, m);
  return true;
}

std::string RecordingDigest::hex() const {
  Sha256 sha;
  for (const auto& [name, t] : topics_) {
    auto key = [&t](const Entry& e) { return std::string_view(t.chunks[e.chunk]).substr(e.offset, e.key_size); };
    auto all = [&t](const Entry& e) {
      return std::string_view(t.chunks[e.chunk]).substr(e.offset + e.key_size, e.size - e.key_size);
    };
    std::vector<Entry> order = t.entries;
    std::sort(order.begin(), order.end(), [&](const Entry& a, const Entry& b) {
      if (a.step != b.step) return a.step < b.step;
      // string_view compares bytes as unsigned char (char_traits<char>::compare is memcmp-like).
      if (const int c = key(a).compare(key(b)); c != 0) return c < 0;
      return all(a).compare(all(b)) < 0;
    });
    for (const Entry& e : order) {
      sha.update_u32(static_cast<std::uint32_t>(name.size()));
      sha.update(name.data(), name.size());
      const std::string_view bytes = all(e);
      sha.update_u32(static_cast<std::uint32_t>(bytes.size()));
      sha.update(bytes.data(), bytes.size());
    }
  }
  return sha.hex();
}

}  // namespace cs::recording
