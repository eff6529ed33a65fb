// Closed-loop reproduction of the paper's NITSMC results with the default parameters (800 s runs).
#include <gtest/gtest.h>

#include <cmath>

#include "quv/sim/metrics.hpp"
#include "quv/sim/paper_figures.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {
namespace {

RunSummary run(ScenarioKind s, ControllerKind c, double dt_s = 0.01, double duration_s = 800.0) {
  RunConfig cfg;
  cfg.scenario = s;
  cfg.controller = c;
  cfg.dt_s = dt_s;
  cfg.duration_s = duration_s;
  EXPECT_EQ(validate(cfg), "");
  return summarize(s, run_closed_loop(cfg, SimParams{}));
}

double largest_abs(const Range& r) { return std::max(std::fabs(r.min), std::fabs(r.max)); }

void expect_matches_paper(const RunSummary& s, const paper::Reported& p) {
  const char* axis[3] = {"xi", "eta", "zeta"};
  for (int i = 0; i < 3; ++i)
    EXPECT_LE(largest_abs(s.error_band_after_100s[i]), paper::kErrorFactor * p.largest_abs_error_after_100s[i])
        << axis[i];
  EXPECT_NEAR(s.phi_range.min, p.phi_min, paper::kAngleTolerance);
  EXPECT_NEAR(s.phi_range.max, p.phi_max, paper::kAngleTolerance);
  EXPECT_NEAR(s.theta_range.min, p.theta_min, paper::kAngleTolerance);
  EXPECT_NEAR(s.theta_range.max, p.theta_max, paper::kAngleTolerance);
  EXPECT_EQ(s.rejected_steps, 0u);
}

TEST(PaperScenarios, HelixNitsmcMatchesFigures7And8) {
  const RunSummary s = run(ScenarioKind::Helix, ControllerKind::Nitsmc);
  expect_matches_paper(s, paper::kHelix);
  ASSERT_TRUE(std::isfinite(s.eta_convergence_s));
  EXPECT_LE(s.eta_convergence_s, paper::kHelixEtaConvergedBy_s);
}

TEST(PaperScenarios, AggressiveNitsmcMatchesFigures11And12) {
  expect_matches_paper(run(ScenarioKind::Aggressive, ControllerKind::Nitsmc), paper::kAggressive);
}

TEST(PaperScenarios, DepthStepsOf5mSettleWithin3sUnderTheThrustLimit) {
  const RunSummary s = run(ScenarioKind::Depth, ControllerKind::Nitsmc, 0.01, 40.0);
  ASSERT_EQ(s.settling_s.size(), std::size(kDepthSteps));
  for (size_t i = 0; i < s.settling_s.size(); ++i) {
    const DepthStep& step = kDepthSteps[i];
    if (std::fabs(std::fabs(step.to_m - step.from_m) - 5.0) > 1e-9) continue;  // the 15 m step is not one
    ASSERT_TRUE(std::isfinite(s.settling_s[i])) << "step " << i << " never settled";
    EXPECT_LE(s.settling_s[i], paper::kDepthSettleWithin_s) << "step " << i;
  }
  EXPECT_LE(s.peak_abs_U[0], kDefaultThrustLimit_N + 1e-9);
}

// Errata §3: with exact model cancellation the inner loop hardly matters for the steady errors,
// which the outer gains and the Coriolis-driven sideslip set.
TEST(PaperScenarios, WithAnExactModelBscAndNitsmcGiveNearlyTheSameSteadyErrors) {
  for (ScenarioKind k : {ScenarioKind::Helix, ScenarioKind::Aggressive}) {
    const RunSummary n = run(k, ControllerKind::Nitsmc), b = run(k, ControllerKind::Bsc);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(b.rms_after_100s[i] / n.rms_after_100s[i], 1.0, 0.15) << i;
  }
}

// The results are properties of the closed loop, not of the integration step.
TEST(PaperScenarios, HelixResultsDoNotDependOnThePlantStep) {
  const RunSummary coarse = run(ScenarioKind::Helix, ControllerKind::Nitsmc, 0.01, 300.0);
  const RunSummary fine = run(ScenarioKind::Helix, ControllerKind::Nitsmc, 0.001, 300.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(coarse.error_band_after_100s[i].min, fine.error_band_after_100s[i].min, 2e-3);
    EXPECT_NEAR(coarse.error_band_after_100s[i].max, fine.error_band_after_100s[i].max, 2e-3);
  }
}

}  // namespace
}  // namespace quv::sim
