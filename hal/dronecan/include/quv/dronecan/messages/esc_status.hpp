#pragma once
// uavcan.equipment.esc.Status (1034): generic ESC status, 110 bits = 14 bytes (3 frames).
//   uint32 error_count, float16 voltage [V], float16 current [A, negative = regenerative braking],
//   float16 temperature [K], int18 rpm, uint7 power_rating_pct [0..127 %], uint5 esc_index.
// "Unknown fields should be set to NAN." The float16 fields are DSDL-saturated: finite values
// beyond +-65504 become +-65504; NaN and inf are sent as such.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct EscStatus {
  static constexpr std::uint16_t kDataTypeId = 1034;
  static constexpr std::uint64_t kSignature = 0xA9AF28AEA2FBB254ull;
  static constexpr char kNormalizedDsdl[] =
      "uavcan.equipment.esc.Status\n"
      "saturated uint32 error_count\n"
      "saturated float16 voltage\n"
      "saturated float16 current\n"
      "saturated float16 temperature\n"
      "saturated int18 rpm\n"
      "saturated uint7 power_rating_pct\n"
      "saturated uint5 esc_index";
  static constexpr std::size_t kMaxPayloadLen = 14;

  std::uint32_t error_count = 0;
  float voltage = 0.0f;      // V
  float current = 0.0f;      // A
  float temperature = 0.0f;  // K
  std::int32_t rpm = 0;      // saturated to int18
  std::uint8_t power_rating_pct = 0;  // saturated to 127
  std::uint8_t esc_index = 0;         // saturated to 31
};
static_assert(dsdl_signature(EscStatus::kNormalizedDsdl) == EscStatus::kSignature);

bool encode(const EscStatus& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// False if the payload is shorter than 14 bytes (extra bytes are ignored).
bool decode(const std::uint8_t* payload, std::size_t len, EscStatus& msg);

}  // namespace quv::dronecan
