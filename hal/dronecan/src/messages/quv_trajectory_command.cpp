#include "quv/dronecan/messages/quv_trajectory_command.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

bool encode(const TrajectoryCommand& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_unsigned(msg.kind, 8);
  w.write_float32(msg.start_offset_s);
  w.write_float32(msg.amplitude_scale);
  w.write_float32(msg.frequency_scale);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, TrajectoryCommand& msg) {
  BitReader r(payload, len);
  TrajectoryCommand m;
  m.kind = static_cast<std::uint8_t>(r.read_unsigned(8));
  m.start_offset_s = r.read_float32();
  m.amplitude_scale = r.read_float32();
  m.frequency_scale = r.read_float32();
  if (!r.ok()) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
