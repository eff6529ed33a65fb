#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"

#include <cmath>
#include <cstring>
#include <initializer_list>

#include "quv/dronecan/bit_codec.hpp"

namespace quv::dronecan {

namespace {

using Compact = CompactNavigationState;

bool fits(std::int32_t v, std::int32_t max) { return v >= -max - 1 && v <= max; }

bool in_range(const Compact& m) {
  const std::int32_t positions[] = {m.xi_mm, m.eta_mm, m.zeta_mm};
  for (std::int32_t p : positions)
    if (!fits(p, Compact::kMaxPosition)) return false;
  return (m.timestamp_usec & ~Compact::kTimestampMask) == 0;
}

// The four bytes at p as a little-endian number: one load on a little-endian MCU.
std::uint32_t load_le32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap32(v);
#endif
  return v;
}

// A 24-bit field sign-extended from bit 23. It reads the byte after the field too: every 24-bit
// field of the message has another field after it.
std::int32_t int24_at(const std::uint8_t* p) { return static_cast<std::int32_t>(load_le32(p) << 8) >> 8; }
std::int16_t int16_at(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}

// x in units of `unit` (1 / unit exactly representable), rounded to the nearest; false if not
// finite or beyond +-max.
bool to_units(float x, float per_unit, std::int32_t max, std::int32_t& out) {
  const float scaled = x * per_unit;
  const float limit = static_cast<float>(max);
  if (!(std::fabs(scaled) <= limit)) return false;  // NaN fails too
  out = static_cast<std::int32_t>(std::lround(scaled));
  return fits(out, max);
}

}  // namespace

bool encode(const Compact& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len) {
  if (!in_range(msg)) return false;
  BitWriter w(buf, capacity);
  w.write_unsigned(msg.timestamp_usec, 24);
  for (std::int32_t p : {msg.xi_mm, msg.eta_mm, msg.zeta_mm}) w.write_signed(p, 24);
  for (std::int16_t v : {msg.phi_100urad, msg.theta_100urad, msg.u_mm_s, msg.v_mm_s, msg.w_mm_s, msg.p_mrad_s,
                         msg.q_mrad_s})
    w.write_signed(v, 16);
  if (!w.ok()) return false;
  out_len = w.byte_length();
  return true;
}

bool decode(const std::uint8_t* payload, std::size_t len, Compact& msg) {
  // A fixed-size type: a shorter payload is not a compact state. Every field is whole bytes at a
  // byte boundary, so the DSDL layout is the fields' little-endian bytes back to back (encode()
  // writes them with the bit writer, the definition; the tests hold the two to each other).
  if (payload == nullptr || len < Compact::kMaxPayloadLen) return false;
  msg.timestamp_usec = load_le32(payload) & Compact::kTimestampMask;
  msg.xi_mm = int24_at(payload + 3);
  msg.eta_mm = int24_at(payload + 6);
  msg.zeta_mm = int24_at(payload + 9);
  std::int16_t* const small[] = {&msg.phi_100urad, &msg.theta_100urad, &msg.u_mm_s,  &msg.v_mm_s,
                                 &msg.w_mm_s,      &msg.p_mrad_s,      &msg.q_mrad_s};
  for (int i = 0; i < 7; ++i) *small[i] = int16_at(payload + 12 + 2 * i);
  return true;
}

bool compact_from(const NavigationState& full, Compact& out) {
  Compact c;
  c.timestamp_usec = static_cast<std::uint32_t>(full.timestamp_usec) & Compact::kTimestampMask;
  const float per_m = 1.0f / Compact::kPositionUnit_m;
  if (!to_units(full.xi, per_m, Compact::kMaxPosition, c.xi_mm) ||
      !to_units(full.eta, per_m, Compact::kMaxPosition, c.eta_mm) ||
      !to_units(full.zeta, per_m, Compact::kMaxPosition, c.zeta_mm))
    return false;
  const struct {
    float value, per_unit;
    std::int16_t* field;
  } small[] = {{full.phi, 1.0f / Compact::kAngleUnit_rad, &c.phi_100urad},
               {full.theta, 1.0f / Compact::kAngleUnit_rad, &c.theta_100urad},
               {full.u, 1.0f / Compact::kVelocityUnit_m_s, &c.u_mm_s},
               {full.v, 1.0f / Compact::kVelocityUnit_m_s, &c.v_mm_s},
               {full.w, 1.0f / Compact::kVelocityUnit_m_s, &c.w_mm_s},
               {full.p, 1.0f / Compact::kRateUnit_rad_s, &c.p_mrad_s},
               {full.q, 1.0f / Compact::kRateUnit_rad_s, &c.q_mrad_s}};
  for (const auto& f : small) {
    std::int32_t units = 0;
    if (!to_units(f.value, f.per_unit, Compact::kMaxSmall, units)) return false;
    *f.field = static_cast<std::int16_t>(units);
  }
  out = c;
  return true;
}

NavigationState expand(const Compact& c, std::uint64_t timestamp_usec) {
  NavigationState m;
  m.timestamp_usec = timestamp_usec;
  m.xi = static_cast<float>(c.xi_mm) * Compact::kPositionUnit_m;
  m.eta = static_cast<float>(c.eta_mm) * Compact::kPositionUnit_m;
  m.zeta = static_cast<float>(c.zeta_mm) * Compact::kPositionUnit_m;
  m.phi = static_cast<float>(c.phi_100urad) * Compact::kAngleUnit_rad;
  m.theta = static_cast<float>(c.theta_100urad) * Compact::kAngleUnit_rad;
  m.u = static_cast<float>(c.u_mm_s) * Compact::kVelocityUnit_m_s;
  m.v = static_cast<float>(c.v_mm_s) * Compact::kVelocityUnit_m_s;
  m.w = static_cast<float>(c.w_mm_s) * Compact::kVelocityUnit_m_s;
  m.p = static_cast<float>(c.p_mrad_s) * Compact::kRateUnit_rad_s;
  m.q = static_cast<float>(c.q_mrad_s) * Compact::kRateUnit_rad_s;
  return m;
}

}  // namespace quv::dronecan
