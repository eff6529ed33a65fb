#pragma once
// quv.ArmCommand (20652, tools/dsdl/quv/20652.ArmCommand.uavcan): arm/disarm a flight controller
// and select its mode. uint7 target_node_id, void1, uint8 mode: 16 bits = 2 bytes (one frame).
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct ArmCommand {
  static constexpr std::uint16_t kDataTypeId = 20652;
  static constexpr std::uint64_t kSignature = 0x1ED41C41D84C13ACull;
  static constexpr char kNormalizedDsdl[] =
      "quv.ArmCommand\n"
      "saturated uint7 target_node_id\n"
      "void1\n"
      "saturated uint8 mode";
  static constexpr std::size_t kMaxPayloadLen = 2;

  static constexpr std::uint8_t kModeDisarmed = 0;
  static constexpr std::uint8_t kModeArmedHold = 1;
  static constexpr std::uint8_t kModeTrackSetpoint = 2;
  static constexpr std::uint8_t kModeTrackBuiltin = 3;

  std::uint8_t target_node_id = 0;  // saturated to 127; 0 is never a valid target
  std::uint8_t mode = kModeDisarmed;
};
static_assert(dsdl_signature(ArmCommand::kNormalizedDsdl) == ArmCommand::kSignature);

bool encode(const ArmCommand& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool decode(const std::uint8_t* payload, std::size_t len, ArmCommand& msg);

}  // namespace quv::dronecan
