#pragma once
// uavcan.protocol.param.ExecuteOpcode (service type 10): save the parameters to non-volatile
// storage, or erase it (back to the defaults), "the node may require a restart in order for some
// changes to take effect". 7 bytes each way (one frame):
//   request:  uint8 opcode (OPCODE_SAVE 0, OPCODE_ERASE 1) | int48 argument ("reserved, keep zero")
//   response: int48 argument (kept zero if ok, else an error code) | bool ok (7 bits of padding)
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

struct ParamExecuteOpcode {
  static constexpr std::uint8_t kServiceTypeId = 10;
  static constexpr std::uint64_t kSignature = 0x3B131AC5EB69D2CDull;
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.param.ExecuteOpcode\n"
      "saturated uint8 opcode\n"
      "saturated int48 argument\n"
      "---\n"
      "saturated int48 argument\n"
      "saturated bool ok";
  static constexpr std::uint8_t kOpcodeSave = 0;
  static constexpr std::uint8_t kOpcodeErase = 1;
};
static_assert(dsdl_signature(ParamExecuteOpcode::kNormalizedDsdl) == ParamExecuteOpcode::kSignature);

struct ParamExecuteOpcodeRequest {
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint16_t kDataTypeId = ParamExecuteOpcode::kServiceTypeId;
  static constexpr std::uint64_t kSignature = ParamExecuteOpcode::kSignature;
  static constexpr std::size_t kMaxPayloadLen = 7;

  std::uint8_t opcode = ParamExecuteOpcode::kOpcodeSave;
  std::int64_t argument = 0;  // saturated to int48
};

struct ParamExecuteOpcodeResponse {
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint16_t kDataTypeId = ParamExecuteOpcode::kServiceTypeId;
  static constexpr std::uint64_t kSignature = ParamExecuteOpcode::kSignature;
  static constexpr std::size_t kMaxPayloadLen = 7;

  std::int64_t argument = 0;  // saturated to int48
  bool ok = false;
};

bool encode(const ParamExecuteOpcodeRequest& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool encode(const ParamExecuteOpcodeResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// False if the payload is shorter than 7 bytes (extra bytes are ignored).
bool decode(const std::uint8_t* payload, std::size_t len, ParamExecuteOpcodeRequest& msg);
bool decode(const std::uint8_t* payload, std::size_t len, ParamExecuteOpcodeResponse& msg);

}  // namespace quv::dronecan
