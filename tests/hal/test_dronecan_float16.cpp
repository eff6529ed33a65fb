// float16 <-> float: exhaustive over all halves, against the compiler's _Float16 (IEEE, round to
// nearest even) where it has one, and the special values by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "quv/dronecan/bit_codec.hpp"
#include "quv/dronecan/float16.hpp"

namespace quv::dronecan {
namespace {

std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
float from_bits(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
bool half_is_nan(std::uint16_t h) { return (h & 0x7C00u) == 0x7C00u && (h & 0x03FFu) != 0; }

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(DroneCanFloat16, KnownValues) {
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(1.0f), 0x3C00);
  EXPECT_EQ(float_to_half(-2.0f), 0xC000);
  EXPECT_EQ(float_to_half(16.0f), 0x4C00);   // ESC Status golden vector
  EXPECT_EQ(float_to_half(2.5f), 0x4100);
  EXPECT_EQ(float_to_half(300.0f), 0x5CB0);
  EXPECT_EQ(float_to_half(0.1f), 0x2E66);
  EXPECT_EQ(float_to_half(1.0f / 3.0f), 0x3555);
  EXPECT_EQ(float_to_half(65504.0f), 0x7BFF);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest subnormal
  EXPECT_EQ(float_to_half(std::ldexp(1023.0f, -24)), 0x03FF);
}

TEST(DroneCanFloat16, RoundsToNearestEven) {
  // 1 + 2^-11 is halfway between 1 and 1 + 2^-10: ties go to the even mantissa.
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3C00);
  EXPECT_EQ(float_to_half(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3C02);
  EXPECT_EQ(float_to_half(std::nextafter(1.0f + std::ldexp(1.0f, -11), 2.0f)), 0x3C01);
  // Subnormal ties: 2^-25 is halfway between 0 and 2^-24.
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);
  EXPECT_EQ(float_to_half(std::ldexp(3.0f, -25)), 0x0002);
  EXPECT_EQ(float_to_half(std::nextafter(std::ldexp(1.0f, -25), 1.0f)), 0x0001);
  // Carry from the largest subnormal into the smallest normal, and from mantissa into exponent.
  EXPECT_EQ(float_to_half(std::ldexp(2047.0f, -25)), 0x0400);
  EXPECT_EQ(float_to_half(2.0f - std::ldexp(1.0f, -12)), 0x4000);
  // Overflow: 65520 is the tie between 65504 and 2^16, and rounds (even) to infinity.
  EXPECT_EQ(float_to_half(std::nextafter(65520.0f, 0.0f)), 0x7BFF);
  EXPECT_EQ(float_to_half(65520.0f), 0x7C00);
  EXPECT_EQ(float_to_half(-1e9f), 0xFC00);
  EXPECT_EQ(float_to_half(1e-30f), 0x0000);
  EXPECT_EQ(float_to_half(-1e-30f), 0x8000);
}

TEST(DroneCanFloat16, InfAndNanArePreserved) {
  EXPECT_EQ(float_to_half(kInf), 0x7C00);
  EXPECT_EQ(float_to_half(-kInf), 0xFC00);
  EXPECT_TRUE(half_is_nan(float_to_half(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(half_is_nan(float_to_half(-std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::quiet_NaN()) & 0x8000, 0x8000);
  // The reference implementations' NaN: 0x7FFF, with the sign (libcanard, libuavcan).
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::quiet_NaN()), 0x7FFF);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::quiet_NaN()), 0xFFFF);
  EXPECT_EQ(float_to_half(from_bits(0x7FC12345u)), 0x7FFF) << "the payload is not kept";
  // A NaN whose payload is only in the low bits must not become infinity.
  EXPECT_TRUE(half_is_nan(float_to_half(from_bits(0x7F800001u))));
  EXPECT_TRUE(half_is_nan(float_to_half(from_bits(0xFF800001u))));
  EXPECT_TRUE(std::isinf(half_to_float(0x7C00)) && half_to_float(0x7C00) > 0);
  EXPECT_TRUE(std::isinf(half_to_float(0xFC00)) && half_to_float(0xFC00) < 0);
  EXPECT_TRUE(std::isnan(half_to_float(0x7E00)));
  EXPECT_TRUE(std::isnan(half_to_float(0x7C01)));  // signalling half NaN
  EXPECT_TRUE(std::isnan(half_to_float(0xFFFF)));
}

TEST(DroneCanFloat16, SaturatedCastClampsFiniteValuesOnly) {
  // DroneCAN spec ch. 3 "Cast mode": 65536.0 -> 65504.0 as float16, infinity preserved.
  EXPECT_EQ(float_to_half_saturated(65536.0f), 0x7BFF);
  EXPECT_EQ(float_to_half_saturated(65520.0f), 0x7BFF);
  EXPECT_EQ(float_to_half_saturated(1e30f), 0x7BFF);
  EXPECT_EQ(float_to_half_saturated(-1e30f), 0xFBFF);
  EXPECT_EQ(float_to_half_saturated(std::numeric_limits<float>::max()), 0x7BFF);
  EXPECT_EQ(float_to_half_saturated(kInf), 0x7C00);
  EXPECT_EQ(float_to_half_saturated(-kInf), 0xFC00);
  EXPECT_TRUE(half_is_nan(float_to_half_saturated(std::nanf(""))));
  EXPECT_EQ(float_to_half_saturated(1.5f), 0x3E00);
}

TEST(DroneCanFloat16, EveryHalfRoundTripsThroughFloat) {
  for (std::uint32_t h = 0; h <= 0xFFFFu; ++h) {
    const auto half = static_cast<std::uint16_t>(h);
    const float f = half_to_float(half);
    if (half_is_nan(half)) {
      ASSERT_TRUE(std::isnan(f)) << std::hex << h;
      const std::uint16_t back = float_to_half(f);
      ASSERT_TRUE(half_is_nan(back)) << std::hex << h;
      ASSERT_EQ(back & 0x8000, half & 0x8000);
    } else {
      ASSERT_EQ(float_to_half(f), half) << std::hex << h;
      ASSERT_EQ(float_to_half_saturated(f), half) << std::hex << h;
    }
  }
}

TEST(DroneCanFloat16, HalfToFloatIsExact) {
  // Value of a finite half from its fields, in double arithmetic.
  for (std::uint32_t h = 0; h <= 0xFFFFu; ++h) {
    const unsigned e = (h >> 10) & 0x1F, m = h & 0x3FF;
    if (e == 0x1F) continue;
    const double mag = e == 0 ? std::ldexp(static_cast<double>(m), -24) : std::ldexp(1.0 + m / 1024.0, static_cast<int>(e) - 15);
    const double want = (h & 0x8000) ? -mag : mag;
    ASSERT_EQ(static_cast<double>(half_to_float(static_cast<std::uint16_t>(h))), want) << std::hex << h;
  }
}

#ifdef __FLT16_MANT_DIG__
TEST(DroneCanFloat16, MatchesCompilerFloat16) {
  auto ref = [](float f) {
    const _Float16 h = static_cast<_Float16>(f);
    std::uint16_t u;
    std::memcpy(&u, &h, 2);
    return u;
  };
  auto check = [&](float f) {
    const std::uint16_t want = ref(f);
    const std::uint16_t got = float_to_half(f);
    if (half_is_nan(want)) {
      ASSERT_TRUE(half_is_nan(got)) << std::hex << bits(f);
    } else {
      ASSERT_EQ(got, want) << std::hex << bits(f);
    }
  };
  // Around every half: the value, the midpoints to both neighbours, and one ulp either side of them.
  for (std::uint32_t h = 0; h < 0x7C00u; ++h) {
    const float lo = half_to_float(static_cast<std::uint16_t>(h));
    const float hi = h + 1 == 0x7C00u ? 65536.0f : half_to_float(static_cast<std::uint16_t>(h + 1));
    const float mid = lo + (hi - lo) / 2;  // exact in float
    for (float f : {lo, mid, std::nextafter(mid, 0.0f), std::nextafter(mid, kInf), std::nextafter(lo, kInf)}) {
      check(f);
      check(-f);
    }
  }
  std::mt19937 rng(16);
  for (int i = 0; i < 2'000'000; ++i) check(from_bits(rng()));
}
#endif

TEST(DroneCanFloat16, BitWriterUsesTheSaturatedCast) {
  std::uint8_t buf[8];
  BitWriter w(buf, sizeof buf);
  w.write_float16(1e6f);
  w.write_float16(-kInf);
  w.write_float16(std::nanf(""));
  w.write_float16(-0.0f);
  BitReader r(buf, 8);
  EXPECT_EQ(r.read_float16(), 65504.0f);
  const float neg_inf = r.read_float16();
  EXPECT_TRUE(std::isinf(neg_inf) && neg_inf < 0);
  EXPECT_TRUE(std::isnan(r.read_float16()));
  const float z = r.read_float16();
  EXPECT_EQ(z, 0.0f);
  EXPECT_TRUE(std::signbit(z));
}

}  // namespace
}  // namespace quv::dronecan
