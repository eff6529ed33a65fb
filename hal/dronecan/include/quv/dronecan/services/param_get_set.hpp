#pragma once
// uavcan.protocol.param.GetSet (service type 11): read or write one configuration parameter, by
// name or, to list them, by index ("ignored if name is nonempty"; "access by index should only be
// used to retrieve the list of parameters").
//   request:  uint13 index | Value value | uint8[<=92] name
//   response: void5 | Value value | void5 | Value default_value | void6 | NumericValue max_value |
//             void6 | NumericValue min_value | uint8[<=92] name
// The unions are in param_value.hpp. `name` is the last field of each half: a tail array, no
// length, as many bytes as are left (DroneCAN spec ch. 3, "tail array optimization"). A request
// with an empty value reads the parameter; one with a value sets it. A response with an empty name
// (and value) means there is no such parameter.
// Sizes: the request is up to 2 + 129 + 92 = 223 bytes, the response 1 + 129 + 1 + 129 + 9 + 9 +
// 92 = 370 (libcanard's 224 and 371 count the 7-bit length of the tail array, which the wire
// leaves out). Both fit LargeReceiver; Receiver takes a request up to 64 bytes (registration_capped).
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/services/param_value.hpp"

namespace quv::dronecan {

struct ParamGetSet {
  static constexpr std::uint8_t kServiceTypeId = 11;
  static constexpr std::uint64_t kSignature = 0xA7B622F939D1A4D5ull;
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.param.GetSet\n"
      "saturated uint13 index\n"
      "uavcan.protocol.param.Value value\n"
      "saturated uint8[<=92] name\n"
      "---\n"
      "void5\n"
      "uavcan.protocol.param.Value value\n"
      "void5\n"
      "uavcan.protocol.param.Value default_value\n"
      "void6\n"
      "uavcan.protocol.param.NumericValue max_value\n"
      "void6\n"
      "uavcan.protocol.param.NumericValue min_value\n"
      "saturated uint8[<=92] name";
  static constexpr std::size_t kMaxNameLen = 92;
};
// Nested types extend the signature in field order, the request's first (crc.hpp).
static_assert(dsdl_signature_extend(
                  dsdl_signature_extend(
                      dsdl_signature_extend(
                          dsdl_signature_extend(dsdl_signature_extend(dsdl_signature(ParamGetSet::kNormalizedDsdl),
                                                                      ParamValue::kSignature),
                                                ParamValue::kSignature),
                          ParamValue::kSignature),
                      ParamNumericValue::kSignature),
                  ParamNumericValue::kSignature) == ParamGetSet::kSignature);

struct ParamGetSetRequest {
  static constexpr TransferKind kKind = TransferKind::kServiceRequest;
  static constexpr std::uint16_t kDataTypeId = ParamGetSet::kServiceTypeId;
  static constexpr std::uint64_t kSignature = ParamGetSet::kSignature;
  static constexpr std::size_t kMaxPayloadLen = 223;
  static constexpr std::size_t kMaxNameLen = ParamGetSet::kMaxNameLen;

  std::uint16_t index = 0;  // saturated to 8191
  ParamValue value;         // empty: read; otherwise: set
  std::uint8_t name_len = 0;
  char name[kMaxNameLen] = {};
};

struct ParamGetSetResponse {
  static constexpr TransferKind kKind = TransferKind::kServiceResponse;
  static constexpr std::uint16_t kDataTypeId = ParamGetSet::kServiceTypeId;
  static constexpr std::uint64_t kSignature = ParamGetSet::kSignature;
  static constexpr std::size_t kMaxPayloadLen = 370;
  static constexpr std::size_t kMaxNameLen = ParamGetSet::kMaxNameLen;

  ParamValue value;          // after a set: the value the parameter took
  ParamValue default_value;  // optional (empty)
  ParamNumericValue max_value;  // optional; not for booleans and strings
  ParamNumericValue min_value;
  std::uint8_t name_len = 0;  // 0: no such parameter
  char name[kMaxNameLen] = {};
};

/// False if name_len > 92, a value is invalid (param_value.hpp) or the buffer is too short.
bool encode(const ParamGetSetRequest& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
bool encode(const ParamGetSetResponse& msg, std::uint8_t* buf, std::size_t capacity, std::size_t& out_len);
/// False if the payload ends inside the fixed part, a union tag or a string length is out of
/// range, or more than 92 bytes of name are left.
bool decode(const std::uint8_t* payload, std::size_t len, ParamGetSetRequest& msg);
bool decode(const std::uint8_t* payload, std::size_t len, ParamGetSetResponse& msg);

}  // namespace quv::dronecan
