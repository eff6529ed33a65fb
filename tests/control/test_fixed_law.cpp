// The law instantiated with Fixed<F>: the controller with both inner loops and the allocation compile
// for Q15.16 and Q10.21 from the same templates; one step from a fresh controller on a helix state
// agrees with double's to what the format's resolution explains; saturations are counted (issue 7
// item 3); the integral and a missing limit keep the rearrangements of docs/fixed_point.md.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "quv/control/allocation.hpp"
#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/trajectories.hpp"

namespace quv {
// Compiled whole, as control/src/instantiate.cpp does for float and double.
template class TrackingController<Fixed<16>, NitsmcInnerLoop<Fixed<16>>>;
template class TrackingController<Fixed<16>, BacksteppingInnerLoop<Fixed<16>>>;
template class TrackingController<Fixed<21>, NitsmcInnerLoop<Fixed<21>>>;
template class TrackingController<Fixed<21>, BacksteppingInnerLoop<Fixed<21>>>;
template AllocationResult<Fixed<16>> allocate(const Wrench<Fixed<16>>&, const ThrusterParams<Fixed<16>>&);
}  // namespace quv

namespace {

using quv::ControlOutput;
using quv::Fixed;
using quv::NavState;
using quv::TrajectoryPoint;

// 100 s into the helix, a few cm, a few hundredths of a radian and a few cm/s off the reference
// (the desired attitude and speed from the double reference).
template <class T> NavState<T> helix_state() {
  const TrajectoryPoint<double> r = quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0);
  const quv::DesiredMotion<double> d = quv::desired_motion(r, quv::default_controller_config().reference);
  return {T(r.pos[0] + 0.05), T(r.pos[1] - 0.03), T(r.pos[2] + 0.02), T(d.phi_d + 0.02), T(d.theta_d - 0.01),
          T(0.01),            T(-0.02),           T(d.w_d + 0.01),    T(0.004),           T(-0.003)};
}

template <class T, template <class> class Loop> ControlOutput<T> first_step(const typename Loop<T>::Gains& g) {
  quv::TrackingController<T, Loop<T>> c(quv::default_controller_config().cast<T>(), g);
  // The double reference, rounded: builtin_trajectory<Fixed<16>> is another trajectory, its
  // omega = 0.01 rad/s being raw 655 (-0.055 %, 5 mm of phase at 100 s; docs/fixed_point.md).
  const TrajectoryPoint<T> ref = quv::convert<T>(quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0));
  return c.step(helix_state<T>(), ref, T(0.01));
}

template <int F, template <class> class Loop> void expect_agreement(const typename Loop<double>::Gains& gd,
                                                                    const typename Loop<Fixed<F>>::Gains& gq,
                                                                    double tol_N, double tol_Nm) {
  const ControlOutput<double> d = first_step<double, Loop>(gd);
  const ControlOutput<Fixed<F>> q = first_step<Fixed<F>, Loop>(gq);
  ASSERT_TRUE(d.ok());
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q.flags, d.flags);
  // No saturation fed the demand.
  EXPECT_EQ(q.U_demand.U1.flags() | q.U_demand.U2.flags() | q.U_demand.U3.flags(), 0);
  EXPECT_NEAR(q.U_demand.U1.to_double(), d.U_demand.U1, tol_N);
  EXPECT_NEAR(q.U_demand.U2.to_double(), d.U_demand.U2, tol_Nm);
  EXPECT_NEAR(q.U_demand.U3.to_double(), d.U_demand.U3, tol_Nm);
}

// The tolerances: the inputs round to 1/2 LSB, and the reference's small terms are coarse in
// Q15.16 (xi'' = 8.4e-4 m/s^2 is 55 LSB, 1 % resolution, and feeds theta_d', q_d, alpha_q). NITSMC
// multiplies an e2 error by inertia beta (b/a) (5/7) |e2|^(-2/7): for pitch at e2 = 0.022 rad/s,
// 8.33 * 10 * 0.78 * 0.71 * 2.98 = 140 N m per rad/s, so 1e-4 rad/s of e2 is 0.014 N m (seen: 0.013).
// Q10.21 has 32 times the resolution.
TEST(FixedLaw, NitsmcFirstStepAgreesWithDouble) {
  const quv::NitsmcGains<double> g = quv::default_nitsmc_gains();
  expect_agreement<16, quv::NitsmcInnerLoop>(g, g.cast<Fixed<16>>(), 0.1, 0.03);
  expect_agreement<21, quv::NitsmcInnerLoop>(g, g.cast<Fixed<21>>(), 0.004, 0.001);
}

TEST(FixedLaw, BacksteppingFirstStepAgreesWithDouble) {
  const quv::BacksteppingGains<double> g = quv::default_bsc_gains();
  expect_agreement<16, quv::BacksteppingInnerLoop>(g, g.cast<Fixed<16>>(), 0.1, 0.01);
  expect_agreement<21, quv::BacksteppingInnerLoop>(g, g.cast<Fixed<21>>(), 0.004, 0.0004);
}

// The mechanism item 3 will count with, end to end through the unchanged law: a saturated input
// marks every output it fed, a NaN input is rejected as in float, and a clean input leaves none.
TEST(FixedLaw, ASaturatedInputMarksTheOutputsItFedAndANanIsRejected) {
  using Q = Fixed<16>;
  const quv::NitsmcGains<Q> g = quv::default_nitsmc_gains().cast<Q>();
  const TrajectoryPoint<Q> ref = quv::convert<Q>(quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0));
  {
    quv::TrackingController<Q, quv::NitsmcInnerLoop<Q>> law(quv::default_controller_config().cast<Q>(), g);
    NavState<Q> x = helix_state<Q>();
    x.zeta = Q(1e6);  // beyond Q15.16's 32768: max with kFixOverflow
    ASSERT_EQ(x.zeta.flags(), quv::kFixOverflow);
    const ControlOutput<Q> out = law.step(x, ref, Q(0.01));
    EXPECT_TRUE(out.ok());  // a saturation is finite: counted, not rejected
    // zeta enters the position error, hence alpha_w (k1 zeta_b) and alpha_p; U1 and U2 carry it.
    EXPECT_EQ(out.U_demand.U1.flags() & quv::kFixOverflow, quv::kFixOverflow);
    EXPECT_EQ(out.U_demand.U2.flags() & quv::kFixOverflow, quv::kFixOverflow);
    EXPECT_EQ(out.error.zeta_b.flags() & quv::kFixOverflow, quv::kFixOverflow);
    EXPECT_EQ(out.desired.w_d.flags(), 0);  // the reference did not see the state
  }
  {
    quv::TrackingController<Q, quv::NitsmcInnerLoop<Q>> law(quv::default_controller_config().cast<Q>(), g);
    NavState<Q> x = helix_state<Q>();
    x.theta = Q(std::nan(""));
    const ControlOutput<Q> out = law.step(x, ref, Q(0.01));
    EXPECT_FALSE(out.ok());
    EXPECT_NE(out.flags & quv::kCtrlInvalidState, 0u);
    EXPECT_EQ(out.U.U1.raw(), 0);
  }
}

// Issue 7 item 3: a saturation is counted on every step it feeds, and then forgotten. Step 1 has
// the state and the reference both beyond Q15.16's 32,768 m, so both saturate to the largest value:
// their difference is 0 (harmless), but flagged, and it feeds step 1's demand, and step 2's through the
// integral of step 1's e2 (taken at the start of step 2). The integral's flag is cleared once
// counted, so step 3 is clean.
TEST(FixedLaw, ASaturationIsCountedOnTheStepsItFedThenForgotten) {
  using Q = Fixed<16>;
  TrajectoryPoint<double> rd = quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0);
  const TrajectoryPoint<Q> ref = quv::convert<Q>(rd);
  rd.pos[2] = 40000.0;
  const TrajectoryPoint<Q> far_ref = quv::convert<Q>(rd);
  quv::TrackingController<Q, quv::NitsmcInnerLoop<Q>> law(quv::default_controller_config().cast<Q>(),
                                                           quv::default_nitsmc_gains().cast<Q>());
  NavState<Q> x = helix_state<Q>();
  x.zeta = Q(40000.02);
  const ControlOutput<Q> s1 = law.step(x, far_ref, Q(0.01));
  EXPECT_TRUE(s1.ok());
  EXPECT_NE(s1.flags & quv::kCtrlSaturated, 0u);
  EXPECT_TRUE(quv::sm::saturated(s1.U_demand.U1));
  EXPECT_EQ(law.saturated_steps(), 1u);
  const ControlOutput<Q> s2 = law.step(helix_state<Q>(), ref, Q(0.01));
  EXPECT_NE(s2.flags & quv::kCtrlSaturated, 0u);
  EXPECT_EQ(law.saturated_steps(), 2u);
  const ControlOutput<Q> s3 = law.step(helix_state<Q>(), ref, Q(0.01));
  EXPECT_EQ(s3.flags & quv::kCtrlSaturated, 0u);
  EXPECT_FALSE(quv::sm::saturated(s3.U_demand.U1) || quv::sm::saturated(s3.U_demand.U2) ||
               quv::sm::saturated(s3.U_demand.U3));
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(quv::sm::saturated(law.inner().integral(i))) << i;
  EXPECT_EQ(law.saturated_steps(), 2u);
  law.reset();
  EXPECT_EQ(law.saturated_steps(), 0u);
}

// In floating point nothing is counted, whatever the input: an overflow is an infinity, rejected.
TEST(FixedLaw, FloatingPointNeverCountsASaturation) {
  quv::TrackingController<float, quv::NitsmcInnerLoop<float>> law(quv::default_controller_config().cast<float>(),
                                                                   quv::default_nitsmc_gains().cast<float>());
  NavState<float> x = helix_state<float>();
  x.zeta = 1e30f;
  const TrajectoryPoint<float> ref = quv::convert<float>(quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(law.step(x, ref, 0.01f).flags & quv::kCtrlSaturated, 0u);
  EXPECT_EQ(law.saturated_steps(), 0u);
  EXPECT_FALSE(quv::sm::saturated(1e38f * 10.0f));
}

// The NITSMC integral sums in IntegralOf<Q15.16> = Q5.26. Steps of e2 dt = 7 LSB x 0.01 s are
// 0.07 LSB of Q15.16, which a Q15.16 sum would round to nothing; in Q5.26 each is 71.6 LSB, rounded
// to 72, so 1,000 of them sum to within 0.6 % of the exact 1000 * 7 * 655 / 2^32.
TEST(FixedLaw, TheIntegralKeepsStepsBelowTheFormatsLsb) {
  using Q = Fixed<16>;
  static_assert(std::is_same<quv::sm::IntegralOf<Q>::type, Fixed<26>>::value, "Q5.26");
  static_assert(std::is_same<quv::sm::IntegralOf<Fixed<21>>::type, Fixed<29>>::value, "capped at Q2.29");
  static_assert(std::is_same<quv::sm::IntegralOf<double>::type, double>::value, "floating point sums in itself");
  quv::NitsmcInnerLoop<Q> loop(quv::default_nitsmc_gains().cast<Q>());
  const Q e2[3] = {Q::from_raw(7), Q::from_raw(-7), Q(0)};
  const int no_windup[3] = {0, 0, 0};
  for (int k = 0; k < 1000; ++k) loop.integrate(e2, Q(0.01), no_windup);
  const double exact = 1000.0 * 7.0 * 655.0 / 4294967296.0;  // dt = 0.01 is raw 655 in Q15.16
  EXPECT_NEAR(loop.integral(0).to_double(), exact, 0.006 * exact);
  EXPECT_EQ(loop.integral(1).raw(), -loop.integral(0).raw());  // odd to the last bit
  EXPECT_EQ(loop.integral(2).raw(), 0);
  EXPECT_EQ(Q::from_raw(7) * Q(0.01), Q(0));  // what a Q15.16 sum would have added
}

// A missing output limit (+inf) is the format's largest value, unflagged: U2, U3 of a clean step
// carry no flag (a flagged limit would mark every output as saturated).
TEST(FixedLaw, NoLimitIsTheLargestValueUnflagged) {
  using Q = Fixed<16>;
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(quv::sm::limit_cast<Q>(inf), Q::max());
  EXPECT_EQ(quv::sm::limit_cast<Q>(inf).flags(), 0);
  EXPECT_EQ(quv::sm::limit_cast<Q>(-inf), Q::lowest());
  EXPECT_EQ(quv::sm::limit_cast<Q>(1e9).flags(), 0);
  EXPECT_EQ(quv::sm::limit_cast<Q>(250.0), Q(250));
  EXPECT_EQ(quv::sm::limit_cast<double>(inf), inf);
  const quv::ControllerConfig<Q> cfg = quv::default_controller_config().cast<Q>();
  EXPECT_EQ(cfg.output_limit.U2.flags(), 0);
  EXPECT_EQ(cfg.output_limit.U1, Q(250));
  const ControlOutput<Q> out = first_step<Q, quv::NitsmcInnerLoop>(quv::default_nitsmc_gains().cast<Q>());
  EXPECT_EQ(out.U.U2.flags() | out.U.U3.flags(), 0);
  EXPECT_EQ(out.flags & quv::kCtrlSaturated, 0u);
}

// desired_motion forms no product of a velocity with an acceleration (docs/fixed_point.md,
// rearrangement 5): a reference of 20, 5, 30 m/s and 900, -400, 1200 m/s² had ζ̇ζ̈ = 36,000 in
// the E7 numerator as printed, beyond Q15.16's 32,768. Rewritten with the direction (ξ̇, ζ̇)/ρ and
// ρ̇, every intermediate stays below 2,200. The tolerance: the direction's components are rounded
// to 1/2 LSB, the accelerations multiply that, and the rates divide it by ρ = 36 m/s:
// (|ξ̈| + |ζ̈|)/2 /ρ = 29 LSB, plus a few for the other roundings.
TEST(FixedLaw, DesiredMotionOfAFastReferenceDoesNotOverflow) {
  using Q = Fixed<16>;
  TrajectoryPoint<double> rd{};
  const double vel[3] = {20.0, 5.0, 30.0}, acc[3] = {900.0, -400.0, 1200.0};
  for (int i = 0; i < 3; ++i) {
    rd.vel[i] = vel[i];
    rd.acc[i] = acc[i];
  }
  const auto lim = quv::default_controller_config().reference;
  const quv::DesiredMotion<double> d = quv::desired_motion(rd, lim);
  const quv::DesiredMotion<Q> q = quv::desired_motion(quv::convert<Q>(rd), quv::ReferenceLimits<Q>{Q(lim.min_planar_speed), Q(lim.max_tilt)});
  ASSERT_EQ(q.flags, d.flags);
  const Q got[] = {q.w_d, q.phi_d, q.theta_d, q.phi_d_dot, q.theta_d_dot, q.p_d, q.q_d};
  const double want[] = {d.w_d, d.phi_d, d.theta_d, d.phi_d_dot, d.theta_d_dot, d.p_d, d.q_d};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(got[i].flags(), 0) << i;
    EXPECT_NEAR(got[i].to_double(), want[i], 34.0 / 65536.0) << i;
  }
  EXPECT_GT(std::fabs(d.theta_d_dot), 1.0);  // a rate the test can see
}

}  // namespace
