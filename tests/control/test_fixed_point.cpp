// Fixed<F>'s arithmetic and conversions (fixed_point.hpp): rounding to nearest with ties away from
// zero against long double's roundl (an independent rounding of the exact value), saturation at
// the symmetric limits with its flag, division by zero, NaN, and the sticky flags.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "fixed_test_support.hpp"
#include "quv/control/fixed_math.hpp"

namespace {

using Q16 = quv::Fixed<16>;
using quv::kFixDivByZero;
using quv::kFixInvalid;
using quv::kFixOverflow;

// The exact value rounded to nearest, ties away from zero (roundl), then saturated: the expectation.
template <int F> int64_t expected_raw(long double exact_scaled, bool& saturates) {
  const long double r = std::roundl(exact_scaled);
  saturates = r > INT32_MAX || r < -INT32_MAX;
  return saturates ? (r > 0 ? INT32_MAX : -INT32_MAX) : static_cast<int64_t>(r);
}

TEST(FixedConversion, GoldenValuesByHand) {
  EXPECT_EQ(Q16(1.5).raw(), 98304);      // 1.5 * 65536
  EXPECT_EQ(Q16(-0.25).raw(), -16384);
  EXPECT_EQ(Q16(3).raw(), 196608);
  EXPECT_EQ(Q16(0.1).raw(), 6554);       // 6553.6 -> 6554
  EXPECT_EQ(Q16(-0.1).raw(), -6554);
  EXPECT_EQ(quv::Fixed<8>(1.0 / 3.0).raw(), 85);  // 85.33
  EXPECT_EQ(Q16(1.5).flags(), 0);
}

TEST(FixedConversion, TiesGoAwayFromZero) {
  EXPECT_EQ(Q16(std::ldexp(1.0, -17)).raw(), 1);    // half an LSB
  EXPECT_EQ(Q16(-std::ldexp(1.0, -17)).raw(), -1);
  EXPECT_EQ(Q16(3 * std::ldexp(1.0, -17)).raw(), 2);  // 1.5 LSB
  EXPECT_EQ(Q16(-3 * std::ldexp(1.0, -17)).raw(), -2);
  EXPECT_EQ(Q16(std::nextafter(std::ldexp(1.0, -17), 0.0)).raw(), 0);  // just under half
}

TEST(FixedConversion, SaturatesAtTheLimitsWithTheFlag) {
  const double max = std::ldexp(double(INT32_MAX), -16);
  EXPECT_EQ(Q16(max).raw(), INT32_MAX);
  EXPECT_EQ(Q16(max).flags(), 0);
  EXPECT_EQ(Q16(max + std::ldexp(0.49, -16)).flags(), 0);  // still rounds to max
  EXPECT_EQ(Q16(max + std::ldexp(0.5, -16)).raw(), INT32_MAX);
  EXPECT_EQ(Q16(max + std::ldexp(0.5, -16)).flags(), kFixOverflow);
  EXPECT_EQ(Q16(-32768.0).raw(), -INT32_MAX);  // -2^31 raw is outside the symmetric range
  EXPECT_EQ(Q16(-32768.0).flags(), kFixOverflow);
  EXPECT_EQ(Q16(1e300).raw(), INT32_MAX);
  EXPECT_EQ(Q16(std::numeric_limits<double>::infinity()).flags(), kFixOverflow);
  EXPECT_EQ(Q16(-std::numeric_limits<double>::infinity()).raw(), -INT32_MAX);
  EXPECT_EQ(Q16(std::numeric_limits<float>::infinity()).raw(), INT32_MAX);
}

TEST(FixedConversion, NanIsZeroAndInvalid) {
  const Q16 n(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(n.raw(), 0);
  EXPECT_EQ(n.flags(), kFixInvalid);
  EXPECT_FALSE(quv::sm::isfinite(n));
  EXPECT_EQ(Q16(std::numeric_limits<float>::quiet_NaN()).flags(), kFixInvalid);
}

TEST(FixedConversion, IntegersSaturate) {
  EXPECT_EQ(Q16(32767).raw(), 32767 * 65536);
  EXPECT_EQ(Q16(32767).flags(), 0);
  EXPECT_EQ(Q16(32768).flags(), kFixOverflow);
  EXPECT_EQ(Q16(-32768).raw(), -INT32_MAX);
  EXPECT_EQ(Q16(-32768).flags(), kFixOverflow);
  EXPECT_EQ(Q16(int64_t(1) << 40).raw(), INT32_MAX);
  EXPECT_EQ(Q16(-7L).raw(), -7 * 65536);
  EXPECT_EQ(Q16(UINT64_MAX).raw(), INT32_MAX);  // not -1 through a signed cast
  EXPECT_EQ(Q16(UINT64_MAX).flags(), kFixOverflow);
  EXPECT_EQ(Q16(uint8_t(200)).raw(), 200 * 65536);
}

TEST(FixedConversion, ToDoubleIsExactToIntTruncates) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int32_t> raw(-INT32_MAX, INT32_MAX);
  for (int i = 0; i < 100000; ++i) {
    const Q16 x = Q16::from_raw(raw(rng));
    EXPECT_EQ(Q16(x.to_double()).raw(), x.raw());  // the round trip through double is exact
    EXPECT_EQ(static_cast<int>(x), static_cast<int>(std::trunc(x.to_double())));
    EXPECT_EQ(x.to_float(), static_cast<float>(std::ldexp(static_cast<double>(x.raw()), -16)));
  }
  EXPECT_EQ(static_cast<int>(Q16(-2.75)), -2);
  EXPECT_EQ(static_cast<int>(Q16(2.75)), 2);
  EXPECT_EQ(static_cast<double>(Q16(-2.75)), -2.75);
}

// From float the conversion runs in single precision (no double on an MCU's path) and gives what
// the exact double conversion gives: random floats of every magnitude, both signs, the halves,
// and the edges (the largest float below 2^31 after scaling, 2^31 itself, inf, NaN), in three
// formats. to_float() is checked against the exact value rounded once, above.
template <int F> void expect_float_conversion_is_the_double_one() {
  using Q = quv::Fixed<F>;
  std::mt19937 rng(11 + F);
  std::uniform_real_distribution<float> mant(1.0f, 2.0f);
  std::uniform_int_distribution<int> expo(-40, 40);
  std::vector<float> xs = {0.0f, -0.0f, 0.5f / float(Q::kOne), 1.5f / float(Q::kOne), -2.5f / float(Q::kOne),
                           std::ldexp(1.0f, 31 - F), -std::ldexp(1.0f, 31 - F), std::nextafter(std::ldexp(1.0f, 31 - F), 0.0f),
                           -std::nextafter(std::ldexp(1.0f, 31 - F), 0.0f), std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::max(), std::numeric_limits<float>::denorm_min()};
  for (int i = 0; i < 200000; ++i) xs.push_back((i & 1 ? -1.0f : 1.0f) * std::ldexp(mant(rng), expo(rng)));
  for (float x : xs) {
    const Q a(x), b(static_cast<double>(x));
    ASSERT_EQ(a.raw(), b.raw()) << x;
    ASSERT_EQ(a.flags(), b.flags()) << x;
  }
}

TEST(FixedConversion, FromFloatIsTheDoubleConversion) {
  expect_float_conversion_is_the_double_one<16>();
  expect_float_conversion_is_the_double_one<21>();
  expect_float_conversion_is_the_double_one<26>();
}

TEST(FixedConversion, BetweenFormatsRoundsAndSaturates) {
  const quv::Fixed<16> a(1.0 + std::ldexp(1.0, -9));  // 1 + half an LSB of Q.8
  EXPECT_EQ(quv::Fixed<8>(a).raw(), 257);               // ties away from zero
  EXPECT_EQ(quv::Fixed<8>(-a).raw(), -257);
  EXPECT_EQ(quv::Fixed<24>(quv::Fixed<16>(1.25)).raw(), 20971520);  // 1.25 * 2^24
  const quv::Fixed<24> big(quv::Fixed<16>(1000));  // Q7.24 ends at 128
  EXPECT_EQ(big.raw(), INT32_MAX);
  EXPECT_EQ(big.flags(), kFixOverflow);
  EXPECT_EQ(quv::Fixed<8>(quv::Fixed<16>(0.5).with_flags(kFixInvalid)).flags(), kFixInvalid);
}

TEST(FixedArithmetic, AddSubtractSaturateExactly) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int32_t> raw(-INT32_MAX, INT32_MAX);
  for (int i = 0; i < 200000; ++i) {
    const Q16 a = Q16::from_raw(raw(rng)), b = Q16::from_raw(raw(rng));
    bool sat = false;
    EXPECT_EQ((a + b).raw(), expected_raw<16>((long double)a.raw() + b.raw(), sat));
    EXPECT_EQ((a + b).flags(), sat ? kFixOverflow : 0);
    EXPECT_EQ((a - b).raw(), expected_raw<16>((long double)a.raw() - b.raw(), sat));
    EXPECT_EQ((a - b).flags(), sat ? kFixOverflow : 0);
  }
  EXPECT_EQ((Q16::max() + Q16::lsb()).flags(), kFixOverflow);
  EXPECT_EQ((Q16::max() + Q16(0)).flags(), 0);
  EXPECT_EQ((Q16::lowest() - Q16::lsb()).raw(), -INT32_MAX);
  EXPECT_EQ((Q16::lowest() - Q16::lsb()).flags(), kFixOverflow);
  EXPECT_EQ((-Q16::lowest()).raw(), INT32_MAX);  // symmetric range: negation never overflows
  EXPECT_EQ((-Q16::lowest()).flags(), 0);
}

TEST(FixedArithmetic, MultiplyRoundsToNearestTiesAwayFromZero) {
  // raw 1 * raw 2^15 is half an LSB; raw 3 * raw 2^15 one and a half.
  EXPECT_EQ((Q16::from_raw(1) * Q16::from_raw(1 << 15)).raw(), 1);
  EXPECT_EQ((Q16::from_raw(-1) * Q16::from_raw(1 << 15)).raw(), -1);
  EXPECT_EQ((Q16::from_raw(3) * Q16::from_raw(1 << 15)).raw(), 2);
  EXPECT_EQ((Q16::from_raw(-3) * Q16::from_raw(1 << 15)).raw(), -2);
  EXPECT_EQ((Q16::from_raw(1) * Q16::from_raw((1 << 15) - 1)).raw(), 0);
  EXPECT_EQ((Q16(1.5) * Q16(-2.25)).raw(), Q16(-3.375).raw());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> e(0.0, 31.0);
  std::bernoulli_distribution neg(0.5);
  for (int i = 0; i < 300000; ++i) {
    const int32_t ra = static_cast<int32_t>(std::exp2(e(rng))) * (neg(rng) ? -1 : 1);
    const int32_t rb = static_cast<int32_t>(std::exp2(e(rng))) * (neg(rng) ? -1 : 1);
    const Q16 a = Q16::from_raw(ra), b = Q16::from_raw(rb);
    bool sat = false;
    // The product of two 31-bit integers is exact in x86's 64-bit long double mantissa.
    const int64_t want = expected_raw<16>(std::ldexp((long double)ra * rb, -16), sat);
    ASSERT_EQ((a * b).raw(), want) << ra << " * " << rb;
    EXPECT_EQ((a * b).flags(), sat ? kFixOverflow : 0);
    EXPECT_EQ(((-a) * b).raw(), -(a * b).raw());  // odd to the last bit
  }
  EXPECT_EQ((Q16::max() * Q16(1)).flags(), 0);
  EXPECT_EQ((Q16::max() * Q16(2)).flags(), kFixOverflow);
  EXPECT_EQ((Q16::lowest() * Q16(-1)).raw(), INT32_MAX);
}

TEST(FixedArithmetic, DivideIsTheNearestQuotient) {
  EXPECT_EQ((Q16(1) / Q16(3)).raw(), 21845);  // 21845.33
  EXPECT_EQ((Q16(2) / Q16(3)).raw(), 43691);  // 43690.67
  EXPECT_EQ((Q16(-1) / Q16(3)).raw(), -21845);
  EXPECT_EQ((Q16::from_raw(1) / Q16::from_raw(1 << 17)).raw(), 1);  // exactly half: away from zero
  EXPECT_EQ((Q16::from_raw(-1) / Q16::from_raw(1 << 17)).raw(), -1);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> e(0.0, 31.0);
  std::bernoulli_distribution neg(0.5);
  for (int i = 0; i < 300000; ++i) {
    const int64_t ra = static_cast<int32_t>(std::exp2(e(rng))) * (neg(rng) ? -1 : 1);
    const int64_t rb = static_cast<int32_t>(std::exp2(e(rng))) * (neg(rng) ? -1 : 1);
    const Q16 q = Q16::from_raw(ra) / Q16::from_raw(rb);
    const int64_t n = ra * 65536;
    // Nearest: |n - q b| <= |b|/2 (checked as 2|n - q b| <= |b|), unless q saturated.
    const long double exact = (long double)n / rb;
    if (std::fabs(exact) >= INT32_MAX + 0.5L) {
      EXPECT_EQ(q.flags(), kFixOverflow);
      EXPECT_EQ(q.raw(), exact > 0 ? INT32_MAX : -INT32_MAX);
      continue;
    }
    const int64_t residual = n - int64_t(q.raw()) * rb;
    ASSERT_LE(2 * std::llabs(residual), std::llabs(rb)) << ra << " / " << rb;
    if (2 * std::llabs(residual) == std::llabs(rb)) {  // a tie: the larger magnitude
      EXPECT_GT(std::fabs((long double)q.raw()), std::fabs(exact));
    }
    EXPECT_EQ(q.flags(), 0);
  }
}

TEST(FixedArithmetic, DivisionByZeroIsDefinedAndFlagged) {
  const Q16 p = Q16(5) / Q16(0), n = Q16(-5) / Q16(0), z = Q16(0) / Q16(0);
  EXPECT_EQ(p.raw(), INT32_MAX);
  EXPECT_EQ(n.raw(), -INT32_MAX);
  EXPECT_EQ(z.raw(), 0);
  for (const Q16& v : {p, n, z}) {
    EXPECT_EQ(v.flags(), kFixDivByZero);
    EXPECT_FALSE(quv::sm::isfinite(v));  // as IEEE's inf and NaN: the law's checks reject the step
  }
  EXPECT_TRUE(quv::sm::isfinite(Q16::max() + Q16(1)));  // a saturation is finite, and counted
}

TEST(FixedFlags, StickThroughEveryOperationAndClearOnRequest) {
  const Q16 bad = Q16(2) * Q16(20000);  // saturated
  ASSERT_EQ(bad.flags(), kFixOverflow);
  const Q16 clean(0.5);
  namespace sm = quv::sm;
  for (const Q16& v : {bad + clean, clean - bad, clean * bad, clean / bad, -bad, sm::abs(bad), sm::sqrt(bad),
                       sm::sin(bad), sm::cos(bad), sm::tan(bad), sm::atan(bad), sm::atan2(clean, bad),
                       sm::exp(-bad), sm::tanh(bad), sm::pow(bad, clean), sm::sgn(bad), sm::sat(bad, clean),
                       sm::clamp(clean, -bad, bad)})
    EXPECT_EQ(v.flags() & kFixOverflow, kFixOverflow);
  const Q16 nan(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ((clean * bad / Q16(0) + nan).flags(), kFixOverflow | kFixDivByZero | kFixInvalid);
  EXPECT_EQ(bad.without_flags().flags(), 0);
  EXPECT_EQ(bad.without_flags().raw(), bad.raw());
  EXPECT_TRUE(bad == Q16::max());  // comparisons look at the value only
  Q16 acc(0);
  acc += bad;
  acc -= Q16::max();
  EXPECT_EQ(acc.raw(), 0);
  EXPECT_EQ(acc.flags(), kFixOverflow);  // the integral remembers what fed it
}

TEST(FixedArithmetic, ConstantsAreConstexpr) {
  constexpr Q16 a = Q16(0.75) * Q16(2) - Q16(1) / Q16(4);
  static_assert(a.raw() == 81920, "1.25 in Q15.16");
  EXPECT_EQ(a.raw(), 81920);
}

}  // namespace
