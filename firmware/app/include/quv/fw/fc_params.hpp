#pragma once
// The flight controller's parameters as DroneCAN tools see them (uavcan.protocol.param.GetSet):
// one table of name, type, bounds and the FcConfig field it reads and writes. The names follow
// the parameter file's layout (tools/params/defaults.json) where the field is there, and fc.* for
// the app's own limits, timeouts and node IDs. The table is constant data: the same on the host
// and in the image, where it lives in flash.
//
// Not in the table: the exponents a, b of the NITSMC surface (odd integers whose ratio the law's
// root needs exact: docs/control.md), the thruster model (a property of the hardware, not a tuning
// knob), the loop period (the board's timer) and the flight controller's own node ID (DroneCAN
// changes it only through a restart).
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/services/param_value.hpp"
#include "quv/fw/fc_config.hpp"

namespace quv::fw {

enum class FcParamType : uint8_t { kReal, kInteger };

/// The field a parameter stands for, in one FcConfig.
struct FcParamSlot {
  float* real = nullptr;    // kReal
  uint32_t* u32 = nullptr;  // kInteger, stored as uint32
  uint8_t* u8 = nullptr;    // kInteger, stored as uint8 (node IDs)
};

struct FcParam {
  const char* name;
  FcParamType type;
  FcParamSlot (*slot)(FcConfig&);
  float real_min, real_max;        // kReal: the accepted range, both ends included
  int64_t integer_min, integer_max;  // kInteger
};

/// Why a value was not taken.
enum class FcParamError : uint8_t {
  kNone,
  kWrongType,   // a real for an integer, a boolean or a string, or an empty value
  kNotFinite,   // NaN or an infinity
  kOutOfRange,  // beyond [min, max]
};
const char* fc_param_error_name(FcParamError e);

/// Longest name: a set request with an integer value (13 bits of index and 3 of the value's tag,
/// then 8 bytes, before the name) must fit the 64-byte transfers the flight controller's receiver
/// takes (dronecan/config.hpp).
inline constexpr size_t kMaxFcParamNameLen = 54;

size_t fc_param_count();
/// The parameter at `index` (0 .. count - 1), or null beyond: how tools list them.
const FcParam* fc_param_at(size_t index);
/// The parameter named exactly `name` (len bytes, no terminator needed), or null.
const FcParam* find_fc_param(const char* name, size_t len);

/// The parameter's value in `cfg`, as GetSet carries it (integer or real).
dronecan::ParamValue read_fc_param(const FcParam& p, const FcConfig& cfg);
/// Its bounds as GetSet carries them.
dronecan::ParamNumericValue fc_param_min(const FcParam& p);
dronecan::ParamNumericValue fc_param_max(const FcParam& p);
/// Writes `v` into `cfg` if it is of the parameter's type (an integer is taken for a real), finite
/// and within the bounds; otherwise leaves `cfg` as it was and says why.
FcParamError write_fc_param(const FcParam& p, const dronecan::ParamValue& v, FcConfig& cfg);

}  // namespace quv::fw
