// Unit tests of quv::sm: the scalar helpers the control law is written in.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quv/control/scalar_math.hpp"

namespace {

// sgn takes exactly the three values -1, 0, +1.
TEST(ScalarMath, SgnThreeValues) {
  EXPECT_EQ(quv::sm::sgn(3.5), 1.0);
  EXPECT_EQ(quv::sm::sgn(-1e-300), -1.0);
  EXPECT_EQ(quv::sm::sgn(0.0), 0.0);
  EXPECT_EQ(quv::sm::sgn(-0.0), 0.0);
  EXPECT_EQ(quv::sm::sgn(2.0f), 1.0f);
  EXPECT_EQ(quv::sm::sgn(-2.0f), -1.0f);
}

// sig(x)^r = |x|^r sgn(x): compare with hand-computed powers (9/7 and 5/7 are the paper's a/b and 2 - a/b).
TEST(ScalarMath, SigPowMagnitudeAndSign) {
  // 2^(9/7) = exp(9/7 ln 2); 0.5^(5/7) = exp(5/7 ln 0.5).
  const double two_9_7 = std::exp(9.0 / 7.0 * std::log(2.0));
  const double half_5_7 = std::exp(5.0 / 7.0 * std::log(0.5));
  EXPECT_NEAR(quv::sm::sig_pow(2.0, 9.0 / 7.0), two_9_7, 1e-14);
  EXPECT_NEAR(quv::sm::sig_pow(-2.0, 9.0 / 7.0), -two_9_7, 1e-14);
  EXPECT_NEAR(quv::sm::sig_pow(0.5, 5.0 / 7.0), half_5_7, 1e-14);
  EXPECT_NEAR(quv::sm::sig_pow(-0.5, 5.0 / 7.0), -half_5_7, 1e-14);
  // r = 1 is the identity, r = 2 is x|x|.
  EXPECT_DOUBLE_EQ(quv::sm::sig_pow(-3.0, 1.0), -3.0);
  EXPECT_DOUBLE_EQ(quv::sm::sig_pow(-3.0, 2.0), -9.0);
  EXPECT_DOUBLE_EQ(quv::sm::sig_pow(3.0, 2.0), 9.0);
}

// sig_pow is odd: sig(-x)^r = -sig(x)^r, for several x and r (the printed eq. 26 product is even, E12).
TEST(ScalarMath, SigPowOddSymmetry) {
  for (double r : {0.3, 5.0 / 7.0, 1.0, 9.0 / 7.0, 1.8}) {
    for (double x : {1e-6, 0.01, 0.7, 1.0, 4.2, 1e3}) {
      const double pos = quv::sm::sig_pow(x, r);
      EXPECT_GT(pos, 0.0);
      EXPECT_EQ(quv::sm::sig_pow(-x, r), -pos) << "x=" << x << " r=" << r;
    }
  }
}

// sig(0)^r = 0 for r > 0 (and for r < 1, where pow(0, r-1) would blow up in a derivative).
TEST(ScalarMath, SigPowAtZero) {
  EXPECT_EQ(quv::sm::sig_pow(0.0, 9.0 / 7.0), 0.0);
  EXPECT_EQ(quv::sm::sig_pow(0.0, 5.0 / 7.0), 0.0);
  EXPECT_EQ(quv::sm::sig_pow(-0.0, 0.5), 0.0);
  EXPECT_EQ(quv::sm::sig_pow(0.0f, 0.5f), 0.0f);
  // Continuity at 0: tiny arguments give tiny values of the right sign.
  EXPECT_NEAR(quv::sm::sig_pow(1e-12, 5.0 / 7.0), std::pow(1e-12, 5.0 / 7.0), 1e-20);
  EXPECT_LT(quv::sm::sig_pow(-1e-12, 5.0 / 7.0), 0.0);
}

// sat(s, Δ) = s/Δ inside the layer, ±1 outside.
TEST(ScalarMath, SatInsideAndOutside) {
  const double d = 0.1;
  EXPECT_DOUBLE_EQ(quv::sm::sat(0.05, d), 0.5);
  EXPECT_DOUBLE_EQ(quv::sm::sat(-0.025, d), -0.25);
  EXPECT_DOUBLE_EQ(quv::sm::sat(0.0, d), 0.0);
  EXPECT_EQ(quv::sm::sat(0.5, d), 1.0);
  EXPECT_EQ(quv::sm::sat(-7.0, d), -1.0);
  EXPECT_EQ(quv::sm::sat(1e300, d), 1.0);
  EXPECT_EQ(quv::sm::sat(-std::numeric_limits<double>::infinity(), d), -1.0);
}

// sat is continuous at ±Δ: values just inside and just outside the boundary agree to O(ε/Δ).
TEST(ScalarMath, SatContinuousAtBoundary) {
  for (double d : {0.1, 1.0, 3.0}) {
    const double eps = 1e-9 * d;
    EXPECT_NEAR(quv::sm::sat(d - eps, d), 1.0, 2e-9);
    EXPECT_EQ(quv::sm::sat(d + eps, d), 1.0);
    EXPECT_NEAR(quv::sm::sat(-d + eps, d), -1.0, 2e-9);
    EXPECT_EQ(quv::sm::sat(-d - eps, d), -1.0);
    EXPECT_DOUBLE_EQ(quv::sm::sat(d, d), 1.0);
    EXPECT_DOUBLE_EQ(quv::sm::sat(-d, d), -1.0);
  }
}

// clamp returns the bound when outside and the value when inside, including infinite bounds.
TEST(ScalarMath, Clamp) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(quv::sm::clamp(5.0, -2.0, 3.0), 3.0);
  EXPECT_EQ(quv::sm::clamp(-5.0, -2.0, 3.0), -2.0);
  EXPECT_EQ(quv::sm::clamp(1.25, -2.0, 3.0), 1.25);
  EXPECT_EQ(quv::sm::clamp(3.0, -2.0, 3.0), 3.0);
  EXPECT_EQ(quv::sm::clamp(1e300, -inf, inf), 1e300);
  EXPECT_EQ(quv::sm::clamp(-1e300, -inf, inf), -1e300);
  EXPECT_EQ(quv::sm::clamp(7.0f, -1.0f, 1.0f), 1.0f);
}

}  // namespace
