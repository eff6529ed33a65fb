// Free yaw (issue 10, item 1): four T200s whose reaction torques are off by ±10 % spin the vehicle
// when nothing holds its heading, and the heading loop (docs/control.md, "Heading hold") holds it.
// 800 s runs, thrusters (allocation, ESC quantisation, motor lag), NITSMC, the paper's outer law.
//
// The bound on |ψ| is the one docs/control.md derives: with the controller's model exact, the
// yaw-rate error obeys ė_r = −k_r e_r + ΔN/M_r − ṙ_d and ψ̇ = −k_ψ e_ψ + e_r cφ/cθ, so
//   |e_ψ| ≤ (ΔN_max/M_r + max|ṙ_d|) / (k_r k_ψ cθ_max).
// ΔN_max: 10 % of the largest reaction torque all four propellers can make, 0.1 · 4 C_Q Ω_max²
// = 0.44 N m; max|ṙ_d| ≤ 0.07 rad/s² (the largest |ṙ| measured, at the start of the aggressive
// curve, where thrust saturates); M_r = I_z − N_ṙ = 8.33 kg m²; k_r = 5, k_ψ = 1 /s; cθ ≥ cos 0.65.
// That is 0.031 rad. Measured: 0.0025 rad (helix), 0.0073 rad (aggressive), both in the first 2 s;
// after 10 s 0.0009 and 0.0013 rad.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "quv/sim/metrics.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {
namespace {

struct YawRun {
  RunSummary sum;
  double band[3];  // max |error| after 100 s, ξ, η, ζ
};

YawRun fly(ScenarioKind s, bool yaw_free, bool heading, const std::array<double, 4>& cq) {
  SimParams p;
  p.C_Q_mismatch = cq;
  p.heading_hold = heading;
  RunConfig cfg;
  cfg.scenario = s;
  cfg.dt_s = 0.01;
  cfg.duration_s = 800;
  cfg.actuators = ActuatorKind::Thrusters;
  cfg.yaw_free = yaw_free;
  const RunResult r = run_closed_loop(cfg, p);
  EXPECT_FALSE(r.diverged());
  YawRun out{summarize(s, r), {}};
  for (int i = 0; i < 3; ++i)
    out.band[i] = std::max(std::fabs(out.sum.error_band_after_100s[i].min), std::fabs(out.sum.error_band_after_100s[i].max));
  return out;
}

constexpr std::array<double, 4> kMatched{1, 1, 1, 1};
// Clockwise propellers (M1, M3) 10 % weak, counter-clockwise 10 % strong, and the reverse.
constexpr std::array<double, 4> kCwWeak{0.9, 1.1, 0.9, 1.1};
constexpr std::array<double, 4> kCwStrong{1.1, 0.9, 1.1, 0.9};

double bound_rad() {
  const ThrusterParams<double> t = t200_thrusters();
  const VehicleParams<double> v = paper_vehicle();
  const double dN = 0.1 * 4 * t.C_Q * t.omega_max * t.omega_max;
  return (dN / (v.I_z - v.N_rdot) + 0.07) / (5.0 * 1.0 * std::cos(0.65));
}

TEST(FreeYaw, HeldYawIsTheDefaultAndUnchanged) {
  // A yaw-held run does not see the mismatch at all: the same samples to the bit.
  SimParams a, b;
  b.C_Q_mismatch = kCwWeak;
  b.heading_hold = true;  // acts only on a free yaw
  RunConfig cfg;
  cfg.dt_s = 0.01;
  cfg.duration_s = 50;
  cfg.actuators = ActuatorKind::Thrusters;
  const RunResult ra = run_closed_loop(cfg, a), rb = run_closed_loop(cfg, b);
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  for (size_t k = 0; k < ra.samples.size(); ++k) {
    ASSERT_EQ(ra.samples[k].nav.xi, rb.samples[k].nav.xi) << k;
    ASSERT_EQ(ra.samples[k].U.U1, rb.samples[k].U.U1) << k;
    ASSERT_EQ(rb.samples[k].psi, 0.0);
  }
}

TEST(FreeYaw, MismatchSpinsTheVehicleWithoutTheHeadingLoop) {
  const YawRun held = fly(ScenarioKind::Helix, false, false, kMatched);
  const YawRun spun = fly(ScenarioKind::Helix, true, false, kCwWeak);
  std::printf("helix, C_Q (0.9, 1.1, 0.9, 1.1), no heading loop: max |psi| %.3f rad, bands %.3f %.3f %.3f m\n",
              spun.sum.psi_abs_max, spun.band[0], spun.band[1], spun.band[2]);
  EXPECT_GT(spun.sum.psi_abs_max, 0.5);  // measured 0.71 rad, still drifting at 800 s
  EXPECT_GT(spun.band[0], 5 * held.band[0]);  // the paper's law assumes ψ = 0: 1.8 m against 0.2 m
}

TEST(FreeYaw, HeadingLoopHoldsPsiAndTheBands) {
  const double bound = bound_rad();
  EXPECT_NEAR(bound, 0.0309, 5e-4);
  for (ScenarioKind s : {ScenarioKind::Helix, ScenarioKind::Aggressive}) {
    const YawRun held = fly(s, false, false, kMatched);
    for (const auto& cq : {kMatched, kCwWeak, kCwStrong}) {
      const YawRun y = fly(s, true, true, cq);
      std::printf("%s C_Q (%.1f, %.1f, %.1f, %.1f), heading loop: max |psi| %.4f rad (after 100 s %.4f), bands %.3f %.3f "
                  "%.3f m (held %.3f %.3f %.3f)\n",
                  scenario_name(s), cq[0], cq[1], cq[2], cq[3], y.sum.psi_abs_max, y.sum.psi_abs_max_after_100s,
                  y.band[0], y.band[1], y.band[2], held.band[0], held.band[1], held.band[2]);
      EXPECT_LT(y.sum.psi_abs_max, bound);
      for (int i = 0; i < 3; ++i) EXPECT_LT(y.band[i], 1.10 * held.band[i]) << "axis " << i;
    }
  }
}

}  // namespace
}  // namespace quv::sim
