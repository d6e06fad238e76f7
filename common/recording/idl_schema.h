// A small OMG IDL 4.2 parser for the subset our topic types use (idl/*.idl): nested modules, structs (single
// inheritance, struct-typed members), enums (with @value), simple typedefs, primitive types, string<N>,
// sequence<T, N>, fixed (multi-dimensional) arrays, @key; other annotations are skipped, @mutable/@optional
// are refused (they change the XCDR1 encoding). It gives the generic CDR decoder (cdr_decoder.h) and the CSV
// export the layout of a recording's messages from the IDL text stored as the channel schema.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cs::recording {

// The numbering is part of the recording digest's canonical encoding (recording_digest.h): append only.
enum class IdlKind {
  kBool,
  kOctet,
  kChar,
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kString,
  kEnum,
  kStruct,
  kSequence
};

// "double", "string", "enum", ... (for messages).
const char* idl_kind_name(IdlKind kind);
// Size in bytes of a primitive kind in CDR (enums: 4); 0 for string, struct, sequence.
std::size_t idl_primitive_size(IdlKind kind);

struct IdlStruct;

struct IdlEnumerator {
  std::string name;
  std::uint32_t value = 0;
};

struct IdlType {
  IdlKind kind = IdlKind::kInt32;
  std::string name;                              // "double", "string<32>", "constellation::Severity", ...
  std::uint32_t bound = 0;                       // kString, kSequence: maximum length; 0 = unbounded
  std::vector<IdlEnumerator> enumerators;        // kEnum, in declaration order
  std::shared_ptr<const IdlStruct> struct_type;  // kStruct
  std::shared_ptr<const IdlType> element;        // kSequence: element type

  // kEnum: the enumerator with this value, nullptr when there is none.
  const IdlEnumerator* enumerator(std::uint32_t value) const;
};

struct IdlField {
  std::string name;
  std::shared_ptr<const IdlType> type;
  std::vector<std::uint32_t> array_dims;  // {} = not an array; {2, 3} = name[2][3]
  bool key = false;                       // @key
  std::string comment;                    // trailing "// ..." comment of the declaration, without "//"
};

// Held by shared_ptr in the schema (enable_shared_from_this lets decode_cdr cache its compiled form safely).
struct IdlStruct : std::enable_shared_from_this<IdlStruct> {
  std::string qualified_name;    // "constellation::SatelliteState"
  std::vector<IdlField> fields;  // a base struct's fields come first
  bool has_key() const;
};

class IdlParseError : public std::runtime_error {
 public:
  IdlParseError(int line, int column, const std::string& message);
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_;
  int column_;
};

class IdlSchema {
 public:
  // Throws IdlParseError ("line:col: message", 1-based) on anything outside the supported subset.
  static IdlSchema parse(const std::string& idl_text);

  // Qualified name, with or without leading "::"; nullptr when unknown. Valid while this schema (or a copy)
  // lives.
  const IdlStruct* find_struct(const std::string& qualified_name) const;
  // Enum, struct or typedef'd type by qualified name; nullptr when unknown.
  std::shared_ptr<const IdlType> find_type(const std::string& qualified_name) const;
  // Qualified names of every struct, in declaration order.
  std::vector<std::string> struct_names() const;

  // True when the text holds a comment line "// @digest exclude: <reason>": the topic's messages are not
  // reproducible from run to run and stay out of the recording digest.
  bool digest_excluded() const { return digest_excluded_; }
  const std::string& digest_exclude_reason() const { return digest_exclude_reason_; }

 private:
  friend class IdlParser;
  std::vector<std::shared_ptr<const IdlStruct>> structs_;
  std::map<std::string, std::shared_ptr<const IdlType>> types_;  // by qualified name
  bool digest_excluded_ = false;
  std::string digest_exclude_reason_;
};

}  // namespace cs::recording
