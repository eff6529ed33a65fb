// sin, cos, sincos, tan, atan, atan2 of Fixed<F> (fixed_math.hpp) against long double's, over
// every raw value of a central range, random raw values over the whole range (uniform and
// log-uniform in magnitude, both signs) and the edges; each against its stated bound in LSB.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "fixed_test_support.hpp"
#include "quv/control/fixed_math.hpp"

namespace {

using fixed_test::lsb_error;
using fixed_test::MaxError;
using fixed_test::sweep;
using fixed_test::value;
namespace sm = quv::sm;

// The kernels' share of a bound: 2^-26 absolute, in LSB of the format.
template <int F> long double kernel_lsb() { return std::ldexp(1.0L, F - 26); }

template <int F> void check_sin_cos(int64_t dense_half_width, int random_count) {
  using Q = quv::Fixed<F>;
  MaxError es{F == 16 ? "sin Q15.16" : "sin"}, ec{F == 16 ? "cos Q15.16" : "cos"};
  const long double bound = 0.5L + kernel_lsb<F>();
  for (int32_t r : sweep(-dense_half_width, dense_half_width, random_count)) {
    const Q x = Q::from_raw(r);
    const long double xv = value<F>(r);
    const quv::sm::SinCos<Q> sc = sm::sincos(x);
    const long double e_s = lsb_error(sc.s, std::sin(xv)), e_c = lsb_error(sc.c, std::cos(xv));
    ASSERT_LE(e_s, bound) << "sin " << (double)xv;
    ASSERT_LE(e_c, bound) << "cos " << (double)xv;
    es.see(e_s, xv);
    ec.see(e_c, xv);
    ASSERT_EQ(sm::sin(x).raw(), sc.s.raw());
    ASSERT_EQ(sm::cos(x).raw(), sc.c.raw());
    ASSERT_EQ(sm::sin(-x).raw(), -sc.s.raw());  // odd and even to the last bit
    ASSERT_EQ(sm::cos(-x).raw(), sc.c.raw());
    ASSERT_EQ(sc.s.flags(), 0);
  }
}

TEST(FixedTrig, SinCosQ16WholeRange) { check_sin_cos<16>(int64_t(1) << 20, 1000000); }  // every raw to |x| = 16 rad
TEST(FixedTrig, SinCosOtherFormats) {
  check_sin_cos<12>(int64_t(1) << 16, 200000);
  check_sin_cos<20>(int64_t(1) << 20, 200000);
  check_sin_cos<24>(int64_t(1) << 20, 200000);
}

TEST(FixedTrig, GoldenValues) {
  using Q = quv::Fixed<16>;
  EXPECT_EQ(sm::sin(Q(0)).raw(), 0);
  EXPECT_EQ(sm::cos(Q(0)).raw(), 65536);                // exactly 1
  EXPECT_EQ(sm::sin(Q(0.5)).raw(), 31420);              // sin 0.5 = 0.4794255 -> 31419.95
  EXPECT_EQ(sm::cos(Q(1)).raw(), 35409);                // 0.5403023 -> 35409.25
  EXPECT_EQ(sm::atan(Q(1)).raw(), 51472);               // pi/4 -> 51471.85
  EXPECT_EQ(sm::atan2(Q(0), Q(-1)).raw(), 205887);      // pi -> 205887.42
  EXPECT_EQ(sm::atan2(Q(-1), Q(0)).raw(), -102944);     // -pi/2 -> -102943.71
  EXPECT_EQ(sm::atan2(Q(0), Q(0)).raw(), 0);            // as C
  EXPECT_EQ(sm::atan2(Q(-2), Q(-2)).raw(), -154416);    // -3pi/4 -> -154415.56
  EXPECT_EQ(sm::tan(Q(1)).raw(), 102066);               // 1.5574077 -> 102066.27
}

TEST(FixedTrig, TanWithinItsBoundAndSaturatesAtThePoles) {
  using Q = quv::Fixed<16>;
  MaxError worst{"tan Q15.16 (|tan| <= 100)"}, rel{"tan Q15.16, error above 1/2 LSB over 1 + tan^2 (whole range)"};
  const long double max = value<16>(INT32_MAX);
  for (int32_t r : sweep(-(int64_t(7) << 16), int64_t(7) << 16, 1000000)) {  // every raw to |x| = 7
    const Q x = Q::from_raw(r);
    const long double xv = value<16>(r), want = std::tan(xv);
    const long double bound = 0.5L + kernel_lsb<16>() * (1 + want * want);
    const Q got = sm::tan(x);
    if (std::fabs(want) * 65536 > (long double)INT32_MAX + bound) {
      ASSERT_EQ(got.flags(), quv::kFixOverflow) << (double)xv;
      ASSERT_EQ(std::llabs(got.raw()), INT32_MAX);
      continue;
    }
    if (std::fabs(want) > max - bound / 65536) continue;  // within the bound of the limit: either is right
    const long double e = lsb_error(got, want);
    ASSERT_LE(e, bound) << (double)xv;
    ASSERT_EQ(got.flags(), 0);
    ASSERT_EQ(sm::tan(-x).raw(), -got.raw());
    if (std::fabs(want) <= 100) worst.see(e, xv);
    rel.see((e - 0.5L) / (1 + want * want), xv);
  }
}

template <int F> void check_atan(int random_count) {
  using Q = quv::Fixed<F>;
  MaxError worst{F == 16 ? "atan Q15.16" : "atan"};
  for (int32_t r : sweep(-(int64_t(1) << 21), int64_t(1) << 21, random_count)) {
    const Q x = Q::from_raw(r);
    const long double e = lsb_error(sm::atan(x), std::atan(value<F>(r)));
    ASSERT_LE(e, 0.5L + kernel_lsb<F>()) << (double)value<F>(r);
    worst.see(e, value<F>(r));
    ASSERT_EQ(sm::atan(-x).raw(), -sm::atan(x).raw());
  }
}
TEST(FixedTrig, AtanWholeRange) {
  check_atan<16>(1000000);
  check_atan<24>(200000);
  check_atan<8>(200000);
}

TEST(FixedTrig, Atan2AllQuadrantsAndMagnitudes) {
  using Q = quv::Fixed<16>;
  MaxError worst{"atan2 Q15.16"};
  const std::vector<int32_t> ys = sweep(-300, 300, 1500, 21), xs = sweep(-300, 300, 1500, 22);
  for (int32_t ry : ys)
    for (int32_t rx : xs) {
      if (ry == 0 && rx == 0) continue;
      const long double want = std::atan2(value<16>(ry), value<16>(rx));
      const long double e = lsb_error(sm::atan2(Q::from_raw(ry), Q::from_raw(rx)), want);
      ASSERT_LE(e, 0.5L + kernel_lsb<16>()) << ry << ", " << rx;
      worst.see(e, want);
    }
}

TEST(FixedTrig, KernelConstantsAreTheMathematicalOnes) {
  namespace d = quv::fixed_detail;
  const long double pi = 3.141592653589793238462643383279502884L;
  EXPECT_EQ(d::kPiQ30, std::llroundl(std::ldexp(pi, 30)));
  EXPECT_EQ(d::kHalfPiQ30, std::llroundl(std::ldexp(pi / 2, 30)));
  EXPECT_EQ(d::kSixthPiQ30, std::llroundl(std::ldexp(pi / 6, 30)));
  EXPECT_EQ(d::kHalfPiQ32, std::llroundl(std::ldexp(pi / 2, 32)));
  EXPECT_NEAR((long double)d::kTurnPerRadQ64, std::ldexp(1.0L, 64) / (2 * pi), 2e3L);  // to 1e-15 relative
  EXPECT_EQ(d::kTanTwelfthPiQ32, std::llroundl(std::ldexp(std::tan(pi / 12), 32)));
  EXPECT_EQ(d::kSqrt3Q30, std::llroundl(std::ldexp(std::sqrt(3.0L), 30)));
  EXPECT_EQ(d::kSqrt2Q30, std::llroundl(std::ldexp(std::sqrt(2.0L), 30)));
  EXPECT_EQ(d::kLn2Q30, std::llroundl(std::ldexp(std::log(2.0L), 30)));
  EXPECT_NEAR((long double)d::kLn2Q56, std::ldexp(std::log(2.0L), 56), 16.0L);
  EXPECT_EQ(d::kLog2eQ30, std::llroundl(std::ldexp(1 / std::log(2.0L), 30)));
  EXPECT_EQ(d::kInvLn2Q16, std::llroundl(std::ldexp(1 / std::log(2.0L), 16)));
}

}  // namespace
