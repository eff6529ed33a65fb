#include "quv/dronecan/messages/esc_status.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

bool encode(const EscStatus& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_unsigned(msg.error_count, 32);
  w.write_float16(msg.voltage);
  w.write_float16(msg.current);
  w.write_float16(msg.temperature);
  w.write_signed_saturated(msg.rpm, 18);
  w.write_unsigned_saturated(msg.power_rating_pct, 7);
  w.write_unsigned_saturated(msg.esc_index, 5);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, EscStatus& msg) {
  BitReader r(payload, len);
  EscStatus m;
  m.error_count = static_cast<std::uint32_t>(r.read_unsigned(32));
  m.voltage = r.read_float16();
  m.current = r.read_float16();
  m.temperature = r.read_float16();
  m.rpm = static_cast<std::int32_t>(r.read_signed(18));
  m.power_rating_pct = static_cast<std::uint8_t>(r.read_unsigned(7));
  m.esc_index = static_cast<std::uint8_t>(r.read_unsigned(5));
  if (!r.ok()) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
