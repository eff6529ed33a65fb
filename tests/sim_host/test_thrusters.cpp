// The plant's ESC/motor/propeller model against independent expectations: the closed-form step
// response 1 − e^(−t/τ), the RawCommand quantisation by hand, the thrust law, eq. (14) written
// out here, and allocation -> RawCommand -> thrusters at steady state within the stated
// quantisation bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "../control/allocation_by_hand.hpp"
#include "quv/control/allocation.hpp"
#include "quv/control/thruster_params.hpp"
#include "quv/sim/thrusters.hpp"

namespace quv::sim {
namespace {

using P = ThrusterParams<double>;

// The motor tests hold their commands for longer than an ESC would (kNoCommandTimeout); the
// timeout has tests of its own at the end.

void command_all(Thrusters& th, int16_t a, int16_t b, int16_t c, int16_t d) {
  const int16_t raw[4] = {a, b, c, d};
  th.command_raw(raw);
}

// Eq. (14) with signed thrust and the §II-A spin directions, written out independently (the
// allocation tests' own expectation).
using Hand = test::HandWrench;
using test::hand_forward;

TEST(Thrusters, StartAtRest) {
  Thrusters th(t200_thrusters());
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(th.speed(i), 0.0);
    EXPECT_EQ(th.thrust(i), 0.0);
  }
  const Wrench<double> w = th.wrench();
  EXPECT_EQ(w.U1, 0.0);
  EXPECT_EQ(w.U2, 0.0);
  EXPECT_EQ(w.U3, 0.0);
  EXPECT_EQ(th.yaw_moment(), 0.0);
}

// Step response from rest: Ω(t) = Ω_cmd (1 − e^(−t/τ)), for any step size (exact discretisation).
TEST(Thrusters, LagStepResponseIsClosedForm) {
  const P p = t200_thrusters();
  const double wc = 4000.0 * p.omega_max / 8191.0;
  for (double dt : {0.001, 0.01, 0.037}) {
    Thrusters th(p, kNoCommandTimeout);
    command_all(th, 4000, -4000, 8191, 0);
    double t = 0.0;
    for (int k = 0; k < 60; ++k) {
      th.step(dt);
      t += dt;
      const double f = 1.0 - std::exp(-t / p.tau_m);
      EXPECT_NEAR(th.speed(0), wc * f, 1e-9 * p.omega_max) << "dt " << dt << " t " << t;
      EXPECT_NEAR(th.speed(1), -wc * f, 1e-9 * p.omega_max);
      EXPECT_NEAR(th.speed(2), p.omega_max * f, 1e-9 * p.omega_max);
      EXPECT_EQ(th.speed(3), 0.0);
    }
  }
  // One time constant: 63.2 %.
  Thrusters th(p, kNoCommandTimeout);
  command_all(th, 8191, 8191, 8191, 8191);
  th.step(p.tau_m);
  EXPECT_NEAR(th.speed(0) / p.omega_max, 1.0 - std::exp(-1.0), 1e-12);
}

// From a running speed to a new command: Ω(t) = Ω_c + (Ω_0 − Ω_c) e^(−t/τ), through zero.
TEST(Thrusters, LagFromRunningSpeedReverses) {
  const P p = t200_thrusters();
  Thrusters th(p, kNoCommandTimeout);
  command_all(th, 6000, 6000, 6000, 6000);
  th.step(100.0 * p.tau_m);  // settled
  const double w0 = 6000.0 * p.omega_max / 8191.0;
  EXPECT_NEAR(th.speed(0), w0, 1e-9);
  command_all(th, -3000, -3000, -3000, -3000);
  const double wc = -3000.0 * p.omega_max / 8191.0;
  for (int k = 1; k <= 20; ++k) {
    th.step(0.01);
    EXPECT_NEAR(th.speed(0), wc + (w0 - wc) * std::exp(-0.01 * k / p.tau_m), 1e-9);
  }
  th.step(0.0);  // ignored
  th.step(-1.0);
  th.step(std::nan(""));
  EXPECT_NEAR(th.speed(0), wc + (w0 - wc) * std::exp(-0.2 / p.tau_m), 1e-9);
}

// The ESC sees whole RawCommand steps of omega_max/8191, and out-of-range raw values clamp.
TEST(Thrusters, CommandQuantisationAndClamping) {
  const P p = t200_thrusters();
  Thrusters th(p, kNoCommandTimeout);
  command_all(th, 1, -1, 8191, -8192);
  const double q = p.omega_max / 8191.0;
  EXPECT_DOUBLE_EQ(th.commanded_speed(0), q);
  EXPECT_DOUBLE_EQ(th.commanded_speed(1), -q);
  EXPECT_DOUBLE_EQ(th.commanded_speed(2), p.omega_max);
  EXPECT_DOUBLE_EQ(th.commanded_speed(3), -p.omega_max);  // −8192 is beyond ±8191: clamped
  EXPECT_EQ(th.raw_command(3), -8191);
  command_all(th, 32767, -32768, 0, 8190);
  EXPECT_DOUBLE_EQ(th.commanded_speed(0), p.omega_max);
  EXPECT_DOUBLE_EQ(th.commanded_speed(1), -p.omega_max);
  EXPECT_EQ(th.commanded_speed(2), 0.0);
  EXPECT_DOUBLE_EQ(th.commanded_speed(3), 8190.0 * q);
  // A speed between two steps reaches the ESC as the nearest step.
  const double want = 1234.4 * q;
  const int16_t raw = omega_to_raw(p, want);
  EXPECT_EQ(raw, 1234);
  command_all(th, raw, raw, raw, raw);
  EXPECT_NEAR(th.commanded_speed(0), want, 0.5 * q);
}

// The speed never exceeds ±omega_max, whatever raw value arrives.
TEST(Thrusters, SpeedClampedToLimit) {
  const P p = t200_thrusters();
  Thrusters th(p, kNoCommandTimeout);
  command_all(th, 8191, -8191, 32767, -32768);
  for (int k = 0; k < 1000; ++k) {
    th.step(0.01);
    for (int i = 0; i < 4; ++i) ASSERT_LE(std::fabs(th.speed(i)), p.omega_max);
  }
  EXPECT_NEAR(th.speed(0), p.omega_max, 1e-9);
  EXPECT_NEAR(th.speed(1), -p.omega_max, 1e-9);
}

// T = C_T Ω|Ω| with C_T_rev in reverse: at full speed the published 6.7 / 5.05 kgf.
TEST(Thrusters, ThrustLaw) {
  const P p = t200_thrusters();
  Thrusters th(p, kNoCommandTimeout);
  command_all(th, 8191, -8191, 4096, -4096);
  th.step(100.0);
  EXPECT_NEAR(th.thrust(0), 6.7 * 9.80665, 1e-9);
  EXPECT_NEAR(th.thrust(1), -5.05 * 9.80665, 1e-9);
  const double w = 4096.0 * p.omega_max / 8191.0;
  EXPECT_NEAR(th.thrust(2), p.C_T_fwd * w * w, 1e-12);
  EXPECT_NEAR(th.thrust(3), -p.C_T_rev * w * w, 1e-12);
}

// The wrench is eq. (14) of the current speeds (with the reaction-torque yaw).
TEST(Thrusters, WrenchIsForwardMapOfSpeeds) {
  const P p = t200_thrusters();
  Thrusters th(p, kNoCommandTimeout);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> raw(-8191, 8191);
  for (int k = 0; k < 50; ++k) {
    command_all(th, int16_t(raw(rng)), int16_t(raw(rng)), int16_t(raw(rng)), int16_t(raw(rng)));
    th.step(0.013);  // mid-transient
    const double om[4] = {th.speed(0), th.speed(1), th.speed(2), th.speed(3)};
    const Hand h = hand_forward(p, om);
    const Wrench<double> w = th.wrench();
    EXPECT_NEAR(w.U1, h.U1, 1e-12);
    EXPECT_NEAR(w.U2, h.U2, 1e-12);
    EXPECT_NEAR(w.U3, h.U3, 1e-12);
    EXPECT_NEAR(th.yaw_moment(), h.N, 1e-12);
  }
}

// allocate() -> omega_to_raw -> ESCs at steady state reproduces the demand within the
// quantisation bound. Per propeller |ΔT_i| ≤ C_T (|Ω_i| q + q²/4), q = omega_max/8191 (the
// command is off by at most q/2); so |ΔU1| ≤ Σ|ΔT_i|, |ΔU2|, |ΔU3| ≤ d Σ|ΔT_i|,
// |ΔN| ≤ C_Q Σ(|Ω_i| q + q²/4). Worst case over all speeds, T200 set: 4 F/8191 (1 + 1/32764)
// = 32.08 mN on U1, 6.81 mN m on U2 and U3, 0.54 mN m on N.
TEST(Thrusters, AllocationThroughRawCommandReproducesDemand) {
  const P p = t200_thrusters();
  const double q = p.omega_max / 8191.0;
  const double d = p.lever();
  const double F = p.max_forward_thrust();
  const double worst_U1 = 4.0 * p.C_T_fwd * (p.omega_max * q + 0.25 * q * q);
  EXPECT_NEAR(worst_U1, 4.0 * F / 8191.0 * (1.0 + 1.0 / 32764.0), 1e-12);
  EXPECT_LT(worst_U1, 0.0321);
  EXPECT_LT(d * worst_U1, 0.00681);

  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u1(-80.0, 120.0), mom(-12.0, 12.0);  // all attainable
  double max_err_U1 = 0.0, max_err_M = 0.0, max_err_N = 0.0;
  for (int k = 0; k < 500; ++k) {
    const Wrench<double> U{u1(rng), mom(rng), mom(rng)};
    const AllocationResult<double> a = allocate(U, p);
    ASSERT_EQ(a.flags, 0u);
    int16_t raw[4];
    double bound_T = 0.0, bound_x = 0.0;
    for (int i = 0; i < 4; ++i) {
      raw[i] = omega_to_raw(p, a.omega[i]);
      bound_T += quantisation_thrust_bound(p, a.omega[i]);
      bound_x += std::fabs(a.omega[i]) * q + 0.25 * q * q;
      // The per-propeller bound, checked by hand from the commanded speed.
      const double wc = raw[i] * p.omega_max / 8191.0;
      ASSERT_LE(std::fabs(wc - a.omega[i]), 0.5 * q + 1e-12);
    }
    Thrusters th(p, kNoCommandTimeout);
    th.command_raw(raw);
    th.step(100.0 * p.tau_m);  // e^-100: steady state
    const Wrench<double> w = th.wrench();
    const double eU1 = std::fabs(w.U1 - U.U1), eU2 = std::fabs(w.U2 - U.U2), eU3 = std::fabs(w.U3 - U.U3);
    const double eN = std::fabs(th.yaw_moment());
    EXPECT_LE(eU1, bound_T + 1e-9);
    EXPECT_LE(eU2, d * bound_T + 1e-9);
    EXPECT_LE(eU3, d * bound_T + 1e-9);
    EXPECT_LE(eN, p.C_Q * bound_x + 1e-12);
    EXPECT_LE(bound_T, worst_U1);
    max_err_U1 = std::fmax(max_err_U1, eU1);
    max_err_M = std::fmax(max_err_M, std::fmax(eU2, eU3));
    max_err_N = std::fmax(max_err_N, eN);
  }
  RecordProperty("max_err_U1_N", std::to_string(max_err_U1));
  RecordProperty("max_err_U23_Nm", std::to_string(max_err_M));
  RecordProperty("max_err_N_Nm", std::to_string(max_err_N));
  EXPECT_LT(max_err_U1, 0.0321);
}

TEST(Thrusters, ResetStops) {
  Thrusters th(t200_thrusters());
  command_all(th, 5000, 5000, 5000, 5000);
  th.step(1.0);
  th.reset();
  EXPECT_EQ(th.speed(0), 0.0);
  EXPECT_EQ(th.commanded_speed(0), 0.0);
  th.step(1.0);
  EXPECT_EQ(th.speed(0), 0.0);
}

// ---- The ESC command timeout ----------------------------------------------------------------

// Commands held up to the timeout, then zero: the speed is the step response up to T = 50 ms and
// decays from Ω(T) after it, Ω(t) = Ω(T) e^(−(t − T)/τ).
TEST(Thrusters, StopWhenCommandsStopForLongerThanTheTimeout) {
  const P p = t200_thrusters();
  Thrusters th(p);
  EXPECT_EQ(th.command_timeout_s(), kEscCommandTimeout_s);
  EXPECT_FALSE(th.command_live());
  command_all(th, 6000, -6000, 6000, -6000);
  EXPECT_TRUE(th.command_live());
  const double wc = 6000.0 * p.omega_max / 8191.0, T = kEscCommandTimeout_s;
  for (int k = 1; k <= 49; ++k) th.step(0.001);  // 49 ms: still live
  EXPECT_TRUE(th.command_live());
  EXPECT_EQ(th.raw_command(0), 6000);
  th.step(0.002);  // crosses 50 ms at its middle
  EXPECT_FALSE(th.command_live());
  EXPECT_EQ(th.command_timeouts(), 1u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(th.raw_command(i), 0);
    EXPECT_EQ(th.commanded_speed(i), 0.0);
  }
  const double w_T = wc * (1.0 - std::exp(-T / p.tau_m));
  EXPECT_NEAR(th.speed(0), w_T * std::exp(-0.001 / p.tau_m), 1e-9 * p.omega_max);
  EXPECT_NEAR(th.speed(1), -w_T * std::exp(-0.001 / p.tau_m), 1e-9 * p.omega_max);
  for (int k = 0; k < 100; ++k) th.step(0.01);  // a second later: stopped
  EXPECT_LT(std::fabs(th.speed(0)), 1e-6 * p.omega_max);
  EXPECT_EQ(th.command_timeouts(), 1u);  // one stop, counted once
  command_all(th, 100, 100, 100, 100);   // a new command: live again
  EXPECT_TRUE(th.command_live());
  th.step(0.01);
  EXPECT_GT(th.speed(0), 0.0);
}

// One long step across the timeout is the two pieces of the closed form, as many short steps are.
TEST(Thrusters, TimeoutInsideOneLongStepTakesEffectAtItsInstant) {
  const P p = t200_thrusters();
  Thrusters one(p), many(p);
  command_all(one, 8191, 8191, -8191, 0);
  command_all(many, 8191, 8191, -8191, 0);
  one.step(0.2);
  for (int k = 0; k < 200; ++k) many.step(0.001);
  const double w_T = p.omega_max * (1.0 - std::exp(-kEscCommandTimeout_s / p.tau_m));
  const double expect = w_T * std::exp(-(0.2 - kEscCommandTimeout_s) / p.tau_m);
  EXPECT_NEAR(one.speed(0), expect, 1e-9 * p.omega_max);
  EXPECT_NEAR(one.speed(2), -expect, 1e-9 * p.omega_max);
  EXPECT_EQ(one.speed(3), 0.0);
  EXPECT_NEAR(many.speed(0), expect, 1e-6 * p.omega_max);  // the sum of 200 steps of 1 ms rounds
  EXPECT_EQ(one.command_timeouts(), 1u);
  EXPECT_EQ(many.command_timeouts(), 1u);
}

// Before any command there is nothing to time out; with the timeout off, commands hold for ever;
// commands at the loop rate never time out.
TEST(Thrusters, NoTimeoutBeforeACommandWithTheTimeoutOffOrAtTheLoopRate) {
  const P p = t200_thrusters();
  Thrusters idle(p);
  idle.step(1.0);
  EXPECT_EQ(idle.command_timeouts(), 0u);
  Thrusters held(p, kNoCommandTimeout);
  EXPECT_EQ(held.command_timeout_s(), 0.0);
  command_all(held, 4000, 4000, 4000, 4000);
  held.step(10.0);
  EXPECT_TRUE(held.command_live());
  EXPECT_EQ(held.raw_command(0), 4000);
  Thrusters looped(p);
  for (int k = 0; k < 1000; ++k) {  // 100 Hz for 10 s
    command_all(looped, 4000, 4000, 4000, 4000);
    for (int i = 0; i < 10; ++i) looped.step(0.001);
  }
  EXPECT_EQ(looped.command_timeouts(), 0u);
  EXPECT_NEAR(looped.speed(0), 4000.0 * p.omega_max / 8191.0, 1e-9 * p.omega_max);
  // A timeout that is not a positive number is off, not a fault.
  for (double bad : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) EXPECT_EQ(Thrusters(p, bad).command_timeout_s(), 0.0);
}

// Motor faults (fault injection): a stopped motor spins down on its lag whatever it is told; a
// stuck one holds its speed; kNone gives it back to its commands.
TEST(Thrusters, MotorFaultsStopOrHoldAMotor) {
  const P p = t200_thrusters();
  Thrusters th(p, kNoCommandTimeout);
  command_all(th, 8191, 8191, 8191, 8191);
  for (int k = 0; k < 1000; ++k) th.step(0.001);
  th.set_motor_fault(1, MotorFault::kStopped);
  th.set_motor_fault(2, MotorFault::kStuck, 100.0);
  EXPECT_EQ(th.speed(2), 100.0) << "at once";
  th.step(p.tau_m);
  EXPECT_NEAR(th.speed(1), p.omega_max * std::exp(-1.0), 1e-5) << "one time constant of spin-down";
  for (int k = 0; k < 2000; ++k) th.step(0.001);
  EXPECT_NEAR(th.speed(1), 0.0, 1e-9);
  EXPECT_EQ(th.speed(2), 100.0);
  EXPECT_NEAR(th.speed(0), p.omega_max, 1e-6);
  EXPECT_NEAR(th.speed(3), p.omega_max, 1e-6);
  EXPECT_EQ(th.motor_fault(1), MotorFault::kStopped);
  th.set_motor_fault(2, MotorFault::kStuck, 1e9);
  EXPECT_EQ(th.speed(2), p.omega_max) << "clamped";
  th.set_motor_fault(1, MotorFault::kNone);
  for (int k = 0; k < 2000; ++k) th.step(0.001);
  EXPECT_NEAR(th.speed(1), p.omega_max, 1e-6) << "follows its command again";
  th.set_motor_fault(7, MotorFault::kStopped);  // no such motor: ignored
}

}  // namespace
}  // namespace quv::sim
