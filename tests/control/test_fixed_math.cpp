// sqrt, exp, tanh and pow of Fixed<F> (fixed_math.hpp) against long double's over their whole
// domain (every raw value of the central range, random raw values over the rest, the edges), each
// against its stated bound; the defined values outside the domain and beyond the range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "fixed_test_support.hpp"
#include "quv/control/fixed_math.hpp"

namespace {

using fixed_test::lsb_error;
using fixed_test::MaxError;
using fixed_test::sweep;
using fixed_test::value;
namespace sm = quv::sm;
using Q16 = quv::Fixed<16>;

TEST(FixedSqrt, CorrectlyRoundedEverywhere) {
  MaxError worst{"sqrt Q15.16"};
  for (int32_t r : sweep(0, int64_t(1) << 22, 1000000)) {
    if (r < 0) r = -r;
    const Q16 s = sm::sqrt(Q16::from_raw(r));
    // Nearest integer g to sqrt(n), n = r 2^16: (2g - 1)^2 < 4n < (2g + 1)^2 (no ties: n is an integer).
    const int64_t g = s.raw(), n = int64_t(r) << 16;
    if (g == 0) ASSERT_EQ(n, 0);
    else ASSERT_LT((2 * g - 1) * (2 * g - 1), 4 * n) << r;
    ASSERT_GT((2 * g + 1) * (2 * g + 1), 4 * n) << r;
    worst.see(lsb_error(s, std::sqrt(value<16>(r))), value<16>(r));
    ASSERT_EQ(s.flags(), 0);
  }
  EXPECT_EQ(sm::sqrt(Q16(2)).raw(), 92682);  // 92681.90
  EXPECT_EQ(sm::sqrt(Q16(0.1)).raw(), 20725);  // sqrt(6554 / 65536) 65536 = 20724.94
  EXPECT_EQ(sm::sqrt(Q16(4)).raw(), 2 * 65536);
  EXPECT_EQ(sm::sqrt(quv::Fixed<24>(0.25)).raw(), 1 << 23);
  EXPECT_EQ(sm::sqrt(quv::Fixed<29>(3.5)).raw(), std::llroundl(std::ldexp(std::sqrt(3.5L), 29)));
}

TEST(FixedSqrt, NegativeIsZeroAndInvalid) {
  const Q16 s = sm::sqrt(Q16(-1));
  EXPECT_EQ(s.raw(), 0);
  EXPECT_EQ(s.flags(), quv::kFixInvalid);
  EXPECT_FALSE(sm::isfinite(s));
  EXPECT_EQ(sm::sqrt(Q16::from_raw(-1)).flags(), quv::kFixInvalid);
}

template <int F> void check_exp(int random_count, const char* name) {
  using Q = quv::Fixed<F>;
  MaxError worst{name}, rel{"exp, error above 1/2 LSB, relative to e^x", "(relative)"};
  const long double max = value<F>(INT32_MAX);
  const int64_t lo = -(int64_t(F + 4) << F), hi = std::llroundl(std::ldexp(std::log(max) + 0.5L, F));
  for (int32_t r : sweep(lo, hi, random_count, 7, (hi - lo) / 2000000 + 1)) {
    const long double xv = value<F>(r), want = std::exp(xv);
    const long double bound = 0.5L + std::ldexp(want, F - 26);
    const Q got = sm::exp(Q::from_raw(r));
    if (want > max + std::ldexp(bound, -F)) {
      ASSERT_EQ(got.raw(), INT32_MAX) << (double)xv;
      ASSERT_EQ(got.flags(), quv::kFixOverflow);
      continue;
    }
    if (want > max - std::ldexp(bound, -F)) continue;  // within the bound of the limit
    const long double e = lsb_error(got, want);
    ASSERT_LE(e, bound) << (double)xv;
    ASSERT_EQ(got.flags(), 0);
    worst.see(e, xv);
    if (want > 1) rel.see((e - 0.5L) / std::ldexp(want, F), xv);
  }
}
TEST(FixedExp, WholeRange) {
  check_exp<16>(1000000, "exp Q15.16");
  check_exp<24>(200000, "exp Q7.24");
  check_exp<8>(200000, "exp Q23.8");
}

TEST(FixedExp, GoldenValuesAndEdges) {
  EXPECT_EQ(sm::exp(Q16(0)).raw(), 65536);  // exactly 1
  EXPECT_EQ(sm::exp(Q16(1)).raw(), 178145);  // e 2^16 = 178145.32
  EXPECT_EQ(sm::exp(Q16(-1)).raw(), 24109);  // 24109.35
  EXPECT_EQ(sm::exp(Q16::lowest()).raw(), 0);
  EXPECT_EQ(sm::exp(Q16::lowest()).flags(), 0);  // underflow to 0 is rounding, not saturation
  EXPECT_EQ(sm::exp(Q16(11)).raw(), INT32_MAX);   // e^11 = 59874 > 32768
  EXPECT_EQ(sm::exp(Q16(11)).flags(), quv::kFixOverflow);
  EXPECT_EQ(sm::exp(Q16::max()).flags(), quv::kFixOverflow);
  // The law's use: the filter gain 1 - e^(-dt/tau) at dt = 0.01 s, tau = 0.05 s.
  // In Q15.16, 0.01 is raw 655 and 0.05 raw 3277 (-0.055 % and +0.006 %), their quotient raw
  // round(655 2^16 / 3277) = 13099: the expectation starts from these, not from 0.2.
  const Q16 ratio = Q16(0.01) / Q16(0.05);
  ASSERT_EQ(ratio.raw(), 13099);
  EXPECT_EQ((Q16(1) - sm::exp(-ratio)).raw(), std::llroundl(std::ldexp(1 - std::exp(-13099.0L / 65536), 16)));
}

TEST(FixedTanh, WholeRange) {
  MaxError worst{"tanh Q15.16"};
  for (int32_t r : sweep(-(int64_t(14) << 16), int64_t(14) << 16, 1000000)) {
    const Q16 x = Q16::from_raw(r);
    const long double e = lsb_error(sm::tanh(x), std::tanh(value<16>(r)));
    ASSERT_LE(e, 0.5L + std::ldexp(1.0L, 16 - 26)) << (double)value<16>(r);
    worst.see(e, value<16>(r));
    ASSERT_EQ(sm::tanh(-x).raw(), -sm::tanh(x).raw());
  }
  EXPECT_EQ(sm::tanh(Q16(0.5)).raw(), 30285);  // 30285.31
  EXPECT_EQ(sm::tanh(Q16::max()).raw(), 65536);
  EXPECT_EQ(sm::tanh(Q16::lowest()).raw(), -65536);
  const quv::Fixed<29> t = sm::tanh(quv::Fixed<29>(0.75));
  EXPECT_LE(lsb_error(t, std::tanh(0.75L)), 0.5L + std::ldexp(1.0L, 29 - 26));
}

TEST(FixedPow, GeneralExponentsWithinTheirBound) {
  MaxError worst{"pow Q15.16 (results <= 16)"}, rel{"pow Q15.16, error above 1/2 LSB, relative to (1 + |y|) x^e", "(relative)"};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> mag(-16.0, 15.0), expo(-3.0, 3.0);
  const long double max = value<16>(INT32_MAX);
  for (int i = 0; i < 1000000; ++i) {
    const Q16 x = Q16::from_raw(std::max<int64_t>(1, std::llround(std::ldexp(std::exp2(mag(rng)), 16))));
    const Q16 e(expo(rng));
    const long double xv = value<16>(x.raw()), ev = value<16>(e.raw());
    const long double want = std::pow(xv, ev), y = ev * std::log2(xv);
    const long double bound = 0.5L + std::ldexp((1 + std::fabs(y)) * want, 16 - 25);
    const Q16 got = sm::pow(x, e);
    if (want > max + bound / 65536) {
      ASSERT_EQ(got.flags(), quv::kFixOverflow);
      continue;
    }
    if (want > max - bound / 65536) continue;
    const long double err = lsb_error(got, want);
    ASSERT_LE(err, bound) << (double)xv << " ^ " << (double)ev;
    if (want <= 16) worst.see(err, xv);
    if (want > 1) rel.see((err - 0.5L) / std::ldexp((1 + std::fabs(y)) * want, 16), xv);
  }
}

TEST(FixedPow, DefinedValuesOutsideTheDomain) {
  EXPECT_EQ(sm::pow(Q16(-2), Q16(0.5)).raw(), 0);
  EXPECT_EQ(sm::pow(Q16(-2), Q16(0.5)).flags(), quv::kFixInvalid);
  EXPECT_EQ(sm::pow(Q16(0), Q16(0.5)).raw(), 0);
  EXPECT_EQ(sm::pow(Q16(0), Q16(0)).raw(), 65536);  // as C: pow(0, 0) = 1
  EXPECT_EQ(sm::pow(Q16(0), Q16(-1)).raw(), INT32_MAX);
  EXPECT_EQ(sm::pow(Q16(0), Q16(-1)).flags(), quv::kFixDivByZero);
  EXPECT_EQ(sm::pow(Q16(1000), Q16(3)).flags(), quv::kFixOverflow);
  EXPECT_EQ(sm::pow(Q16(1000), Q16(-3)).raw(), 0);  // 1e-9: below half an LSB
  EXPECT_EQ(sm::pow(Q16::max(), Q16::max()).flags(), quv::kFixOverflow);
  EXPECT_EQ(sm::pow(Q16::max(), Q16::lowest()).raw(), 0);
  EXPECT_EQ(sm::pow(Q16(1), Q16::max()).raw(), 65536);  // log2 1 = 0 exactly
  EXPECT_EQ(sm::pow(Q16(2), Q16(0.5)).raw(), 92682);
}

}  // namespace
