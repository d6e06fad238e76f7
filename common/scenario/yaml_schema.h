// Private to common/scenario: a typed, key-checked walk over yaml-cpp nodes. Every problem becomes a
// ScenarioError "FILE:LINE:COLUMN: key 'dotted.path[index].key': MESSAGE" (1-based, from the yaml-cpp mark).
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace cs::yaml_schema {

// Throws ScenarioError at a yaml-cpp mark (0-based; a null mark gives line 0, column 0).
[[noreturn]] void fail(const std::string& file, const YAML::Mark& mark, const std::string& key,
                       const std::string& message);

// Optimal-string-alignment distance (insertions, deletions, substitutions, adjacent transpositions).
std::size_t edit_distance(const std::string& a, const std::string& b);
// The option closest to word if its distance is at most max_distance (ties: the first listed).
std::optional<std::string> closest(const std::string& word, const std::vector<std::string>& options,
                                   std::size_t max_distance = 2);
std::string join(const std::vector<std::string>& words, const std::string& separator = ", ");
// Shortest round-trip-free human form of a number: 5400, 0.1, 1e-11.
std::string format_number(double x);

// A closed, open or half-open interval of doubles that can describe itself ("> 0", "in [0, 1)").
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range any() { return {}; }
  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range half_open(double lo, double hi) { return {lo, hi, false, true}; }  // [lo, hi)

  bool contains(double x) const;
  bool unbounded() const;
  std::string describe() const;  // "> 0", ">= 0", "in [0, 1]", "" when unbounded
};

class Map;

// One node of the document together with where it is: its dotted key path and the mark to report.
class Value {
 public:
  Value(const std::string* file, YAML::Node node, std::string path, YAML::Mark mark);

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  const YAML::Mark& mark() const { return mark_; }
  const std::string& file() const { return *file_; }
  bool is_null() const { return !node_.IsDefined() || node_.IsNull(); }

  [[noreturn]] void fail(const std::string& message) const;
  // What the node holds, for messages: 'text', "nothing (an empty value)", "a list of 2 items", "a mapping".
  std::string found() const;

  double number(const Range& range = Range::any()) const;             // a finite number within range
  long long integer(long long lo, long long hi) const;                // an integer in lo..hi
  std::uint64_t unsigned_integer() const;                             // 0 .. 2^64-1
  bool boolean() const;                                               // true or false
  std::string string() const;                                         // any scalar, non-empty
  std::size_t choice(const std::vector<std::string>& options) const;  // index of the word given
  std::vector<double> numbers(std::size_t count, const Range& range = Range::any()) const;
  std::vector<Value> list() const;                       // a sequence (possibly empty)
  Map map(std::vector<std::string> allowed_keys) const;  // a mapping with only these keys

 private:
  const std::string* file_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
};

// A mapping whose keys have been checked: every key is a scalar, appears once and is one of the allowed keys.
class Map {
 public:
  Map(const Value& self, std::vector<std::string> allowed_keys);

  const Value& self() const { return self_; }
  bool has(const std::string& key) const { return find(key) != nullptr; }
  std::optional<Value> get(const std::string& key) const;
  // The value of a required key; when it is missing, the error points at this mapping.
  Value require(const std::string& key) const;
  // Where the key itself was written (for errors about the key rather than its value).
  const YAML::Mark& key_mark(const std::string& key) const;
  std::string child_path(const std::string& key) const;
  // Keys present among the given ones, in document order.
  std::vector<std::string> present(const std::vector<std::string>& keys) const;
  [[noreturn]] void fail_at_key(const std::string& key, const std::string& message) const;

 private:
  struct Entry {
    std::string key;
    YAML::Mark key_mark;
    Value value;
  };
  const Entry* find(const std::string& key) const;

  Value self_;
  std::vector<Entry> entries_;
};

}  // namespace cs::yaml_schema
