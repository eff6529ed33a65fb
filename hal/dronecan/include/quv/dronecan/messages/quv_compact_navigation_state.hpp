#pragma once
// quv.CompactNavigationState (20654, tools/dsdl/quv/20654.CompactNavigationState.uavcan): the
// fields of quv.NavigationState as scaled integers, 208 bits = 26 bytes (4 frames instead of 8).
// The struct holds the wire's integers; compact_from() and expand() convert to and from the SI
// floats of NavigationState, so the scales are written once, here.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"

namespace quv::dronecan {

struct CompactNavigationState {
  static constexpr std::uint16_t kDataTypeId = 20654;
  static constexpr std::uint64_t kSignature = 0xB96EE59877038F6Bull;
  static constexpr char kNormalizedDsdl[] =
      "quv.CompactNavigationState\n"
      "saturated uint24 timestamp_usec\n"
      "saturated int24 xi_mm\n"
      "saturated int24 eta_mm\n"
      "saturated int24 zeta_mm\n"
      "saturated int16 phi_100urad\n"
      "saturated int16 theta_100urad\n"
      "saturated int16 u_mm_s\n"
      "saturated int16 v_mm_s\n"
      "saturated int16 w_mm_s\n"
      "saturated int16 p_mrad_s\n"
      "saturated int16 q_mrad_s";
  static constexpr std::size_t kMaxPayloadLen = 26;

  // One unit of each field in SI units, and the largest magnitude a field carries.
  static constexpr float kPositionUnit_m = 1.0e-3f;
  static constexpr float kAngleUnit_rad = 1.0e-4f;
  static constexpr float kVelocityUnit_m_s = 1.0e-3f;
  static constexpr float kRateUnit_rad_s = 1.0e-3f;
  static constexpr std::int32_t kMaxPosition = (1 << 23) - 1;
  static constexpr std::int32_t kMaxSmall = (1 << 15) - 1;  // the int16 fields
  static constexpr std::uint32_t kTimestampMask = (1u << 24) - 1;

  std::uint32_t timestamp_usec = 0;  // the low 24 bits of the sender's microsecond clock
  std::int32_t xi_mm = 0, eta_mm = 0, zeta_mm = 0;  // int24 on the wire
  std::int16_t phi_100urad = 0, theta_100urad = 0;
  std::int16_t u_mm_s = 0, v_mm_s = 0, w_mm_s = 0;
  std::int16_t p_mrad_s = 0, q_mrad_s = 0;
};
static_assert(dsdl_signature(CompactNavigationState::kNormalizedDsdl) == CompactNavigationState::kSignature);

/// Encoding refuses (false) a position outside int24 and any other field outside int16: the
/// DSDL's "saturated" would clamp it, and a clamped position is a wrong one.
bool encode(const CompactNavigationState& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool decode(const std::uint8_t* payload, std::size_t len, CompactNavigationState& msg);

/// Each field rounded to the nearest unit. False, and `out` untouched, if a field is not finite or
/// is outside the compact range (the sender then sends the full NavigationState).
bool compact_from(const NavigationState& full, CompactNavigationState& out);

/// The SI state; the 24-bit stamp is the caller's to extend (fw::NavStampExtender on the flight
/// controller), `timestamp_usec` is what it made of it.
NavigationState expand(const CompactNavigationState& c, std::uint64_t timestamp_usec);

}  // namespace quv::dronecan
