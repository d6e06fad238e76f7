// Generic (type-agnostic) decoder of XCDR1 plain-CDR payloads (OMG DDS-XTypes 1.3 §7.4 "XCDR1", as written
// by Fast CDR 1.0 for our final structs), driven by a struct parsed from IDL (idl_schema.h): turns a recorded
// payload into a flat list of named values (CSV export, plots, recording digest) with no code per topic.
//
// Payload: 4-byte encapsulation header {0x00, 0x00 = CDR_BE | 0x01 = CDR_LE, options (ignored) x2}, then the
// struct's members in order; primitives aligned to their size (1, 2, 4, 8) counted from the byte after the
// header; boolean/octet/char 1 byte; enum uint32; string = uint32 length including the NUL, bytes, NUL;
// sequence = uint32 count, elements; array = elements.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "recording/idl_schema.h"

namespace cs::recording {

struct FieldValue {
  std::string path;                // "r_eci_m[0]", "failures[1].sat_id", "state_digest[31]"
  IdlKind kind = IdlKind::kUInt8;  // primitive kind, kString or kEnum
  std::uint64_t u = 0;             // unsigned ints, bool, octet, char
  std::int64_t i = 0;              // signed ints
  double d = 0;                    // float/double
  std::string s;                   // strings; for enums the enumerator name (the decimal value if unknown)
  std::uint32_t enum_value = 0;
  bool key = false;  // part of the @key of the top-level struct

  // CSV-ready text: double %.17g and float %.9g (round-trip exact), integers in decimal, boolean true/false,
  // char as itself (\xNN when not printable), enum names, strings as they are.
  std::string to_text() const;
  // Numeric value (bool 0/1, enum its value); NaN for strings.
  double as_number() const;
};

struct SequenceLength {
  std::uint32_t sequence_id = 0;  // CdrDecoder::sequence_paths() index of the sequence member
  std::uint32_t length = 0;
};

struct DecodedMessage {
  std::vector<FieldValue> fields;                         // every leaf value in declaration order
  std::vector<SequenceLength> sequences;                  // the length of every sequence met, in order
  const FieldValue* find(const std::string& path) const;  // nullptr when absent
};

// Short buffer, bad header, string without NUL, string or sequence longer than its bound, boolean not 0/1.
class CdrDecodeError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace detail {
// One step of a compiled struct: a leaf read, or a sequence whose element ops follow it up to body_end.
struct CdrOp {
  enum class Code : std::uint8_t { kPrimitive, kString, kEnum, kSequence };
  Code code = Code::kPrimitive;
  IdlKind kind = IdlKind::kUInt8;
  std::uint8_t size = 0;  // kPrimitive/kEnum: bytes (also the alignment)
  bool key = false;
  std::uint32_t bound = 0;                   // kString/kSequence: 0 = unbounded
  std::uint32_t body_end = 0;                // kSequence: index past the element's ops
  std::uint32_t sequence_id = 0;             // kSequence
  std::uint32_t element_min_size = 0;        // kSequence: fewest bytes one element can take
  std::string path;                          // relative to the enclosing sequence element ("" / ".x" / "[2]")
  std::shared_ptr<const IdlType> enum_type;  // kEnum
};
}  // namespace detail

// A struct compiled once into a flat list of operations; decode() then runs over every message of a channel.
class CdrDecoder {
 public:
  explicit CdrDecoder(const IdlStruct& type);  // self-contained: the schema need not outlive it

  DecodedMessage decode(const std::uint8_t* data, std::size_t size) const;
  // Same, reusing out's storage (no allocation once it has seen the largest message): the fast path.
  void decode(const std::uint8_t* data, std::size_t size, DecodedMessage& out) const;

  const std::string& type_name() const { return type_name_; }
  // One pattern per sequence member, SequenceLength::sequence_id indexes it: "failures[]", "a[1][]",
  // "s[].x[]"
  // ("[]" stands for the index of an enclosing sequence).
  const std::vector<std::string>& sequence_paths() const { return sequence_paths_; }
  // Flattened leaf paths in declaration order when sequence k holds max_lengths[k] elements (missing = 0).
  std::vector<std::string> paths(const std::vector<std::uint32_t>& max_lengths) const;

 private:
  struct Reader;
  void run(std::size_t begin, std::size_t end, const std::string& prefix, Reader& r, DecodedMessage& out,
           std::size_t& n) const;
  void list_paths(std::size_t begin, std::size_t end, const std::string& prefix,
                  const std::vector<std::uint32_t>& max_lengths, std::vector<std::string>& out) const;

  std::string type_name_;
  std::vector<detail::CdrOp> ops_;
  std::vector<std::string> sequence_paths_;
};

// Decodes one payload. The compiled type is cached per thread for structs owned by an IdlSchema (a struct
// copied out of one is compiled at each call); CdrDecoder with a reused DecodedMessage is faster still.
DecodedMessage decode_cdr(const IdlStruct& type, const std::uint8_t* data, std::size_t size);

// Column layout of a CSV of one channel: observe() every message first (each sequence gets as many columns
// as its longest occurrence), then header() and one row() per message (empty cells past a sequence's end).
class CsvLayout {
 public:
  explicit CsvLayout(const CdrDecoder& decoder);  // keeps a reference: the decoder must outlive it

  void observe(const DecodedMessage& m);
  std::vector<std::string> paths() const;   // "r_eci_m[0]", ...
  std::vector<std::string> header() const;  // "r_eci_m[0] (m)", ... (csv_column_name + unit_of_field)
  // One cell per column; throws std::logic_error for a value without a column (a message not observed).
  std::vector<std::string> row(const DecodedMessage& m) const;

 private:
  void refresh() const;

  const CdrDecoder& decoder_;
  std::vector<std::uint32_t> max_lengths_;
  mutable bool stale_ = true;
  mutable std::vector<std::string> paths_;
  mutable std::unordered_map<std::string, std::size_t> column_;
};

}  // namespace cs::recording
