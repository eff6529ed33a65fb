// Unit tests of the NITSMC inner loop (eqs. 25-29 with E12, E13): the sliding-surface rate with an
// exact model, and conditional integration (anti-windup).
#include <gtest/gtest.h>

#include <cmath>

#include "quv/control/nitsmc.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/control/vehicle_model.hpp"

namespace {

using quv::ChannelAccel;
using quv::NavState;
using quv::NitsmcChannelGains;

// Three different channel gain sets (a/b = 9/7, 5/3, 7/5), so a channel mix-up would show.
quv::NitsmcGains<double> test_gains() {
  return {{NitsmcChannelGains<double>{10.0, 9.0, 7.0, 3.0, 0.1}, NitsmcChannelGains<double>{4.0, 5.0, 3.0, 1.5, 0.5},
           NitsmcChannelGains<double>{7.0, 7.0, 5.0, 2.0, 0.05}}};
}

// s = e1 + |e2|^(a/b) sgn(e2)/β, by hand, for both signs of e2.
TEST(Nitsmc, SurfaceDefinition) {
  const NitsmcChannelGains<double> g{10.0, 9.0, 7.0, 3.0, 0.1};
  EXPECT_NEAR(quv::nitsmc_surface(0.2, 0.5, g), 0.2 + std::pow(0.5, 9.0 / 7.0) / 10.0, 1e-15);
  EXPECT_NEAR(quv::nitsmc_surface(0.2, -0.5, g), 0.2 - std::pow(0.5, 9.0 / 7.0) / 10.0, 1e-15);
  EXPECT_EQ(quv::nitsmc_surface(-0.3, 0.0, g), -0.3);
}

// With the vehicle model exact, ν̇ from channel_accel(wrench_for_accel(nitsmc_accel)) gives
// ṡ = e2 + (1/β)(a/b)|e2|^(a/b-1) ė2 = -(h/β)(a/b)|e2|^(a/b-1) sat(s/Δ), ė2 = ν̇ - α̇ (E13).
TEST(Nitsmc, SurfaceRateClosedFormWithExactModel) {
  const quv::VehicleParams<double> vp = quv::paper_vehicle();
  const quv::NitsmcGains<double> gains = test_gains();
  const NavState<double> x{1.0, -2.0, 3.0, 0.3, -0.2, 0.15, -0.1, 0.45, 0.2, -0.3};
  const double alpha[3] = {0.6, 0.05, -0.4};
  const double alpha_dot[3] = {0.3, -0.7, 0.25};
  const double rate[3] = {x.w, x.p, x.q};
  // e1 values put channel 0 inside the boundary layer and 1, 2 outside (both signs).
  const double e1[3] = {0.01, 2.0, -1.0};
  double want_acc[3];
  for (int i = 0; i < 3; ++i) want_acc[i] = quv::nitsmc_accel(e1[i], rate[i] - alpha[i], alpha_dot[i], gains.ch[i]);
  const ChannelAccel<double> actual = quv::channel_accel(
      vp, x, quv::wrench_for_accel(vp, x, ChannelAccel<double>{want_acc[0], want_acc[1], want_acc[2]}));
  const double nu_dot[3] = {actual.w_dot, actual.p_dot, actual.q_dot};
  for (int i = 0; i < 3; ++i) {
    const NitsmcChannelGains<double>& g = gains.ch[i];
    const double r = g.a / g.b;
    const double e2 = rate[i] - alpha[i];
    const double e2_dot = nu_dot[i] - alpha_dot[i];
    const double s_dot = e2 + (1.0 / g.beta) * r * std::pow(std::abs(e2), r - 1.0) * e2_dot;
    // Closed form, with s and sat written out by hand.
    const double s = e1[i] + std::copysign(std::pow(std::abs(e2), r), e2) / g.beta;
    const double sat = std::abs(s) <= g.boundary ? s / g.boundary : std::copysign(1.0, s);
    const double closed = -(g.h / g.beta) * r * std::pow(std::abs(e2), r - 1.0) * sat;
    EXPECT_NEAR(s_dot, closed, 1e-12) << "channel " << i;
    EXPECT_NEAR(quv::nitsmc_surface_rate_ideal(e1[i], e2, g), closed, 1e-14) << "channel " << i;
    EXPECT_GT(std::abs(closed), 1e-3) << "channel " << i;  // non-trivial
  }
}

// ė2 itself is the reaching law of E13: ė2 = -β(b/a) sig(e2)^(2-a/b) - h sat(s/Δ).
TEST(Nitsmc, AccelCommandReachingLaw) {
  const NitsmcChannelGains<double> g{10.0, 9.0, 7.0, 3.0, 0.1};
  for (double e2 : {-0.8, -0.01, 0.02, 0.5}) {
    const double e1 = 0.03, alpha_dot = 0.4;
    const double s = e1 + std::copysign(std::pow(std::abs(e2), 9.0 / 7.0), e2) / 10.0;
    const double sat = std::abs(s) <= 0.1 ? s / 0.1 : std::copysign(1.0, s);
    const double want = alpha_dot - 10.0 * (7.0 / 9.0) * std::copysign(std::pow(std::abs(e2), 5.0 / 7.0), e2) - 3.0 * sat;
    EXPECT_NEAR(quv::nitsmc_accel(e1, e2, alpha_dot, g), want, 1e-14) << "e2=" << e2;
  }
}

// The same closed form along a finite difference: s(e1 + h e2, e2 + h ė2) - s(e1 - h e2, e2 - h ė2) over 2h.
TEST(Nitsmc, SurfaceRateFiniteDifference) {
  const NitsmcChannelGains<double> g{10.0, 9.0, 7.0, 3.0, 0.1};
  const double e1 = 0.04, e2 = -0.3, alpha_dot = 0.0;
  const double e2_dot = quv::nitsmc_accel(e1, e2, alpha_dot, g) - alpha_dot;  // exact model: ν̇ = command
  const double h = 1e-6;
  const double fd =
      (quv::nitsmc_surface(e1 + h * e2, e2 + h * e2_dot, g) - quv::nitsmc_surface(e1 - h * e2, e2 - h * e2_dot, g)) /
      (2 * h);
  EXPECT_NEAR(fd, quv::nitsmc_surface_rate_ideal(e1, e2, g), 1e-7);
}

// accel_command applies nitsmc_accel per channel with the loop's own integral and gains.
TEST(Nitsmc, InnerLoopUsesOwnIntegral) {
  const quv::NitsmcGains<double> gains = test_gains();
  quv::NitsmcInnerLoop<double> loop(gains);
  const double e2[3] = {0.2, -0.4, 0.1};
  const int none[3] = {0, 0, 0};
  loop.integrate(e2, 0.5, none);
  loop.integrate(e2, 0.25, none);
  const double e1[3] = {0.15, -0.3, 0.075};  // e2 · 0.75 by hand
  quv::InnerLoopInput<double> in{};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(loop.integral(i), e1[i], 1e-15);
    in.e2[i] = e2[i];
    in.alpha_dot[i] = 0.1 * (i + 1);
  }
  const ChannelAccel<double> a = loop.accel_command(in);
  const double got[3] = {a.w_dot, a.p_dot, a.q_dot};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(got[i], quv::nitsmc_accel(e1[i], e2[i], in.alpha_dot[i], gains.ch[i]), 1e-15);
    EXPECT_NEAR(loop.surface(i, e2[i]), quv::nitsmc_surface(e1[i], e2[i], gains.ch[i]), 1e-15);
  }
  loop.reset();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(loop.integral(i), 0.0);
}

// Anti-windup, upper limit (+1): e2 < 0 (integration would raise U) is frozen, e2 > 0 integrates.
TEST(Nitsmc, AntiWindupUpperLimit) {
  quv::NitsmcInnerLoop<double> loop(test_gains());
  const double e2[3] = {-0.5, 0.5, -0.2};
  const int windup[3] = {1, 1, 0};
  loop.integrate(e2, 0.1, windup);
  EXPECT_EQ(loop.integral(0), 0.0);         // frozen
  EXPECT_NEAR(loop.integral(1), 0.05, 1e-15);  // moves U away from the limit: allowed
  EXPECT_NEAR(loop.integral(2), -0.02, 1e-15); // not limited
}

// Anti-windup, lower limit (-1): the mirror image.
TEST(Nitsmc, AntiWindupLowerLimit) {
  quv::NitsmcInnerLoop<double> loop(test_gains());
  const double e2[3] = {0.5, -0.5, 0.2};
  const int windup[3] = {-1, -1, 0};
  loop.integrate(e2, 0.1, windup);
  EXPECT_EQ(loop.integral(0), 0.0);
  EXPECT_NEAR(loop.integral(1), -0.05, 1e-15);
  EXPECT_NEAR(loop.integral(2), 0.02, 1e-15);
}

// The anti-windup direction is right: inside the layer U1 = inertia·ν̇ - f rises when e1 falls, so
// integrating e2 < 0 pushes U1 up (toward a +limit) and e2 > 0 pushes it down.
TEST(Nitsmc, IntegrationDirectionMovesUAsAssumed) {
  const quv::VehicleParams<double> vp = quv::paper_vehicle();
  const NitsmcChannelGains<double> g{10.0, 9.0, 7.0, 3.0, 0.1};
  const NavState<double> x{0, 0, 0, 0.1, 0.1, 0.0, 0.0, 0.3, 0.0, 0.0};
  const double dt = 0.01;
  for (double e2 : {-0.05, 0.05}) {
    const double e1 = -quv::sm::sig_pow(e2, 9.0 / 7.0) / g.beta;  // s = 0: inside the layer
    auto U1 = [&](double e1v) {
      return quv::wrench_for_accel(vp, x, ChannelAccel<double>{quv::nitsmc_accel(e1v, e2, 0.0, g), 0.0, 0.0}).U1;
    };
    const double dU = U1(e1 + e2 * dt) - U1(e1);
    // ∂U1/∂e1 = -(m - Z_ẇ) h/Δ, so the change is -(m - Z_ẇ)(h/Δ) e2 dt.
    EXPECT_NEAR(dU, -vp.heave_inertia() * g.h / g.boundary * e2 * dt, 1e-9);
    EXPECT_EQ(dU > 0, e2 < 0);
  }
}

// Float instantiation of the surface and command agrees with double.
TEST(Nitsmc, FloatMatchesDouble) {
  const NitsmcChannelGains<float> gf{10.0f, 9.0f, 7.0f, 3.0f, 0.1f};
  const NitsmcChannelGains<double> gd{10.0, 9.0, 7.0, 3.0, 0.1};
  EXPECT_NEAR(quv::nitsmc_accel(0.01f, -0.3f, 0.2f, gf), quv::nitsmc_accel(0.01, -0.3, 0.2, gd), 1e-5);
}

}  // namespace
