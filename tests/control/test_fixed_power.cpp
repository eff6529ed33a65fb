// The NITSMC powers for Fixed<F> (fixed_power.hpp): |x|^(a/b) and |x|^(2 - a/b) for the exponents
// in use (9/7 and 5/7 of the default gains, 5/3 and 1/3 of tools/params/nitsmc_5_3.json) and the
// other branches (integer exponents, a = 0, a = 2b, b = 99), every raw value of the central range
// and random ones over the whole range, against long double's pow; the sign-preserving pair the law
// calls (SignedPowerPair), its symmetry, zero, and saturation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "fixed_test_support.hpp"
#include "quv/control/rational_power.hpp"

namespace {

using fixed_test::lsb_error;
using fixed_test::MaxError;
using fixed_test::sweep;
using fixed_test::value;
namespace sm = quv::sm;
using Q16 = quv::Fixed<16>;

struct Ratio {
  int a, b;
};
constexpr Ratio kRatios[] = {{9, 7}, {5, 3}, {7, 5}, {13, 7}, {11, 9}, {3, 2}, {1, 2}, {1, 1}, {0, 1}, {2, 1}, {197, 99}};

// The stated bound for a result `want` = x^r, y = r log2 x.
long double bound(long double want, long double y) { return 0.5L + std::ldexp((1 + std::fabs(y)) * want, 16 - 25); }

void check_pair(const Ratio& q, MaxError& worst, int64_t dense = int64_t(1) << 20, int random_count = 300000) {
  const long double max = value<16>(INT32_MAX);
  const long double r1 = (long double)q.a / q.b, r2 = 2 - r1;
  for (int32_t raw : sweep(0, dense, random_count, 31 + q.a)) {
    if (raw < 0) raw = -raw;
    const Q16 x = Q16::from_raw(raw);
    const long double xv = value<16>(raw);
    const sm::RatioPowers<Q16> p = sm::pow_ratio_pair(x, q.a, q.b);
    const Q16 got[2] = {p.first, p.second};
    const long double r[2] = {r1, r2};
    for (int i = 0; i < 2; ++i) {
      const long double want = std::pow(xv, r[i]);
      const long double y = xv > 0 ? r[i] * std::log2(xv) : 0;
      const long double b = bound(want, y);
      if (want > max + b / 65536) {
        ASSERT_EQ(got[i].raw(), INT32_MAX);
        ASSERT_EQ(got[i].flags(), quv::kFixOverflow) << (double)xv << "^" << (double)r[i];
        continue;
      }
      if (want > max - b / 65536) continue;
      const long double e = lsb_error(got[i], want);
      ASSERT_LE(e, b) << (double)xv << " ^ " << q.a << "/" << q.b << (i ? " second" : " first");
      ASSERT_EQ(got[i].flags(), 0);
      if (want <= 16) worst.see(e, xv);
    }
  }
}

TEST(FixedRatioPower, ExponentsInUseWholeRange) {
  MaxError worst{"|x|^(9/7), |x|^(5/7) Q15.16 (results <= 16)"};
  check_pair({9, 7}, worst);
  MaxError worst53{"|x|^(5/3), |x|^(1/3) Q15.16 (results <= 16)"};
  check_pair({5, 3}, worst53);
}

TEST(FixedRatioPower, OtherExponents) {
  MaxError worst{"other a/b Q15.16 (results <= 16)"};
  for (const Ratio& q : kRatios) check_pair(q, worst, int64_t(1) << 17, 100000);
}

TEST(FixedRatioPower, GoldenValuesAndIntegerExponents) {
  const sm::RatioPowers<Q16> p = sm::pow_ratio_pair(Q16(2), 9, 7);
  EXPECT_EQ(p.first.raw(), 159779);  // 2^(9/7) 2^16 = 159778.56
  EXPECT_EQ(sm::pow_ratio_pair(Q16(0.5), 9, 7).second.raw(), 39945);  // 0.5^(5/7) 2^16 = 39944.64
  // Exponents 0, 1, 2 are exact products, not logarithms.
  const Q16 x = Q16::from_raw(123457);
  EXPECT_EQ(sm::pow_ratio_pair(x, 7, 7).first.raw(), x.raw());
  EXPECT_EQ(sm::pow_ratio_pair(x, 14, 7).first.raw(), (x * x).raw());
  EXPECT_EQ(sm::pow_ratio_pair(x, 0, 7).first.raw(), 65536);
  EXPECT_EQ(sm::pow_ratio_pair(x, 0, 7).second.raw(), (x * x).raw());
  EXPECT_EQ(sm::pow_ratio_pair(Q16(0), 9, 7).first.raw(), 0);
  EXPECT_EQ(sm::pow_ratio_pair(Q16(0), 0, 7).first.raw(), 65536);  // pow(0, 0) = 1
  EXPECT_EQ(sm::pow_ratio(Q16(2), 9, 7).raw(), 159779);
  EXPECT_EQ(sm::sig_pow_ratio(Q16(-2), 9, 7).raw(), -159779);
  EXPECT_EQ(sm::pow_ratio_pair(Q16(-1), 9, 7).first.flags(), quv::kFixInvalid);
}

TEST(FixedRatioPower, ExponentsOutsideTheDomainAreInvalidNotACrash) {
  for (const Ratio& q : {Ratio{1, 0}, Ratio{1, -3}, Ratio{-1, 3}, Ratio{7, 3}, Ratio{1, 65536}}) {
    const sm::RatioPowers<Q16> p = sm::pow_ratio_pair(Q16(2), q.a, q.b);
    EXPECT_EQ(p.first.raw(), 0);
    EXPECT_EQ(p.first.flags(), quv::kFixInvalid) << q.a << "/" << q.b;
    EXPECT_EQ(p.second.flags(), quv::kFixInvalid);
  }
}

TEST(FixedSignedPowerPair, OddToTheLastBitAndZeroAtZero) {
  const sm::SignedPowerPair<Q16> pair(Q16(9), Q16(7));
  for (int32_t raw : sweep(-(1 << 18), 1 << 18, 200000, 41)) {
    const Q16 x = Q16::from_raw(raw);
    const sm::RatioPowers<Q16> p = pair(x), n = pair(-x);
    ASSERT_EQ(n.first.raw(), -p.first.raw());
    ASSERT_EQ(n.second.raw(), -p.second.raw());
    const sm::RatioPowers<Q16> direct = sm::pow_ratio_pair(sm::abs(x), 9, 7);
    ASSERT_EQ(std::abs(p.first.raw()), direct.first.raw());
    ASSERT_EQ(std::abs(p.second.raw()), direct.second.raw());
  }
  EXPECT_EQ(pair(Q16(0)).first.raw(), 0);
  EXPECT_EQ(pair(Q16(0)).second.raw(), 0);
  // sig_pow_gains, the surface's call, goes through the same pair.
  EXPECT_EQ(sm::sig_pow_gains(Q16(-2), Q16(9), Q16(7)).raw(), -159779);
}

TEST(FixedSignedPowerPair, SaturatesWithTheFlagAndCarriesTheGainsFlags) {
  const sm::SignedPowerPair<Q16> pair(Q16(9), Q16(7));
  // |x|^(9/7) > 32768 from |x| = 32768^(7/9) = 3251.0 on.
  EXPECT_EQ(pair(Q16(3252)).first.flags(), quv::kFixOverflow);
  EXPECT_EQ(pair(Q16(-3252)).first.raw(), -INT32_MAX);
  EXPECT_EQ(pair(Q16(3250)).first.flags(), 0);
  EXPECT_EQ(pair(Q16(3252)).second.flags(), 0);  // 3252^(5/7) = 322: in range
  const sm::SignedPowerPair<Q16> flagged(Q16(9).with_flags(quv::kFixInvalid), Q16(7));
  EXPECT_EQ(flagged(Q16(0.5)).first.flags(), quv::kFixInvalid);
}

TEST(FixedSignedPowerPair, NonRatioExponentsTakeTheGeneralPower) {
  const sm::SignedPowerPair<Q16> pair(Q16(1.3), Q16(1));  // 1.3 is not an integer: no ratio plan
  const Q16 x(0.7);
  const long double r = value<16>(Q16(1.3).raw());
  EXPECT_LE(lsb_error(pair(x).first, std::pow(value<16>(x.raw()), r)), 0.51L);
  EXPECT_LE(lsb_error(pair(-x).second, -std::pow(value<16>(x.raw()), 2 - r)), 0.51L);
}

}  // namespace
