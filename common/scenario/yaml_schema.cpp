// Typed, key-checked reading of yaml-cpp nodes for the scenario loader: values, ranges, mappings, errors.
#include "scenario/yaml_schema.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <utility>

#include "scenario/scenario_loader.h"

namespace cs::yaml_schema {

namespace {

// yaml-cpp gives a quoted scalar the non-specific tag "!", a plain one "?".
bool is_quoted(const YAML::Node& n) { return n.Tag() == "!"; }

bool valid(const YAML::Mark& m) { return m.line >= 0 && m.column >= 0; }

std::string quote(const std::string& s) {
  constexpr std::size_t kMax = 60;
  if (s.size() <= kMax) return "'" + s + "'";
  return "'" + s.substr(0, kMax) + "...'";
}

std::optional<double> parse_double(const std::string& text) {
  std::string_view s(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+' || s.front() == ' ') return std::nullopt;
  double x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x, std::chars_format::general);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

template <class Int>
std::optional<Int> parse_int(const std::string& text) {
  std::string_view s(text);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty() || s.front() == '+') return std::nullopt;
  Int x = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x, 10);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return x;
}

std::string describe_int_range(long long lo, long long hi) {
  if (hi >= std::numeric_limits<int>::max()) return ">= " + std::to_string(lo);
  return "in " + std::to_string(lo) + ".." + std::to_string(hi);
}

std::string with_range(const std::string& what, const Range& r) {
  return r.unbounded() ? what : what + " " + r.describe();
}

}  // namespace

void fail(const std::string& file, const YAML::Mark& mark, const std::string& key,
          const std::string& message) {
  const bool ok = valid(mark);
  throw ScenarioError(file, ok ? mark.line + 1 : 0, ok ? mark.column + 1 : 0, key, message);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::optional<std::string> closest(const std::string& word, const std::vector<std::string>& options,
                                   std::size_t max_distance) {
  std::optional<std::string> best;
  std::size_t best_d = max_distance + 1;
  for (const auto& o : options) {
    // The distance is at least the difference in length: skip the O(|word| |o|) table (a megabyte of
    // hostile text would take seconds and gigabytes) when it cannot be within max_distance.
    const std::size_t shorter = std::min(word.size(), o.size());
    if (std::max(word.size(), o.size()) - shorter > max_distance) continue;
    const std::size_t d = edit_distance(word, o);
    if (d < best_d) {
      best_d = d;
      best = o;
    }
  }
  return best;
}

std::string join(const std::vector<std::string>& words, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i) out += separator;
    out += words[i];
  }
  return out;
}

std::string format_number(double x) {
  char buf[64];
  if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

bool Range::contains(double x) const {
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

bool Range::unbounded() const { return std::isinf(lo) && std::isinf(hi); }

std::string Range::describe() const {
  if (unbounded()) return "";
  if (std::isinf(hi)) return (lo_open ? "> " : ">= ") + format_number(lo);
  if (std::isinf(lo)) return (hi_open ? "< " : "<= ") + format_number(hi);
  return std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
         (hi_open ? ")" : "]");
}

// ---------------------------------------------------------------------------------------------------------------
Value::Value(const std::string* file, YAML::Node node, std::string path, YAML::Mark mark)
    : file_(file), node_(std::move(node)), path_(std::move(path)), mark_(mark) {}

void Value::fail(const std::string& message) const { yaml_schema::fail(*file_, mark_, path_, message); }

std::string Value::found() const {
  if (is_null()) return "nothing (an empty value)";
  if (node_.IsScalar()) return (is_quoted(node_) ? "the quoted string " : "") + quote(node_.Scalar());
  if (node_.IsSequence()) {
    const std::size_t n = node_.size();
    return "a list of " + std::to_string(n) + (n == 1 ? " item" : " items");
  }
  if (node_.IsMap()) return "a mapping";
  return "an unknown kind of node";
}

double Value::number(const Range& range) const {
  const std::string expected = with_range("a number", range);
  if (!node_.IsScalar()) fail("expected " + expected + ", got " + found());
  const auto x = parse_double(node_.Scalar());
  if (!x) fail("expected " + expected + ", got " + found());
  if (is_quoted(node_)) fail("expected " + expected + ", got " + found() + " (write numbers without quotes)");
  if (!range.contains(*x)) fail("out of range: must be " + range.describe() + ", got " + node_.Scalar());
  return *x;
}

long long Value::integer(long long lo, long long hi) const {
  const std::string expected = "an integer " + describe_int_range(lo, hi);
  if (!node_.IsScalar() || is_quoted(node_)) fail("expected " + expected + ", got " + found());
  const auto x = parse_int<long long>(node_.Scalar());
  if (!x) fail("expected " + expected + ", got " + found());
  if (*x < lo || *x > hi)
    fail("out of range: must be " + describe_int_range(lo, hi) + ", got " + node_.Scalar());
  return *x;
}

std::uint64_t Value::unsigned_integer() const {
  const std::string expected = "an integer in 0..18446744073709551615";
  if (!node_.IsScalar() || is_quoted(node_)) fail("expected " + expected + ", got " + found());
  const auto x = parse_int<std::uint64_t>(node_.Scalar());
  if (!x) fail("expected " + expected + ", got " + found());
  return *x;
}

bool Value::boolean() const {
  if (node_.IsScalar() && !is_quoted(node_)) {
    const std::string& s = node_.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail("expected a bool (true or false), got " + found());
}

std::string Value::string() const {
  if (!node_.IsScalar()) fail("expected a string, got " + found());
  if (node_.Scalar().empty()) fail("expected a non-empty string, got an empty one");
  return node_.Scalar();
}

std::size_t Value::choice(const std::vector<std::string>& options) const {
  const std::string expected = "one of " + join(options, ", ");
  if (!node_.IsScalar()) fail("expected " + expected + "; got " + found());
  const auto it = std::find(options.begin(), options.end(), node_.Scalar());
  if (it != options.end()) return static_cast<std::size_t>(it - options.begin());
  std::string msg = "expected " + expected + "; got " + found();
  if (const auto c = closest(node_.Scalar(), options)) msg += ", did you mean '" + *c + "'?";
  fail(msg);
}

std::vector<double> Value::numbers(std::size_t count, const Range& range) const {
  const std::string expected = "a list of " + std::to_string(count) + " numbers";
  if (!node_.IsSequence() || node_.size() != count) fail("expected " + expected + ", got " + found());
  std::vector<double> out;
  for (const Value& item : list()) out.push_back(item.number(range));
  return out;
}

std::vector<Value> Value::list() const {
  if (!node_.IsSequence()) fail("expected a list, got " + found());
  std::vector<Value> out;
  std::size_t i = 0;
  for (const auto& item : node_) {
    const YAML::Mark m = valid(item.Mark()) ? item.Mark() : mark_;
    out.emplace_back(file_, item, path_ + "[" + std::to_string(i) + "]", m);
    ++i;
  }
  return out;
}

Map Value::map(std::vector<std::string> allowed_keys) const { return Map(*this, std::move(allowed_keys)); }

// ---------------------------------------------------------------------------------------------------------------
Map::Map(const Value& self, std::vector<std::string> allowed_keys) : self_(self) {
  const YAML::Node& node = self.node();
  if (!node.IsMap()) self.fail("expected a mapping (key: value lines), got " + self.found());
  for (const auto& pair : node) {
    const YAML::Node k = pair.first;  // copies: the iterator's pair is a temporary
    if (!k.IsScalar()) {
      Value(&self.file(), k, self.path(), k.Mark())
          .fail("expected a key name, got " + Value(&self.file(), k, "", k.Mark()).found());
    }
    const std::string key = k.Scalar();
    const std::string path = child_path(key);
    if (const Entry* first = find(key)) {
      yaml_schema::fail(self.file(), k.Mark(), path,
                        "duplicate key; it was already given at line " +
                            std::to_string(first->key_mark.line + 1) + ", column " +
                            std::to_string(first->key_mark.column + 1));
    }
    if (std::find(allowed_keys.begin(), allowed_keys.end(), key) == allowed_keys.end()) {
      std::string msg = "unknown key";
      if (const auto c = closest(key, allowed_keys)) msg += ", did you mean '" + *c + "'?";
      msg += " (allowed here: " + join(allowed_keys) + ")";
      yaml_schema::fail(self.file(), k.Mark(), path, msg);
    }
    const YAML::Node v = pair.second;
    // An empty value has no text of its own: point at its key (its mark is often the next line).
    const bool use_key_mark = !v.IsDefined() || v.IsNull() || !valid(v.Mark());
    entries_.push_back(
        Entry{key, k.Mark(), Value(&self.file(), v, path, use_key_mark ? k.Mark() : v.Mark())});
  }
}

const Map::Entry* Map::find(const std::string& key) const {
  for (const auto& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

std::optional<Value> Map::get(const std::string& key) const {
  if (const Entry* e = find(key)) return e->value;
  return std::nullopt;
}

Value Map::require(const std::string& key) const {
  if (const Entry* e = find(key)) return e->value;
  yaml_schema::fail(self_.file(), self_.mark(), child_path(key),
                    "missing required key '" + key + "' in this mapping");
}

const YAML::Mark& Map::key_mark(const std::string& key) const {
  if (const Entry* e = find(key)) return e->key_mark;
  return self_.mark();
}

std::string Map::child_path(const std::string& key) const {
  return self_.path().empty() ? key : self_.path() + "." + key;
}

std::vector<std::string> Map::present(const std::vector<std::string>& keys) const {
  std::vector<std::string> out;
  for (const auto& e : entries_) {
    if (std::find(keys.begin(), keys.end(), e.key) != keys.end()) out.push_back(e.key);
  }
  return out;
}

void Map::fail_at_key(const std::string& key, const std::string& message) const {
  yaml_schema::fail(self_.file(), key_mark(key), child_path(key), message);
}

}  // namespace cs::yaml_schema
