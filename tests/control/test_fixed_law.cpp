// A first instantiation of the law with Fixed<F> (issue 7 item 2 prepared, not done): the
// controller with both inner loops and the allocation compile for Q15.16 and Q10.21 from the same
// templates, and one step from a fresh controller on a helix state agrees with double's to what the
// format's resolution explains. The range work (docs/fixed_point.md, "Range table") is item 2's.
#include <gtest/gtest.h>

#include <cmath>

#include "quv/control/allocation.hpp"
#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/paper_defaults.hpp"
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
  const TrajectoryPoint<double> rd = quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0);
  TrajectoryPoint<T> ref;
  for (int i = 0; i < 3; ++i) {
    ref.pos[i] = T(rd.pos[i]);
    ref.vel[i] = T(rd.vel[i]);
    ref.acc[i] = T(rd.acc[i]);
  }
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
  // No saturation fed the demand (the +inf output limits of U2, U3 are saturated on conversion,
  // so the applied U carries kFixOverflow there: item 2 decides how a missing limit is written).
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
  const auto cast = [&](auto one) {
    using T = decltype(one);
    return quv::BacksteppingGains<T>{{T(g.c[0]), T(g.c[1]), T(g.c[2])}};
  };
  expect_agreement<16, quv::BacksteppingInnerLoop>(g, cast(Fixed<16>(0)), 0.1, 0.01);
  expect_agreement<21, quv::BacksteppingInnerLoop>(g, cast(Fixed<21>(0)), 0.004, 0.0004);
}

// The mechanism item 3 will count with, end to end through the unchanged law: a saturated input
// marks every output it fed, a NaN input is rejected as in float, and a clean input leaves none.
TEST(FixedLaw, ASaturatedInputMarksTheOutputsItFedAndANanIsRejected) {
  using Q = Fixed<16>;
  const quv::NitsmcGains<Q> g = quv::default_nitsmc_gains().cast<Q>();
  const TrajectoryPoint<double> rd = quv::builtin_trajectory(quv::BuiltinTrajectory::Helix, 100.0);
  TrajectoryPoint<Q> ref;
  for (int i = 0; i < 3; ++i) {
    ref.pos[i] = Q(rd.pos[i]);
    ref.vel[i] = Q(rd.vel[i]);
    ref.acc[i] = Q(rd.acc[i]);
  }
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

}  // namespace
