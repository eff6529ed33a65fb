#pragma once
// quv.NavigationState (20653, tools/dsdl/quv/20653.NavigationState.uavcan): the 5-DOF navigation
// state (yaw held): earth position with the zeta axis UP, roll and pitch, body velocities and
// rates; SI units. 384 bits = 48 bytes (8 frames). Field names follow quv::NavState.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct NavigationState {
  static constexpr std::uint16_t kDataTypeId = 20653;
  static constexpr std::uint64_t kSignature = 0x9438F279C3234EF5ull;
  static constexpr char kNormalizedDsdl[] =
      "quv.NavigationState\n"
      "saturated uint64 timestamp_usec\n"
      "saturated float32 xi\n"
      "saturated float32 eta\n"
      "saturated float32 zeta\n"
      "saturated float32 phi\n"
      "saturated float32 theta\n"
      "saturated float32 u\n"
      "saturated float32 v\n"
      "saturated float32 w\n"
      "saturated float32 p\n"
      "saturated float32 q";
  static constexpr std::size_t kMaxPayloadLen = 48;

  std::uint64_t timestamp_usec = 0;
  float xi = 0.0f, eta = 0.0f, zeta = 0.0f;  // m, earth frame, zeta up
  float phi = 0.0f, theta = 0.0f;            // rad
  float u = 0.0f, v = 0.0f, w = 0.0f;        // m/s, body frame
  float p = 0.0f, q = 0.0f;                  // rad/s
};
static_assert(dsdl_signature(NavigationState::kNormalizedDsdl) == NavigationState::kSignature);

bool encode(const NavigationState& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool decode(const std::uint8_t* payload, std::size_t len, NavigationState& msg);

}  // namespace quv::dronecan
