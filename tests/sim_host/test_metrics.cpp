// summarize() on RunResults built by hand: every figure of merit is worked out below from the few
// samples chosen, not by running the code twice.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "quv/sim/metrics.hpp"

namespace quv::sim {
namespace {

constexpr double kTol = 1e-12;

struct Row {
  double t;
  double ex, ey, ez;  // position error (actual - desired)
  double phi, theta;
  double U1, U2, U3;
};

// The reference is a fixed non-zero point, so an error is only right if it is actual - desired.
constexpr double kRef[3] = {3.0, -2.0, 1.5};

Sample make_sample(const Row& r) {
  Sample s{};
  s.t_s = r.t;
  s.ref.pos[0] = kRef[0];
  s.ref.pos[1] = kRef[1];
  s.ref.pos[2] = kRef[2];
  s.nav.xi = kRef[0] + r.ex;
  s.nav.eta = kRef[1] + r.ey;
  s.nav.zeta = kRef[2] + r.ez;
  s.nav.phi = r.phi;
  s.nav.theta = r.theta;
  s.U = {r.U1, r.U2, r.U3};
  return s;
}

RunResult make_run(const std::vector<Row>& rows, unsigned rejected = 0) {
  RunResult run;
  for (const Row& r : rows) run.samples.push_back(make_sample(r));
  run.rejected_steps = rejected;
  return run;
}

// Five samples, three of them at or after 100 s.
//    t     e_xi   e_eta  e_zeta   phi    theta    U1   U2    U3
const std::vector<Row> kRows = {
    {0.0, 1.0, 0.5, -0.3, 0.2, 0.35, 10, -2, 3},
    {50.0, 0.4, -0.3, 0.1, -0.4, 0.25, -30, 1, 0.5},
    {100.0, 0.2, 0.05, -0.02, 0.1, 0.05, 20, 4, -1},
    {150.0, -0.1, -0.08, 0.04, 0.05, -0.3, 22, 3, -4},
    {200.0, 0.05, 0.02, 0.0, 0.0, 0.0, 19, 3.5, -1.5},
};

TEST(Summarize, TheSteadyPartCanStartElsewhere) {
  // From 50 s (the campaign's --steady-from): xi {0.4, 0.2, -0.1, 0.05}; |dU1| into each of the
  // four samples from 50 s on: 40, 50, 2, 3.
  const RunSummary s = summarize(ScenarioKind::Helix, make_run(kRows), 50.0);
  EXPECT_NEAR(s.error_band_after_100s[0].min, -0.1, kTol);
  EXPECT_NEAR(s.error_band_after_100s[0].max, 0.4, kTol);
  EXPECT_NEAR(s.mean_abs_dU_after_100s[0], (40.0 + 50.0 + 2.0 + 3.0) / 4.0, kTol);
}

TEST(Summarize, ErrorBandsAfter100sAreActualMinusDesired) {
  const RunSummary s = summarize(ScenarioKind::Helix, make_run(kRows));
  // t >= 100: xi {0.2, -0.1, 0.05}, eta {0.05, -0.08, 0.02}, zeta {-0.02, 0.04, 0}.
  EXPECT_NEAR(s.error_band_after_100s[0].min, -0.1, kTol);
  EXPECT_NEAR(s.error_band_after_100s[0].max, 0.2, kTol);
  EXPECT_NEAR(s.error_band_after_100s[1].min, -0.08, kTol);
  EXPECT_NEAR(s.error_band_after_100s[1].max, 0.05, kTol);
  EXPECT_NEAR(s.error_band_after_100s[2].min, -0.02, kTol);
  EXPECT_NEAR(s.error_band_after_100s[2].max, 0.04, kTol);
}

TEST(Summarize, RmsAfter100s) {
  const RunSummary s = summarize(ScenarioKind::Helix, make_run(kRows));
  EXPECT_NEAR(s.rms_after_100s[0], std::sqrt((0.04 + 0.01 + 0.0025) / 3.0), kTol);
  EXPECT_NEAR(s.rms_after_100s[1], std::sqrt((0.0025 + 0.0064 + 0.0004) / 3.0), kTol);
  EXPECT_NEAR(s.rms_after_100s[2], std::sqrt((0.0004 + 0.0016 + 0.0) / 3.0), kTol);
}

TEST(Summarize, AttitudeRangesOverTheWholeRun) {
  const RunSummary s = summarize(ScenarioKind::Helix, make_run(kRows));
  EXPECT_DOUBLE_EQ(s.phi_range.min, -0.4);
  EXPECT_DOUBLE_EQ(s.phi_range.max, 0.2);
  EXPECT_DOUBLE_EQ(s.theta_range.min, -0.3);
  EXPECT_DOUBLE_EQ(s.theta_range.max, 0.35);  // at the first sample
}

TEST(Summarize, PeakAbsUOverTheWholeRun) {
  const RunSummary s = summarize(ScenarioKind::Helix, make_run(kRows));
  EXPECT_DOUBLE_EQ(s.peak_abs_U[0], 30.0);  // the -30 at t = 50 (the largest U1 is 22)
  EXPECT_DOUBLE_EQ(s.peak_abs_U[1], 4.0);   // the 4 at t = 100 (the most negative U2 is -2)
  EXPECT_DOUBLE_EQ(s.peak_abs_U[2], 4.0);   // the -4 at t = 150 (the largest U3 is 3)
}

// |U(k) - U(k-1)| for every sample k at or after 100 s (the change that takes effect at t_k):
// the pairs 50->100, 100->150, 150->200.
TEST(Summarize, MeanAbsChangeOfUPerStepAfter100s) {
  const RunSummary s = summarize(ScenarioKind::Helix, make_run(kRows));
  EXPECT_NEAR(s.mean_abs_dU_after_100s[0], (50.0 + 2.0 + 3.0) / 3.0, kTol);
  EXPECT_NEAR(s.mean_abs_dU_after_100s[1], (3.0 + 1.0 + 0.5) / 3.0, kTol);
  EXPECT_NEAR(s.mean_abs_dU_after_100s[2], (1.5 + 3.0 + 2.5) / 3.0, kTol);
}

TEST(Summarize, RejectedStepsCopiedAndNoSettlingOutsideDepth) {
  const RunSummary s = summarize(ScenarioKind::Aggressive, make_run(kRows, 7));
  EXPECT_EQ(s.rejected_steps, 7u);
  EXPECT_TRUE(s.settling_s.empty());
  EXPECT_TRUE(summarize(ScenarioKind::Helix, make_run(kRows)).settling_s.empty());
}

TEST(Summarize, NothingAfter100sGivesNaNs) {
  const RunResult run = make_run({{0.0, 0.3, 0.2, 0.1, 0.1, 0.1, 1, 1, 1}, {99.99, 0.3, 0.05, 0.1, 0.1, 0.1, 2, 2, 2}});
  const RunSummary s = summarize(ScenarioKind::Helix, run);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(s.rms_after_100s[i])) << i;
    EXPECT_TRUE(std::isnan(s.mean_abs_dU_after_100s[i])) << i;
    EXPECT_TRUE(std::isnan(s.error_band_after_100s[i].min)) << i;
    EXPECT_TRUE(std::isnan(s.error_band_after_100s[i].max)) << i;
  }
  EXPECT_DOUBLE_EQ(s.peak_abs_U[0], 2.0);  // whole-run figures still exist
}

TEST(Summarize, EmptyRunHasNoConvergence) {
  const RunSummary s = summarize(ScenarioKind::Helix, RunResult{});
  EXPECT_TRUE(std::isnan(s.eta_convergence_s));
  EXPECT_TRUE(std::isnan(s.rms_after_100s[0]));
}

// --- η convergence: the time from which |η_e| <= 0.1 m holds for every later sample.

TEST(Summarize, EtaNeverConvergedIsNaN) {
  // Inside for a while, but outside again at the last sample.
  const RunResult run = make_run({{0.0, 0, 0.5, 0, 0, 0, 0, 0, 0},
                                  {10.0, 0, 0.05, 0, 0, 0, 0, 0, 0},
                                  {20.0, 0, -0.2, 0, 0, 0, 0, 0, 0}});
  EXPECT_TRUE(std::isnan(summarize(ScenarioKind::Helix, run).eta_convergence_s));
}

TEST(Summarize, EtaInsideFromTheStartConvergesAtTheFirstSample) {
  const RunResult run = make_run({{0.0, 5, 0.09, 5, 0, 0, 0, 0, 0},
                                  {10.0, 5, -0.1 + 1e-9, 5, 0, 0, 0, 0, 0},
                                  {20.0, 5, 0.0, 5, 0, 0, 0, 0, 0}});
  EXPECT_DOUBLE_EQ(summarize(ScenarioKind::Helix, run).eta_convergence_s, 0.0);
}

TEST(Summarize, EtaOutsideOnlyAtTheLastButOneSample) {
  // Out at 0, 50 and 150; in at 100 and 200. Inside for good only from the sample at 200.
  const RunResult run = make_run({{0.0, 0, 0.5, 0, 0, 0, 0, 0, 0},
                                  {50.0, 0, 0.2, 0, 0, 0, 0, 0, 0},
                                  {100.0, 0, 0.01, 0, 0, 0, 0, 0, 0},
                                  {150.0, 0, -0.11, 0, 0, 0, 0, 0, 0},
                                  {200.0, 0, 0.02, 0, 0, 0, 0, 0, 0}});
  const double t = summarize(ScenarioKind::Helix, run).eta_convergence_s;
  ASSERT_FALSE(std::isnan(t));
  EXPECT_GE(t, 150.0);  // it was outside at 150
}

// The convergence time is the first sample of the final stretch inside the band ("from then on
// |η_e| <= kConvergedBand_m"), like the depth settling time. With kRows |η_e| is 0.5 at 0 s, 0.3
// at 50 s and inside from 100 s on: 100 s. (This pinned a defect, since fixed: the time of the
// last sample outside was reported, 50 s here.)
TEST(Summarize, EtaConvergenceTimeIsTheFirstSampleOfTheFinalStretchInside) {
  EXPECT_DOUBLE_EQ(summarize(ScenarioKind::Helix, make_run(kRows)).eta_convergence_s, 100.0);
  const RunResult first_out = make_run({{0.0, 0, 0.5, 0, 0, 0, 0, 0, 0},
                                        {10.0, 0, 0.05, 0, 0, 0, 0, 0, 0},
                                        {20.0, 0, 0.0, 0, 0, 0, 0, 0, 0}});
  EXPECT_DOUBLE_EQ(summarize(ScenarioKind::Helix, first_out).eta_convergence_s, 10.0);
}

// --- Depth settling: per step of kDepthSteps, the time after the step from which |ζ - target|
// stays within 2 % of the step size until the next step; NaN when outside at the window's last
// sample. Bands: 0->5: 0.1 m, 5->10: 0.1 m, 10->-5: 0.3 m, -5->0: 0.1 m.

RunResult depth_run() {
  // ζ every 0.5 s from 0 to 20 s (reference position left at kRef; only ζ matters here).
  const double z[] = {
      0.0,  2.0,  4.5,  5.05, 4.95, 5.2,  5.08, 5.0,  5.0,  5.0,    // 0 .. 4.5: in from 3.0 (out at 2.5)
      5.0,  9.95, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.04,  // 5 .. 9.5: in from 5.5
      10.0, 3.0,  -4.0, -5.1, -5.2, -5.0, -4.9, -5.0, -5.29, -5.5,  // 10 .. 14.5: out at 14.5
      -5.0, -1.0, 0.05, 0.0,  0.0,  -0.09, 0.0, 0.0, 0.0,  0.0, 0.0  // 15 .. 20: in from 16.0
  };
  RunResult run;
  for (size_t k = 0; k < std::size(z); ++k) {
    Sample s{};
    s.t_s = 0.5 * static_cast<double>(k);
    s.nav.zeta = z[k];
    run.samples.push_back(s);
  }
  return run;
}

TEST(Summarize, DepthSettlingPerStep) {
  const RunSummary s = summarize(ScenarioKind::Depth, depth_run());
  ASSERT_EQ(s.settling_s.size(), 4u);
  EXPECT_NEAR(s.settling_s[0], 3.0, kTol);        // back in at 3.0 after leaving at 2.5
  EXPECT_NEAR(s.settling_s[1], 0.5, kTol);        // 5.5 - 5
  EXPECT_TRUE(std::isnan(s.settling_s[2]));       // -5.5 at 14.5 is 0.5 m off, band 0.3 m
  EXPECT_NEAR(s.settling_s[3], 1.0, kTol);        // 16 - 15
}

TEST(Summarize, DepthSettlingBandScalesWithTheStepSize) {
  // 10 -> -5 is a 15 m step: 2 % = 0.3 m. A constant 0.25 m offset settles at once (0.25 < 0.3);
  // on the 5 m steps (band 0.1 m) the same offset never settles.
  RunResult run;
  for (int k = 0; k <= 40; ++k) {
    Sample s{};
    s.t_s = 0.5 * k;
    const double target = s.t_s < 5 ? 5.0 : s.t_s < 10 ? 10.0 : s.t_s < 15 ? -5.0 : 0.0;
    s.nav.zeta = target + 0.25;
    run.samples.push_back(s);
  }
  const RunSummary s = summarize(ScenarioKind::Depth, run);
  ASSERT_EQ(s.settling_s.size(), 4u);
  EXPECT_TRUE(std::isnan(s.settling_s[0]));
  EXPECT_TRUE(std::isnan(s.settling_s[1]));
  EXPECT_NEAR(s.settling_s[2], 0.0, kTol);
  EXPECT_TRUE(std::isnan(s.settling_s[3]));
}

TEST(Summarize, DepthStepWithNoSamplesIsNaN) {
  RunResult run;  // samples only up to 4 s: the later three steps have none
  for (int k = 0; k <= 8; ++k) {
    Sample s{};
    s.t_s = 0.5 * k;
    s.nav.zeta = 5.0;
    run.samples.push_back(s);
  }
  const RunSummary s = summarize(ScenarioKind::Depth, run);
  ASSERT_EQ(s.settling_s.size(), 4u);
  EXPECT_NEAR(s.settling_s[0], 0.0, kTol);
  for (int i = 1; i < 4; ++i) EXPECT_TRUE(std::isnan(s.settling_s[i])) << i;
}

}  // namespace
}  // namespace quv::sim
