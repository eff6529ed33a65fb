#pragma once
// uavcan.protocol.NodeStatus (341): the heartbeat every node broadcasts, 56 bits = 7 bytes (one
// frame). Send it every 1000 ms at most (2 ms at least); peers consider a node offline after
// 3000 ms of silence (facts §1.1).
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct NodeStatus {
  static constexpr std::uint16_t kDataTypeId = 341;
  static constexpr std::uint64_t kSignature = 0x0F0868D0C1A7C6F1ull;
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.NodeStatus\n"
      "saturated uint32 uptime_sec\n"
      "saturated uint2 health\n"
      "saturated uint3 mode\n"
      "saturated uint3 sub_mode\n"
      "saturated uint16 vendor_specific_status_code";
  static constexpr std::size_t kMaxPayloadLen = 7;

  static constexpr std::uint16_t kMaxBroadcastingPeriodMs = 1000;
  static constexpr std::uint16_t kMinBroadcastingPeriodMs = 2;
  static constexpr std::uint16_t kOfflineTimeoutMs = 3000;

  static constexpr std::uint8_t kHealthOk = 0;
  static constexpr std::uint8_t kHealthWarning = 1;
  static constexpr std::uint8_t kHealthError = 2;
  static constexpr std::uint8_t kHealthCritical = 3;

  static constexpr std::uint8_t kModeOperational = 0;
  static constexpr std::uint8_t kModeInitialization = 1;
  static constexpr std::uint8_t kModeMaintenance = 2;
  static constexpr std::uint8_t kModeSoftwareUpdate = 3;
  static constexpr std::uint8_t kModeOffline = 7;

  std::uint32_t uptime_sec = 0;
  std::uint8_t health = kHealthOk;       // saturated to 3
  std::uint8_t mode = kModeOperational;  // saturated to 7
  std::uint8_t sub_mode = 0;             // saturated to 7; keep 0
  std::uint16_t vendor_specific_status_code = 0;
};
static_assert(dsdl_signature(NodeStatus::kNormalizedDsdl) == NodeStatus::kSignature);

bool encode(const NodeStatus& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// False if the payload is shorter than 7 bytes.
bool decode(const std::uint8_t* payload, std::size_t len, NodeStatus& msg);

class BitWriter;
class BitReader;
/// NodeStatus as a field of another type (GetNodeInfo's response starts with one): its 56 bits at
/// the writer's (reader's) position. False once the writer (reader) has run out of room; `msg` is
/// then left as it was.
bool write_nested(BitWriter& w, const NodeStatus& msg);
bool read_nested(BitReader& r, NodeStatus& msg);

}  // namespace quv::dronecan
