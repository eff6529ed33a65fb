#include "quv/dronecan/services/param_value.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

namespace {
constexpr unsigned kStringLenBits = 8;  // ceil(log2(128 + 1))
}

bool write_nested(BitWriter& w, const ParamValue& v) {
  if (v.tag > ParamValue::Tag::kString || v.string_len > ParamValue::kMaxStringLen) return false;
  w.write_unsigned(static_cast<std::uint8_t>(v.tag), ParamValue::kTagBits);
  switch (v.tag) {
    case ParamValue::Tag::kEmpty: break;
    case ParamValue::Tag::kInteger: w.write_signed(v.integer_value, 64); break;
    case ParamValue::Tag::kReal: w.write_float32(v.real_value); break;
    case ParamValue::Tag::kBoolean: w.write_unsigned(v.boolean_value, 8); break;
    case ParamValue::Tag::kString:
      w.write_unsigned(v.string_len, kStringLenBits);
      for (std::size_t i = 0; i < v.string_len; ++i) w.write_unsigned(static_cast<std::uint8_t>(v.string_value[i]), 8);
      break;
  }
  return w.ok();
}

bool write_nested(BitWriter& w, const ParamNumericValue& v) {
  if (v.tag > ParamNumericValue::Tag::kReal) return false;
  w.write_unsigned(static_cast<std::uint8_t>(v.tag), ParamNumericValue::kTagBits);
  if (v.tag == ParamNumericValue::Tag::kInteger) w.write_signed(v.integer_value, 64);
  if (v.tag == ParamNumericValue::Tag::kReal) w.write_float32(v.real_value);
  return w.ok();
}

bool read_nested(BitReader& r, ParamValue& v) {
  ParamValue m;
  const auto tag = r.read_unsigned(ParamValue::kTagBits);
  if (!r.ok() || tag > static_cast<std::uint8_t>(ParamValue::Tag::kString)) return false;
  m.tag = static_cast<ParamValue::Tag>(tag);
  switch (m.tag) {
    case ParamValue::Tag::kEmpty: break;
    case ParamValue::Tag::kInteger: m.integer_value = r.read_signed(64); break;
    case ParamValue::Tag::kReal: m.real_value = r.read_float32(); break;
    case ParamValue::Tag::kBoolean: m.boolean_value = static_cast<std::uint8_t>(r.read_unsigned(8)); break;
    case ParamValue::Tag::kString:
      m.string_len = static_cast<std::uint8_t>(r.read_unsigned(kStringLenBits));
      if (m.string_len > ParamValue::kMaxStringLen) return false;
      for (std::size_t i = 0; i < m.string_len; ++i) m.string_value[i] = static_cast<char>(r.read_unsigned(8));
      break;
  }
  if (!r.ok()) return false;
  v = m;
  return true;
}

bool read_nested(BitReader& r, ParamNumericValue& v) {
  ParamNumericValue m;
  const auto tag = r.read_unsigned(ParamNumericValue::kTagBits);
  if (!r.ok() || tag > static_cast<std::uint8_t>(ParamNumericValue::Tag::kReal)) return false;
  m.tag = static_cast<ParamNumericValue::Tag>(tag);
  if (m.tag == ParamNumericValue::Tag::kInteger) m.integer_value = r.read_signed(64);
  if (m.tag == ParamNumericValue::Tag::kReal) m.real_value = r.read_float32();
  if (!r.ok()) return false;
  v = m;
  return true;
}

}  // namespace quv::dronecan
