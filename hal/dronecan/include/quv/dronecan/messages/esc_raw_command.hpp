#pragma once
// uavcan.equipment.esc.RawCommand (1030): "int14[<=20] cmd", one command per ESC in
// [-8192, 8191], the ESC reading the element at its own esc_index. Positive = forward rotation,
// negative = reverse, 0 = stop (DSDL comments; facts §1.1).
//
// On classic CAN the array is the last field of the top-level type with 14-bit (>= 8) elements,
// so it is tail-array optimised: no length prefix, the elements back to back, and the receiver
// takes count = floor(8 * payload_len / 14). Four ESCs are 56 bits: one frame, no CRC.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct EscRawCommand {
  static constexpr std::uint16_t kDataTypeId = 1030;
  static constexpr std::uint64_t kSignature = 0x217F5C87D7EC951Dull;
  static constexpr char kNormalizedDsdl[] = "uavcan.equipment.esc.RawCommand\nsaturated int14[<=20] cmd";
  static constexpr std::size_t kMaxCommands = 20;
  static constexpr std::size_t kMaxPayloadLen = 36;  // ceil(285 / 8), as generated headers size it
  static constexpr std::int16_t kMin = -8192;
  static constexpr std::int16_t kMax = 8191;

  std::int16_t cmd[kMaxCommands] = {};  // saturated to [kMin, kMax] when encoded
  std::uint8_t count = 0;               // elements used, <= kMaxCommands
};
static_assert(dsdl_signature(EscRawCommand::kNormalizedDsdl) == EscRawCommand::kSignature);

/// False if count > 20 or the buffer is shorter than ceil(14 * count / 8).
bool encode(const EscRawCommand& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// False if the payload holds more than 20 elements.
bool decode(const std::uint8_t* payload, std::size_t len, EscRawCommand& msg);

}  // namespace quv::dronecan
