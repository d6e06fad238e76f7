// Recording digest (see recording_digest.h). A message's canonical bytes interleave field heads (path, kind)
// and values; the heads are interned per shape and only the value bytes are kept (about 1/3 of the canonical
// bytes), in per-topic arenas. Messages of one shape compare like their value bytes (values are
// self-delimiting given the kinds), others compare by their rebuilt canonical bytes. Hashed with OpenSSL EVP
// SHA-256 when hex() is asked.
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

void put_head(std::string& out, const FieldValue& f) {
  put_bytes(out, f.path);
  out.push_back(static_cast<char>(static_cast<std::uint8_t>(f.kind)));
}

void put_value(std::string& out, const FieldValue& f) {
  switch (f.kind) {
    case IdlKind::kInt8:
    case IdlKind::kInt16:
    case IdlKind::kInt32:
    case IdlKind::kInt64:
      put_u64(out, static_cast<std::uint64_t>(f.i));
      break;
    case IdlKind::kFloat:
    case IdlKind::kDouble: {
      std::uint64_t bits = 0;
      static_assert(sizeof bits == sizeof f.d, "IEEE-754 binary64 expected");
      std::memcpy(&bits, &f.d, sizeof bits);
      put_u64(out, bits);
      break;
    }
    case IdlKind::kString:
      put_bytes(out, f.s);
      break;
    case IdlKind::kEnum:
      put_u32(out, f.enum_value);
      break;
    default:
      put_u64(out, f.u);
      break;  // bool, octet, char, unsigned
  }
}

std::uint32_t get_u32(const char* p) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[k])) << (8 * k);
  return v;
}

// Canonical bytes from interned heads and the matching value bytes.
void rebuild(std::string& out, std::string_view heads, std::string_view values) {
  out.clear();
  std::size_t h = 0, v = 0;
  while (h < heads.size()) {
    const std::size_t head = 4 + get_u32(heads.data() + h) + 1;
    out.append(heads.substr(h, head));
    const auto kind = static_cast<IdlKind>(static_cast<unsigned char>(heads[h + head - 1]));
    h += head;
    const std::size_t n = kind == IdlKind::kString ? 4 + get_u32(values.data() + v)
                          : kind == IdlKind::kEnum ? 4
                                                   : 8;
    out.append(values.substr(v, n));
    v += n;
  }
}

std::uint64_t step_of(const DecodedMessage& m) {
  for (const auto& f : m.fields) {
    if (f.path != "step") continue;
    switch (f.kind) {
      case IdlKind::kInt8:
      case IdlKind::kInt16:
      case IdlKind::kInt32:
      case IdlKind::kInt64:
        return static_cast<std::uint64_t>(f.i);
      case IdlKind::kUInt8:
      case IdlKind::kUInt16:
      case IdlKind::kUInt32:
      case IdlKind::kUInt64:
      case IdlKind::kOctet:
        return f.u;
      default:
        return 0;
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
    if (EVP_DigestUpdate(ctx_, data, n) != 1)
      throw std::runtime_error("RecordingDigest: SHA-256 update failed");
  }
  void update_u32(std::uint32_t v) {
    std::uint8_t b[4];
    for (int k = 0; k < 4; ++k) b[k] = static_cast<std::uint8_t>(v >> (8 * k));
    update(b, 4);
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    if (EVP_DigestFinal_ex(ctx_, md, &len) != 1)
      throw std::runtime_error("RecordingDigest: SHA-256 final failed");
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
    if (!key_only || f.key) {
      put_head(out, f);
      put_value(out, f);
    }
  return out;
}

std::uint32_t RecordingDigest::intern(const std::string& heads) {
  auto it = shape_ids_.find(heads);
  if (it != shape_ids_.end()) return it->second;
  const auto id = static_cast<std::uint32_t>(shapes_.size());
  shapes_.push_back(heads);
  shape_ids_.emplace(heads, id);
  return id;
}

void RecordingDigest::add(const std::string& topic, const DecodedMessage& m) {
  thread_local std::string heads, values;
  heads.clear();
  values.clear();
  for (const auto& f : m.fields)
    if (f.key) {
      put_head(heads, f);
      put_value(values, f);
    }
  const std::uint32_t key_shape = intern(heads);
  const std::size_t key_size = values.size();
  heads.clear();
  for (const auto& f : m.fields) {
    put_head(heads, f);
    put_value(values, f);
  }
  const std::uint32_t shape = intern(heads);
  if (heads.size() + values.size() > 0xffffffffu)
    throw std::length_error("RecordingDigest: message larger than 4 GiB");

  Topic& t = topics_[topic];
  if (t.chunks.empty() || t.chunks.back().size() + values.size() > t.chunks.back().capacity()) {
    t.chunks.emplace_back();
    t.chunks.back().reserve(std::max(kChunkBytes, values.size()));
  }
  std::string& chunk = t.chunks.back();
  t.entries.push_back({step_of(m), shape, key_shape, static_cast<std::uint32_t>(t.chunks.size() - 1),
                       static_cast<std::uint32_t>(chunk.size()), static_cast<std::uint32_t>(key_size),
                       static_cast<std::uint32_t>(values.size())});
  chunk.append(values);
  ++count_;
}

bool RecordingDigest::add(const std::string& topic, const IdlSchema& schema, const DecodedMessage& m) {
  if (schema.digest_excluded()) return false;
  add(topic, m);
  return true;
}

std::string RecordingDigest::hex() const {
  Sha256 sha;
  std::string a_bytes, b_bytes;
  for (const auto& [name, t] : topics_) {
    auto key = [&t](const Entry& e) {
      return std::string_view(t.chunks[e.chunk]).substr(e.offset, e.key_size);
    };
    auto all = [&t](const Entry& e) {
      return std::string_view(t.chunks[e.chunk]).substr(e.offset + e.key_size, e.size - e.key_size);
    };
    // string_view compares bytes as unsigned char (char_traits<char>::compare is memcmp-like).
    auto less = [&](const Entry& a, const Entry& b) {
      if (a.step != b.step) return a.step < b.step;
      int c;
      if (a.key_shape == b.key_shape) {
        c = key(a).compare(key(b));
      } else {
        rebuild(a_bytes, shapes_[a.key_shape], key(a));
        rebuild(b_bytes, shapes_[b.key_shape], key(b));
        c = a_bytes.compare(b_bytes);
      }
      if (c != 0) return c < 0;
      if (a.shape == b.shape) return all(a).compare(all(b)) < 0;
      rebuild(a_bytes, shapes_[a.shape], all(a));
      rebuild(b_bytes, shapes_[b.shape], all(b));
      return a_bytes < b_bytes;
    };
    std::vector<Entry> order = t.entries;
    std::sort(order.begin(), order.end(), less);
    for (const Entry& e : order) {
      rebuild(a_bytes, shapes_[e.shape], all(e));
      sha.update_u32(static_cast<std::uint32_t>(name.size()));
      sha.update(name.data(), name.size());
      sha.update_u32(static_cast<std::uint32_t>(a_bytes.size()));
      sha.update(a_bytes.data(), a_bytes.size());
    }
  }
  return sha.hex();
}

std::set<std::string> digest_excluded_fields(const IdlStruct& type) {
  std::set<std::string> names;
  for (const auto& f : type.fields) {
    if (f.comment.find("@digest exclude") != std::string::npos) names.insert(f.name);
  }
  return names;
}

DecodedMessage without_fields(const DecodedMessage& m, const std::set<std::string>& top_level_names) {
  if (top_level_names.empty()) return m;
  DecodedMessage out;
  out.sequences = m.sequences;
  for (const auto& f : m.fields) {
    const std::string top = f.path.substr(0, f.path.find_first_of("[."));
    if (!top_level_names.count(top)) out.fields.push_back(f);
  }
  return out;
}

}  // namespace cs::recording
