#pragma once
// quv.TrajectorySetpoint (20650, tools/dsdl/quv/20650.TrajectorySetpoint.uavcan): one point of the
// desired trajectory, earth frame with the zeta axis UP, SI units. 352 bits = 44 bytes (7 frames).
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct TrajectorySetpoint {
  static constexpr std::uint16_t kDataTypeId = 20650;
  static constexpr std::uint64_t kSignature = 0xC6F0F29242739D3Eull;
  static constexpr char kNormalizedDsdl[] =
      "quv.TrajectorySetpoint\n"
      "saturated uint64 timestamp_usec\n"
      "saturated float32[3] position\n"
      "saturated float32[3] velocity\n"
      "saturated float32[3] acceleration";
  static constexpr std::size_t kMaxPayloadLen = 44;

  std::uint64_t timestamp_usec = 0;  // sender's monotonic clock, us
  float position[3] = {};            // [xi, eta, zeta], m
  float velocity[3] = {};            // m/s
  float acceleration[3] = {};        // m/s^2
};
static_assert(dsdl_signature(TrajectorySetpoint::kNormalizedDsdl) == TrajectorySetpoint::kSignature);

bool encode(const TrajectorySetpoint& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool decode(const std::uint8_t* payload, std::size_t len, TrajectorySetpoint& msg);

}  // namespace quv::dronecan
