// Unit tests of TrackingController (both inner loops, double and float): input rejection without
// side effects, output limiting with anti-windup, report_saturation, and float-vs-double agreement.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "quv/control/controller.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/sim/plant.hpp"
#include "quv/sim/rk4.hpp"

namespace {

using quv::BacksteppingInnerLoop;
using quv::ControlOutput;
using quv::ControllerConfig;
using quv::NavState;
using quv::NitsmcInnerLoop;
using quv::TrackingController;
using quv::TrajectoryPoint;
using quv::Wrench;

template <class T> ControllerConfig<T> config() {
  const ControllerConfig<double> d = quv::default_controller_config();
  ControllerConfig<T> c{};
  c.model = d.model.template cast<T>();
  c.outer = {T(d.outer.k1), T(d.outer.k2), T(d.outer.k3), T(d.outer.max_travel_speed)};
  c.reference = {T(d.reference.min_planar_speed), T(d.reference.max_tilt)};
  c.filter_tau_s = T(d.filter_tau_s);
  c.output_limit = {T(d.output_limit.U1), T(d.output_limit.U2), T(d.output_limit.U3)};
  c.max_attitude = T(d.max_attitude);
  return c;
}

// The default configuration without any output limit.
template <class T> ControllerConfig<T> unlimited_config() {
  ControllerConfig<T> c = config<T>();
  c.output_limit = {std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(),
                    std::numeric_limits<T>::infinity()};
  return c;
}

template <class T> quv::NitsmcGains<T> gains_for(quv::NitsmcGains<T>*) {
  const quv::NitsmcGains<double> d = quv::default_nitsmc_gains();
  quv::NitsmcGains<T> g{};
  for (int i = 0; i < 3; ++i)
    g.ch[i] = {T(d.ch[i].beta), T(d.ch[i].a), T(d.ch[i].b), T(d.ch[i].h), T(d.ch[i].boundary)};
  return g;
}
template <class T> quv::BacksteppingGains<T> gains_for(quv::BacksteppingGains<T>*) {
  const quv::BacksteppingGains<double> d = quv::default_bsc_gains();
  return {{T(d.c[0]), T(d.c[1]), T(d.c[2])}};
}

template <class T, class Inner> struct Combo {
  using Scalar = T;
  using Loop = Inner;
  using Ctl = TrackingController<T, Inner>;
  static typename Inner::Gains gains() { return gains_for<T>(static_cast<typename Inner::Gains*>(nullptr)); }
  static Ctl make(const ControllerConfig<T>& c = config<T>()) { return Ctl(c, gains()); }
};

template <class T> TrajectoryPoint<T> helix(double t) {
  const double s = std::sin(0.01 * t), c = std::cos(0.01 * t);
  return {{T(10 * s), T(10 * c), T(0.3 * t)}, {T(0.1 * c), T(-0.1 * s), T(0.3)}, {T(-0.001 * s), T(-0.001 * c), T(0)}};
}

// A deterministic, slightly perturbed state near the helix at step k (not a plant: just varied inputs).
template <class T> NavState<T> near_helix(int k) {
  const double t = 0.01 * k;
  const TrajectoryPoint<T> r = helix<T>(t);
  return {T(r.pos[0] + 0.3 + 0.01 * std::sin(k)), T(r.pos[1] - 0.2), T(r.pos[2] + 0.1 * std::cos(0.3 * k)),
          T(0.05 + 0.01 * std::sin(0.7 * k)),     T(0.3),           T(0.02),
          T(-0.01),                                T(0.25 + 0.01 * k), T(0.01),
          T(-0.02)};
}

// Exactly on the helix at time t with the desired attitude, no sideslip or rates, and heave speed w:
// then α_w = w_d ≈ 0.316 m/s, so w = 0 gives e_w2 < 0 (U1 demand > 0) and w = 2.5 gives e_w2 > 0.
template <class T> NavState<T> on_helix(double t, T w) {
  const TrajectoryPoint<T> r = helix<T>(t);
  const quv::DesiredMotion<T> d = quv::desired_motion(r, quv::default_reference_limits<T>());
  return {r.pos[0], r.pos[1], r.pos[2], d.phi_d, d.theta_d, T(0), T(0), w, T(0), T(0)};
}

constexpr double kDt = 0.01;

template <class Ctl> struct HasIntegral : std::false_type {};
template <class T> struct HasIntegral<TrackingController<T, NitsmcInnerLoop<T>>> : std::true_type {};

// Bit-for-bit equality of everything a step returns, plus the NITSMC integral.
template <class Ctl, class T>
void expect_same(const Ctl& a, const ControlOutput<T>& oa, const Ctl& b, const ControlOutput<T>& ob, int step) {
  EXPECT_EQ(oa.flags, ob.flags) << "step " << step;
  EXPECT_EQ(oa.U.U1, ob.U.U1) << "step " << step;
  EXPECT_EQ(oa.U.U2, ob.U.U2) << "step " << step;
  EXPECT_EQ(oa.U.U3, ob.U.U3) << "step " << step;
  EXPECT_EQ(oa.U_demand.U1, ob.U_demand.U1) << "step " << step;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(oa.alpha_dot[i], ob.alpha_dot[i]) << "step " << step << " ch " << i;
  if constexpr (HasIntegral<Ctl>::value) {
    for (int i = 0; i < 3; ++i) EXPECT_EQ(a.inner().integral(i), b.inner().integral(i)) << "step " << step;
  }
}

template <class T> void expect_zero_wrench(const ControlOutput<T>& o) {
  EXPECT_EQ(o.U.U1, T(0));
  EXPECT_EQ(o.U.U2, T(0));
  EXPECT_EQ(o.U.U3, T(0));
  EXPECT_EQ(o.U_demand.U1, T(0));
  EXPECT_FALSE(o.ok());
}

template <class C> class ControllerTyped : public ::testing::Test {};
using Combos = ::testing::Types<Combo<double, NitsmcInnerLoop<double>>, Combo<double, BacksteppingInnerLoop<double>>,
                                Combo<float, NitsmcInnerLoop<float>>, Combo<float, BacksteppingInnerLoop<float>>>;
TYPED_TEST_SUITE(ControllerTyped, Combos);

// Runs a and b through steps 0..4, gives a alone the bad call, then both steps 5..9, comparing bit for bit.
template <class C, class Bad> void check_rejection_is_side_effect_free(Bad bad_call) {
  using T = typename C::Scalar;
  auto a = C::make(), b = C::make();
  for (int k = 0; k < 5; ++k) {
    a.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    b.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
  }
  bad_call(a);
  for (int k = 5; k < 10; ++k) {
    const auto oa = a.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    const auto ob = b.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    ASSERT_TRUE(oa.ok());
    expect_same(a, oa, b, ob, k);
  }
}

// NaN or Inf in any NavState field: zero U, exactly kCtrlInvalidState, and no internal state moved.
TYPED_TEST(ControllerTyped, NonFiniteStateRejectedWithoutSideEffects) {
  using T = typename TypeParam::Scalar;
  for (int field = 0; field < 10; ++field) {
    for (T bad : {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
      check_rejection_is_side_effect_free<TypeParam>([&](auto& ctl) {
        NavState<T> x = near_helix<T>(5);
        T* f[10] = {&x.xi, &x.eta, &x.zeta, &x.phi, &x.theta, &x.u, &x.v, &x.w, &x.p, &x.q};
        *f[field] = bad;
        const auto o = ctl.step(x, helix<T>(0.05), T(kDt));
        EXPECT_EQ(o.flags, static_cast<unsigned>(quv::kCtrlInvalidState)) << "field " << field;
        expect_zero_wrench(o);
      });
    }
  }
}

// dt ≤ 0, NaN or Inf: zero U, exactly kCtrlInvalidStep, no internal state moved.
TYPED_TEST(ControllerTyped, InvalidStepRejectedWithoutSideEffects) {
  using T = typename TypeParam::Scalar;
  for (T dt : {T(0), T(-0.01), std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity()}) {
    check_rejection_is_side_effect_free<TypeParam>([&](auto& ctl) {
      const auto o = ctl.step(near_helix<T>(5), helix<T>(0.05), dt);
      EXPECT_EQ(o.flags, static_cast<unsigned>(quv::kCtrlInvalidStep)) << "dt " << dt;
      expect_zero_wrench(o);
    });
  }
}

// A trajectory point the reference cannot fly (NaN, or horizontal travel) is rejected the same way.
TYPED_TEST(ControllerTyped, UnusableReferenceRejectedWithoutSideEffects) {
  using T = typename TypeParam::Scalar;
  check_rejection_is_side_effect_free<TypeParam>([&](auto& ctl) {
    TrajectoryPoint<T> r = helix<T>(0.05);
    r.acc[1] = std::numeric_limits<T>::quiet_NaN();
    const auto o = ctl.step(near_helix<T>(5), r, T(kDt));
    EXPECT_EQ(o.flags, static_cast<unsigned>(quv::kRefNonFinite));
    expect_zero_wrench(o);
  });
  check_rejection_is_side_effect_free<TypeParam>([&](auto& ctl) {
    const TrajectoryPoint<T> r{{0, 0, 0}, {T(1), 0, 0}, {0, 0, 0}};
    const auto o = ctl.step(near_helix<T>(5), r, T(kDt));
    EXPECT_TRUE(o.flags & quv::kRefTiltLimit);
    expect_zero_wrench(o);
  });
}

// |φ| or |θ| at or beyond max_attitude (1.5 rad) is rejected; just inside is accepted.
TYPED_TEST(ControllerTyped, AttitudeBeyondLimitRejected) {
  using T = typename TypeParam::Scalar;
  for (T phi : {T(1.51), T(-1.51), T(1.5), T(3.0)}) {
    auto ctl = TypeParam::make();
    NavState<T> x = near_helix<T>(0);
    x.phi = phi;
    const auto o = ctl.step(x, helix<T>(0), T(kDt));
    EXPECT_EQ(o.flags, static_cast<unsigned>(quv::kCtrlInvalidState)) << "phi " << phi;
    expect_zero_wrench(o);
  }
  for (T theta : {T(1.51), T(-1.6)}) {
    auto ctl = TypeParam::make();
    NavState<T> x = near_helix<T>(0);
    x.theta = theta;
    EXPECT_EQ(ctl.step(x, helix<T>(0), T(kDt)).flags, static_cast<unsigned>(quv::kCtrlInvalidState));
  }
  auto ctl = TypeParam::make();
  NavState<T> x = near_helix<T>(0);
  x.phi = T(1.45);
  EXPECT_TRUE(ctl.step(x, helix<T>(0), T(kDt)).ok());
}

// With output_limit set, U is the demand clamped to ±limit, and only the cut channel's flag is raised.
TYPED_TEST(ControllerTyped, OutputLimitClampsAndFlags) {
  using T = typename TypeParam::Scalar;
  ControllerConfig<T> c = config<T>();
  c.output_limit = {T(5), std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity()};
  for (T w : {T(0), T(2.5)}) {  // below α_w ≈ 0.3 (demand > 0) and above it (demand < 0)
    auto ctl = TypeParam::make(c);
    const NavState<T> x = on_helix<T>(0, w);
    ctl.step(x, helix<T>(0), T(kDt));
    const auto o = ctl.step(x, helix<T>(0.01), T(kDt));
    ASSERT_TRUE(o.ok());
    EXPECT_GT(std::abs(o.U_demand.U1), T(5)) << "w " << w;
    EXPECT_EQ(o.U.U1, o.U_demand.U1 > 0 ? T(5) : T(-5));
    EXPECT_EQ(o.U_demand.U1 > 0, w == T(0));
    EXPECT_TRUE(o.flags & quv::kCtrlLimitedU1);
    EXPECT_FALSE(o.flags & quv::kCtrlLimitedU2);
    EXPECT_FALSE(o.flags & quv::kCtrlLimitedU3);
    EXPECT_EQ(o.U.U2, o.U_demand.U2);
    EXPECT_EQ(o.U.U3, o.U_demand.U3);
  }
  // Without a limit the flag stays down.
  auto free_ctl = TypeParam::make(unlimited_config<T>());
  const NavState<T> x = on_helix<T>(0, T(0.3));
  free_ctl.step(x, helix<T>(0), T(kDt));
  EXPECT_FALSE(free_ctl.step(x, helix<T>(0.01), T(kDt)).flags & quv::kCtrlLimitedU1);
}

template <class C> class ControllerNitsmc : public ::testing::Test {};
using NitsmcCombos = ::testing::Types<Combo<double, NitsmcInnerLoop<double>>, Combo<float, NitsmcInnerLoop<float>>>;
TYPED_TEST_SUITE(ControllerNitsmc, NitsmcCombos);

// With U1 held at the limit, e1 of the heave channel never moves toward the limited side (e2 < 0
// at the upper limit, e2 > 0 at the lower one), while an unlimited controller's e1 does.
TYPED_TEST(ControllerNitsmc, IntegralDoesNotWindUpTowardLimit) {
  using T = typename TypeParam::Scalar;
  ControllerConfig<T> c = config<T>();
  c.output_limit.U1 = T(5);
  for (T w : {T(0), T(2.5)}) {
    auto lim = TypeParam::make(c), free_ctl = TypeParam::make(unlimited_config<T>());
    const NavState<T> x = on_helix<T>(0, w);
    T prev = T(0);
    for (int k = 0; k < 50; ++k) {
      const auto o = lim.step(x, helix<T>(0.01 * k), T(kDt));
      free_ctl.step(x, helix<T>(0.01 * k), T(kDt));
      ASSERT_TRUE(o.flags & quv::kCtrlLimitedU1) << "k " << k;
      const T e2 = x.w - o.alpha.alpha_w;
      ASSERT_EQ(e2 < 0, w == T(0));  // the heave error pushes U1 further into the limit
      const T now = lim.inner().integral(0);
      if (w == T(0)) {
        EXPECT_GE(now, prev) << "k " << k;  // e1 falling would raise U1
      } else {
        EXPECT_LE(now, prev) << "k " << k;  // e1 rising would lower U1
      }
      prev = now;
    }
    EXPECT_EQ(lim.inner().integral(0), T(0));
    // The unlimited controller integrated e2 (≈ ±0.3 or ±2.2 m/s over 0.49 s): the check above could fail.
    EXPECT_GT(std::abs(free_ctl.inner().integral(0)), T(0.1));
    EXPECT_EQ(free_ctl.inner().integral(0) < 0, w == T(0));
    // The unlimited channels kept integrating in the limited controller too.
    EXPECT_EQ(lim.inner().integral(1), free_ctl.inner().integral(1));
  }
}

// report_saturation decides the anti-windup: an upper-side cut of U1 freezes an e2 < 0 (integrating
// it would raise U1 further), a lower-side cut or none lets it integrate (e1 = e2 dt by hand).
TYPED_TEST(ControllerNitsmc, ReportedSaturationChangesAntiWindup) {
  using T = typename TypeParam::Scalar;
  const ControllerConfig<T> c = unlimited_config<T>();
  auto cut_up = TypeParam::make(c), uncut = TypeParam::make(c), cut_down = TypeParam::make(c);
  const NavState<T> x = on_helix<T>(0, T(0));
  const auto o1 = cut_up.step(x, helix<T>(0), T(kDt));
  uncut.step(x, helix<T>(0), T(kDt));
  cut_down.step(x, helix<T>(0), T(kDt));
  const T e2 = x.w - o1.alpha.alpha_w;
  ASSERT_LT(e2, T(0));
  ASSERT_GT(o1.U_demand.U1, T(0));
  cut_up.report_saturation({+1, 0, 0});
  uncut.report_saturation({0, 0, 0});
  cut_down.report_saturation({-1, 0, 0});
  cut_up.step(x, helix<T>(0.01), T(kDt));
  uncut.step(x, helix<T>(0.01), T(kDt));
  cut_down.step(x, helix<T>(0.01), T(kDt));
  EXPECT_EQ(cut_up.inner().integral(0), T(0));
  EXPECT_EQ(uncut.inner().integral(0), e2 * T(kDt));
  EXPECT_EQ(cut_down.inner().integral(0), e2 * T(kDt));
  // The other channels were reported uncut: they integrate in all three.
  EXPECT_EQ(cut_up.inner().integral(1), uncut.inner().integral(1));
  EXPECT_NE(uncut.inner().integral(1), T(0));
}

// A report covers one step only: the step after a reported cut, with nothing reported, integrates
// again (the sides are not sticky).
TYPED_TEST(ControllerNitsmc, ReportedSaturationLastsOneStep) {
  using T = typename TypeParam::Scalar;
  const ControllerConfig<T> c = unlimited_config<T>();
  auto ctl = TypeParam::make(c);
  const NavState<T> x = on_helix<T>(0, T(0));
  const auto o1 = ctl.step(x, helix<T>(0), T(kDt));
  ctl.report_saturation({+1, 0, 0});
  const auto o2 = ctl.step(x, helix<T>(0.01), T(kDt));
  ASSERT_EQ(ctl.inner().integral(0), T(0));
  ctl.step(x, helix<T>(0.02), T(kDt));  // integrates o2's e2, which nothing cut
  const T e2_second = x.w - o2.alpha.alpha_w;
  ASSERT_LT(e2_second, T(0));
  EXPECT_EQ(ctl.inner().integral(0), e2_second * T(kDt));
  (void)o1;
}

// The controller's own output limit is decided from its clamp: a cut U1 freezes the integral even
// when the actuators report nothing.
TYPED_TEST(ControllerNitsmc, OwnLimitCutsWithoutAReport) {
  using T = typename TypeParam::Scalar;
  ControllerConfig<T> c = unlimited_config<T>();
  auto free_ctl = TypeParam::make(c);
  const NavState<T> x = on_helix<T>(0, T(0));
  const auto o_free = free_ctl.step(x, helix<T>(0), T(kDt));
  ASSERT_GT(o_free.U_demand.U1, T(1));
  c.output_limit.U1 = o_free.U_demand.U1 / T(2);  // this step's demand is cut from above
  auto lim = TypeParam::make(c);
  const auto o1 = lim.step(x, helix<T>(0), T(kDt));
  ASSERT_TRUE(o1.flags & quv::kCtrlLimitedU1);
  ASSERT_LT(x.w - o1.alpha.alpha_w, T(0));
  lim.report_saturation({0, 0, 0});
  lim.step(x, helix<T>(0.01), T(kDt));
  EXPECT_EQ(lim.inner().integral(0), T(0));
}

// The caller pattern of sim_host/src/simulation.cpp (step, then report_saturation() every cycle,
// including after a rejected step, whose zero output an ideal actuator does not cut) must not
// change what a later step does: a controller that saw a NaN sample continues exactly like one that
// never saw it, even when the rejected step's report says "cut" (a report after a rejected step
// belongs to no accepted step and is ignored).
TYPED_TEST(ControllerNitsmc, ReportAfterRejectedStepIsNotMisattributed) {
  using T = typename TypeParam::Scalar;
  const ControllerConfig<T> c = unlimited_config<T>();
  auto saw_bad = TypeParam::make(c), clean = TypeParam::make(c);
  const NavState<T> x = on_helix<T>(0, T(0));
  const auto o1 = saw_bad.step(x, helix<T>(0), T(kDt));
  clean.step(x, helix<T>(0), T(kDt));
  saw_bad.report_saturation({0, 0, 0});
  clean.report_saturation({0, 0, 0});
  NavState<T> bad = x;
  bad.q = std::numeric_limits<T>::quiet_NaN();
  const auto rej = saw_bad.step(bad, helix<T>(0.01), T(kDt));
  ASSERT_FALSE(rej.ok());
  saw_bad.report_saturation({+1, +1, +1});  // must not be taken as the previous step's
  saw_bad.step(x, helix<T>(0.02), T(kDt));
  clean.step(x, helix<T>(0.02), T(kDt));
  EXPECT_EQ(saw_bad.inner().integral(0), clean.inner().integral(0))
      << "the zero reported for a rejected step froze the integral of the previous accepted step";
  EXPECT_EQ(clean.inner().integral(0), (x.w - o1.alpha.alpha_w) * T(kDt));
}

// kCtrlRejected includes kCtrlNonFiniteOutput and controller.hpp promises "no internal state moved"
// under those flags. Huge-but-finite p and v (p·v overflows in the model) give a non-finite U; the
// next good step's α̇ must equal that of a controller that never saw the sample. (Before the fix
// the α filters had already taken the sample on that path.)
TEST(ControllerRejection, NonFiniteOutputLeavesNoTrace) {
  using C = Combo<double, BacksteppingInnerLoop<double>>;
  auto a = C::make(), b = C::make();
  for (int k = 0; k < 5; ++k) {
    a.step(near_helix<double>(k), helix<double>(0.01 * k), kDt);
    b.step(near_helix<double>(k), helix<double>(0.01 * k), kDt);
  }
  NavState<double> x = near_helix<double>(40);  // a different pose, so its α differs from step 5's
  x.p = 1e160;
  x.v = 1e160;
  const auto o = a.step(x, helix<double>(0.4), kDt);
  ASSERT_TRUE(o.flags & quv::kCtrlNonFiniteOutput);
  expect_zero_wrench(o);
  const auto oa = a.step(near_helix<double>(5), helix<double>(0.05), kDt);
  const auto ob = b.step(near_helix<double>(5), helix<double>(0.05), kDt);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(oa.alpha_dot[i], ob.alpha_dot[i]) << "channel " << i;
  EXPECT_EQ(oa.U.U3, ob.U.U3);
}

// The same under the flatness outer law, whose observer and command filter are state too: the
// rejected step leaves them as they were, and reset() clears them.
TEST(ControllerRejection, FlatnessLawLeavesNoTraceAndResets) {
  ControllerConfig<double> cfg = quv::default_controller_config();
  cfg.outer_law = quv::OuterLawKind::Flatness;
  using Ctl = TrackingController<double, NitsmcInnerLoop<double>>;
  Ctl a(cfg, quv::default_nitsmc_gains()), b(cfg, quv::default_nitsmc_gains());
  for (int k = 0; k < 5; ++k) {
    a.step(near_helix<double>(k), helix<double>(0.01 * k), kDt);
    b.step(near_helix<double>(k), helix<double>(0.01 * k), kDt);
  }
  ASSERT_NE(a.flatness_state().force[0], 0.0) << "the observer has moved: the check means something";
  NavState<double> x = near_helix<double>(40);
  x.p = 1e160;
  x.v = 1e160;
  ASSERT_TRUE(a.step(x, helix<double>(0.4), kDt).flags & quv::kCtrlNonFiniteOutput);
  for (int k = 5; k < 10; ++k) {
    const auto oa = a.step(near_helix<double>(k), helix<double>(0.01 * k), kDt);
    const auto ob = b.step(near_helix<double>(k), helix<double>(0.01 * k), kDt);
    ASSERT_TRUE(oa.ok());
    expect_same(a, oa, b, ob, k);
    EXPECT_EQ(oa.desired.theta_d, ob.desired.theta_d) << "step " << k;
    EXPECT_EQ(a.flatness_state().force[1], b.flatness_state().force[1]) << "step " << k;
  }
  a.reset();
  Ctl fresh(cfg, quv::default_nitsmc_gains());
  const auto oa = a.step(near_helix<double>(0), helix<double>(0.0), kDt);
  const auto of = fresh.step(near_helix<double>(0), helix<double>(0.0), kDt);
  expect_same(a, oa, fresh, of, 0);
  EXPECT_EQ(oa.desired.phi_d, of.desired.phi_d);
}

// reset() returns the controller to its initial state: the next steps equal a fresh controller's.
TYPED_TEST(ControllerTyped, ResetEqualsFresh) {
  using T = typename TypeParam::Scalar;
  auto used = TypeParam::make(), fresh = TypeParam::make();
  for (int k = 0; k < 7; ++k) used.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
  used.reset();
  for (int k = 0; k < 4; ++k) {
    const auto ou = used.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    const auto of = fresh.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    expect_same(used, ou, fresh, of, k);
  }
}

// configure(): a used controller given a new configuration and gains steps bit for bit as one
// constructed with them, and not as it did with the old ones.
TYPED_TEST(ControllerTyped, ConfigureEqualsFreshWithTheNewOnes) {
  using T = typename TypeParam::Scalar;
  ControllerConfig<T> cfg = config<T>();
  cfg.outer.k1 = cfg.outer.k1 * T(2);
  cfg.outer.k2 = cfg.outer.k2 * T(0.5);
  cfg.output_limit.U1 = T(120);
  auto gains = TypeParam::gains();
  if constexpr (HasIntegral<typename TypeParam::Ctl>::value)
    for (auto& ch : gains.ch) ch.beta = ch.beta * T(1.5);
  auto used = TypeParam::make(), old = TypeParam::make();
  typename TypeParam::Ctl fresh(cfg, gains);
  for (int k = 0; k < 7; ++k) used.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
  used.configure(cfg, gains);
  EXPECT_EQ(used.config().outer.k1, cfg.outer.k1);
  bool differs_from_old = false;
  for (int k = 0; k < 4; ++k) {
    const auto ou = used.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    const auto of = fresh.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    const auto oo = old.step(near_helix<T>(k), helix<T>(0.01 * k), T(kDt));
    expect_same(used, ou, fresh, of, k);
    differs_from_old = differs_from_old || ou.U.U1 != oo.U.U1 || ou.U.U2 != oo.U.U2 || ou.U.U3 != oo.U.U3;
  }
  EXPECT_TRUE(differs_from_old) << "the new gains change the output";
}

// The first accepted step returns α̇ = 0 (the filter only seeds), by the DerivativeFilter contract.
TYPED_TEST(ControllerTyped, FirstStepHasNoDerivativeKick) {
  using T = typename TypeParam::Scalar;
  auto ctl = TypeParam::make();
  const auto o = ctl.step(near_helix<T>(0), helix<T>(0), T(kDt));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(o.alpha_dot[i], T(0));
  const auto o2 = ctl.step(near_helix<T>(1), helix<T>(0.01), T(kDt));
  EXPECT_NE(o2.alpha_dot[1], T(0));
}

// Float vs double over 100 control steps (1 s) of the helix on the 6-DOF plant (RK4, yaw held), each
// controller in its own closed loop from the same start. Tolerances: U within 5e-3 N (N·m) + 1e-4
// relative, positions within 1e-5 m, angles within 1e-4 rad (observed: |ΔU| ≤ 6e-4 N, about 10x inside the bound).
template <template <class> class Inner> void float_tracks_double() {
  using D = Combo<double, Inner<double>>;
  using F = Combo<float, Inner<float>>;
  auto cd = D::make();
  auto cf = F::make();
  const quv::sim::Plant plant(quv::paper_vehicle(), true);
  const TrajectoryPoint<double> r0 = helix<double>(0);
  const quv::DesiredMotion<double> d0 = quv::desired_motion(r0, quv::default_reference_limits<double>());
  // Start 0.2 m off the path so the loop has something to correct.
  const NavState<double> x0{r0.pos[0] + 0.2, r0.pos[1], r0.pos[2] - 0.1, d0.phi_d, d0.theta_d, 0, 0, d0.w_d, 0, 0};
  quv::sim::Vec12 sd = quv::sim::PlantState::from_nav(x0).x, sf = sd;
  double max_du = 0;
  for (int k = 0; k < 100; ++k) {
    const double t = k * kDt;
    const NavState<double> nd = quv::sim::PlantState{sd}.nav(), nf = quv::sim::PlantState{sf}.nav();
    const auto od = cd.step(nd, helix<double>(t), kDt);
    const NavState<float> nff{float(nf.xi), float(nf.eta), float(nf.zeta), float(nf.phi), float(nf.theta),
                              float(nf.u),  float(nf.v),   float(nf.w),    float(nf.p),   float(nf.q)};
    const auto of = cf.step(nff, helix<float>(t), float(kDt));
    ASSERT_TRUE(od.ok() && of.ok()) << "k " << k;
    const double du[3] = {of.U.U1 - od.U.U1, of.U.U2 - od.U.U2, of.U.U3 - od.U.U3};
    const double ud[3] = {od.U.U1, od.U.U2, od.U.U3};
    for (int i = 0; i < 3; ++i) {
      EXPECT_LE(std::abs(du[i]), 5e-3 + 1e-4 * std::abs(ud[i])) << "k " << k << " ch " << i;
      max_du = std::max(max_du, std::abs(du[i]));
    }
    const Wrench<double> uf{of.U.U1, of.U.U2, of.U.U3};
    const quv::sim::Vec6 td = quv::sim::wrench_to_tau(od.U), tf = quv::sim::wrench_to_tau(uf);
    sd = quv::sim::rk4_step([&](const quv::sim::Vec12& s) { return plant.derivative(s, td); }, sd, kDt);
    sf = quv::sim::rk4_step([&](const quv::sim::Vec12& s) { return plant.derivative(s, tf); }, sf, kDt);
  }
  const double dpos = (sd.head<3>() - sf.head<3>()).cwiseAbs().maxCoeff();
  EXPECT_LT(dpos, 1e-5);
  ::testing::Test::RecordProperty("max_abs_dpos", std::to_string(dpos));
  EXPECT_LT((sd.segment<2>(3) - sf.segment<2>(3)).cwiseAbs().maxCoeff(), 1e-4);
  // The run did move: the vehicle travelled and corrected (so agreement is not trivially of zeros).
  EXPECT_GT((sd.head<3>() - quv::sim::PlantState::from_nav(x0).x.head<3>()).norm(), 0.1);
  ::testing::Test::RecordProperty("max_abs_dU", std::to_string(max_du));
}

TEST(ControllerFloat, NitsmcTracksDouble) { float_tracks_double<NitsmcInnerLoop>(); }
TEST(ControllerFloat, BacksteppingTracksDouble) { float_tracks_double<BacksteppingInnerLoop>(); }

}  // namespace
