// ScalarBridge: the law in one scalar on states given in another. Its two changes of coordinates
// are checked against what they must leave unchanged (the double law, bit for bit), its bound
// against the closed form of the range it protects, and its conversions by round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quv/control/allocation_bridge.hpp"
#include "quv/control/backstepping.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/trajectories.hpp"

namespace {

using quv::ControlOutput;
using quv::Fixed;
using quv::LawFixed;
using quv::NavState;
using quv::ScalarBridge;
using quv::TrajectoryPoint;

// A state near the helix at time t, off it by a few cm, mrad and cm/s that change with t.
NavState<double> near_helix(double t) {
  const TrajectoryPoint<double> r = quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, t);
  const quv::DesiredMotion<double> d = quv::desired_motion(r, quv::default_controller_config().reference);
  const double s = std::sin(0.37 * t), c = std::cos(0.23 * t);
  return {r.pos[0] + 0.05 * s, r.pos[1] - 0.03 * c, r.pos[2] + 0.02 * s * c, d.phi_d + 0.02 * c, d.theta_d - 0.01 * s,
          0.01 * c,            -0.02 * s,           d.w_d + 0.01 * c,        0.004 * s,          -0.003 * c};
}

// In double the bridge is the plain controller: p - p_d formed before the law is the same double
// the law forms itself, and nothing is bounded. 300 steps from 100 s on, where ζ_d = 30 m.
template <template <class> class Loop> void expect_double_bridge_is_the_plain_law(const typename Loop<double>::Gains& g) {
  const quv::ControllerConfig<double> cfg = quv::default_controller_config();
  quv::TrackingController<double, Loop<double>> plain(cfg, g);
  ScalarBridge<double, Loop> bridged(cfg, g);
  for (int k = 0; k < 300; ++k) {
    const double t = 100.0 + 0.01 * k;
    const TrajectoryPoint<double> ref = quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, t);
    const ControlOutput<double> a = plain.step(near_helix(t), ref, 0.01);
    const ControlOutput<double> b = bridged.step(near_helix(t), ref, 0.01);
    ASSERT_EQ(a.flags, b.flags) << k;
    ASSERT_EQ(a.U.U1, b.U.U1) << k;
    ASSERT_EQ(a.U.U2, b.U.U2) << k;
    ASSERT_EQ(a.U.U3, b.U.U3) << k;
    ASSERT_EQ(a.error.zeta_b, b.error.zeta_b) << k;
    ASSERT_EQ(a.alpha_dot[2], b.alpha_dot[2]) << k;
  }
  EXPECT_EQ(bridged.bounded_steps(), 0u);
  EXPECT_EQ(bridged.saturated_steps(), 0u);
}

TEST(ScalarBridge, InDoubleItIsThePlainLawBitForBit) {
  expect_double_bridge_is_the_plain_law<quv::NitsmcInnerLoop>(quv::default_nitsmc_gains());
  expect_double_bridge_is_the_plain_law<quv::BacksteppingInnerLoop>(quv::default_bsc_gains());
}

// The positions' shift is what lets a fixed law fly where the absolute position is out of its
// range: 40,000 m up the helix's axis (Q15.16 ends at 32,768 m) the bridged fixed law gives what it
// gives at the same errors near the start, while the plain fixed law saturates.
TEST(ScalarBridge, FixedLawFliesBeyondTheFormatsPositionRange) {
  const quv::ControllerConfig<double> cfg = quv::default_controller_config();
  const TrajectoryPoint<double> near = quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0);
  TrajectoryPoint<double> far = near;
  far.pos[2] += 40000.0;
  NavState<double> x_near = near_helix(100.0), x_far = x_near;
  x_far.zeta += 40000.0;
  ScalarBridge<LawFixed, quv::NitsmcInnerLoop> a(cfg, quv::default_nitsmc_gains()), b(cfg, quv::default_nitsmc_gains());
  const ControlOutput<double> on_near = a.step(x_near, near, 0.01);
  const ControlOutput<double> on_far = b.step(x_far, far, 0.01);
  EXPECT_EQ(on_far.flags & quv::kCtrlSaturated, 0u);
  EXPECT_EQ(on_near.U.U1, on_far.U.U1);  // 40,000 m is exact in double: the same differences
  EXPECT_EQ(on_near.U.U3, on_far.U.U3);

  quv::TrackingController<LawFixed, quv::NitsmcInnerLoop<LawFixed>> plain(cfg.cast<LawFixed>(),
                                                                           quv::default_nitsmc_gains().cast<LawFixed>());
  const ControlOutput<LawFixed> raw = plain.step(quv::convert<LawFixed>(x_far), quv::convert<LawFixed>(far), LawFixed(0.01));
  EXPECT_NE(raw.flags & quv::kCtrlSaturated, 0u);
  EXPECT_EQ(plain.saturated_steps(), 1u);
}

// The bound keeps |v|² of three components and the products of desired_motion under a quarter of
// the format's range: 3 v_max² = max/4 and a_max = max/4, here in closed form for Q15.16.
TEST(ScalarBridge, ReferenceRangeOfQ15_16) {
  const double max = Fixed<16>::max().to_double();  // 32768 - 2^-16
  EXPECT_NEAR(quv::ReferenceRange<Fixed<16>>::max_speed(), std::sqrt(max / 12.0), 1e-12);
  EXPECT_NEAR(quv::ReferenceRange<Fixed<16>>::max_speed(), 52.26, 0.01);
  EXPECT_EQ(quv::ReferenceRange<Fixed<16>>::max_accel(), max / 4.0);
  EXPECT_TRUE(std::isinf(quv::ReferenceRange<double>::max_speed()));
  EXPECT_TRUE(std::isinf(quv::ReferenceRange<float>::max_accel()));
}

// The depth steps' reference (eq. 38 with k = 100: ζ̇_d up to 630 m/s, ζ̈_d up to 96,000 m/s²) is
// bounded and flagged for a fixed law, and the law then sees no saturation; a double law sees the
// reference as it is.
TEST(ScalarBridge, DepthStepReferenceIsBoundedAndFlaggedForFixedOnly) {
  const quv::ControllerConfig<double> cfg = quv::default_controller_config();
  ScalarBridge<LawFixed, quv::NitsmcInnerLoop> fixed(cfg, quv::default_nitsmc_gains());
  ScalarBridge<double, quv::NitsmcInnerLoop> dbl(cfg, quv::default_nitsmc_gains());
  TrajectoryPoint<double> ref{};
  ref.vel[2] = 630.0;
  ref.acc[2] = -96000.0;
  NavState<double> x{};
  const ControlOutput<double> f = fixed.step(x, ref, 0.01);
  const ControlOutput<double> d = dbl.step(x, ref, 0.01);
  EXPECT_TRUE(f.ok());
  EXPECT_NE(f.flags & quv::kCtrlReferenceBounded, 0u);
  EXPECT_EQ(f.flags & quv::kCtrlSaturated, 0u);
  EXPECT_EQ(fixed.bounded_steps(), 1u);
  EXPECT_NEAR(f.desired.w_d, quv::ReferenceRange<LawFixed>::max_speed(), 1e-4);
  EXPECT_EQ(d.flags & quv::kCtrlReferenceBounded, 0u);
  EXPECT_EQ(d.desired.w_d, 630.0);
  EXPECT_EQ(dbl.bounded_steps(), 0u);
  // A NaN is not bounded into a number: the law rejects it, as without the bridge.
  ref.acc[0] = std::nan("");
  EXPECT_FALSE(fixed.step(x, ref, 0.01).ok());
  fixed.reset();
  EXPECT_EQ(fixed.bounded_steps(), 0u);
}

// step_command() is step() read back only as far as the flight controller uses it: the same wrench,
// demand and flags, in fixed point from a twin bridge and in float from the plain law.
TEST(ScalarBridge, StepCommandIsTheStepsWrenchDemandAndFlags) {
  const quv::ControllerConfig<float> cfg = quv::default_controller_config().cast<float>();
  const quv::NitsmcGains<float> g = quv::default_nitsmc_gains().cast<float>();
  ScalarBridge<LawFixed, quv::NitsmcInnerLoop> full(cfg, g), command(cfg, g);
  ScalarBridge<float, quv::NitsmcInnerLoop> plain_full(cfg, g), plain_command(cfg, g);
  for (int k = 0; k < 200; ++k) {
    const double t = 50.0 + 0.01 * k;
    const NavState<float> x = quv::convert<float>(near_helix(t));
    TrajectoryPoint<float> ref = quv::convert<float>(quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, t));
    if (k == 100) ref.vel[2] = 700.0f;  // one bounded step
    const ControlOutput<float> a = full.step(x, ref, 0.01f);
    const quv::ControlCommand<float> b = command.step_command(x, ref, 0.01f);
    ASSERT_EQ(a.flags, b.flags) << k;
    ASSERT_EQ(a.ok(), b.ok()) << k;
    ASSERT_EQ(a.U.U1, b.U.U1) << k;
    ASSERT_EQ(a.U.U3, b.U.U3) << k;
    ASSERT_EQ(a.U_demand.U2, b.U_demand.U2) << k;
    const ControlOutput<float> c = plain_full.step(x, ref, 0.01f);
    const quv::ControlCommand<float> d = plain_command.step_command(x, ref, 0.01f);
    ASSERT_EQ(c.flags, d.flags) << k;
    ASSERT_EQ(c.U.U2, d.U.U2) << k;
  }
  EXPECT_EQ(command.bounded_steps(), 1u);
  EXPECT_EQ(full.bounded_steps(), 1u);
}

// convert() keeps every field: double -> float -> double gives each value rounded to float.
TEST(ScalarBridge, ConvertKeepsEveryField) {
  quv::DesiredMotion<double> d{};
  double* f[] = {&d.w_d, &d.phi_d, &d.theta_d, &d.sphi_d, &d.cphi_d, &d.stheta_d,
                 &d.ctheta_d, &d.ttheta_d, &d.phi_d_dot, &d.theta_d_dot, &d.p_d, &d.q_d};
  for (int i = 0; i < 12; ++i) *f[i] = 0.1 * (i + 1) + 1e-9;
  d.flags = 5;
  const quv::DesiredMotion<double> back = quv::convert<double>(quv::convert<float>(d));
  const double* b[] = {&back.w_d, &back.phi_d, &back.theta_d, &back.sphi_d, &back.cphi_d, &back.stheta_d,
                       &back.ctheta_d, &back.ttheta_d, &back.phi_d_dot, &back.theta_d_dot, &back.p_d, &back.q_d};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(*b[i], double(float(*f[i]))) << i;
  EXPECT_EQ(back.flags, 5u);
  const NavState<double> x = near_helix(3.0);
  const NavState<double> xb = quv::convert<double>(quv::convert<LawFixed>(x));
  EXPECT_NEAR(xb.q, x.q, 0.5 / 65536.0);
  EXPECT_NEAR(xb.zeta, x.zeta, 0.5 / 65536.0);
}

// The allocation in top-speed units (allocation_bridge.hpp) is the SI allocation: in double the
// speeds agree to rounding, and AllocationIn<double> is allocate() itself.
TEST(AllocationIn, TopSpeedUnitsAreAChangeOfUnitsOnly) {
  const quv::ThrusterParams<double> p = quv::default_thrusters();
  const quv::ThrusterParams<double> n = quv::in_top_speed_units(p);
  EXPECT_EQ(n.omega_max, 1.0);
  EXPECT_NEAR(n.C_T_fwd, 6.7 * 9.80665, 1e-9);  // the largest forward thrust, N
  EXPECT_NEAR(n.C_Q, 1.10, 1e-12);
  const quv::AllocationIn<double> in_double(p);
  for (double u1 : {-150.0, -20.0, 0.0, 35.0, 180.0, 300.0})
    for (double u2 : {-30.0, -4.0, 0.0, 2.5, 40.0})
      for (double u3 : {-12.0, 0.0, 7.0}) {
        const quv::Wrench<double> w{u1, u2, u3};
        const quv::AllocationResult<double> si = quv::allocate(w, p), top = quv::allocate(w, n);
        const quv::AllocationResult<double> same = in_double(w);
        ASSERT_EQ(si.flags, top.flags);
        ASSERT_EQ(si.flags, same.flags);
        for (int i = 0; i < 4; ++i) {
          EXPECT_NEAR(top.omega[i] * p.omega_max, si.omega[i], 1e-9 * p.omega_max);
          EXPECT_EQ(same.omega[i], si.omega[i]);
        }
      }
}

// In Q15.16 the speeds ω̂ come out within a few LSB, except near zero thrust, where ω̂ = sqrt(x̂)
// turns a few LSB of x̂ into sqrt(2^-15) = 0.0055 of Ω_max (2.3 rad/s): the test holds the speeds
// to the square root's Hölder bound from the thrusts. The thrusts are recomputed from the rounded
// speeds and each is held within what the ESC can tell apart anyway: one RawCommand step at full thrust,
// 2 F / 8191 = 0.016 N (measured: 0.009 N, 4.5 LSB of ω̂). U1 sums four, U3 four times d = 0.21 m.
// Saturating demands give the same flags and the same cut sides; so do yaw demands, the yaw
// channel being given up first (yaw_allocation.hpp).
TEST(AllocationIn, FixedPointAllocatesAsDouble) {
  const quv::ThrusterParams<double> p = quv::default_thrusters();
  const quv::AllocationIn<LawFixed> in_fixed(p);
  int n = 0;
  for (double N_d : {0.0, 1.5, -3.0})
  for (double u1 = -220.0; u1 <= 280.0; u1 += 23.0)
    for (double u2 = -45.0; u2 <= 45.0; u2 += 6.5)
      for (double u3 = -40.0; u3 <= 40.0; u3 += 9.0) {
        const quv::Wrench<double> w{u1, u2, u3};
        const quv::AllocationResult<double> d = quv::allocate(w, N_d, p), q = in_fixed(w, N_d);
        ASSERT_EQ(q.flags & quv::kAllocScalarSaturated, 0u) << u1 << " " << u2 << " " << u3;
        ASSERT_EQ(q.flags, d.flags) << u1 << " " << u2 << " " << u3;
        EXPECT_EQ(q.limited.U1, d.limited.U1);
        // With a yaw demand the pairs' levels split by N_d/(2 C_Q), one rounding more on each
        // pair's search: two steps (measured 0.017 N).
        const double raw_step_N = (N_d == 0.0 ? 1.0 : 2.0) * 2.0 * p.max_forward_thrust() / p.raw_max;
        for (int i = 0; i < 4; ++i) {
          EXPECT_NEAR(q.thrust[i], d.thrust[i], raw_step_N) << i;
          // |sqrt a - sqrt b| <= sqrt|a - b|: the speed follows from the thrust, plus its rounding.
          const double dx = std::fabs(q.thrust[i] - d.thrust[i]) / p.max_reverse_thrust();
          EXPECT_LE(std::fabs(q.omega[i] - d.omega[i]) / p.omega_max, std::sqrt(dx) + 2.0 / 65536.0) << i;
        }
        EXPECT_NEAR(q.achieved.U1, d.achieved.U1, 4 * raw_step_N);
        EXPECT_NEAR(q.achieved.U3, d.achieved.U3, 4 * p.lever() * raw_step_N);
        EXPECT_NEAR(q.yaw_Nm, d.yaw_Nm, 4 * (p.C_Q / p.C_T_rev) * raw_step_N);
        ++n;
      }
  EXPECT_GT(n, 6000);
}

}  // namespace
