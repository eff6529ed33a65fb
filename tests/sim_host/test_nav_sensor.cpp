// The navigation the controller sees (nav_sensor.hpp): perfect by default; a delay of whole
// periods returns the truth of that many samples ago; the white noise has the standard deviation
// asked for and no mean; the bias wanders with the stationary deviation and the correlation time
// of a first-order Gauss-Markov process; outliers come at their rate and size; and a seed gives
// one sequence. The statistics are over 200,000 seeded samples, with bounds of several standard
// errors (deterministic: the seed is fixed).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "quv/sim/nav_sensor.hpp"

namespace quv::sim {
namespace {

NavState<double> truth(int k) {
  const double t = 0.01 * k;
  return {t, 2 * t, -t, 0.1, -0.1, 0.3, 0.0, 0.1, 0.0, 0.0};
}

TEST(NavSensor, PerfectByDefault) {
  const NavSensorParams p;
  EXPECT_TRUE(p.perfect());
  NavSensor s(p, 0.01);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(s.measure(truth(k)).xi, truth(k).xi);
}

TEST(NavSensor, ADelayOfWholePeriodsGivesTheOlderTruth) {
  NavSensorParams p;
  p.delay_s = 0.049;  // the nearest whole number of 10 ms periods: 5
  EXPECT_FALSE(p.perfect());
  NavSensor s(p, 0.01);
  EXPECT_EQ(s.delay_samples(), 5);
  for (int k = 0; k < 20; ++k) {
    const NavState<double> y = s.measure(truth(k));
    EXPECT_EQ(y.xi, truth(k < 5 ? 0 : k - 5).xi) << "before it fills, the first state";
    EXPECT_EQ(y.eta, truth(k < 5 ? 0 : k - 5).eta);
  }
}

TEST(NavSensor, WhiteNoiseHasTheDeviationAskedForAndNoMean) {
  NavSensorParams p;
  p.noise.position_m = 0.05;
  p.noise.rate_rad_s = 0.002;
  p.noise.seed = 7;
  NavSensor s(p, 0.01);
  const NavState<double> x{};
  const int n = 200000;
  double sum = 0, sum2 = 0, sum_q2 = 0;
  for (int k = 0; k < n; ++k) {
    const NavState<double> y = s.measure(x);
    sum += y.eta;
    sum2 += y.eta * y.eta;
    sum_q2 += y.q * y.q;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 5 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 0.05 * 5 / std::sqrt(2.0 * n));
  EXPECT_NEAR(std::sqrt(sum_q2 / n), 0.002, 0.002 * 5 / std::sqrt(2.0 * n));
}

TEST(NavSensor, TheBiasWandersAsAGaussMarkovProcess) {
  NavSensorParams p;
  p.bias_position_m = 0.5;
  p.bias_time_constant_s = 2.0;
  p.noise.seed = 3;
  const double T = 0.01;
  NavSensor s(p, T);
  const int settle = 2000, n = 400000, lag = 200;  // 20 s to settle; lag = τ
  std::vector<double> b;
  b.reserve(n);
  for (int k = 0; k < settle + n; ++k) {
    const double y = s.measure(NavState<double>{}).xi;
    if (k >= settle) b.push_back(y);
  }
  double sum2 = 0, lagged = 0;
  for (int k = 0; k < n; ++k) sum2 += b[k] * b[k];
  for (int k = 0; k + lag < n; ++k) lagged += b[k] * b[k + lag];
  const double var = sum2 / n, corr = (lagged / (n - lag)) / var;
  // n samples span 4,000 s = 2,000 τ: about 1,000 independent stretches, a few % of error.
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.05);
  EXPECT_NEAR(corr, std::exp(-1.0), 0.06) << "the autocorrelation at one time constant";
  // It starts at zero and moves slowly: the first step is small against its deviation.
  NavSensor fresh(p, T);
  EXPECT_LT(std::fabs(fresh.measure(NavState<double>{}).xi), 0.5 * 5 * std::sqrt(1 - std::exp(-2 * T / 2.0)));
}

TEST(NavSensor, OutliersComeAtTheirRateAndSize) {
  NavSensorParams p;
  p.noise.outlier_probability = 0.01;
  p.noise.outlier_m = 3.0;
  NavSensor s(p, 0.01);
  int jumps = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const NavState<double> y = s.measure(NavState<double>{});
    if (y.xi != 0.0) {
      ++jumps;
      EXPECT_EQ(std::fabs(y.xi), 3.0);
      EXPECT_EQ(std::fabs(y.zeta), 3.0) << "every axis jumps";
    }
  }
  EXPECT_NEAR(jumps, 1000, 5 * std::sqrt(1000.0));
}

TEST(NavSensor, OneSeedOneSequenceAndTheBiasDoesNotMoveTheNoise) {
  NavSensorParams p;
  p.noise.position_m = 0.1;
  p.noise.seed = 11;
  NavSensorParams with_bias = p;
  with_bias.bias_position_m = 0.2;
  NavSensor a(p, 0.01), b(p, 0.01), c(with_bias, 0.01);
  NavSensorParams other = p;
  other.noise.seed = 12;
  NavSensor d(other, 0.01);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const NavState<double> ya = a.measure(truth(k)), yb = b.measure(truth(k)), yc = c.measure(truth(k)),
                           yd = d.measure(truth(k));
    EXPECT_EQ(ya.xi, yb.xi);
    EXPECT_EQ(ya.phi, yc.phi) << "the attitude's noise is the same with the bias on";
    differs = differs || ya.xi != yd.xi;
  }
  EXPECT_TRUE(differs) << "another seed, another sequence";
}

}  // namespace
}  // namespace quv::sim
