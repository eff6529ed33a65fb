#pragma once
// The nested types of uavcan.protocol.param.GetSet (services/param_get_set.hpp): unions, each the
// tag of the field it holds followed by that one field only (DroneCAN spec ch. 3, "Unions"; the
// tag is ceil(log2(number of fields)) bits).
//   uavcan.protocol.param.Empty          no fields (0 bits): "no value"
//   uavcan.protocol.param.Value          @union, 3-bit tag: 0 Empty empty | 1 int64 integer_value |
//                                        2 float32 real_value | 3 uint8 boolean_value |
//                                        4 uint8[<=128] string_value (8-bit length first, always:
//                                        a nested type is never the top level's tail)
//   uavcan.protocol.param.NumericValue   @union, 2-bit tag: 0 Empty | 1 int64 | 2 float32
// GetSet puts void padding before each (5 bits before a Value, 6 before a NumericValue), so that
// each value's field starts at a byte. A tag beyond the last field does not decode.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

class BitWriter;
class BitReader;

struct ParamEmpty {
  static constexpr char kNormalizedDsdl[] = "uavcan.protocol.param.Empty";
  static constexpr std::uint64_t kSignature = 0x6C4D0E8EF37361DFull;
};
static_assert(dsdl_signature(ParamEmpty::kNormalizedDsdl) == ParamEmpty::kSignature);

struct ParamValue {
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.param.Value\n"
      "@union\n"
      "uavcan.protocol.param.Empty empty\n"
      "saturated int64 integer_value\n"
      "saturated float32 real_value\n"
      "saturated uint8 boolean_value\n"
      "saturated uint8[<=128] string_value";
  // The constant of the generated headers (dronecan_dsdlc UAVCAN_PROTOCOL_PARAM_VALUE_SIGNATURE).
  static constexpr std::uint64_t kSignature = 0x29F14BF484727267ull;
  static constexpr unsigned kTagBits = 3;
  static constexpr std::size_t kMaxStringLen = 128;
  static constexpr std::size_t kMaxBits = kTagBits + 8 + kMaxStringLen * 8;  // the string: 1035

  enum class Tag : std::uint8_t { kEmpty = 0, kInteger = 1, kReal = 2, kBoolean = 3, kString = 4 };

  Tag tag = Tag::kEmpty;  // which field below is on the wire; the others are ignored
  std::int64_t integer_value = 0;
  float real_value = 0.0f;
  std::uint8_t boolean_value = 0;  // uint8 on the wire ("for alignment reasons"): 0 false, else true
  std::uint8_t string_len = 0;
  char string_value[kMaxStringLen] = {};
};
static_assert(dsdl_signature_extend(dsdl_signature(ParamValue::kNormalizedDsdl), ParamEmpty::kSignature) ==
              ParamValue::kSignature);

struct ParamNumericValue {
  static constexpr char kNormalizedDsdl[] =
      "uavcan.protocol.param.NumericValue\n"
      "@union\n"
      "uavcan.protocol.param.Empty empty\n"
      "saturated int64 integer_value\n"
      "saturated float32 real_value";
  static constexpr std::uint64_t kSignature = 0x0DA6D6FEA22E3587ull;
  static constexpr unsigned kTagBits = 2;
  static constexpr std::size_t kMaxBits = kTagBits + 64;

  enum class Tag : std::uint8_t { kEmpty = 0, kInteger = 1, kReal = 2 };

  Tag tag = Tag::kEmpty;
  std::int64_t integer_value = 0;
  float real_value = 0.0f;
};
static_assert(dsdl_signature_extend(dsdl_signature(ParamNumericValue::kNormalizedDsdl), ParamEmpty::kSignature) ==
              ParamNumericValue::kSignature);

/// The tag and the selected field at the writer's position. False if the tag is not one of the
/// union's, string_len > 128, or the writer ran out of room.
bool write_nested(BitWriter& w, const ParamValue& v);
bool write_nested(BitWriter& w, const ParamNumericValue& v);
/// False if the tag is not one of the union's, a string's length is > 128, or the payload ends
/// first; `v` is then left as it was. The fields not selected by the tag come out zero.
bool read_nested(BitReader& r, ParamValue& v);
bool read_nested(BitReader& r, ParamNumericValue& v);

}  // namespace quv::dronecan
