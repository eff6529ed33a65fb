// Thrust allocation unit tests. The expectations are written out here independently of
// allocation.hpp: the forward map literally as eq. (14) of the paper with signed speeds
// (T_i = C_T Ω_i|Ω_i|, errata E19) and the reaction torque from the spin directions of §II-A,
// limits from the propeller's own thrust law, and hand-derived boundary values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "allocation_by_hand.hpp"
#include "quv/control/allocation.hpp"
#include "quv/control/thruster_params.hpp"

namespace quv {
namespace {

using P = ThrusterParams<double>;

using Hand = test::HandWrench;
using test::hand_forward;

double hand_thrust(const P& p, double om) { return (om >= 0.0 ? p.C_T_fwd : p.C_T_rev) * om * std::fabs(om); }

// Scale for "exact up to rounding" comparisons of wrenches of order 100 N.
constexpr double kTolN = 1e-9;

void expect_achieved_is_forward(const P& p, const AllocationResult<double>& r) {
  const Hand h = hand_forward(p, r.omega);
  EXPECT_NEAR(r.achieved.U1, h.U1, kTolN);
  EXPECT_NEAR(r.achieved.U2, h.U2, kTolN);
  EXPECT_NEAR(r.achieved.U3, h.U3, kTolN);
  EXPECT_NEAR(r.yaw_Nm, h.N, kTolN);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(std::fabs(r.omega[i]), p.omega_max) << "propeller " << i + 1;
    EXPECT_NEAR(r.thrust[i], hand_thrust(p, r.omega[i]), kTolN);
  }
}

// Demands that fit the T200 set, including ones needing reverse thrust on some propellers.
std::vector<Wrench<double>> feasible_demands() {
  return {{0.0, 0.0, 0.0},    {100.0, 0.0, 0.0},  {-100.0, 0.0, 0.0}, {120.0, 11.0, 13.0},
          {120.0, -11.0, 13.0}, {21.0, 1.9, -1.9}, {0.0, 5.0, 0.0},    {0.0, 0.0, -5.0},
          {10.0, 8.0, 3.0},   {-30.0, -6.0, 9.0}, {-150.0, 2.0, -3.0}, {200.0, 4.0, 4.0},
          {5.0, 20.0, -15.0}, {-5.0, -25.0, 12.0}};
}

TEST(Allocation, T200DefaultsAreThePublishedFigures) {
  const P p = t200_thrusters();
  EXPECT_NEAR(p.max_forward_thrust(), 6.7 * 9.80665, 1e-9);
  EXPECT_NEAR(p.max_reverse_thrust(), 5.05 * 9.80665, 1e-9);
  EXPECT_NEAR(p.omega_max, 3900.0 * 2.0 * 3.14159265358979323846 / 60.0, 1e-9);
  EXPECT_NEAR(p.C_Q * p.omega_max * p.omega_max, 1.10, 1e-12);
  EXPECT_EQ(p.raw_max, 8191);
  EXPECT_NEAR(p.lever(), 0.30 / std::sqrt(2.0), 1e-15);
  EXPECT_TRUE(thruster_params_valid(p));
}

// The forward map equals eq. (14) written by hand, for random signed speeds.
TEST(Allocation, ForwardMapIsEq14WithReactionTorque) {
  const P p = t200_thrusters();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> om(-p.omega_max, p.omega_max);
  for (int k = 0; k < 200; ++k) {
    const double w[4] = {om(rng), om(rng), om(rng), om(rng)};
    const PropellerWrench<double> f = forward_from_speed(p, w);
    const Hand h = hand_forward(p, w);
    EXPECT_NEAR(f.U.U1, h.U1, 1e-12);
    EXPECT_NEAR(f.U.U2, h.U2, 1e-12);
    EXPECT_NEAR(f.U.U3, h.U3, 1e-12);
    EXPECT_NEAR(f.N, h.N, 1e-12);
  }
}

// A T = [U1, U2, U3, N] with the row-4 coefficients picked by each thrust's sign.
TEST(Allocation, EffectivenessMatrixTimesThrustIsForwardMap) {
  const P p = t200_thrusters();
  const double w[4] = {300.0, -150.0, 20.0, -400.0};
  double t[4];
  bool rev[4];
  for (int i = 0; i < 4; ++i) {
    t[i] = hand_thrust(p, w[i]);
    rev[i] = t[i] < 0.0;
  }
  const Effectiveness<double> A = effectiveness_matrix(p, rev);
  double y[4] = {0, 0, 0, 0};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) y[r] += A.a[r][c] * t[c];
  const Hand h = hand_forward(p, w);
  EXPECT_NEAR(y[0], h.U1, 1e-12);
  EXPECT_NEAR(y[1], h.U2, 1e-12);
  EXPECT_NEAR(y[2], h.U3, 1e-12);
  EXPECT_NEAR(y[3], h.N, 1e-12);
}

// Paper text after (14): increasing Ω2 and Ω3 raises U2. §II-A: raising M3, M4 over M1, M2 gives
// the "pitch forward" moment, +U3 by (14); raising M2, M4 over M1, M3 yaws clockwise (N < 0).
TEST(Allocation, Eq14SignConventions) {
  const P p = t200_thrusters();
  const double base[4] = {200.0, 200.0, 200.0, 200.0};
  const PropellerWrench<double> f0 = forward_from_speed(p, base);
  EXPECT_NEAR(f0.U.U1, 4.0 * p.C_T_fwd * 200.0 * 200.0, 1e-12);
  EXPECT_NEAR(f0.U.U2, 0.0, 1e-12);
  EXPECT_NEAR(f0.U.U3, 0.0, 1e-12);
  EXPECT_NEAR(f0.N, 0.0, 1e-15);

  const double roll[4] = {200.0, 210.0, 210.0, 200.0};
  const PropellerWrench<double> fr = forward_from_speed(p, roll);
  EXPECT_GT(fr.U.U2, 0.0);
  EXPECT_NEAR(fr.U.U3, 0.0, 1e-12);
  EXPECT_NEAR(fr.N, 0.0, 1e-15);

  const double pitch[4] = {200.0, 200.0, 210.0, 210.0};
  const PropellerWrench<double> fp = forward_from_speed(p, pitch);
  EXPECT_GT(fp.U.U3, 0.0);
  EXPECT_NEAR(fp.U.U2, 0.0, 1e-12);

  const double yaw[4] = {190.0, 210.0, 190.0, 210.0};
  const PropellerWrench<double> fy = forward_from_speed(p, yaw);
  EXPECT_LT(fy.N, 0.0);
  EXPECT_NEAR(fy.N, p.C_Q * 2.0 * (190.0 * 190.0 - 210.0 * 210.0), 1e-15);
  EXPECT_NEAR(fy.U.U2, 0.0, 1e-12);
  EXPECT_NEAR(fy.U.U3, 0.0, 1e-12);
}

// forward(allocate(U)) = U with N = 0 and no flag, for demands that fit.
TEST(Allocation, ForwardOfInverseIsIdentityWithZeroYaw) {
  const P p = t200_thrusters();
  for (const Wrench<double>& U : feasible_demands()) {
    const AllocationResult<double> r = allocate(U, p);
    SCOPED_TRACE(::testing::Message() << "U = " << U.U1 << ", " << U.U2 << ", " << U.U3);
    EXPECT_EQ(r.flags, 0u);
    EXPECT_FALSE(r.saturated());
    EXPECT_EQ(r.moment_scale, 1.0);
    const Hand h = hand_forward(p, r.omega);
    EXPECT_NEAR(h.U1, U.U1, kTolN);
    EXPECT_NEAR(h.U2, U.U2, kTolN);
    EXPECT_NEAR(h.U3, U.U3, kTolN);
    EXPECT_NEAR(h.N, 0.0, 1e-12);
    expect_achieved_is_forward(p, r);
  }
}

// With no reverse thrust needed every thrust has the same C_T, and the zero-yaw inverse is the
// pseudo-inverse T_i = U1/4 + (r2_i U2 + r3_i U3)/(4d) of the three orthogonal rows of (14).
TEST(Allocation, AllForwardIsThePseudoInverse) {
  const P p = t200_thrusters();
  const double d = 0.30 * std::sqrt(2.0) / 2.0;
  const Wrench<double> U{120.0, 11.0, 13.0};
  const double want[4] = {U.U1 / 4 - (U.U2 + U.U3) / (4 * d), U.U1 / 4 + (U.U2 - U.U3) / (4 * d),
                          U.U1 / 4 + (U.U2 + U.U3) / (4 * d), U.U1 / 4 - (U.U2 - U.U3) / (4 * d)};
  const AllocationResult<double> r = allocate(U, p);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(want[i], 0.0);
    EXPECT_NEAR(r.thrust[i], want[i], 1e-10);
    EXPECT_NEAR(r.omega[i], std::sqrt(want[i] / p.C_T_fwd), 1e-9);
  }
  // The same pseudo-inverse with all thrusts reversed (uniform C_T_rev).
  const Wrench<double> D{-120.0, 5.0, -3.0};
  const AllocationResult<double> q = allocate(D, p);
  const double wd[4] = {D.U1 / 4 - (D.U2 + D.U3) / (4 * d), D.U1 / 4 + (D.U2 - D.U3) / (4 * d),
                        D.U1 / 4 + (D.U2 + D.U3) / (4 * d), D.U1 / 4 - (D.U2 - D.U3) / (4 * d)};
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(wd[i], 0.0);
    EXPECT_NEAR(q.thrust[i], wd[i], 1e-10);
    EXPECT_NEAR(q.omega[i], -std::sqrt(-wd[i] / p.C_T_rev), 1e-9);
  }
}

// When signs mix, the pseudo-inverse would leave a yaw moment (C_T_fwd ≠ C_T_rev); the
// allocation shifts thrust between the diagonal pairs to cancel it exactly.
TEST(Allocation, MixedSignsStillZeroYaw) {
  const P p = t200_thrusters();
  const double d = p.lever();
  // Low thrust, roll and pitch: M1 reverse in the CW pair, M4 reverse in the CCW pair, with
  // different differences in the two pairs (pure roll alone would balance by symmetry).
  const Wrench<double> U{5.0, 20.0, 10.0};
  const double pinv[4] = {U.U1 / 4 - (U.U2 + U.U3) / (4 * d), U.U1 / 4 + (U.U2 - U.U3) / (4 * d),
                          U.U1 / 4 + (U.U2 + U.U3) / (4 * d), U.U1 / 4 - (U.U2 - U.U3) / (4 * d)};
  double pinv_om[4];
  for (int i = 0; i < 4; ++i) {
    const double ct = pinv[i] >= 0 ? p.C_T_fwd : p.C_T_rev;
    pinv_om[i] = (pinv[i] >= 0 ? 1.0 : -1.0) * std::sqrt(std::fabs(pinv[i]) / ct);
  }
  EXPECT_GT(std::fabs(hand_forward(p, pinv_om).N), 1e-3);  // the naive answer yaws

  const AllocationResult<double> r = allocate(U, p);
  EXPECT_EQ(r.flags, 0u);
  EXPECT_LT(r.thrust[0], 0.0);
  EXPECT_GT(r.thrust[2], 0.0);
  EXPECT_LT(r.thrust[3], 0.0);
  EXPECT_GT(r.thrust[1], 0.0);
  double t[4];
  zero_yaw_thrusts(p, U, t);  // the unlimited inverse gives the same thrusts here
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(t[i], r.thrust[i], 1e-10);
  const Hand h = hand_forward(p, r.omega);
  EXPECT_NEAR(h.N, 0.0, 1e-12);
  EXPECT_NEAR(h.U1, U.U1, kTolN);
  EXPECT_NEAR(h.U2, U.U2, kTolN);
  EXPECT_NEAR(h.U3, U.U3, kTolN);
  // Zero yaw is Σ Ω|Ω| equal on the two diagonals, whatever C_Q is.
  const double x[4] = {r.omega[0] * std::fabs(r.omega[0]), r.omega[1] * std::fabs(r.omega[1]),
                       r.omega[2] * std::fabs(r.omega[2]), r.omega[3] * std::fabs(r.omega[3])};
  EXPECT_NEAR(x[0] + x[2], x[1] + x[3], 1e-8);
}

// Priority 2: too much U1. Moments and zero yaw are kept exactly; U1 goes to the largest
// attainable value. Pure roll by hand: each pair at difference D = U2/(2d), the larger thrust
// at F, so U1_max = 2(F + F − D) = 4F − U2/d; at the other end U1_min = −4R + U2/d.
TEST(Allocation, ThrustGivenUpFirstMomentsKeptExactly) {
  const P p = t200_thrusters();
  const double F = 6.7 * 9.80665, R = 5.05 * 9.80665, d = 0.30 * std::sqrt(2.0) / 2.0;
  const double U2 = 8.0;
  {
    const AllocationResult<double> r = allocate(Wrench<double>{400.0, U2, 0.0}, p);
    EXPECT_EQ(r.flags, static_cast<unsigned>(kAllocThrustReduced));
    EXPECT_TRUE(r.saturated());
    EXPECT_EQ(r.limited.U1, +1);  // cut from above; the moments were not cut
    EXPECT_EQ(r.limited.U2, 0);
    EXPECT_EQ(r.limited.U3, 0);
    EXPECT_NEAR(r.achieved.U1, 4 * F - U2 / d, 1e-9);
    EXPECT_NEAR(r.U1_max, 4 * F - U2 / d, 1e-9);
    EXPECT_NEAR(r.achieved.U2, U2, kTolN);
    EXPECT_NEAR(r.achieved.U3, 0.0, kTolN);
    EXPECT_NEAR(r.yaw_Nm, 0.0, 1e-12);
    EXPECT_NEAR(r.omega[1], p.omega_max, 1e-9);  // M2, M3: the larger of each pair at the limit
    EXPECT_NEAR(r.omega[2], p.omega_max, 1e-9);
    expect_achieved_is_forward(p, r);
  }
  {
    const AllocationResult<double> r = allocate(Wrench<double>{-400.0, U2, 0.0}, p);
    EXPECT_EQ(r.flags, static_cast<unsigned>(kAllocThrustReduced));
    EXPECT_EQ(r.limited.U1, -1);
    EXPECT_NEAR(r.achieved.U1, -4 * R + U2 / d, 1e-9);
    EXPECT_NEAR(r.U1_min, -4 * R + U2 / d, 1e-9);
    EXPECT_NEAR(r.achieved.U2, U2, kTolN);
    EXPECT_NEAR(r.achieved.U3, 0.0, kTolN);
    EXPECT_NEAR(r.yaw_Nm, 0.0, 1e-12);
    EXPECT_NEAR(r.omega[0], -p.omega_max, 1e-9);
    EXPECT_NEAR(r.omega[3], -p.omega_max, 1e-9);
    expect_achieved_is_forward(p, r);
  }
  // Nearest: just inside the boundary needs no flag, just outside does.
  const double top = 4 * F - U2 / d;
  EXPECT_EQ(allocate(Wrench<double>{top - 1e-6, U2, 0.0}, p).flags, 0u);
  EXPECT_EQ(allocate(Wrench<double>{top + 1e-6, U2, 0.0}, p).flags, static_cast<unsigned>(kAllocThrustReduced));
}

// The attainable U1 interval with general moments: every demand inside is met exactly, and a
// demand beyond it lands on its end with the moments unchanged.
TEST(Allocation, ThrustIntervalIsTight) {
  const P p = t200_thrusters();
  const double U2 = 12.0, U3 = -7.0;
  const AllocationResult<double> ref = allocate(Wrench<double>{0.0, U2, U3}, p);
  ASSERT_EQ(ref.flags, 0u);
  ASSERT_LT(ref.U1_min, 0.0);
  ASSERT_GT(ref.U1_max, 0.0);
  for (int k = 0; k <= 20; ++k) {
    // both ends exactly (a + (b − a) need not round to b)
    const double U1 = k == 20 ? ref.U1_max : ref.U1_min + (ref.U1_max - ref.U1_min) * k / 20.0;
    const AllocationResult<double> r = allocate(Wrench<double>{U1, U2, U3}, p);
    EXPECT_EQ(r.flags, 0u) << U1;
    EXPECT_NEAR(r.achieved.U1, U1, 1e-8);
    EXPECT_NEAR(r.achieved.U2, U2, kTolN);
    EXPECT_NEAR(r.achieved.U3, U3, kTolN);
    EXPECT_NEAR(r.yaw_Nm, 0.0, 1e-12);
  }
  const AllocationResult<double> hi = allocate(Wrench<double>{ref.U1_max + 50.0, U2, U3}, p);
  EXPECT_NEAR(hi.achieved.U1, ref.U1_max, 1e-9);
  EXPECT_NEAR(hi.achieved.U2, U2, kTolN);
  EXPECT_NEAR(hi.achieved.U3, U3, kTolN);
  // At the top end some propeller runs at +omega_max; at the bottom one at −omega_max.
  double top = 0.0;
  for (double w : hi.omega) top = std::fmax(top, w);
  EXPECT_NEAR(top, p.omega_max, 1e-9);
  const AllocationResult<double> lo = allocate(Wrench<double>{ref.U1_min - 50.0, U2, U3}, p);
  double bottom = 0.0;
  for (double w : lo.omega) bottom = std::fmin(bottom, w);
  EXPECT_NEAR(bottom, -p.omega_max, 1e-9);
  EXPECT_NEAR(lo.achieved.U1, ref.U1_min, 1e-9);
}

// Priority 3: moments that no U1 can carry are scaled uniformly by the largest feasible factor.
// By hand: with U2, U3 > 0 the CW pair carries T3 − T1 = (U2 + U3)/(2d), at most F + R (M3 at
// +omega_max, M1 at −omega_max), so k = 2d(F + R)/(U2 + U3).
TEST(Allocation, MomentsScaledUniformlyWhenTheyCannotFit) {
  const P p = t200_thrusters();
  const double F = 6.7 * 9.80665, R = 5.05 * 9.80665, d = 0.30 * std::sqrt(2.0) / 2.0;
  const Wrench<double> U{40.0, 60.0, 30.0};
  const double k = 2 * d * (F + R) / (U.U2 + U.U3);
  ASSERT_LT(k, 1.0);
  const AllocationResult<double> r = allocate(U, p);
  EXPECT_TRUE(r.flags & kAllocMomentsScaled);
  EXPECT_TRUE(r.saturated());
  EXPECT_EQ(r.limited.U2, +1);
  EXPECT_EQ(r.limited.U3, +1);
  EXPECT_NEAR(r.moment_scale, k, 1e-12);
  EXPECT_NEAR(r.achieved.U2, k * U.U2, 1e-8);
  EXPECT_NEAR(r.achieved.U3, k * U.U3, 1e-8);
  EXPECT_NEAR(r.achieved.U2 / r.achieved.U3, U.U2 / U.U3, 1e-9);  // direction kept
  EXPECT_NEAR(r.yaw_Nm, 0.0, 1e-9);
  EXPECT_NEAR(r.omega[2], p.omega_max, 1e-6);
  EXPECT_NEAR(r.omega[0], -p.omega_max, 1e-6);
  expect_achieved_is_forward(p, r);
  // A slightly smaller factor needs no scaling.
  const AllocationResult<double> in = allocate(Wrench<double>{0.0, 0.999 * k * U.U2, 0.999 * k * U.U3}, p);
  EXPECT_FALSE(in.flags & kAllocMomentsScaled);
  EXPECT_NEAR(in.achieved.U2, 0.999 * k * U.U2, kTolN);
}

// Random demands over and far beyond the envelope: the speed limit holds, yaw stays zero, the
// achieved wrench is the forward map, flags say what was given up, and unflagged means exact.
TEST(Allocation, LimitsNeverExceededAndFlagsHonest) {
  const P p = t200_thrusters();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u1(-600.0, 600.0), mom(-80.0, 80.0);
  int n_exact = 0, n_u1 = 0, n_scaled = 0;
  for (int k = 0; k < 3000; ++k) {
    const Wrench<double> U{u1(rng), mom(rng) * (k % 3 == 0 ? 0.2 : 1.0), mom(rng) * (k % 3 == 0 ? 0.2 : 1.0)};
    const AllocationResult<double> r = allocate(U, p);
    ASSERT_TRUE(r.ok());
    expect_achieved_is_forward(p, r);
    EXPECT_NEAR(r.yaw_Nm, 0.0, 1e-9);
    // The sides the allocation reports as cut follow from the demand against what it could give:
    // U1 above U1_max (or below U1_min) when given up, the moments' signs when scaled.
    const int want_u1 = !(r.flags & kAllocThrustReduced) ? 0 : (U.U1 > r.U1_max ? +1 : -1);
    EXPECT_EQ(r.limited.U1, want_u1) << k;
    const bool scaled = (r.flags & kAllocMomentsScaled) != 0;
    EXPECT_EQ(r.limited.U2, scaled ? (U.U2 > 0 ? 1 : -1) : 0) << k;
    EXPECT_EQ(r.limited.U3, scaled ? (U.U3 > 0 ? 1 : -1) : 0) << k;
    if (r.flags == 0) {
      ++n_exact;
      EXPECT_NEAR(r.achieved.U1, U.U1, 1e-8);
      EXPECT_NEAR(r.achieved.U2, U.U2, 1e-8);
      EXPECT_NEAR(r.achieved.U3, U.U3, 1e-8);
    } else if (r.flags == kAllocThrustReduced) {
      ++n_u1;
      EXPECT_NEAR(r.achieved.U2, U.U2, 1e-8);
      EXPECT_NEAR(r.achieved.U3, U.U3, 1e-8);
      EXPECT_TRUE(std::fabs(r.achieved.U1 - r.U1_min) < 1e-8 || std::fabs(r.achieved.U1 - r.U1_max) < 1e-8);
      EXPECT_TRUE(U.U1 > r.U1_max || U.U1 < r.U1_min);
    } else {
      ++n_scaled;
      EXPECT_TRUE(r.flags & kAllocMomentsScaled);
      EXPECT_LT(r.moment_scale, 1.0);
      EXPECT_NEAR(r.achieved.U2, r.moment_scale * U.U2, 1e-7);
      EXPECT_NEAR(r.achieved.U3, r.moment_scale * U.U3, 1e-7);
    }
  }
  EXPECT_GT(n_exact, 100);  // every branch was exercised
  EXPECT_GT(n_u1, 100);
  EXPECT_GT(n_scaled, 100);
}

// The paper's scenarios: the T200 set carries the helix/aggressive envelope unsaturated.
TEST(Allocation, PaperScenarioEnvelopeFits) {
  const P p = t200_thrusters();
  for (const Wrench<double>& U : {Wrench<double>{120.0, 11.0, 13.0}, Wrench<double>{120.0, -11.0, -13.0},
                                  Wrench<double>{30.0, 19.0, 0.5}, Wrench<double>{250.0, 0.0, 0.0},
                                  Wrench<double>{-150.0, 3.6, 3.5}}) {
    const AllocationResult<double> r = allocate(U, p);
    EXPECT_EQ(r.flags, 0u) << U.U1 << " " << U.U2 << " " << U.U3;
    double m = 0.0;
    for (double w : r.omega) m = std::fmax(m, std::fabs(w));
    EXPECT_LT(m, p.omega_max);
  }
  // 120 N with 11 and 13 N m together: the busiest propeller at 30 + 24/(4d) N, 89 % of F.
  const AllocationResult<double> r = allocate(Wrench<double>{120.0, 11.0, 13.0}, p);
  const double d = 0.30 * std::sqrt(2.0) / 2.0;
  EXPECT_NEAR(r.thrust[2], 30.0 + 24.0 / (4 * d), 1e-9);
  EXPECT_LT(r.thrust[2] / p.max_forward_thrust(), 0.9);
}

TEST(Allocation, NonFiniteDemandGivesZeroAndFlag) {
  const P p = t200_thrusters();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Wrench<double>& U : {Wrench<double>{nan, 0.0, 0.0}, Wrench<double>{10.0, nan, 0.0},
                                  Wrench<double>{10.0, 1.0, -inf}, Wrench<double>{inf, 0.0, 0.0}}) {
    const AllocationResult<double> r = allocate(U, p);
    EXPECT_EQ(r.flags, static_cast<unsigned>(kAllocNonFiniteDemand));
    EXPECT_FALSE(r.ok());
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(r.omega[i], 0.0);
      EXPECT_EQ(r.thrust[i], 0.0);
    }
    EXPECT_EQ(r.achieved.U1, 0.0);
    EXPECT_EQ(r.achieved.U2, 0.0);
    EXPECT_EQ(r.achieved.U3, 0.0);
    EXPECT_EQ(r.yaw_Nm, 0.0);
  }
  P bad = p;
  bad.C_T_rev = nan;
  EXPECT_EQ(allocate(Wrench<double>{10.0, 0.0, 0.0}, bad).flags, static_cast<unsigned>(kAllocInvalidParams));
  bad = p;
  bad.b = 0.0;
  EXPECT_EQ(allocate(Wrench<double>{10.0, 0.0, 0.0}, bad).flags, static_cast<unsigned>(kAllocInvalidParams));
}

// RawCommand: ±8191 steps over ±omega_max, round to nearest (halves away from zero), clamp.
// omega_max = 8191 rad/s makes one step exactly 1 rad/s, so the halves are exact.
TEST(Allocation, RawCommandRoundingAndClamping) {
  P p = t200_thrusters();
  p.omega_max = 8191.0;
  EXPECT_EQ(omega_to_raw(p, 0.0), 0);
  EXPECT_EQ(omega_to_raw(p, 2.4999), 2);
  EXPECT_EQ(omega_to_raw(p, 2.5), 3);
  EXPECT_EQ(omega_to_raw(p, -2.5), -3);
  EXPECT_EQ(omega_to_raw(p, -2.4999), -2);
  EXPECT_EQ(omega_to_raw(p, 0.4999), 0);
  EXPECT_EQ(omega_to_raw(p, -0.5), -1);
  EXPECT_EQ(omega_to_raw(p, 8190.6), 8191);
  EXPECT_EQ(omega_to_raw(p, 8191.0), 8191);
  EXPECT_EQ(omega_to_raw(p, 1e9), 8191);
  EXPECT_EQ(omega_to_raw(p, -1e9), -8191);
  EXPECT_EQ(omega_to_raw(p, std::numeric_limits<double>::infinity()), 8191);
  EXPECT_EQ(omega_to_raw(p, -std::numeric_limits<double>::infinity()), -8191);
  EXPECT_EQ(omega_to_raw(p, std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(raw_to_omega(p, 8191), 8191.0);
  EXPECT_EQ(raw_to_omega(p, -8192), -8191.0);  // the int14 end that ±8191 does not use
  EXPECT_EQ(raw_to_omega(p, 20000), 8191.0);
  EXPECT_EQ(raw_to_omega(p, -37), -37.0);

  // T200: every raw value survives raw -> omega -> raw, and omega -> raw -> omega is within half
  // a step (omega_max/8191 = 0.0499 rad/s).
  const P t = t200_thrusters();
  for (int raw = -8191; raw <= 8191; ++raw) ASSERT_EQ(omega_to_raw(t, raw_to_omega<double>(t, raw)), raw);
  const double step = t.omega_max / 8191.0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> om(-t.omega_max, t.omega_max);
  for (int k = 0; k < 2000; ++k) {
    const double w = om(rng);
    EXPECT_LE(std::fabs(raw_to_omega<double>(t, omega_to_raw(t, w)) - w), 0.5 * step + 1e-12);
  }
}

// The float instantiation agrees with double to float precision.
TEST(Allocation, FloatMatchesDouble) {
  const P p = t200_thrusters();
  const ThrusterParams<float> pf = p.cast<float>();
  for (const Wrench<double>& U : feasible_demands()) {
    const AllocationResult<double> r = allocate(U, p);
    const AllocationResult<float> f =
        allocate(Wrench<float>{float(U.U1), float(U.U2), float(U.U3)}, pf);
    EXPECT_EQ(f.flags, r.flags);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.omega[i], r.omega[i], 2e-3 * p.omega_max);
    EXPECT_NEAR(f.achieved.U1, U.U1, 1e-3);
    EXPECT_NEAR(f.yaw_Nm, 0.0f, 1e-5);
  }
}

}  // namespace
}  // namespace quv
