// Unit tests of DerivativeFilter: the α̇ estimate against the closed form of its transient.
#include <gtest/gtest.h>

#include <cmath>

#include "quv/control/derivative_filter.hpp"

namespace {

// The first call only seeds the filter: output 0 and filtered() = the sample, whatever the sample.
TEST(DerivativeFilter, FirstCallReturnsZero) {
  quv::DerivativeFilter<double> f;
  EXPECT_EQ(f.update(123.4, 0.01, 0.05), 0.0);
  EXPECT_EQ(f.filtered(), 123.4);
}

// Ramp α = c t sampled every dt: after the seed the k-th output is c (1 - (1 - g)^k), g = 1 - e^{-dt/τ}
// (derived in the test: the lag d_k = α_k - f_k obeys d_k = (1 - g)(d_{k-1} + c dt)), so it converges to c.
TEST(DerivativeFilter, RampTransientClosedForm) {
  const double c = 2.5, dt = 0.01, tau = 0.05;
  const double g = 1.0 - std::exp(-dt / tau);
  quv::DerivativeFilter<double> f;
  f.update(0.0, dt, tau);
  for (int k = 1; k <= 400; ++k) {
    const double out = f.update(c * k * dt, dt, tau);
    const double want = c * (1.0 - std::pow(1.0 - g, k));
    EXPECT_NEAR(out, want, 1e-11) << "k=" << k;
  }
  EXPECT_NEAR(f.update(c * 401 * dt, dt, tau), c, 1e-12);
}

// The same ramp starting from a nonzero offset and a negative slope, with another dt/τ.
TEST(DerivativeFilter, RampWithOffset) {
  const double c = -0.7, a0 = 3.0, dt = 0.002, tau = 0.1;
  const double g = 1.0 - std::exp(-dt / tau);
  quv::DerivativeFilter<double> f;
  f.update(a0, dt, tau);
  for (int k = 1; k <= 50; ++k) {
    const double out = f.update(a0 + c * k * dt, dt, tau);
    EXPECT_NEAR(out, c * (1.0 - std::pow(1.0 - g, k)), 1e-11) << "k=" << k;
  }
}

// A step of height A: each output is g(1-g)^{k-1} A/dt, so Σ output·dt is the filter's total travel → A.
TEST(DerivativeFilter, StepIntegratesToHeight) {
  const double A = 4.0, dt = 0.01, tau = 0.05;
  const double g = 1.0 - std::exp(-dt / tau);
  quv::DerivativeFilter<double> f;
  f.update(0.0, dt, tau);
  double sum = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double out = f.update(A, dt, tau);
    if (k <= 3) {
      EXPECT_NEAR(out, g * std::pow(1.0 - g, k - 1) * A / dt, 1e-10);
    }
    sum += out * dt;
  }
  EXPECT_NEAR(sum, A, 1e-9);
  EXPECT_NEAR(f.filtered(), A, 1e-12);
}

// reset() makes the next call a seed again (output 0) and forgets the old filter state.
TEST(DerivativeFilter, ResetReseeds) {
  quv::DerivativeFilter<double> f;
  f.update(0.0, 0.01, 0.05);
  EXPECT_NE(f.update(10.0, 0.01, 0.05), 0.0);
  f.reset();
  EXPECT_EQ(f.filtered(), 0.0);
  EXPECT_EQ(f.update(-5.0, 0.01, 0.05), 0.0);
  EXPECT_EQ(f.filtered(), -5.0);
  // After the reseed the response is the fresh one: a step of +1 from -5 gives g/dt.
  const double g = 1.0 - std::exp(-0.01 / 0.05);
  EXPECT_NEAR(f.update(-4.0, 0.01, 0.05), g / 0.01, 1e-12);
}

// A constant input gives exactly zero derivative after the seed.
TEST(DerivativeFilter, ConstantGivesZero) {
  quv::DerivativeFilter<float> f;
  f.update(1.25f, 0.01f, 0.05f);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(f.update(1.25f, 0.01f, 0.05f), 0.0f);
}

// The shared-gain form is the same filter: gain() is 1 - exp(-dt/τ) and that per second, and
// update_with_gain with it gives what update gives.
TEST(DerivativeFilter, SharedGainEqualsUpdate) {
  const quv::FilterGain<double> g = quv::DerivativeFilter<double>::gain(0.01, 0.05);
  EXPECT_DOUBLE_EQ(g.fraction, 1.0 - std::exp(-0.2));
  EXPECT_DOUBLE_EQ(g.rate, (1.0 - std::exp(-0.2)) / 0.01);
  quv::DerivativeFilter<double> a, b;
  for (int k = 0; k < 20; ++k) {
    const double alpha = std::sin(0.3 * k) + 0.1 * k;
    EXPECT_EQ(a.update(alpha, 0.01, 0.05), b.update_with_gain(alpha, g)) << k;
  }
  EXPECT_EQ(a.filtered(), b.filtered());
}

}  // namespace
