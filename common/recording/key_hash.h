// The DDS instance key hash of a decoded message (OMG DDS-XTypes 1.3 §7.6.8; as the fastddsgen 2.3 getKey
// computes it): the @key fields serialized as big-endian plain CDR, MD5 of it when the key can exceed 16
// bytes (any string key), else the bytes zero-padded. Replay needs it to write keyed topics generically.
#pragma once
#include <array>
#include <cstdint>

#include "recording/cdr_decoder.h"

namespace cs::recording {

std::array<std::uint8_t, 16> key_hash(const DecodedMessage& m);

}  // namespace cs::recording
