// DSDL (UAVCAN v0) normalisation for signatures; see dsdl_normalize.hpp for the rule.
#include "quv/dronecan/dsdl_normalize.hpp"

namespace quv::dronecan {
namespace {

struct Str {
  const char* p = nullptr;
  std::size_t n = 0;
  bool equals(const char* lit) const {
    std::size_t i = 0;
    for (; i < n; ++i)
      if (lit[i] == '\0' || lit[i] != p[i]) return false;
    return lit[i] == '\0';
  }
  bool contains(char c) const {
    for (std::size_t i = 0; i < n; ++i)
      if (p[i] == c) return true;
    return false;
  }
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_lower(char c) { return c >= 'a' && c <= 'z'; }
bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

class Out {
 public:
  Out(char* buf, std::size_t cap) : buf_(buf), cap_(cap) {}
  void put(char c) {
    if (buf_ == nullptr || len_ >= cap_) {
      ok_ = false;
      return;
    }
    buf_[len_++] = c;
  }
  void put(Str s) {
    for (std::size_t i = 0; i < s.n; ++i) put(s.p[i]);
  }
  void put(const char* lit) {
    while (*lit != '\0') put(*lit++);
  }
  void put_number(unsigned long v) {
    char digits[24];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0);
    while (n > 0) put(digits[--n]);
  }
  void new_line() {
    if (len_ > 0) put('\n');
  }
  bool ok() const { return ok_; }
  std::size_t length() const { return len_; }

 private:
  char* buf_;
  std::size_t cap_;
  std::size_t len_ = 0;
  bool ok_ = true;
};

// Parses a decimal or 0x-hex number that fills the whole string.
bool parse_number(Str s, unsigned long& v) {
  if (s.n == 0) return false;
  unsigned base = 10;
  std::size_t i = 0;
  if (s.n > 2 && s.p[0] == '0' && (s.p[1] == 'x' || s.p[1] == 'X')) {
    base = 16;
    i = 2;
  }
  v = 0;
  for (; i < s.n; ++i) {
    const char c = s.p[i];
    unsigned d = 0;
    if (is_digit(c)) d = static_cast<unsigned>(c - '0');
    else if (base == 16 && c >= 'a' && c <= 'f') d = static_cast<unsigned>(c - 'a' + 10);
    else if (base == 16 && c >= 'A' && c <= 'F') d = static_cast<unsigned>(c - 'A' + 10);
    else return false;
    if (d >= base) return false;
    v = v * base + d;
    if (v > 0xFFFFFFul) return false;  // no sane array is that long
  }
  return true;
}

bool valid_attribute_name(Str s) {
  if (s.n == 0 || !(is_lower(s.p[0]) || is_upper(s.p[0]))) return false;
  for (std::size_t i = 1; i < s.n; ++i)
    if (!(is_lower(s.p[i]) || is_upper(s.p[i]) || is_digit(s.p[i]) || s.p[i] == '_')) return false;
  return true;
}

enum class Kind { kVoid, kPrimitive, kCompound, kInvalid };

// Classifies a scalar type name (no array suffix) and checks primitive bit lengths.
Kind classify(Str t) {
  if (t.equals("bool")) return Kind::kPrimitive;
  std::size_t letters = 0;
  while (letters < t.n && is_lower(t.p[letters])) ++letters;
  if (letters == t.n || letters == 0) {
    // All lower case and no digits (not a primitive), or starts with something else.
    return (t.n > 0 && (is_upper(t.p[0]) || t.contains('.'))) ? Kind::kCompound : Kind::kInvalid;
  }
  if (t.contains('.') || is_upper(t.p[0])) return Kind::kCompound;
  const Str base{t.p, letters};
  const Str digits{t.p + letters, t.n - letters};
  if (digits.n > 2) return Kind::kInvalid;
  unsigned long bits = 0;
  for (std::size_t i = 0; i < digits.n; ++i) {
    if (!is_digit(digits.p[i])) return Kind::kInvalid;
    bits = bits * 10 + static_cast<unsigned long>(digits.p[i] - '0');
  }
  if (base.equals("void")) return (bits >= 1 && bits <= 64) ? Kind::kVoid : Kind::kInvalid;
  if (base.equals("float")) return (bits == 16 || bits == 32 || bits == 64) ? Kind::kPrimitive : Kind::kInvalid;
  if (base.equals("uint") || base.equals("int")) return (bits >= 2 && bits <= 64) ? Kind::kPrimitive : Kind::kInvalid;
  return Kind::kInvalid;
}

constexpr std::size_t kMaxTokens = 16;

}  // namespace

DsdlNormalizeResult dsdl_normalize(const char* full_name, std::size_t full_name_len, const char* source,
                                   std::size_t source_len, char* out_buf, std::size_t out_capacity) {
  DsdlNormalizeResult r;
  Out out(out_buf, out_capacity);
  const Str name{full_name, full_name_len};
  if (full_name == nullptr || full_name_len == 0 || source == nullptr) {
    r.error_line = 0;
    return r;
  }
  // Namespace of this type, for nested type names written without one.
  std::size_t ns_len = 0;
  for (std::size_t i = 0; i < name.n; ++i)
    if (name.p[i] == '.') ns_len = i;
  const Str ns{full_name, ns_len};

  out.put(name);
  bool fields_in_section = false;
  bool union_in_section = false;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < source_len) {
    ++line_no;
    std::size_t end = pos;
    while (end < source_len && source[end] != '\n') ++end;
    // Tokenise [pos, end) up to a comment.
    Str tok[kMaxTokens];
    std::size_t ntok = 0;
    std::size_t i = pos;
    bool too_many = false;
    while (i < end && source[i] != '#') {
      while (i < end && is_space(source[i])) ++i;
      if (i >= end || source[i] == '#') break;
      const std::size_t start = i;
      while (i < end && !is_space(source[i]) && source[i] != '#') ++i;
      if (ntok == kMaxTokens) {
        too_many = true;
        break;
      }
      tok[ntok++] = Str{source + start, i - start};
    }
    pos = end + 1;
    if (ntok == 0 && !too_many) continue;
    auto fail = [&]() {
      r.error_line = line_no;
      return r;
    };
    if (too_many) return fail();

    if (ntok == 1 && tok[0].equals("---")) {
      if (r.is_service) return fail();
      r.is_service = true;
      fields_in_section = false;
      union_in_section = false;
      out.new_line();
      out.put("---");
      continue;
    }
    if (ntok == 1 && tok[0].equals("@union")) {
      if (union_in_section || fields_in_section) return fail();  // must come before the fields
      union_in_section = true;
      out.new_line();
      out.put("@union");
      continue;
    }

    std::size_t t = 0;
    const char* cast = "saturated";
    bool explicit_cast = false;
    if (tok[0].equals("saturated") || tok[0].equals("truncated")) {
      cast = tok[0].equals("saturated") ? "saturated" : "truncated";
      explicit_cast = true;
      ++t;
    }
    if (t >= ntok) return fail();
    const Str type = tok[t++];
    // A constant: "<type> NAME = <expression>". Constants do not enter the signature.
    bool is_constant = false;
    for (std::size_t k = t; k < ntok; ++k)
      if (tok[k].contains('=')) is_constant = true;
    if (is_constant) continue;

    // Split an array suffix off the type.
    Str scalar = type;
    Str array_spec;
    bool is_array = false;
    for (std::size_t k = 0; k < type.n; ++k) {
      if (type.p[k] == '[') {
        if (type.p[type.n - 1] != ']') return fail();
        scalar = Str{type.p, k};
        array_spec = Str{type.p + k + 1, type.n - k - 2};
        is_array = true;
        break;
      }
    }
    const Kind kind = classify(scalar);
    if (kind == Kind::kInvalid) return fail();

    if (kind == Kind::kVoid) {
      if (explicit_cast || is_array || ntok - t > 1) return fail();
      out.new_line();
      out.put(scalar);
      fields_in_section = true;
      continue;
    }
    if (ntok - t != 1 || !valid_attribute_name(tok[t])) return fail();
    const Str field_name = tok[t];

    out.new_line();
    if (kind == Kind::kPrimitive) {
      out.put(cast);
      out.put(' ');
      out.put(scalar);
    } else {
      if (explicit_cast) return fail();  // no cast mode on compound types
      if (!scalar.contains('.')) {
        if (ns.n == 0) return fail();
        out.put(ns);
        out.put('.');
      }
      out.put(scalar);
      ++r.nested_fields;
    }
    if (is_array) {
      unsigned long max = 0;
      if (array_spec.n > 2 && array_spec.p[0] == '<' && array_spec.p[1] == '=') {
        if (!parse_number(Str{array_spec.p + 2, array_spec.n - 2}, max) || max == 0) return fail();
        out.put("[<=");
      } else if (array_spec.n > 1 && array_spec.p[0] == '<') {
        if (!parse_number(Str{array_spec.p + 1, array_spec.n - 1}, max) || max < 2) return fail();
        --max;
        out.put("[<=");
      } else {
        if (!parse_number(array_spec, max) || max == 0) return fail();
        out.put("[");
      }
      out.put_number(max);
      out.put(']');
    }
    out.put(' ');
    out.put(field_name);
    fields_in_section = true;
  }
  if (!out.ok()) {
    r.error_line = line_no;
    return r;
  }
  r.ok = true;
  r.length = out.length();
  return r;
}

DsdlFileName parse_dsdl_file_name(const char* file_name, std::size_t len) {
  DsdlFileName f;
  if (file_name == nullptr) return f;
  const Str ext{".uavcan", 7};
  if (len <= ext.n) return f;
  for (std::size_t i = 0; i < ext.n; ++i)
    if (file_name[len - ext.n + i] != ext.p[i]) return f;
  const std::size_t stem_len = len - ext.n;
  std::size_t dot = stem_len;
  for (std::size_t i = 0; i < stem_len; ++i)
    if (file_name[i] == '.') {
      if (dot != stem_len) return f;  // more than one dot: versioned names are not supported
      dot = i;
    }
  const char* short_name = file_name;
  std::size_t short_len = stem_len;
  if (dot != stem_len) {
    unsigned long id = 0;
    if (!parse_number(Str{file_name, dot}, id) || id > 0xFFFFul) return f;
    f.has_default_id = true;
    f.default_id = static_cast<std::uint16_t>(id);
    short_name = file_name + dot + 1;
    short_len = stem_len - dot - 1;
  }
  if (short_len == 0 || !is_upper(short_name[0])) return f;
  for (std::size_t i = 0; i < short_len; ++i)
    if (!(is_lower(short_name[i]) || is_upper(short_name[i]) || is_digit(short_name[i]) || short_name[i] == '_'))
      return f;
  f.ok = true;
  f.short_name = short_name;
  f.short_name_len = short_len;
  return f;
}

}  // namespace quv::dronecan
