// OMG IDL 4.2 subset parser (see idl_schema.h): a lexer that keeps comments (field descriptions, the
// "@digest exclude" marker) and a recursive-descent parser over the tokens.
#include "recording/idl_schema.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <set>
#include <utility>

namespace cs::recording {

const char* idl_kind_name(IdlKind kind) {
  switch (kind) {
    case IdlKind::kBool:
      return "boolean";
    case IdlKind::kOctet:
      return "octet";
    case IdlKind::kChar:
      return "char";
    case IdlKind::kInt8:
      return "int8";
    case IdlKind::kUInt8:
      return "uint8";
    case IdlKind::kInt16:
      return "int16";
    case IdlKind::kUInt16:
      return "uint16";
    case IdlKind::kInt32:
      return "int32";
    case IdlKind::kUInt32:
      return "uint32";
    case IdlKind::kInt64:
      return "int64";
    case IdlKind::kUInt64:
      return "uint64";
    case IdlKind::kFloat:
      return "float";
    case IdlKind::kDouble:
      return "double";
    case IdlKind::kString:
      return "string";
    case IdlKind::kEnum:
      return "enum";
    case IdlKind::kStruct:
      return "struct";
    case IdlKind::kSequence:
      return "sequence";
  }
  return "?";
}

std::size_t idl_primitive_size(IdlKind kind) {
  switch (kind) {
    case IdlKind::kBool:
    case IdlKind::kOctet:
    case IdlKind::kChar:
    case IdlKind::kInt8:
    case IdlKind::kUInt8:
      return 1;
    case IdlKind::kInt16:
    case IdlKind::kUInt16:
      return 2;
    case IdlKind::kInt32:
    case IdlKind::kUInt32:
    case IdlKind::kFloat:
    case IdlKind::kEnum:
      return 4;
    case IdlKind::kInt64:
    case IdlKind::kUInt64:
    case IdlKind::kDouble:
      return 8;
    default:
      return 0;
  }
}

const IdlEnumerator* IdlType::enumerator(std::uint32_t value) const {
  for (const auto& e : enumerators)
    if (e.value == value) return &e;
  return nullptr;
}

bool IdlStruct::has_key() const {
  for (const auto& f : fields)
    if (f.key) return true;
  return false;
}

IdlParseError::IdlParseError(int line, int column, const std::string& message)
    : std::runtime_error(std::to_string(line) + ":" + std::to_string(column) + ": " + message),
      line_(line),
      column_(column) {}

namespace {

enum class Tok { kIdent, kNumber, kString, kPunct, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  std::string text;  // identifier (escaped "_x" -> "x"), number text, string contents, punctuation
  int line = 1;
  int col = 1;
};

struct Comment {
  int line = 1;
  int col = 1;
  bool own_line = false;  // nothing but blanks before it on its line
  std::string text;       // without the delimiters, trimmed
};

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

class Lexer {
 public:
  explicit Lexer(const std::string& text) : s_(text) {}

  void run(std::vector<Token>& tokens, std::vector<Comment>& comments) {
    bool line_blank = true;  // only blanks so far on the current line
    while (p_ < s_.size()) {
      const char c = s_[p_];
      if (c == '\n') {
        advance();
        line_blank = true;
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        advance();
        continue;
      }
      const int line = line_, col = col_;
      if (c == '#' && line_blank) {  // preprocessor line (#include, #pragma, ...), with continuations
        while (p_ < s_.size() && s_[p_] != '\n') {
          if (s_[p_] == '\\' && p_ + 1 < s_.size() && s_[p_ + 1] == '\n') advance();
          advance();
        }
        continue;
      }
      if (c == '/' && peek(1) == '/') {
        const std::size_t b = p_ + 2;
        while (p_ < s_.size() && s_[p_] != '\n') advance();
        comments.push_back({line, col, line_blank, trim(s_.substr(b, p_ - b))});
        continue;
      }
      if (c == '/' && peek(1) == '*') {
        advance();
        advance();
        const std::size_t b = p_;
        while (p_ < s_.size() && !(s_[p_] == '*' && peek(1) == '/')) advance();
        if (p_ >= s_.size()) throw IdlParseError(line, col, "unterminated /* comment");
        comments.push_back({line, col, line_blank, trim(s_.substr(b, p_ - b))});
        advance();
        advance();
        line_blank = false;
        continue;
      }
      line_blank = false;
      Token t;
      t.line = line;
      t.col = col;
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        const std::size_t b = p_;
        while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_'))
          advance();
        t.kind = Tok::kIdent;
        t.text = s_.substr(b, p_ - b);
        if (t.text[0] == '_' && t.text.size() > 1) t.text.erase(0, 1);  // escaped identifier
      } else if (std::isdigit(static_cast<unsigned char>(c))) {
        const std::size_t b = p_;
        while (p_ < s_.size()) {
          const char d = s_[p_];
          const bool exp_sign =
              (d == '+' || d == '-') && (s_[p_ - 1] == 'e' || s_[p_ - 1] == 'E') &&
              !(s_[b] == '0' && b + 1 < s_.size() && (s_[b + 1] == 'x' || s_[b + 1] == 'X'));
          if (!(std::isalnum(static_cast<unsigned char>(d)) || d == '.' || exp_sign)) break;
          advance();
        }
        t.kind = Tok::kNumber;
        t.text = s_.substr(b, p_ - b);
      } else if (c == '"' || c == '\'') {
        advance();
        std::string v;
        while (p_ < s_.size() && s_[p_] != c && s_[p_] != '\n') {
          if (s_[p_] == '\\' && p_ + 1 < s_.size()) advance();
          v += s_[p_];
          advance();
        }
        if (p_ >= s_.size() || s_[p_] != c) throw IdlParseError(line, col, "unterminated literal");
        advance();
        t.kind = Tok::kString;
        t.text = v;
      } else if (c == ':' && peek(1) == ':') {
        advance();
        advance();
        t.kind = Tok::kPunct;
        t.text = "::";
      } else if (std::ispunct(static_cast<unsigned char>(c))) {
        advance();
        t.kind = Tok::kPunct;
        t.text = std::string(1, c);
      } else {
        throw IdlParseError(
            line, col, "unexpected character (byte " + std::to_string(static_cast<unsigned char>(c)) + ")");
      }
      tokens.push_back(std::move(t));
    }
    Token end;
    end.line = line_;
    end.col = col_;
    tokens.push_back(end);
  }

 private:
  char peek(std::size_t k) const { return p_ + k < s_.size() ? s_[p_ + k] : '\0'; }
  void advance() {
    if (s_[p_] == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    ++p_;
  }

  const std::string& s_;
  std::size_t p_ = 0;
  int line_ = 1;
  int col_ = 1;
};

struct Annotation {
  std::string name;
  std::vector<Token> args;  // tokens between the parentheses
  Token at;
};

struct Declarator {
  std::string name;
  std::vector<std::uint32_t> dims;
  Token at;
};

// A type as written, with the array dimensions a typedef may carry (typedef double Vec3[3]).
struct TypeRef {
  std::shared_ptr<const IdlType> type;
  std::vector<std::uint32_t> dims;
};

}  // namespace

class IdlParser {
 public:
  IdlParser(std::vector<Token> tokens, std::vector<Comment> comments)
      : t_(std::move(tokens)), comments_(std::move(comments)) {}

  IdlSchema run() {
    for (const auto& c : comments_) {
      static const std::string kMarker = "@digest exclude";
      if (c.own_line && c.text.compare(0, kMarker.size(), kMarker) == 0) {
        schema_.digest_excluded_ = true;
        std::string reason = c.text.substr(kMarker.size());
        if (!reason.empty() && reason[0] == ':') reason.erase(0, 1);
        schema_.digest_exclude_reason_ = trim(reason);
      }
    }
    while (cur().kind != Tok::kEnd) definition();
    return std::move(schema_);
  }

 private:
  // --- token helpers ---
  const Token& cur() const { return t_[i_]; }
  bool is(const char* text) const { return cur().kind != Tok::kString && cur().text == text; }
  bool accept(const char* text) {
    if (!is(text)) return false;
    ++i_;
    return true;
  }
  [[noreturn]] void fail(const Token& at, const std::string& msg) const {
    throw IdlParseError(at.line, at.col, msg);
  }
  std::string describe(const Token& t) const {
    if (t.kind == Tok::kEnd) return "end of input";
    return "'" + t.text + "'";
  }
  void expect(const char* text) {
    if (!accept(text)) fail(cur(), std::string("expected '") + text + "', found " + describe(cur()));
  }
  Token identifier(const char* what) {
    if (cur().kind != Tok::kIdent)
      fail(cur(), std::string("expected ") + what + ", found " + describe(cur()));
    return t_[i_++];
  }
  std::uint32_t positive_integer(const char* what) {
    const Token& t = cur();
    if (t.kind != Tok::kNumber)
      fail(t, std::string("expected ") + what + " (an integer literal), found " + describe(t));
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(t.text.c_str(), &end, 0);
    if (errno != 0 || *end != '\0' || v == 0 || v > 0xffffffffULL)
      fail(t, std::string("bad ") + what + " '" + t.text + "': a positive 32-bit integer is expected");
    ++i_;
    return static_cast<std::uint32_t>(v);
  }

  std::string scope_prefix() const {
    std::string s;
    for (const auto& m : scope_) s += m + "::";
    return s;
  }
  std::string qualify(const std::string& name) const { return scope_prefix() + name; }

  void declare(const Token& at, const std::string& qname, std::shared_ptr<const IdlType> type,
               std::vector<std::uint32_t> dims = {}) {
    if (aliases_.count(qname)) fail(at, "'" + qname + "' is already declared");
    aliases_[qname] = TypeRef{type, std::move(dims)};
    schema_.types_[qname] = std::move(type);
  }

  // --- annotations ---
  std::vector<Annotation> annotations() {
    std::vector<Annotation> out;
    while (is("@")) {
      Annotation a;
      a.at = cur();
      ++i_;
      a.name = identifier("annotation name").text;
      while (accept("::")) a.name += "::" + identifier("annotation name").text;
      if (accept("(")) {
        int depth = 1;
        while (true) {
          if (cur().kind == Tok::kEnd) fail(a.at, "unterminated annotation parameters");
          if (is("(")) ++depth;
          if (is(")") && --depth == 0) break;
          a.args.push_back(cur());
          ++i_;
        }
        ++i_;
      }
      out.push_back(std::move(a));
    }
    return out;
  }

  // Refuses the annotations that change the XCDR1 encoding; returns whether @key is set.
  bool check_annotations(const std::vector<Annotation>& anns, std::uint32_t* enum_value = nullptr) {
    bool key = false;
    for (const auto& a : anns) {
      auto arg_is = [&](const char* v) { return a.args.size() == 1 && a.args[0].text == v; };
      if (a.name == "key" || a.name == "Key") {
        if (a.args.empty() || arg_is("TRUE") || arg_is("true"))
          key = true;
        else if (!(arg_is("FALSE") || arg_is("false")))
          fail(a.at, "@key takes no parameter, TRUE or FALSE");
      } else if (a.name == "mutable" || (a.name == "extensibility" && arg_is("MUTABLE"))) {
        fail(a.at, "@mutable types are not supported (PL_CDR encoding)");
      } else if (a.name == "optional" && !arg_is("FALSE") && !arg_is("false")) {
        fail(a.at, "@optional members are not supported");
      } else if (a.name == "value") {
        if (!enum_value) fail(a.at, "@value is only supported on enumerators");
        if (a.args.size() != 1 || a.args[0].kind != Tok::kNumber) fail(a.at, "@value needs an integer");
        char* end = nullptr;
        const unsigned long long v = std::strtoull(a.args[0].text.c_str(), &end, 0);
        if (*end != '\0' || v > 0xffffffffULL) fail(a.args[0], "bad @value");
        *enum_value = static_cast<std::uint32_t>(v);
      }
    }
    return key;
  }

  // --- definitions ---
  void definition() {
    const auto anns = annotations();
    const Token& t = cur();
    if (accept(";")) return;
    if (t.kind != Tok::kIdent)
      fail(t, "expected a definition (module, struct, enum, typedef), found " + describe(t));
    if (t.text == "module") {
      check_annotations(anns);
      module();
    } else if (t.text == "struct") {
      check_annotations(anns);
      structure();
    } else if (t.text == "enum") {
      check_annotations(anns);
      enumeration();
    } else if (t.text == "typedef") {
      check_annotations(anns);
      type_definition();
    } else if (t.text == "union" || t.text == "const" || t.text == "interface" || t.text == "exception" ||
               t.text == "bitset" || t.text == "bitmask" || t.text == "valuetype" || t.text == "native") {
      fail(t, "'" + t.text + "' is not supported by this IDL parser");
    } else {
      fail(t, "expected a definition (module, struct, enum, typedef), found " + describe(t));
    }
  }

  void module() {
    ++i_;
    const Token name = identifier("module name");
    expect("{");
    scope_.push_back(name.text);
    while (!is("}")) {
      if (cur().kind == Tok::kEnd) fail(name, "module '" + name.text + "' is not closed");
      definition();
    }
    ++i_;
    scope_.pop_back();
    accept(";");
  }

  void enumeration() {
    ++i_;
    const Token name = identifier("enum name");
    auto type = std::make_shared<IdlType>();
    type->kind = IdlKind::kEnum;
    type->name = qualify(name.text);
    expect("{");
    std::uint32_t next = 0;
    std::set<std::string> names;
    std::set<std::uint32_t> values;
    do {
      if (is("}")) break;  // trailing comma
      const auto anns = annotations();
      std::uint32_t value = next;
      check_annotations(anns, &value);
      const Token e = identifier("enumerator");
      if (!names.insert(e.text).second) fail(e, "enumerator '" + e.text + "' appears twice");
      if (!values.insert(value).second)
        fail(e, "enumerator '" + e.text + "' repeats value " + std::to_string(value));
      type->enumerators.push_back({e.text, value});
      next = value + 1;
    } while (accept(","));
    if (type->enumerators.empty()) fail(name, "enum '" + name.text + "' has no enumerators");
    expect("}");
    expect(";");
    declare(name, type->name, type);
  }

  void type_definition() {
    ++i_;
    const TypeRef base = type_spec();
    do {
      const Declarator d = declarator();
      TypeRef alias = base;
      alias.dims.insert(alias.dims.begin(), d.dims.begin(), d.dims.end());
      declare(d.at, qualify(d.name), alias.type, alias.dims);
    } while (accept(","));
    expect(";");
  }

  void structure() {
    ++i_;
    const Token name = identifier("struct name");
    const std::string qname = qualify(name.text);
    if (accept(";")) {  // forward declaration: usable once defined
      forward_.insert(qname);
      return;
    }
    auto st = std::make_shared<IdlStruct>();
    st->qualified_name = qname;
    if (accept(":")) {
      const Token at = cur();
      const TypeRef base = type_spec();
      if (base.type->kind != IdlKind::kStruct || !base.dims.empty())
        fail(at, "a struct can only inherit a struct");
      st->fields = base.type->struct_type->fields;
    }
    expect("{");
    while (!accept("}")) {
      if (cur().kind == Tok::kEnd) fail(name, "struct '" + name.text + "' is not closed");
      member(*st);
    }
    expect(";");
    auto type = std::make_shared<IdlType>();
    type->kind = IdlKind::kStruct;
    type->name = qname;
    type->struct_type = st;
    forward_.erase(qname);
    declare(name, qname, type);
    schema_.structs_.push_back(st);
  }

  void member(IdlStruct& st) {
    const auto anns = annotations();
    const bool key = check_annotations(anns);
    const TypeRef type = type_spec();
    std::vector<Declarator> decls;
    do decls.push_back(declarator());
    while (accept(","));
    const Token semi = cur();
    expect(";");
    const std::string comment = trailing_comment(semi);
    for (auto& d : decls) {
      for (const auto& f : st.fields)
        if (f.name == d.name)
          fail(d.at, "member '" + d.name + "' appears twice in '" + st.qualified_name + "'");
      IdlField f;
      f.name = d.name;
      f.type = type.type;
      f.array_dims = d.dims;
      f.array_dims.insert(f.array_dims.end(), type.dims.begin(), type.dims.end());
      f.key = key;
      f.comment = comment;
      st.fields.push_back(std::move(f));
    }
  }

  std::string trailing_comment(const Token& semi) {
    while (next_comment_ < comments_.size() &&
           (comments_[next_comment_].line < semi.line ||
            (comments_[next_comment_].line == semi.line && comments_[next_comment_].col < semi.col)))
      ++next_comment_;
    if (next_comment_ >= comments_.size()) return {};
    const Comment& c = comments_[next_comment_];
    // Same line, and no other declaration between the ';' and the comment.
    const bool token_between = cur().line == c.line && cur().col < c.col;
    return c.line == semi.line && !token_between ? c.text : std::string();
  }

  Declarator declarator() {
    Declarator d;
    d.at = identifier("member name");
    d.name = d.at.text;
    while (accept("[")) {
      d.dims.push_back(positive_integer("array dimension"));
      expect("]");
    }
    return d;
  }

  std::shared_ptr<const IdlType> primitive(IdlKind kind, const std::string& name) {
    auto t = std::make_shared<IdlType>();
    t->kind = kind;
    t->name = name;
    return t;
  }

  TypeRef type_spec() {
    const Token t = cur();
    if (t.kind != Tok::kIdent && !is("::")) fail(t, "expected a type, found " + describe(t));
    static const std::map<std::string, IdlKind> kSimple = {
        {"boolean", IdlKind::kBool},  {"octet", IdlKind::kOctet},   {"char", IdlKind::kChar},
        {"int8", IdlKind::kInt8},     {"uint8", IdlKind::kUInt8},   {"int16", IdlKind::kInt16},
        {"uint16", IdlKind::kUInt16}, {"int32", IdlKind::kInt32},   {"uint32", IdlKind::kUInt32},
        {"int64", IdlKind::kInt64},   {"uint64", IdlKind::kUInt64}, {"float", IdlKind::kFloat},
        {"double", IdlKind::kDouble}, {"short", IdlKind::kInt16}};
    if (t.kind == Tok::kIdent) {
      auto it = kSimple.find(t.text);
      if (it != kSimple.end()) {
        ++i_;
        return {primitive(it->second, t.text), {}};
      }
      if (t.text == "long") {
        ++i_;
        if (accept("long")) return {primitive(IdlKind::kInt64, "long long"), {}};
        if (is("double")) fail(t, "'long double' is not supported");
        return {primitive(IdlKind::kInt32, "long"), {}};
      }
      if (t.text == "unsigned") {
        ++i_;
        if (accept("short")) return {primitive(IdlKind::kUInt16, "unsigned short"), {}};
        if (accept("long")) {
          if (accept("long")) return {primitive(IdlKind::kUInt64, "unsigned long long"), {}};
          return {primitive(IdlKind::kUInt32, "unsigned long"), {}};
        }
        fail(cur(), "expected 'short' or 'long' after 'unsigned', found " + describe(cur()));
      }
      if (t.text == "string") {
        ++i_;
        auto s = std::make_shared<IdlType>();
        s->kind = IdlKind::kString;
        s->name = "string";
        if (accept("<")) {
          s->bound = positive_integer("string bound");
          expect(">");
          s->name += "<" + std::to_string(s->bound) + ">";
        }
        return {s, {}};
      }
      if (t.text == "sequence") {
        ++i_;
        expect("<");
        const Token et = cur();
        const TypeRef element = type_spec();
        if (!element.dims.empty()) fail(et, "a sequence of an array typedef is not supported");
        auto s = std::make_shared<IdlType>();
        s->kind = IdlKind::kSequence;
        s->element = element.type;
        s->name = "sequence<" + element.type->name;
        if (accept(",")) {
          s->bound = positive_integer("sequence bound");
          s->name += ", " + std::to_string(s->bound);
        }
        expect(">");
        s->name += ">";
        return {s, {}};
      }
      if (t.text == "wchar" || t.text == "wstring" || t.text == "any" || t.text == "fixed" ||
          t.text == "map" || t.text == "Object" || t.text == "ValueBase")
        fail(t, "type '" + t.text + "' is not supported by this IDL parser");
    }
    return named_type();
  }

  // A scoped name resolved as IDL does: relative names from the innermost enclosing module outwards.
  TypeRef named_type_ref(const Token& at, const std::string& written, bool absolute) {
    std::vector<std::string> candidates;
    if (absolute) {
      candidates.push_back(written);
    } else {
      for (std::size_t n = scope_.size() + 1; n-- > 0;) {
        std::string prefix;
        for (std::size_t k = 0; k < n; ++k) prefix += scope_[k] + "::";
        candidates.push_back(prefix + written);
      }
    }
    for (const auto& c : candidates) {
      auto it = aliases_.find(c);
      if (it != aliases_.end()) return it->second;
    }
    for (const auto& c : candidates)
      if (forward_.count(c))
        fail(at, "struct '" + c + "' is used before it is defined (recursive types are not supported)");
    fail(at, "unknown type '" + written + "'");
  }

  TypeRef named_type() {
    const Token at = cur();
    const bool absolute = accept("::");
    std::string written = identifier("type name").text;
    while (accept("::")) written += "::" + identifier("type name").text;
    return named_type_ref(at, written, absolute);
  }

  std::vector<Token> t_;
  std::vector<Comment> comments_;
  std::size_t i_ = 0;
  std::size_t next_comment_ = 0;
  std::vector<std::string> scope_;
  std::map<std::string, TypeRef> aliases_;  // every declared type name, with a typedef's array dimensions
  std::set<std::string> forward_;
  IdlSchema schema_;
};

IdlSchema IdlSchema::parse(const std::string& idl_text) {
  std::vector<Token> tokens;
  std::vector<Comment> comments;
  Lexer(idl_text).run(tokens, comments);
  return IdlParser(std::move(tokens), std::move(comments)).run();
}

const IdlStruct* IdlSchema::find_struct(const std::string& qualified_name) const {
  auto t = find_type(qualified_name);
  return t && t->kind == IdlKind::kStruct ? t->struct_type.get() : nullptr;
}

std::shared_ptr<const IdlType> IdlSchema::find_type(const std::string& qualified_name) const {
  const std::string name =
      qualified_name.compare(0, 2, "::") == 0 ? qualified_name.substr(2) : qualified_name;
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : it->second;
}

std::vector<std::string> IdlSchema::struct_names() const {
  std::vector<std::string> names;
  for (const auto& s : structs_) names.push_back(s->qualified_name);
  return names;
}

}  // namespace cs::recording
