#include "quv/dronecan/messages/quv_arm_command.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

bool encode(const ArmCommand& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_unsigned_saturated(msg.target_node_id, 7);
  w.write_void(1);
  w.write_unsigned(msg.mode, 8);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, ArmCommand& msg) {
  BitReader r(payload, len);
  ArmCommand m;
  m.target_node_id = static_cast<std::uint8_t>(r.read_unsigned(7));
  r.skip(1);
  m.mode = static_cast<std::uint8_t>(r.read_unsigned(8));
  if (!r.ok()) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
