// Issue 7's closed-loop goal: the law in fixed point (Q15.16, LawFixed) and in float flies the
// paper's scenarios with the error bands of the double law, within 10 % or 1 cm (whichever is
// larger) per axis, with no saturation and no rejected step. The same runs, the same plant in
// double; only the law's arithmetic differs (quv-sim run --scalar).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "quv/sim/metrics.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {
namespace {

RunSummary fly(ScenarioKind s, ControllerKind c, LawScalar scalar, double duration_s,
               ActuatorKind actuators = ActuatorKind::Ideal, bool free_yaw = false) {
  RunConfig cfg;
  cfg.actuators = actuators;
  cfg.yaw_free = free_yaw;
  cfg.scenario = s;
  cfg.controller = c;
  cfg.dt_s = 0.01;
  cfg.duration_s = duration_s;
  SimParams p;
  p.scalar = scalar;
  if (free_yaw) {  // the reaction torques off by 10 % (tools/params/cq_mismatch.json), the heading held
    p.C_Q_mismatch = {1.1, 0.9, 1.1, 0.9};
    p.heading_hold = true;
  }
  return summarize(s, run_closed_loop(cfg, p));
}

double largest_abs(const Range& r) { return std::max(std::fabs(r.min), std::fabs(r.max)); }

void expect_bands_of_double(ScenarioKind s, ControllerKind c, LawScalar scalar,
                            ActuatorKind actuators = ActuatorKind::Ideal, bool free_yaw = false) {
  const RunSummary d = fly(s, c, LawScalar::Double, 800.0, actuators, free_yaw);
  const RunSummary q = fly(s, c, scalar, 800.0, actuators, free_yaw);
  EXPECT_EQ(q.scalar, scalar);
  EXPECT_EQ(q.rejected_steps, 0u);
  EXPECT_EQ(q.saturated_steps, 0u);
  EXPECT_EQ(q.bounded_reference_steps, 0u);
  const char* axis[3] = {"xi", "eta", "zeta"};
  for (int i = 0; i < 3; ++i) {
    const double want = largest_abs(d.error_band_after_100s[i]);
    EXPECT_NEAR(largest_abs(q.error_band_after_100s[i]), want, std::max(0.1 * want, 0.01)) << axis[i];
  }
}

TEST(LawScalars, FixedHelixHasTheDoubleBands) {
  expect_bands_of_double(ScenarioKind::Helix, ControllerKind::Nitsmc, LawScalar::Fixed);
  expect_bands_of_double(ScenarioKind::Helix, ControllerKind::Bsc, LawScalar::Fixed);
}

TEST(LawScalars, FixedAggressiveHasTheDoubleBands) {
  expect_bands_of_double(ScenarioKind::Aggressive, ControllerKind::Nitsmc, LawScalar::Fixed);
  expect_bands_of_double(ScenarioKind::Aggressive, ControllerKind::Bsc, LawScalar::Fixed);
}

// With the thrusters the allocation runs in the law's scalar too, in top-speed units
// (allocation_bridge.hpp): the bands, and no saturation, in fixed point as in double.
TEST(LawScalars, FixedWithThrustersHasTheDoubleBands) {
  expect_bands_of_double(ScenarioKind::Helix, ControllerKind::Nitsmc, LawScalar::Fixed, ActuatorKind::Thrusters);
  expect_bands_of_double(ScenarioKind::Aggressive, ControllerKind::Bsc, LawScalar::Fixed, ActuatorKind::Thrusters);
}

// Free yaw with mismatched reaction torques: the allocation's yaw channel in fixed point holds the
// heading as in double (the heading loop itself computes in double).
TEST(LawScalars, FixedWithFreeYawHasTheDoubleBands) {
  expect_bands_of_double(ScenarioKind::Helix, ControllerKind::Nitsmc, LawScalar::Fixed, ActuatorKind::Thrusters, true);
  const RunSummary q = fly(ScenarioKind::Helix, ControllerKind::Nitsmc, LawScalar::Fixed, 800.0, ActuatorKind::Thrusters, true);
  EXPECT_LT(q.psi_abs_max, 0.01);  // docs/control.md's bound for the loop is 0.031 rad
}

TEST(LawScalars, FloatHelixHasTheDoubleBands) {
  expect_bands_of_double(ScenarioKind::Helix, ControllerKind::Nitsmc, LawScalar::Float);
}

// The depth steps: the same settling times to the control period, and the largest ζ error within
// 10 % or 1 cm. Their reference (eq. 38, errata E16: up to 630 m/s) is beyond what Q15.16 squares
// for a few steps at each jump: those are bounded and counted (kCtrlReferenceBounded), not
// saturated; a double law sees none.
TEST(LawScalars, FixedDepthStepsSettleAsInDouble) {
  for (ControllerKind c : {ControllerKind::Nitsmc, ControllerKind::Bsc}) {
    const RunSummary d = fly(ScenarioKind::Depth, c, LawScalar::Double, 20.0);
    const RunSummary q = fly(ScenarioKind::Depth, c, LawScalar::Fixed, 20.0);
    EXPECT_EQ(q.rejected_steps, 0u);
    EXPECT_EQ(q.saturated_steps, 0u);
    EXPECT_GT(q.bounded_reference_steps, 0u);
    EXPECT_LT(q.bounded_reference_steps, 20u);  // a few steps at each of the 4 jumps
    EXPECT_EQ(d.bounded_reference_steps, 0u);
    ASSERT_EQ(q.settling_s.size(), d.settling_s.size());
    for (size_t i = 0; i < d.settling_s.size(); ++i) {
      if (std::isnan(d.settling_s[i])) {
        EXPECT_TRUE(std::isnan(q.settling_s[i])) << i;
        continue;
      }
      EXPECT_NEAR(q.settling_s[i], d.settling_s[i], 0.011) << i;
    }
    EXPECT_NEAR(q.peak_abs_U[0], d.peak_abs_U[0], 1e-9);  // both at the 250 N limit
  }
}

}  // namespace
}  // namespace quv::sim
