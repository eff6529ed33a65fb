#include "quv/dronecan/messages/quv_navigation_state.hpp"

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

bool encode(const NavigationState& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  BitWriter w(buf, capacity);
  w.write_unsigned(msg.timestamp_usec, 64);
  const float fields[] = {msg.xi, msg.eta, msg.zeta, msg.phi, msg.theta, msg.u, msg.v, msg.w, msg.p, msg.q};
  for (float f : fields) w.write_float32(f);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, NavigationState& msg) {
  BitReader r(payload, len);
  NavigationState m;
  m.timestamp_usec = r.read_unsigned(64);
  float* const fields[] = {&m.xi, &m.eta, &m.zeta, &m.phi, &m.theta, &m.u, &m.v, &m.w, &m.p, &m.q};
  for (float* f : fields) *f = r.read_float32();
  if (!r.ok()) return false;
  msg = m;
  return true;
}

}  // namespace quv::dronecan
