#include "quv/dronecan/services/param_get_set.hpp"

#include "byte_arrays.hpp"
#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

namespace {
constexpr unsigned kIndexBits = 13;
constexpr unsigned kValuePadBits = 5, kNumericPadBits = 6;  // to the byte after each union's tag
}  // namespace

bool encode(const ParamGetSetRequest& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  if (msg.name_len > ParamGetSetRequest::kMaxNameLen) return false;
  BitWriter w(buf, capacity);
  w.write_unsigned_saturated(msg.index, kIndexBits);
  if (!write_nested(w, msg.value)) return false;
  detail::write_bytes(w, msg.name, msg.name_len);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool encode(const ParamGetSetResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  if (msg.name_len > ParamGetSetResponse::kMaxNameLen) return false;
  BitWriter w(buf, capacity);
  w.write_void(kValuePadBits);
  if (!write_nested(w, msg.value)) return false;
  w.write_void(kValuePadBits);
  if (!write_nested(w, msg.default_value)) return false;
  w.write_void(kNumericPadBits);
  if (!write_nested(w, msg.max_value)) return false;
  w.write_void(kNumericPadBits);
  if (!write_nested(w, msg.min_value)) return false;
  detail::write_bytes(w, msg.name, msg.name_len);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, ParamGetSetRequest& msg) {
  BitReader r(payload, len);
  ParamGetSetRequest m;
  m.index = static_cast<std::uint16_t>(r.read_unsigned(kIndexBits));
  if (!r.ok() || !read_nested(r, m.value)) return false;
  if (!detail::read_tail_bytes(r, m.name, ParamGetSetRequest::kMaxNameLen, m.name_len)) return false;
  msg = m;
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, ParamGetSetResponse& msg) {
  BitReader r(payload, len);
  ParamGetSetResponse m;
  // Void fields are skipped, whatever they hold (the sender must send zeros).
  r.skip(kValuePadBits);
  if (!r.ok() || !read_nested(r, m.value)) return false;
  r.skip(kValuePadBits);
  if (!r.ok() || !read_nested(r, m.default_value)) return false;
  r.skip(kNumericPadBits);
  if (!r.ok() || !read_nested(r, m.max_value)) return false;
  r.skip(kNumericPadBits);
  if (!r.ok() || !read_nested(r, m.min_value)) return false;
  if (!detail::read_tail_bytes(r, m.name, ParamGetSetResponse::kMaxNameLen, m.name_len)) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
