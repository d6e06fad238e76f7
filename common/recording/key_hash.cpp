// Key hash from the decoded key fields: big-endian CDR (XTypes 1.3 §7.6.8), MD5 through OpenSSL.
#include "recording/key_hash.h"

#include <cstring>
#include <vector>

#include <openssl/evp.h>

namespace cs::recording {
namespace {

class BigEndianCdr {
 public:
  void align(std::size_t n) {
    while (bytes.size() % n != 0) bytes.push_back(0);
  }
  void put(std::uint64_t v, std::size_t n) {
    align(n);
    for (std::size_t i = 0; i < n; ++i) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * (n - 1 - i))));
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size() + 1), 4);
    bytes.insert(bytes.end(), s.begin(), s.end());
    bytes.push_back(0);
  }
  std::vector<std::uint8_t> bytes;
};

}  // namespace

std::array<std::uint8_t, 16> key_hash(const DecodedMessage& m) {
  BigEndianCdr cdr;
  bool unbounded = false;
  for (const FieldValue& f : m.fields) {
    if (!f.key) continue;
    switch (f.kind) {
      case IdlKind::kString:
        cdr.put_string(f.s);
        unbounded = true;
        break;
      case IdlKind::kEnum:
        cdr.put(f.enum_value, 4);
        break;
      case IdlKind::kFloat: {
        float x = static_cast<float>(f.d);
        std::uint32_t u;
        std::memcpy(&u, &x, 4);
        cdr.put(u, 4);
        break;
      }
      case IdlKind::kDouble: {
        std::uint64_t u;
        std::memcpy(&u, &f.d, 8);
        cdr.put(u, 8);
        break;
      }
      case IdlKind::kInt8:
      case IdlKind::kInt16:
      case IdlKind::kInt32:
      case IdlKind::kInt64:
        cdr.put(static_cast<std::uint64_t>(f.i), idl_primitive_size(f.kind));
        break;
      default:
        cdr.put(f.u, idl_primitive_size(f.kind));
        break;
    }
  }
  std::array<std::uint8_t, 16> h{};
  if (unbounded || cdr.bytes.size() > 16) {
    unsigned int len = 0;
    unsigned char md[EVP_MAX_MD_SIZE];
    EVP_Digest(cdr.bytes.data(), cdr.bytes.size(), md, &len, EVP_md5(), nullptr);
    std::memcpy(h.data(), md, 16);
  } else {
    std::memcpy(h.data(), cdr.bytes.data(), cdr.bytes.size());
  }
  return h;
}

}  // namespace cs::recording
