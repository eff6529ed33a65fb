// IEEE binary16 conversion by bit manipulation; see float16.hpp for the rounding contract.
#include "quv/dronecan/float16.hpp"

#include <cstring>

namespace quv::dronecan {
namespace {

std::uint32_t bits_of(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

float float_of(std::uint32_t u) {
  float f = 0.0f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// Rounds `value >> shift` to nearest, ties to even (shift >= 1).
std::uint32_t shift_round_even(std::uint32_t value, unsigned shift) {
  const std::uint32_t kept = value >> shift;
  const std::uint32_t rest = value & ((1u << shift) - 1u);
  const std::uint32_t half = 1u << (shift - 1u);
  return (rest > half || (rest == half && (kept & 1u) != 0)) ? kept + 1u : kept;
}

constexpr std::uint32_t kF32ExpMask = 0x7F800000u;
constexpr std::uint32_t kF32Inf = 0x7F800000u;
constexpr std::uint32_t kF32HalfOverflow = 0x477FF000u;   // 65520: the tie between 65504 and 2^16
constexpr std::uint32_t kF32HalfMinNormal = 0x38800000u;  // 2^-14
constexpr std::uint32_t kF32HalfSubnormalTie = 0x33000000u;  // 2^-25: half of the smallest subnormal

}  // namespace

std::uint16_t float_to_half(float f) {
  const std::uint32_t x = bits_of(f);
  const auto sign = static_cast<std::uint16_t>((x >> 16) & 0x8000u);
  const std::uint32_t ax = x & 0x7FFFFFFFu;

  if ((ax & kF32ExpMask) == kF32ExpMask) {
    if (ax == kF32Inf) return static_cast<std::uint16_t>(sign | 0x7C00u);
    // NaN: every payload bit set, as the DroneCAN reference implementations (libcanard's and
    // libuavcan's converters) send it, so a byte-for-byte comparison with their output holds.
    return static_cast<std::uint16_t>(sign | 0x7FFFu);
  }
  if (ax >= kF32HalfOverflow) return static_cast<std::uint16_t>(sign | 0x7C00u);
  if (ax >= kF32HalfMinNormal) {
    // Normal half: rebias the exponent (127 -> 15) and round the mantissa from 23 to 10 bits.
    // A carry out of the mantissa correctly bumps the exponent; it cannot reach inf here.
    const std::uint32_t rebased = ax - (112u << 23);
    return static_cast<std::uint16_t>(sign | shift_round_even(rebased, 13));
  }
  if (ax <= kF32HalfSubnormalTie) return sign;  // rounds to (signed) zero
  // Subnormal half: value = m * 2^(e - 150); in units of 2^-24 that is m >> (126 - e).
  const std::uint32_t e = ax >> 23;
  const std::uint32_t m = (ax & 0x007FFFFFu) | 0x00800000u;
  return static_cast<std::uint16_t>(sign | shift_round_even(m, 126u - e));
}

std::uint16_t float_to_half_saturated(float f) {
  const std::uint32_t ax = bits_of(f) & 0x7FFFFFFFu;
  const bool finite = (ax & kF32ExpMask) != kF32ExpMask;
  if (finite && ax > bits_of(kFloat16Max)) return f < 0.0f ? 0xFBFFu : 0x7BFFu;
  return float_to_half(f);
}

float half_to_float(std::uint16_t h) {
  const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
  const int exp = (h >> 10) & 0x1F;
  std::uint32_t mant = h & 0x03FFu;
  if (exp == 0x1F) return float_of(sign | kF32Inf | (mant << 13));  // inf, or NaN with its payload
  if (exp == 0) {
    if (mant == 0) return float_of(sign);
    // Subnormal: m * 2^-24. Normalise so the leading 1 becomes the implicit bit.
    int e = 1;
    while ((mant & 0x0400u) == 0) {
      mant <<= 1;
      --e;
    }
    mant &= 0x03FFu;
    // e is in -9..0 here, so the float exponent field e + 112 is in 103..112.
    return float_of(sign | (static_cast<std::uint32_t>(e + 112) << 23) | (mant << 13));
  }
  return float_of(sign | (static_cast<std::uint32_t>(exp + 112) << 23) | (mant << 13));
}

}  // namespace quv::dronecan
