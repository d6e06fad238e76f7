// Generic XCDR1 (OMG DDS-XTypes 1.3 §7.4) decoder: the IDL struct is compiled once into a flat op list
// (fixed arrays and nested structs unrolled, paths precomputed); a sequence op is followed by its element's
// ops.
#include "recording/cdr_decoder.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>

#include "recording/field_units.h"

namespace cs::recording {

using detail::CdrOp;

namespace {

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

std::uint64_t min_size(const IdlType& t) {
  switch (t.kind) {
    case IdlKind::kString:
    case IdlKind::kSequence:
      return 4;
    case IdlKind::kStruct: {
      std::uint64_t sum = 0;
      for (const auto& f : t.struct_type->fields) {
        std::uint64_t n = min_size(*f.type);
        for (auto d : f.array_dims) n = std::min<std::uint64_t>(n * d, 1ULL << 40);
        sum = std::min<std::uint64_t>(sum + n, 1ULL << 40);
      }
      return sum;
    }
    default:
      return idl_primitive_size(t.kind);
  }
}

void append_index(std::string& s, std::uint64_t index) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof buf, index);
  s.push_back('[');
  s.append(buf, res.ptr);
  s.push_back(']');
}

class Compiler {
 public:
  Compiler(std::vector<CdrOp>& ops, std::vector<std::string>& sequence_paths)
      : ops_(ops), sequence_paths_(sequence_paths) {}

  // path: relative to the enclosing sequence element (or the message); pattern: the same from the message
  // with "[]" for enclosing sequence indices; relative: inside a sequence element (members need a ".").
  void type(const IdlType& t, const std::vector<std::uint32_t>& dims, std::size_t dim,
            const std::string& path, const std::string& pattern, bool relative, bool key) {
    if (dim < dims.size()) {
      for (std::uint32_t k = 0; k < dims[dim]; ++k) {
        std::string p = path, q = pattern;
        append_index(p, k);
        append_index(q, k);
        type(t, dims, dim + 1, p, q, relative, key);
      }
      return;
    }
    CdrOp op;
    op.kind = t.kind;
    op.key = key;
    op.path = path;
    switch (t.kind) {
      case IdlKind::kStruct: {
        const IdlStruct& st = *t.struct_type;
        const bool nested_keys = st.has_key();
        for (const auto& f : st.fields) {
          const std::string sep = (path.empty() && !relative) ? "" : ".";
          const std::string qsep = pattern.empty() ? "" : ".";
          type(*f.type, f.array_dims, 0, path + sep + f.name, pattern + qsep + f.name, relative,
               key && (!nested_keys || f.key));
        }
        return;
      }
      case IdlKind::kString:
        op.code = CdrOp::Code::kString;
        op.bound = t.bound;
        ops_.push_back(std::move(op));
        return;
      case IdlKind::kEnum:
        op.code = CdrOp::Code::kEnum;
        op.size = 4;
        op.enum_type = std::make_shared<IdlType>(t);
        ops_.push_back(std::move(op));
        return;
      case IdlKind::kSequence: {
        op.code = CdrOp::Code::kSequence;
        op.bound = t.bound;
        op.sequence_id = static_cast<std::uint32_t>(sequence_paths_.size());
        op.element_min_size =
            static_cast<std::uint32_t>(std::min<std::uint64_t>(min_size(*t.element), 1U << 30));
        sequence_paths_.push_back(pattern + "[]");
        const std::size_t at = ops_.size();
        ops_.push_back(std::move(op));
        type(*t.element, {}, 0, "", pattern + "[]", true, key);
        ops_[at].body_end = static_cast<std::uint32_t>(ops_.size());
        return;
      }
      default:
        op.code = CdrOp::Code::kPrimitive;
        op.size = static_cast<std::uint8_t>(idl_primitive_size(t.kind));
        ops_.push_back(std::move(op));
        return;
    }
  }

 private:
  std::vector<CdrOp>& ops_;
  std::vector<std::string>& sequence_paths_;
};

template <typename T>
T load(const std::uint8_t* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof v);
  if (swap) {
    if constexpr (sizeof(T) == 2) v = static_cast<T>(__builtin_bswap16(static_cast<std::uint16_t>(v)));
    if constexpr (sizeof(T) == 4) v = static_cast<T>(__builtin_bswap32(static_cast<std::uint32_t>(v)));
    if constexpr (sizeof(T) == 8) v = static_cast<T>(__builtin_bswap64(static_cast<std::uint64_t>(v)));
  }
  return v;
}

template <typename F, typename U>
F load_float(const std::uint8_t* p, bool swap) {
  const U bits = load<U>(p, swap);
  F f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

FieldValue& slot(DecodedMessage& out, std::size_t& n) {
  if (n == out.fields.size()) out.fields.emplace_back();
  FieldValue& f = out.fields[n++];
  f.u = 0;
  f.i = 0;
  f.d = 0;
  f.s.clear();
  f.enum_value = 0;
  return f;
}

}  // namespace

struct CdrDecoder::Reader {
  const std::uint8_t* base;  // first byte after the encapsulation header: alignment origin
  std::size_t size;          // bytes after the header
  std::size_t pos;
  bool swap;
  const std::string* type_name;

  [[noreturn]] void short_buffer(std::size_t need, const std::string& prefix, const CdrOp& op) const {
    throw CdrDecodeError(*type_name + ": payload too short: '" + prefix + op.path + "' needs " +
                         std::to_string(need) + " byte(s) at offset " + std::to_string(pos + 4) + " of " +
                         std::to_string(size + 4));
  }
  const std::uint8_t* take(std::size_t align, std::size_t n, const std::string& prefix, const CdrOp& op) {
    pos = (pos + align - 1) & ~(align - 1);
    if (pos > size || size - pos < n) short_buffer(n, prefix, op);
    const std::uint8_t* p = base + pos;
    pos += n;
    return p;
  }
};

CdrDecoder::CdrDecoder(const IdlStruct& type) : type_name_(type.qualified_name) {
  Compiler c(ops_, sequence_paths_);
  for (const auto& f : type.fields) c.type(*f.type, f.array_dims, 0, f.name, f.name, false, f.key);
}

DecodedMessage CdrDecoder::decode(const std::uint8_t* data, std::size_t size) const {
  DecodedMessage m;
  decode(data, size, m);
  return m;
}

void CdrDecoder::decode(const std::uint8_t* data, std::size_t size, DecodedMessage& out) const {
  if (size < 4)
    throw CdrDecodeError(type_name_ + ": payload of " + std::to_string(size) + " byte(s) has no header");
  if (data[0] != 0 || data[1] > 1) {
    char buf[96];
    std::snprintf(buf, sizeof buf, ": unsupported encapsulation 0x%02x%02x (CDR_BE 0x0000 or CDR_LE 0x0001)",
                  data[0], data[1]);
    throw CdrDecodeError(type_name_ + buf);
  }
  const bool little = data[1] == 1;
  Reader r{data + 4, size - 4, 0, little != kHostLittleEndian, &type_name_};
  out.sequences.clear();
  std::size_t n = 0;
  static const std::string kEmpty;
  run(0, ops_.size(), kEmpty, r, out, n);
  out.fields.resize(n);
}

void CdrDecoder::run(std::size_t begin, std::size_t end, const std::string& prefix, Reader& r,
                     DecodedMessage& out, std::size_t& n) const {
  for (std::size_t k = begin; k < end; ++k) {
    const CdrOp& op = ops_[k];
    switch (op.code) {
      case CdrOp::Code::kPrimitive: {
        const std::uint8_t* p = r.take(op.size, op.size, prefix, op);
        FieldValue& f = slot(out, n);
        if (prefix.empty())
          f.path.assign(op.path);
        else
          f.path.assign(prefix).append(op.path);
        f.kind = op.kind;
        f.key = op.key;
        switch (op.kind) {
          case IdlKind::kBool:
            if (*p > 1)
              throw CdrDecodeError(type_name_ + ": boolean '" + f.path + "' holds " + std::to_string(*p));
            f.u = *p;
            break;
          case IdlKind::kOctet:
          case IdlKind::kChar:
          case IdlKind::kUInt8:
            f.u = *p;
            break;
          case IdlKind::kInt8:
            f.i = static_cast<std::int8_t>(*p);
            break;
          case IdlKind::kInt16:
            f.i = load<std::int16_t>(p, r.swap);
            break;
          case IdlKind::kUInt16:
            f.u = load<std::uint16_t>(p, r.swap);
            break;
          case IdlKind::kInt32:
            f.i = load<std::int32_t>(p, r.swap);
            break;
          case IdlKind::kUInt32:
            f.u = load<std::uint32_t>(p, r.swap);
            break;
          case IdlKind::kInt64:
            f.i = load<std::int64_t>(p, r.swap);
            break;
          case IdlKind::kUInt64:
            f.u = load<std::uint64_t>(p, r.swap);
            break;
          case IdlKind::kFloat:
            f.d = load_float<float, std::uint32_t>(p, r.swap);
            break;
          case IdlKind::kDouble:
            f.d = load_float<double, std::uint64_t>(p, r.swap);
            break;
          default:
            break;
        }
        break;
      }
      case CdrOp::Code::kEnum: {
        const std::uint32_t v = load<std::uint32_t>(r.take(4, 4, prefix, op), r.swap);
        FieldValue& f = slot(out, n);
        if (prefix.empty())
          f.path.assign(op.path);
        else
          f.path.assign(prefix).append(op.path);
        f.kind = IdlKind::kEnum;
        f.key = op.key;
        f.enum_value = v;
        if (const IdlEnumerator* e = op.enum_type->enumerator(v))
          f.s.assign(e->name);
        else
          f.s.assign(std::to_string(v));
        break;
      }
      case CdrOp::Code::kString: {
        const std::uint32_t len = load<std::uint32_t>(r.take(4, 4, prefix, op), r.swap);
        const std::uint8_t* p = r.take(1, len, prefix, op);
        if (len > 0 && p[len - 1] != 0)
          throw CdrDecodeError(type_name_ + ": string '" + prefix + op.path + "' is not NUL-terminated");
        const std::uint32_t chars = len > 0 ? len - 1 : 0;
        if (op.bound != 0 && chars > op.bound)
          throw CdrDecodeError(type_name_ + ": string '" + prefix + op.path + "' of " +
                               std::to_string(chars) + " characters exceeds its bound " +
                               std::to_string(op.bound));
        FieldValue& f = slot(out, n);
        if (prefix.empty())
          f.path.assign(op.path);
        else
          f.path.assign(prefix).append(op.path);
        f.kind = IdlKind::kString;
        f.key = op.key;
        f.s.assign(reinterpret_cast<const char*>(p), chars);
        break;
      }
      case CdrOp::Code::kSequence: {
        const std::uint32_t count = load<std::uint32_t>(r.take(4, 4, prefix, op), r.swap);
        if (op.bound != 0 && count > op.bound)
          throw CdrDecodeError(type_name_ + ": sequence '" + prefix + op.path + "' of " +
                               std::to_string(count) + " elements exceeds its bound " +
                               std::to_string(op.bound));
        if (op.element_min_size > 0 && count > (r.size - r.pos) / op.element_min_size)
          r.short_buffer(static_cast<std::size_t>(count) * op.element_min_size, prefix, op);
        out.sequences.push_back({op.sequence_id, count});
        std::string child;
        child.reserve(prefix.size() + op.path.size() + 8);
        for (std::uint32_t e = 0; e < count; ++e) {
          child.assign(prefix).append(op.path);
          append_index(child, e);
          run(k + 1, op.body_end, child, r, out, n);
        }
        k = op.body_end - 1;
        break;
      }
    }
  }
}

std::vector<std::string> CdrDecoder::paths(const std::vector<std::uint32_t>& max_lengths) const {
  std::vector<std::string> out;
  list_paths(0, ops_.size(), "", max_lengths, out);
  return out;
}

void CdrDecoder::list_paths(std::size_t begin, std::size_t end, const std::string& prefix,
                            const std::vector<std::uint32_t>& max_lengths,
                            std::vector<std::string>& out) const {
  for (std::size_t k = begin; k < end; ++k) {
    const CdrOp& op = ops_[k];
    if (op.code != CdrOp::Code::kSequence) {
      out.push_back(prefix + op.path);
      continue;
    }
    const std::uint32_t count = op.sequence_id < max_lengths.size() ? max_lengths[op.sequence_id] : 0;
    for (std::uint32_t e = 0; e < count; ++e) {
      std::string child = prefix + op.path;
      append_index(child, e);
      list_paths(k + 1, op.body_end, child, max_lengths, out);
    }
    k = op.body_end - 1;
  }
}

DecodedMessage decode_cdr(const IdlStruct& type, const std::uint8_t* data, std::size_t size) {
  const std::weak_ptr<const IdlStruct> owner = type.weak_from_this();
  if (owner.expired()) return CdrDecoder(type).decode(data, size);
  struct Cached {
    std::weak_ptr<const IdlStruct> owner;  // expired once the schema is gone: the address may be reused
    std::unique_ptr<CdrDecoder> decoder;
  };
  thread_local std::unordered_map<const IdlStruct*, Cached> cache;
  auto it = cache.find(&type);
  if (it == cache.end() || it->second.owner.owner_before(owner) || owner.owner_before(it->second.owner) ||
      it->second.owner.expired()) {
    if (cache.size() >= 256) {
      for (auto c = cache.begin(); c != cache.end();)
        c = c->second.owner.expired() ? cache.erase(c) : std::next(c);
      if (cache.size() >= 256) cache.clear();
    }
    it = cache.insert_or_assign(&type, Cached{owner, std::make_unique<CdrDecoder>(type)}).first;
  }
  return it->second.decoder->decode(data, size);
}

std::string FieldValue::to_text() const {
  char buf[32];
  switch (kind) {
    case IdlKind::kBool:
      return u ? "true" : "false";
    case IdlKind::kChar:
      if (u >= 0x20 && u < 0x7f) return std::string(1, static_cast<char>(u));
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(u));
      return buf;
    case IdlKind::kOctet:
    case IdlKind::kUInt8:
    case IdlKind::kUInt16:
    case IdlKind::kUInt32:
    case IdlKind::kUInt64:
      return std::to_string(u);
    case IdlKind::kInt8:
    case IdlKind::kInt16:
    case IdlKind::kInt32:
    case IdlKind::kInt64:
      return std::to_string(i);
    case IdlKind::kFloat:
      std::snprintf(buf, sizeof buf, "%.9g", d);
      return buf;
    case IdlKind::kDouble:
      std::snprintf(buf, sizeof buf, "%.17g", d);
      return buf;
    case IdlKind::kString:
    case IdlKind::kEnum:
      return s;
    default:
      return {};
  }
}

double FieldValue::as_number() const {
  switch (kind) {
    case IdlKind::kBool:
    case IdlKind::kOctet:
    case IdlKind::kChar:
    case IdlKind::kUInt8:
    case IdlKind::kUInt16:
    case IdlKind::kUInt32:
    case IdlKind::kUInt64:
      return static_cast<double>(u);
    case IdlKind::kInt8:
    case IdlKind::kInt16:
    case IdlKind::kInt32:
    case IdlKind::kInt64:
      return static_cast<double>(i);
    case IdlKind::kFloat:
    case IdlKind::kDouble:
      return d;
    case IdlKind::kEnum:
      return enum_value;
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

const FieldValue* DecodedMessage::find(const std::string& path) const {
  for (const auto& f : fields)
    if (f.path == path) return &f;
  return nullptr;
}

CsvLayout::CsvLayout(const CdrDecoder& decoder)
    : decoder_(decoder), max_lengths_(decoder.sequence_paths().size(), 0) {}

void CsvLayout::observe(const DecodedMessage& m) {
  for (const auto& s : m.sequences) {
    if (s.sequence_id >= max_lengths_.size()) max_lengths_.resize(s.sequence_id + 1, 0);
    if (s.length > max_lengths_[s.sequence_id]) {
      max_lengths_[s.sequence_id] = s.length;
      stale_ = true;
    }
  }
}

void CsvLayout::refresh() const {
  if (!stale_) return;
  paths_ = decoder_.paths(max_lengths_);
  column_.clear();
  for (std::size_t c = 0; c < paths_.size(); ++c) column_.emplace(paths_[c], c);
  stale_ = false;
}

std::vector<std::string> CsvLayout::paths() const {
  refresh();
  return paths_;
}

std::vector<std::string> CsvLayout::header() const {
  refresh();
  std::vector<std::string> h;
  h.reserve(paths_.size());
  for (const auto& p : paths_) h.push_back(csv_column_name(p, unit_of_field(p)));
  return h;
}

std::vector<std::string> CsvLayout::row(const DecodedMessage& m) const {
  refresh();
  std::vector<std::string> cells(paths_.size());
  for (const auto& f : m.fields) {
    auto it = column_.find(f.path);
    if (it == column_.end())
      throw std::logic_error("CsvLayout(" + decoder_.type_name() + "): no column for '" + f.path +
                             "' (observe() every message before writing rows)");
    cells[it->second] = f.to_text();
  }
  return cells;
}

}  // namespace cs::recording
