#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

bool encode(const TrajectorySetpoint& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_unsigned(msg.timestamp_usec, 64);
  for (float v : msg.position) w.write_float32(v);
  for (float v : msg.velocity) w.write_float32(v);
  for (float v : msg.acceleration) w.write_float32(v);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, TrajectorySetpoint& msg) {
  BitReader r(payload, len);
  TrajectorySetpoint m;
  m.timestamp_usec = r.read_unsigned(64);
  for (float& v : m.position) v = r.read_float32();
  for (float& v : m.velocity) v = r.read_float32();
  for (float& v : m.acceleration) v = r.read_float32();
  if (!r.ok()) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
