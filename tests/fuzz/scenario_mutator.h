// Structured mutations of scenario YAML text for the fuzz tests: byte and line edits, indentation, hostile
// scalars (NaN, .inf, 1e309, 2^64, huge and empty strings, unicode, ~, lists for maps), key renames and
// duplicates, deep nesting, anchors and aliases (alias bombs, self references), tabs, NUL bytes, document
// markers and truncation. Deterministic for a given Rng.
#pragma once
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "fuzz_common.h"

namespace cs::fuzz {

// A span of text: [begin, end).
struct Span {
  std::size_t begin = 0, end = 0;
};

inline bool is_space(char c) { return c == ' ' || c == '\t'; }

// The scalar tokens of the text: values (after "key: ", "- ", "[", "{", ",") and keys (followed by ':').
struct Tokens {
  std::vector<Span> values, keys;
};

inline Tokens scan_tokens(const std::string& t) {
  Tokens out;
  std::size_t i = 0;
  const std::size_t n = t.size();
  while (i < n) {
    const std::size_t line_end = std::min(n, t.find('\n', i));
    std::size_t j = i;
    while (j < line_end && is_space(t[j])) ++j;
    if (j < line_end && t[j] == '#') {
      i = line_end + 1;
      continue;
    }
    char prev = '\n';  // the previous non-space structural character
    while (j < line_end) {
      const char c = t[j];
      if (c == '#' && j > 0 && is_space(t[j - 1])) break;  // comment
      if (is_space(c)) {
        ++j;
        continue;
      }
      if (c == '[' || c == '{' || c == ',' || c == ']' || c == '}' ||
          (c == ':' && (j + 1 == line_end || is_space(t[j + 1]))) ||
          (c == '-' && (j + 1 == line_end || is_space(t[j + 1])))) {
        prev = c;
        ++j;
        continue;
      }
      // A token: up to a flow indicator, ": ", " #" or the end of the line.
      std::size_t k = j;
      const bool in_flow = prev == '[' || prev == '{' || prev == ',';
      while (k < line_end) {
        const char d = t[k];
        if (in_flow && (d == ',' || d == ']' || d == '}')) break;
        if (d == ':' && (k + 1 == line_end || is_space(t[k + 1]))) break;
        if (d == '#' && is_space(t[k - 1])) break;
        ++k;
      }
      std::size_t e = k;
      while (e > j && is_space(t[e - 1])) --e;
      if (e > j) {
        if (k < line_end && t[k] == ':')
          out.keys.push_back({j, e});
        else
          out.values.push_back({j, e});
      }
      j = k;
      prev = 'x';
    }
    i = line_end + 1;
  }
  return out;
}

inline std::vector<std::string> split_lines(const std::string& t) {
  std::vector<std::string> lines;
  std::size_t i = 0;
  while (i < t.size()) {
    const std::size_t e = t.find('\n', i);
    if (e == std::string::npos) {
      lines.push_back(t.substr(i));
      break;
    }
    lines.push_back(t.substr(i, e - i + 1));
    i = e + 1;
  }
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l;
  return out;
}

inline std::string nested(const std::string& open, const std::string& leaf, const std::string& close,
                          std::size_t depth) {
  std::string out;
  out.reserve(depth * (open.size() + close.size()) + leaf.size());
  for (std::size_t i = 0; i < depth; ++i) out += open;
  out += leaf;
  for (std::size_t i = 0; i < depth; ++i) out += close;
  return out;
}

// The billion laughs in flow style: `levels` anchors, each a list of `width` aliases of the one before.
inline std::string alias_bomb(std::size_t levels, std::size_t width, const std::string& tag) {
  std::string out = "[&" + tag + "0 [lol";
  for (std::size_t i = 1; i < width; ++i) out += ", lol";
  out += "]";
  for (std::size_t l = 1; l < levels; ++l) {
    out += ", &" + tag + std::to_string(l) + " [";
    for (std::size_t i = 0; i < width; ++i) out += (i ? ", *" : "*") + tag + std::to_string(l - 1);
    out += "]";
  }
  return out + "]";
}

inline std::string long_string(Rng& rng) {
  static const std::size_t kLengths[] = {33, 200, 4096, 70000};
  std::size_t n = kLengths[rng.below(std::size(kLengths))];
  if (rng.chance(0.02)) n = 1500000;  // rare: a megabyte and a half in one scalar
  std::string s(n, 'a');
  for (std::size_t i = 0; i < n; i += 1 + rng.below(64)) s[i] = static_cast<char>('a' + rng.below(26));
  return s;
}

inline const std::vector<std::string>& hostile_scalars() {
  static const std::vector<std::string> v = {
      // non-finite and out-of-range numbers in every spelling
      "NaN", "nan", ".nan", ".NaN", ".NAN", ".inf", "-.inf", "+.inf", ".Inf", "inf", "-inf", "infinity",
      "1e309", "-1e309", "1e-400", "4.9e-324", "2.2250738585072014e-308", "1.7976931348623157e308",
      "-1.7976931348623157e308", "1e308", "1e-308", "-1", "0", "-0", "-0.0", "+0", "+1", "0.0", "1", "2", "3",
      "0x10", "0o17", "0b101", "1_000", "1,5", "1.5.5", "1e", "e5", ".", "-", "+", "--1", "1e+", "0.", ".5",
      "5.", "1E3", "9223372036854775807", "9223372036854775808", "-9223372036854775808",
      "-9223372036854775809", "18446744073709551615", "18446744073709551616", "-18446744073709551616",
      "2147483647", "2147483648", "-2147483649", "4294967296", "99999999999999999999999999999999", "1e12",
      "1e13", "1e15", "1e-12", "0.000000001", "232", "233", "100000", "100001", "1048576", "1048577", "3600",
      "3600.0001", "0.01", "0.0099", "13", "14", "90", "180", "360", "0.9999999999999", "1.0000000000001",
      // empty and null-like
      "", "''", "\"\"", "~", "null", "Null", "NULL", "true", "false", "True", "yes", "no", "on", "off", "y",
      "n",
      // quoted, tagged, anchored
      "'5'", "\"5\"", "'1e309'", "\"nan\"", "!!float 1", "!!int 5", "!!str 5", "!!float .nan", "!!int 1e3",
      "!!binary aGk=", "!!null", "!!bool true", "!!timestamp 2001-12-14", "!custom 1", "!<tag:x> 1",
      "&anchor 1", "*undefined_alias", "&a [*a]", "&m {k: *m}", "&s [1, *s, 3]", "|\n  block\n",
      ">-\n  folded\n", "|", ">", "\"\\0\"", "\"\\x00\"", "\"\\uD800\"", "\"\\U0010FFFF\"", "\"\\e\"",
      "\"a\\\nb\"",
      // collections where scalars are expected and the other way round
      "[]", "{}", "[1, 2]", "[1, 2, 3]", "[1, 2, 3, 4]", "[1, 2, 3, 4, 5, 6]", "[0, 0, 0]", "[0, 0, 0, 0]",
      "[.nan, 0, 0]", "[1e309, 0, 0]", "[1.7976931348623157e308, 1.7976931348623157e308, 0]",
      "[[1, 2, 3], [4, 5, 6], [7, 8, 9]]", "[[1, 0, 0], [0, 1, 0], [0, 0, -1]]", "[[]]", "[{}]", "{a: 1}",
      "{x: [1]}", "{id: x}", "[{id: x}]", "[a, b]", "{? a}", "{a, b}", "[a: 1]", "- a", "- - -", "? a",
      // dates and names
      "2012-13-45T99:99:99Z", "2012-01-01T00:00:00.Z", "0000-01-01", "9999-12-31T23:59:60.999Z", "2012-02-30",
      "2012-01-01T24:00:00Z", "2012-01-01T00:00:00+01:00", "-2012-01-01", "12012-01-01", "2012-1-1",
      "2012-01-01T00:00:00.99999999999999999999999Z",
      // syntax fragments
      "  ", "#", ": :", "a: b: c", "%", "@", "`", "\t", "\"unterminated", "'unterminated", "[unclosed",
      "{unclosed", "]", "}", ",", "&", "*", "!", "!!", "---", "...", "<<", "<<: *x", "=", "\\"};
  return v;
}

inline const std::vector<std::string>& unicode_strings() {
  static const std::vector<std::string> v = {
      "\xc3\xa9",                  // é
      "\xe6\x97\xa5\xe6\x9c\xac",  // 日本
      "\xf0\x9f\x9a\x80",          // rocket
      "\xe2\x80\xae"
      "reversed",                                  // RTL override
      "\xef\xbb\xbf",                              // BOM
      "\xe2\x80\x8b",                              // zero-width space
      "\xff\xfe",                                  // invalid UTF-8
      "\xc0\xaf",                                  // overlong '/'
      "\xed\xa0\x80",                              // lone surrogate
      "\xf4\x90\x80\x80",                          // beyond U+10FFFF
      "\xc3",                                      // truncated sequence
      "a\xcc\x81",                                 // combining accent
      "\xd0\xb0\xd0\xbb\xd1\x8c\xd1\x84\xd0\xb0",  // альфа (Cyrillic look-alikes)
  };
  return v;
}

// One mutation of `text`; appends what it did to `log`.
class ScenarioMutator {
 public:
  ScenarioMutator(std::vector<std::string> known_keys, std::vector<std::string> donor_lines)
      : keys_(std::move(known_keys)), donors_(std::move(donor_lines)) {}

  void mutate(std::string& text, Rng& rng, std::string& log) const {
    struct Op {
      const char* name;
      int weight;
      void (ScenarioMutator::*fn)(std::string&, Rng&) const;
    };
    static const Op kOps[] = {
        {"hostile-value", 22, &ScenarioMutator::hostile_value},
        {"perturb-number", 8, &ScenarioMutator::perturb_number},
        {"rename-key", 10, &ScenarioMutator::rename_key},
        {"duplicate-line", 6, &ScenarioMutator::duplicate_line},
        {"delete-line", 6, &ScenarioMutator::delete_line},
        {"swap-lines", 4, &ScenarioMutator::swap_lines},
        {"indent", 6, &ScenarioMutator::indent},
        {"structure", 6, &ScenarioMutator::structure},
        {"alias", 5, &ScenarioMutator::alias},
        {"splice", 6, &ScenarioMutator::splice},
        {"unicode", 4, &ScenarioMutator::unicode},
        {"yaml-syntax", 4, &ScenarioMutator::yaml_syntax},
        {"flip-bit", 3, &ScenarioMutator::flip_bit},
        {"insert-byte", 3, &ScenarioMutator::insert_byte},
        {"delete-bytes", 3, &ScenarioMutator::delete_bytes},
        {"truncate", 2, &ScenarioMutator::truncate},
        {"tab", 3, &ScenarioMutator::tab},
        {"nul", 2, &ScenarioMutator::nul},
    };
    int total = 0;
    for (const Op& op : kOps) total += op.weight;
    int r = static_cast<int>(rng.below(static_cast<std::size_t>(total)));
    for (const Op& op : kOps) {
      if (r < op.weight) {
        (this->*op.fn)(text, rng);
        log += std::string(log.empty() ? "" : ",") + op.name;
        return;
      }
      r -= op.weight;
    }
  }

  std::string hostile(Rng& rng) const {
    const std::size_t k = rng.below(100);
    if (k < 70) return rng.pick(hostile_scalars());
    if (k < 80) return long_string(rng);
    if (k < 88) return rng.pick(unicode_strings());
    if (k < 94) return rng.pick(keys_);
    if (k < 97) return "[" + nested("[", "1", "]", 1 + rng.below(3000)) + "]";
    return alias_bomb(3 + rng.below(7), 2 + rng.below(9), "h");
  }

 private:
  static void replace(std::string& t, const Span& s, const std::string& with) {
    t.replace(s.begin, s.end - s.begin, with);
  }

  void hostile_value(std::string& t, Rng& rng) const {
    const Tokens tok = scan_tokens(t);
    if (tok.values.empty()) return insert_byte(t, rng);
    replace(t, rng.pick(tok.values), hostile(rng));
  }

  // A number replaced by one just beside it, or by another number of the file (cross-field values).
  void perturb_number(std::string& t, Rng& rng) const {
    const Tokens tok = scan_tokens(t);
    std::vector<Span> numbers;
    std::vector<double> seen;
    for (const Span& s : tok.values) {
      const std::string text = t.substr(s.begin, s.end - s.begin);
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (end != text.c_str() && *end == '\0') {
        numbers.push_back(s);
        seen.push_back(x);
      }
    }
    if (numbers.empty()) return hostile_value(t, rng);
    const std::size_t i = rng.below(numbers.size());
    double x = seen[i];
    switch (rng.below(6)) {
      case 0:
        x = seen[rng.below(seen.size())];
        break;
      case 1:
        x = seen[rng.below(seen.size())] * (1 - 1e-13);
        break;
      case 2:
        x = std::nextafter(x, rng.chance(0.5) ? 1e308 : -1e308);
        break;
      case 3:
        x = -x;
        break;
      case 4:
        x *= std::pow(10.0, static_cast<double>(rng.below(40)) - 20);
        break;
      default:
        x += rng.uniform(-1, 1) * (std::abs(x) + 1);
        break;
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    replace(t, numbers[i], buf);
  }

  void rename_key(std::string& t, Rng& rng) const {
    const Tokens tok = scan_tokens(t);
    if (tok.keys.empty()) return hostile_value(t, rng);
    const Span s = rng.pick(tok.keys);
    std::string key = t.substr(s.begin, s.end - s.begin);
    switch (rng.below(7)) {
      case 0:  // another key of the schema: misplaced
        key = rng.pick(keys_);
        break;
      case 1:  // typo: drop a character
        if (key.size() > 1) key.erase(rng.below(key.size()), 1);
        break;
      case 2:  // typo: swap neighbours
        if (key.size() > 1) {
          const std::size_t i = rng.below(key.size() - 1);
          std::swap(key[i], key[i + 1]);
        }
        break;
      case 3:
        key = rng.pick(hostile_scalars());
        break;
      case 4:
        key = long_string(rng);
        break;
      case 5:
        key.insert(rng.below(key.size() + 1), rng.pick(unicode_strings()));
        break;
      default:
        for (char& c : key) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        break;
    }
    replace(t, s, key);
  }

  void duplicate_line(std::string& t, Rng& rng) const {
    auto lines = split_lines(t);
    if (lines.empty()) return;
    const std::size_t i = rng.below(lines.size());
    const std::size_t copies = rng.chance(0.1) ? 1 + rng.below(200) : 1;
    std::string line = lines[i];
    if (!line.empty() && line.back() != '\n') line += '\n';
    lines.insert(lines.begin() + static_cast<long>(i), copies, line);
    t = join_lines(lines);
  }

  void delete_line(std::string& t, Rng& rng) const {
    auto lines = split_lines(t);
    if (lines.empty()) return;
    const std::size_t i = rng.below(lines.size());
    const std::size_t n = std::min(lines.size() - i, rng.chance(0.2) ? 1 + rng.below(10) : std::size_t{1});
    lines.erase(lines.begin() + static_cast<long>(i), lines.begin() + static_cast<long>(i + n));
    t = join_lines(lines);
  }

  void swap_lines(std::string& t, Rng& rng) const {
    auto lines = split_lines(t);
    if (lines.size() < 2) return;
    const std::size_t i = rng.below(lines.size() - 1);
    const std::size_t j = rng.chance(0.5) ? i + 1 : rng.below(lines.size());
    std::swap(lines[i], lines[j]);
    if (!lines.back().empty() && lines.back().back() != '\n') lines.back() += '\n';
    for (auto& l : lines)
      if (l.empty() || l.back() != '\n') l += '\n';
    t = join_lines(lines);
  }

  void indent(std::string& t, Rng& rng) const {
    auto lines = split_lines(t);
    if (lines.empty()) return;
    const std::size_t i = rng.below(lines.size());
    const std::size_t n = rng.chance(0.3) ? 1 + rng.below(8) : 1;  // a block of lines
    const std::size_t how = rng.below(4);
    for (std::size_t k = i; k < std::min(lines.size(), i + n); ++k) {
      std::string& l = lines[k];
      std::size_t lead = 0;
      while (lead < l.size() && l[lead] == ' ') ++lead;
      switch (how) {
        case 0:
          l.insert(0, 1 + rng.below(4), ' ');
          break;
        case 1:
          l.erase(0, std::min(lead, 1 + rng.below(4)));
          break;
        case 2:
          l.erase(0, lead);
          break;
        default:
          l.replace(0, lead, std::string(lead / 2 + 1, '\t'));
          break;
      }
    }
    t = join_lines(lines);
  }

  // A value replaced by a structure of the wrong kind or a deep one.
  void structure(std::string& t, Rng& rng) const {
    const Tokens tok = scan_tokens(t);
    if (tok.values.empty()) return insert_byte(t, rng);
    const Span s = rng.pick(tok.values);
    std::string with;
    const std::size_t depth = std::vector<std::size_t>{2, 10, 100, 1000, 1999, 2001, 5000}[rng.below(7)];
    switch (rng.below(6)) {
      case 0:
        with = nested("[", "1", "]", depth);
        break;
      case 1:
        with = nested("{a: ", "1", "}", depth);
        break;
      case 2: {  // block mapping nested under the value's key
        std::string block;
        for (std::size_t d = 0; d < std::min<std::size_t>(depth, 300); ++d)
          block += "\n" + std::string(2 * d + 2, ' ') + "k" + std::to_string(d) + ":";
        with = block + " 1";
        break;
      }
      case 3:
        with = alias_bomb(3 + rng.below(8), 2 + rng.below(10), "b");
        break;
      case 4: {  // a long flow list or mapping
        const std::size_t n = 1 + rng.below(20000);
        with = rng.chance(0.5) ? "[" : "{";
        const bool map = with == "{";
        for (std::size_t i = 0; i < n; ++i)
          with += (i ? ", " : "") + (map ? "k" + std::to_string(i) + ": 1" : std::string("1"));
        with += map ? "}" : "]";
        break;
      }
      default:
        with = rng.chance(0.5) ? "[" + t.substr(s.begin, s.end - s.begin) + "]"
                               : "{x: " + t.substr(s.begin, s.end - s.begin) + "}";
        break;
    }
    replace(t, s, with);
  }

  // Anchors and aliases: one value aliased to another (also to itself or to an undefined anchor), or a
  // whole list item repeated through an alias.
  void alias(std::string& t, Rng& rng) const {
    const Tokens tok = scan_tokens(t);
    if (tok.values.size() < 2) return hostile_value(t, rng);
    std::size_t a = rng.below(tok.values.size());
    std::size_t b = rng.below(tok.values.size());
    if (a > b) std::swap(a, b);
    const std::string name = "x" + std::to_string(rng.below(3));
    switch (rng.below(4)) {
      case 0:  // later value := alias of an earlier one
        replace(t, tok.values[b], "*" + name);
        t.insert(tok.values[a].begin, "&" + name + " ");
        break;
      case 1:  // alias used before its anchor
        t.insert(tok.values[b].begin, "&" + name + " ");
        replace(t, tok.values[a], "*" + name);
        break;
      case 2: {  // a list item ("- ") anchored and repeated at the end of the file
        const std::size_t dash = t.find("\n  - ", rng.below(t.size()));
        if (dash == std::string::npos) return;
        t.insert(dash + 5, "&" + name + " ");
        if (!t.empty() && t.back() != '\n') t += '\n';
        for (std::size_t i = 0, n = 1 + rng.below(3); i < n; ++i) t += "  - *" + name + "\n";
        break;
      }
      default:
        replace(t, tok.values[a], alias_bomb(2 + rng.below(9), 2 + rng.below(10), name));
        break;
    }
  }

  // A line of another scenario file inserted somewhere, at its own or another indentation.
  void splice(std::string& t, Rng& rng) const {
    auto lines = split_lines(t);
    std::string donor = rng.pick(donors_);
    if (rng.chance(0.5)) {
      const std::size_t lead = donor.find_first_not_of(' ');
      donor = std::string(2 * rng.below(5), ' ') + donor.substr(lead == std::string::npos ? 0 : lead);
    }
    if (donor.empty() || donor.back() != '\n') donor += '\n';
    if (!lines.empty() && lines.back().back() != '\n') lines.back() += '\n';
    lines.insert(lines.begin() + static_cast<long>(rng.below(lines.size() + 1)), donor);
    t = join_lines(lines);
  }

  void unicode(std::string& t, Rng& rng) const {
    const std::string u = rng.pick(unicode_strings());
    if (rng.chance(0.15)) {
      t.insert(0, u);  // e.g. a BOM before the document
      return;
    }
    const Tokens tok = scan_tokens(t);
    const std::vector<Span>& spans = rng.chance(0.5) && !tok.keys.empty() ? tok.keys : tok.values;
    if (spans.empty()) return;
    const Span s = rng.pick(spans);
    t.insert(s.begin + rng.below(s.end - s.begin + 1), u);
  }

  void yaml_syntax(std::string& t, Rng& rng) const {
    static const std::vector<std::string> kLines = {"---\n",
                                                    "...\n",
                                                    "--- !!map\n",
                                                    "%YAML 1.2\n",
                                                    "%TAG ! tag:x:\n",
                                                    "? complex\n",
                                                    ": value\n",
                                                    "? [a, b]\n: c\n",
                                                    "!!set\n",
                                                    "<<: {a: 1}\n",
                                                    "&top\n",
                                                    "*top\n",
                                                    "- \n",
                                                    "-\n",
                                                    "|\n",
                                                    ">\n",
                                                    "'\n",
                                                    "\"\n",
                                                    "[\n",
                                                    "{\n",
                                                    "]\n",
                                                    "}\n",
                                                    "key with spaces: 1\n",
                                                    "\"quoted key\": 1\n",
                                                    "? \n",
                                                    "!!binary |\n  aGk=\n",
                                                    "%YAML 9.9\n---\n"};
    auto lines = split_lines(t);
    const std::size_t at = rng.chance(0.2) ? 0 : rng.below(lines.size() + 1);
    if (!lines.empty() && lines.back().back() != '\n') lines.back() += '\n';
    lines.insert(lines.begin() + static_cast<long>(at), rng.pick(kLines));
    t = join_lines(lines);
  }

  void flip_bit(std::string& t, Rng& rng) const {
    if (t.empty()) return;
    t[rng.below(t.size())] ^= static_cast<char>(1u << rng.below(8));
  }

  void insert_byte(std::string& t, Rng& rng) const {
    static const char kBytes[] = ":-[]{},&*!|>'\"#%@`?\t\n\r\\ ~=";
    char c = rng.chance(0.7) ? kBytes[rng.below(sizeof kBytes - 1)] : static_cast<char>(rng.below(256));
    t.insert(t.begin() + static_cast<long>(rng.below(t.size() + 1)), c);
  }

  void delete_bytes(std::string& t, Rng& rng) const {
    if (t.empty()) return;
    const std::size_t i = rng.below(t.size());
    t.erase(i, std::min(t.size() - i, 1 + rng.below(rng.chance(0.2) ? 200 : 4)));
  }

  void truncate(std::string& t, Rng& rng) const { t.resize(rng.below(t.size() + 1)); }

  void tab(std::string& t, Rng& rng) const {
    const std::size_t sp = t.find(' ', rng.below(t.size() + 1));
    if (sp == std::string::npos) return;
    t[sp] = '\t';
  }

  void nul(std::string& t, Rng& rng) const {
    t.insert(t.begin() + static_cast<long>(rng.below(t.size() + 1)), '\0');
  }

  std::vector<std::string> keys_;
  std::vector<std::string> donors_;
};

}  // namespace cs::fuzz
