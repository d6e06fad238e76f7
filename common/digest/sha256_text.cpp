// SHA-256 (OpenSSL EVP) of a byte string, as hex.
#include "digest/sha256_text.h"

#include <openssl/evp.h>

#include <cstdio>

namespace cs {
std::string sha256_hex(const std::string& bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr);
  std::string hex;
  char buf[3];
  for (unsigned int i = 0; i < len; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", md[i]);
    hex += buf;
  }
  return hex;
}
}  // namespace cs
