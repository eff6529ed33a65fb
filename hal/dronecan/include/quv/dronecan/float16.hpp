#pragma once
// IEEE 754 binary16 <-> binary32 with integer-only code (no FPU or half type needed).
// float -> half rounds to nearest, ties to even; overflow gives +-inf; inf stays inf; NaN stays
// NaN as 0x7FFF with its sign (what libcanard and libuavcan send). half -> float is exact.
#include <cstdint>

namespace quv::dronecan {

inline constexpr float kFloat16Max = 65504.0f;

/// IEEE conversion: |f| >= 65520 becomes +-inf.
std::uint16_t float_to_half(float f);

/// DSDL "saturated float16": finite values beyond +-65504 become +-65504 (DroneCAN spec ch. 3,
/// "Cast mode": 65536.0 -> 65504.0, infinity preserved); inf and NaN are kept.
std::uint16_t float_to_half_saturated(float f);

float half_to_float(std::uint16_t h);

}  // namespace quv::dronecan
