// Recording digest: SHA-256 of a recording's decoded message contents in a canonical order (topic, step, key,
// contents), identical for two runs of the same scenario whatever the arrival order. Raw CDR bytes cannot be
// hashed (Fast CDR leaves alignment padding uninitialised), so values are hashed in a canonical encoding:
//   field   = path (u32 length + bytes) | kind (u8, IdlKind numbering) | value
//   value   = u64 (bool, octet, char, unsigned) | i64 (signed) | float64 bit pattern (float, double)
//             | u32 length + bytes (string) | u32 (enum value); every integer little-endian
//   message = its fields in decoded order
// Messages are sorted by topic name (bytewise), step field (u64, 0 without one), the canonical bytes of the
// key fields (key=true, in order), then the message's canonical bytes; duplicates are kept. Hash = SHA-256
// over, for each message: topic (u32 length + bytes) | u32 canonical byte count | canonical bytes.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "recording/cdr_decoder.h"
#include "recording/idl_schema.h"

namespace cs::recording {

// Top-level fields of a type whose IDL comment holds "@digest exclude" (e.g. a launch's run id): the digest
// leaves them out, as it leaves out whole types marked so (IdlSchema::digest_excluded()).
std::set<std::string> digest_excluded_fields(const IdlStruct& type);
// The message without the fields (and their elements) named at top level.
DecodedMessage without_fields(const DecodedMessage& m, const std::set<std::string>& top_level_names);

class RecordingDigest {
 public:
  // Adds one message of a topic. Messages of a topic whose schema is digest_excluded() are not added by the
  // caller (or use the overload below).
  void add(const std::string& topic, const DecodedMessage& m);
  // Adds m unless schema.digest_excluded(); returns whether it was added.
  bool add(const std::string& topic, const IdlSchema& schema, const DecodedMessage& m);

  std::string hex() const;  // SHA-256 hex over every added message in canonical order
  std::uint64_t message_count() const { return count_; }

  // The canonical bytes of one message (all fields, or only its key fields).
  static std::string canonical_bytes(const DecodedMessage& m, bool key_only = false);

 private:
  // One message: the value bytes of its key fields then of all its fields, in a chunk of its topic's arena;
  // the paths and kinds (the same for most messages of a topic) are interned as shapes.
  struct Entry {
    std::uint64_t step;
    std::uint32_t shape;      // heads (path + kind) of all fields
    std::uint32_t key_shape;  // heads of the key fields
    std::uint32_t chunk;
    std::uint32_t offset;
    std::uint32_t key_size;
    std::uint32_t size;  // key values + all values
  };
  struct Topic {
    std::vector<std::string> chunks;
    std::vector<Entry> entries;
  };
  std::uint32_t intern(const std::string& heads);

  std::map<std::string, Topic> topics_;
  std::vector<std::string> shapes_;
  std::map<std::string, std::uint32_t> shape_ids_;
  std::uint64_t count_ = 0;
};

}  // namespace cs::recording
