#pragma once
// uavcan.protocol.RestartNode (service type 5): restart a node, e.g. for new parameters to apply.
//   request:  uint40 magic_number; "the request should be rejected if magic_number does not equal
//             MAGIC_NUMBER" (0xACCE551B1E): a guard against a stray frame, not security. 5 bytes.
//   response: bool ok (7 bits of padding). 1 byte.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct RestartNode {
  static constexpr std::uint8_t kServiceTypeId = 5;
  static constexpr std::uint64_t kSignature = 0x569E05394A3017F0ull;
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.RestartNode\n"
      "saturated uint40 magic_number\n"
      "---\n"
      "saturated bool ok";
  static constexpr std::uint64_t kMagicNumber = 0xACCE551B1Eull;
};
static_assert(dsdl_signature(RestartNode::kNormalizedDsdl) == RestartNode::kSignature);

struct RestartNodeRequest {
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint16_t kDataTypeId = RestartNode::kServiceTypeId;
  static constexpr std::uint64_t kSignature = RestartNode::kSignature;
  static constexpr std::size_t kMaxPayloadLen = 5;

  std::uint64_t magic_number = RestartNode::kMagicNumber;  // saturated to 40 bits
  /// What a server must check before it restarts.
  bool has_magic_number() const { return magic_number == RestartNode::kMagicNumber; }
};

struct RestartNodeResponse {
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint16_t kDataTypeId = RestartNode::kServiceTypeId;
  static constexpr std::uint64_t kSignature = RestartNode::kSignature;
  static constexpr std::size_t kMaxPayloadLen = 1;

  bool ok = false;
};

bool encode(const RestartNodeRequest& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool encode(const RestartNodeResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// False if the payload is shorter than the type (5 bytes, 1 byte); extra bytes are ignored.
bool decode(const std::uint8_t* payload, std::size_t len, RestartNodeRequest& msg);
bool decode(const std::uint8_t* payload, std::size_t len, RestartNodeResponse& msg);

}  // namespace quv::dronecan
