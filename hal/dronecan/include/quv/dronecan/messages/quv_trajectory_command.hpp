#pragma once
// quv.TrajectoryCommand (20651, tools/dsdl/quv/20651.TrajectoryCommand.uavcan): start a built-in
// trajectory (helix, aggressive, depth) with a start time offset and amplitude/frequency scales.
// 104 bits = 13 bytes (3 frames). The receiver validates kind and the scales.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct TrajectoryCommand {
  static constexpr std::uint16_t kDataTypeId = 20651;
  static constexpr std::uint64_t kSignature = 0xEE2765FD049F80BDull;
  static constexpr char kNormalizedDsdl[] =
      "quv.TrajectoryCommand\n"
      "saturated uint8 kind\n"
      "saturated float32 start_offset_s\n"
      "saturated float32 amplitude_scale\n"
      "saturated float32 frequency_scale";
  static constexpr std::size_t kMaxPayloadLen = 13;

  static constexpr std::uint8_t kKindHelix = 0;
  static constexpr std::uint8_t kKindAggressive = 1;
  static constexpr std::uint8_t kKindDepth = 2;

  std::uint8_t kind = kKindHelix;
  float start_offset_s = 0.0f;   // t = 0 of the trajectory is this long after reception, s
  float amplitude_scale = 1.0f;  // multiplies the displacement from the start point
  float frequency_scale = 1.0f;  // the trajectory's time argument becomes frequency_scale * t
};
static_assert(dsdl_signature(TrajectoryCommand::kNormalizedDsdl) == TrajectoryCommand::kSignature);

bool encode(const TrajectoryCommand& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool decode(const std::uint8_t* payload, std::size_t len, TrajectoryCommand& msg);

}  // namespace quv::dronecan
