// Run state digest: SHA-256 (OpenSSL EVP) of canonical little-endian state records — see state_digest.h.
#include "digest/state_digest.h"

#include <openssl/evp.h>

#include <cstring>
#include <stdexcept>

namespace cs {
namespace {

// Record: u64 step | f64 t | f64 r[3] | f64 v[3] | f64 q[w,x,y,z] | f64 omega[3] = 15 fields of 8 bytes.
constexpr std::size_t kRecordFields = 15;
constexpr std::size_t kRecordBytes = kRecordFields * 8;

void put_u64_le(std::uint64_t x, std::uint8_t* out) {
  for (int k = 0; k < 8; ++k) out[k] = static_cast<std::uint8_t>(x >> (8 * k));
}

void put_f64_le(double x, std::uint8_t* out) {
  std::uint64_t bits = 0;
  static_assert(sizeof(bits) == sizeof(x), "IEEE-754 binary64 expected");
  std::memcpy(&bits, &x, sizeof(bits));
  put_u64_le(bits, out);
}

EVP_MD_CTX* new_sha256_ctx() {
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  if (!ctx) throw std::runtime_error("StateDigest: EVP_MD_CTX_new failed");
  if (EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) != 1) {
    EVP_MD_CTX_free(ctx);
    throw std::runtime_error("StateDigest: EVP_DigestInit_ex(SHA-256) failed");
  }
  return ctx;
}

void update(EVP_MD_CTX* ctx, const void* data, std::size_t n) {
  if (EVP_DigestUpdate(ctx, data, n) != 1) throw std::runtime_error("StateDigest: EVP_DigestUpdate failed");
}

Digest32 final(EVP_MD_CTX* ctx) {
  Digest32 d{};
  unsigned int len = 0;
  if (EVP_DigestFinal_ex(ctx, d.data(), &len) != 1 || len != d.size()) {
    throw std::runtime_error("StateDigest: EVP_DigestFinal_ex failed");
  }
  return d;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

struct StateDigest::Impl {
  EVP_MD_CTX* ctx = nullptr;
  bool finished = false;
  Impl() : ctx(new_sha256_ctx()) {}
  ~Impl() { EVP_MD_CTX_free(ctx); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

StateDigest::StateDigest() : impl_(std::make_unique<Impl>()) {}
StateDigest::~StateDigest() = default;
StateDigest::StateDigest(StateDigest&&) noexcept = default;
StateDigest& StateDigest::operator=(StateDigest&&) noexcept = default;

void StateDigest::add(std::uint64_t step, double t_s, const double r[3], const double v[3],
                      const double q_wxyz[4], const double omega[3]) {
  if (!impl_ || impl_->finished) throw std::logic_error("StateDigest::add after finish()");
  std::uint8_t rec[kRecordBytes];
  std::uint8_t* p = rec;
  put_u64_le(step, p);
  p += 8;
  put_f64_le(t_s, p);
  p += 8;
  for (int k = 0; k < 3; ++k, p += 8) put_f64_le(r[k], p);
  for (int k = 0; k < 3; ++k, p += 8) put_f64_le(v[k], p);
  for (int k = 0; k < 4; ++k, p += 8) put_f64_le(q_wxyz[k], p);
  for (int k = 0; k < 3; ++k, p += 8) put_f64_le(omega[k], p);
  update(impl_->ctx, rec, sizeof(rec));
  ++records_;
}

Digest32 StateDigest::finish() {
  if (!impl_ || impl_->finished) throw std::logic_error("StateDigest::finish called twice");
  impl_->finished = true;
  return final(impl_->ctx);
}

std::string to_hex(const Digest32& d) {
  static const char kHex[] = "0123456789abcdef";
  std::string s(2 * d.size(), '0');
  for (std::size_t k = 0; k < d.size(); ++k) {
    s[2 * k] = kHex[d[k] >> 4];
    s[2 * k + 1] = kHex[d[k] & 0x0f];
  }
  return s;
}

bool from_hex(const std::string& hex, Digest32* out) {
  if (out == nullptr || hex.size() != 2 * out->size()) return false;
  Digest32 d{};
  for (std::size_t k = 0; k < d.size(); ++k) {
    const int hi = hex_value(hex[2 * k]), lo = hex_value(hex[2 * k + 1]);
    if (hi < 0 || lo < 0) return false;
    d[k] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  *out = d;
  return true;
}

Digest32 combine_satellite_digests(const std::map<std::string, Digest32>& per_satellite) {
  EVP_MD_CTX* ctx = new_sha256_ctx();
  try {
    const std::uint8_t zero = 0;
    // std::map<std::string> orders by std::char_traits<char>::compare, i.e. by unsigned bytes (like memcmp).
    for (const auto& [id, digest] : per_satellite) {
      update(ctx, id.data(), id.size());
      update(ctx, &zero, 1);
      update(ctx, digest.data(), digest.size());
    }
    const Digest32 d = final(ctx);
    EVP_MD_CTX_free(ctx);
    return d;
  } catch (...) {
    EVP_MD_CTX_free(ctx);
    throw;
  }
}

}  // namespace cs
