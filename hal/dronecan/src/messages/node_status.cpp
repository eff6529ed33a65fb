#include "quv/dronecan/messages/node_status.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

bool write_nested(BitWriter& w, const NodeStatus& msg) {
  w.write_unsigned(msg.uptime_sec, 32);
  w.write_unsigned_saturated(msg.health, 2);
  w.write_unsigned_saturated(msg.mode, 3);
  w.write_unsigned_saturated(msg.sub_mode, 3);
  w.write_unsigned(msg.vendor_specific_status_code, 16);
  return w.ok();
}

bool read_nested(BitReader& r, NodeStatus& msg) {
  NodeStatus m;
  m.uptime_sec = static_cast<std::uint32_t>(r.read_unsigned(32));
  m.health = static_cast<std::uint8_t>(r.read_unsigned(2));
  m.mode = static_cast<std::uint8_t>(r.read_unsigned(3));
  m.sub_mode = static_cast<std::uint8_t>(r.read_unsigned(3));
  m.vendor_specific_status_code = static_cast<std::uint16_t>(r.read_unsigned(16));
  if (!r.ok()) return false;
  msg = m;
  return true;
}

bool encode(const NodeStatus& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  if (!write_nested(w, msg)) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, NodeStatus& msg) {
  BitReader r(payload, len);
  return read_nested(r, msg);
}

}  // namespace quv::dronecan
