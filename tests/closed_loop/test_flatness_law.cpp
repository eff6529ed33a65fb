// Issue 10 item 4: the flatness outer law (docs/outer_law.md) against the paper's, both flown here
// with the same inner loop, plant and thrust limit. What is pinned: on the helix and the aggressive
// curve the steady error band (max |error| after 100 s, each axis) at most 0.2 of the paper law's,
// with the chattering (mean |ΔU| per step after 100 s) within 1 % of it; under a steady current of
// 0.3 m/s the worst error after 60 s (aggressive: 120 s) below 0.5 m, where the paper's law sits 8-10 m off
// (test_ocean_current.cpp); the paper's law stays the default.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quv/sim/campaign.hpp"
#include "quv/sim/metrics.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {
namespace {

RunResult fly(ScenarioKind s, OuterLawKind law, const OceanCurrentParams& current = {}, double duration_s = 800.0) {
  RunConfig cfg;
  cfg.scenario = s;
  cfg.controller = ControllerKind::Nitsmc;
  cfg.dt_s = 0.01;
  cfg.duration_s = duration_s;
  SimParams p;
  p.controller.outer_law = law;
  p.current = current;
  return run_closed_loop(cfg, p);
}

double largest_abs(const Range& r) { return std::max(std::fabs(r.min), std::fabs(r.max)); }

void expect_beats_the_paper_law(ScenarioKind s) {
  const RunSummary paper = summarize(s, fly(s, OuterLawKind::Paper));
  const RunSummary flat = summarize(s, fly(s, OuterLawKind::Flatness));
  const char* axis[3] = {"xi", "eta", "zeta"};
  EXPECT_EQ(flat.rejected_steps, 0u);
  for (int i = 0; i < 3; ++i) {
    const double ours = largest_abs(flat.error_band_after_100s[i]), theirs = largest_abs(paper.error_band_after_100s[i]);
    std::printf("%s %s: max |error| after 100 s %.4f m (paper's law %.4f m), mean |dU%d| %.5f (%.5f)\n",
                scenario_name(s), axis[i], ours, theirs, i + 1, flat.mean_abs_dU_after_100s[i],
                paper.mean_abs_dU_after_100s[i]);
    EXPECT_LE(ours, 0.2 * theirs) << axis[i];
    EXPECT_LE(flat.mean_abs_dU_after_100s[i], 1.01 * paper.mean_abs_dU_after_100s[i]) << "U" << i + 1;
  }
}

TEST(FlatnessLaw, HelixBandsAFifthOfThePaperLaws) { expect_beats_the_paper_law(ScenarioKind::Helix); }
TEST(FlatnessLaw, AggressiveBandsAFifthOfThePaperLaws) { expect_beats_the_paper_law(ScenarioKind::Aggressive); }

TEST(FlatnessLaw, SteadyCurrentOfThreeTenthsLeavesDecimetresNotMetres) {
  OceanCurrentParams current;
  current.mean_m_s = {0.3, 0.0, 0.0};
  for (ScenarioKind s : {ScenarioKind::Helix, ScenarioKind::Aggressive}) {
    const RunResult r = fly(s, OuterLawKind::Flatness, current, 300.0);
    ASSERT_LT(r.diverged_at_s, 0.0);
    EXPECT_EQ(r.rejected_steps, 0u);
    double worst = 0, worst_120 = 0, worst_180 = 0, attitude = 0;
    for (const Sample& k : r.samples) {
      attitude = std::max({attitude, std::fabs(k.nav.phi), std::fabs(k.nav.theta)});
      if (k.t_s < 60) continue;
      const double e = std::hypot(k.nav.xi - k.ref.pos[0], k.nav.eta - k.ref.pos[1], k.nav.zeta - k.ref.pos[2]);
      worst = std::max(worst, e);
      if (k.t_s >= 120) worst_120 = std::max(worst_120, e);
      if (k.t_s >= 180) worst_180 = std::max(worst_180, e);
    }
    std::printf("%s, 0.3 m/s along xi: worst |error| after 60 s %.3f m (after 120 s %.3f, 180 s %.3f), |attitude| up "
                "to %.2f rad\n", scenario_name(s), worst, worst_120, worst_180, attitude);
    // The aggressive curve starts 5 m off; with the along-axis term held to 0.3 m/s
    // (docs/outer_law.md, step 7) it closes in this current by 120 s (1.7 m at 60 s).
    EXPECT_LT(s == ScenarioKind::Aggressive ? worst_120 : worst, 0.5) << scenario_name(s);
    EXPECT_LT(worst, 2.0) << scenario_name(s);
    EXPECT_LT(attitude, 1.3) << "inside the reference's 1.4 rad tilt limit";
  }
}

TEST(FlatnessLaw, ThePapersLawStaysTheDefault) {
  EXPECT_EQ(SimParams{}.controller.outer_law, OuterLawKind::Paper);
}

// Navigation noise reaches the command filtered (docs/outer_law.md, "Noise"): the law reads the
// observer's sideslip (û, v̂) and a low-passed position error. Campaign run 3 (seed 1, helix,
// NITSMC): velocity noise 5.3 mm/s, little else. Read raw, the commanded pitch moved 3.0 mrad per
// step and the pitch moment 1.05 N m per step; filtered 0.33 mrad and 0.45 N m (the paper's law:
// 0.02 mrad and 0.20 N m; its command does not read the velocity).
TEST(FlatnessLaw, NavigationNoiseReachesTheCommandFiltered) {
  CampaignSettings s;
  SimParams base;
  base.controller.outer_law = OuterLawKind::Flatness;
  const RunConditions c = draw_conditions(s, 3);
  ASSERT_NEAR(c.nav_velocity_m_s, 0.0053, 0.0001) << "the campaign's run 3";
  const SimParams p = apply_conditions(base, c);
  const RunResult r = run_closed_loop(run_config(s, ControllerKind::Nitsmc), p);
  const RunSummary sum = summarize(s.scenario, r, s.steady_from_s);
  double dtheta = 0;
  int n = 0;
  for (size_t i = 1; i < r.samples.size(); ++i) {
    if (r.samples[i].t_s < s.steady_from_s) continue;
    dtheta += std::fabs(r.samples[i].theta_d - r.samples[i - 1].theta_d);
    ++n;
  }
  dtheta /= n;
  std::printf("run 3: mean |d theta_c| per step %.2g rad, mean |dU3| %.3f N m, worst axis %.4f m\n", dtheta,
              sum.mean_abs_dU_after_100s[2],
              std::max({largest_abs(sum.error_band_after_100s[0]), largest_abs(sum.error_band_after_100s[1]),
                        largest_abs(sum.error_band_after_100s[2])}));
  EXPECT_LT(dtheta, 0.6e-3);
  EXPECT_LT(sum.mean_abs_dU_after_100s[2], 0.6);
  for (int i = 0; i < 3; ++i) EXPECT_LT(largest_abs(sum.error_band_after_100s[i]), 0.03) << i;
}

// The held along-axis term (docs/outer_law.md, step 7). Campaign run 4 (seed 1, helix, NITSMC)
// with its 0.24 m/s cross-current alone (exact model, no noise, no bias, no delay): with k1 ζ^B
// free to 2.75 m/s the vehicle swung along its leaning axis for the whole run and ended 9.1 m
// off. And the aggressive-curve runs BSC lost on this law before (33, 62, 92, 104, 105 of the
// 200-run campaign, all conditions): none is lost now, four stay within 2 m.
TEST(FlatnessLaw, ACrossCurrentDoesNotSwingTheVehicleAlongItsAxis) {
  CampaignSettings s;
  SimParams base;
  base.controller.outer_law = OuterLawKind::Flatness;
  RunConditions c = draw_conditions(s, 4);
  ASSERT_NEAR(c.current_speed_m_s, 0.237, 0.001) << "the campaign's run 4";
  c.nav_position_m = c.nav_attitude_rad = c.nav_velocity_m_s = c.nav_rate_rad_s = c.nav_bias_m = c.delay_s = 0;
  SimParams p = apply_conditions(base, c);
  p.controller.model = base.controller.model;
  const ControllerOutcome alone = fly(s, p, ControllerKind::Nitsmc);
  for (int i = 0; i < 3; ++i) EXPECT_LT(alone.max_abs_error_m[i], 0.3) << i;
  s.scenario = ScenarioKind::Aggressive;
  for (int run : {33, 62, 92, 104, 105}) {
    const ControllerOutcome o = fly(s, apply_conditions(base, draw_conditions(s, run)), ControllerKind::Bsc);
    EXPECT_FALSE(o.lost) << "run " << run;
    // Run 33 is the campaign's worst BSC run on this curve: 16.0 m on ξ (0.29 m/s), not lost.
    for (int i = 0; i < 3; ++i) EXPECT_LT(o.max_abs_error_m[i], run == 33 ? 17.0 : 2.0) << "run " << run << ", axis " << i;
  }
}

}  // namespace
}  // namespace quv::sim
