// SHA-256 of a byte string as lowercase hex (scenario fingerprints: every process of a run must load the
// same).
#pragma once
#include <string>

namespace cs {
std::string sha256_hex(const std::string& bytes);
}  // namespace cs
