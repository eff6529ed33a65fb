// Allocation with a yaw-moment demand (yaw_allocation.hpp). The expectations are independent of
// the implementation: the forward map written out from eq. (14) and the spin directions, the
// closed-form four-row pseudo-inverse when every thrust is forward, the yaw capacity worked out
// by hand from the propellers' limits, and the priority of docs/allocation.md (yaw first).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "allocation_by_hand.hpp"
#include "quv/control/yaw_allocation.hpp"

namespace quv {
namespace {

using P = ThrusterParams<double>;

using Hand = test::HandWrench;
using test::hand_forward;

bool same_bits(const AllocationResult<double>& a, const AllocationResult<double>& b) {
  for (int i = 0; i < 4; ++i)
    if (std::memcmp(&a.omega[i], &b.omega[i], sizeof(double)) != 0 ||
        std::memcmp(&a.thrust[i], &b.thrust[i], sizeof(double)) != 0)
      return false;
  const double x[] = {a.achieved.U1, a.achieved.U2, a.achieved.U3, a.yaw_Nm, a.moment_scale, a.U1_min, a.U1_max};
  const double y[] = {b.achieved.U1, b.achieved.U2, b.achieved.U3, b.yaw_Nm, b.moment_scale, b.U1_min, b.U1_max};
  return std::memcmp(x, y, sizeof x) == 0 && a.flags == b.flags && a.limited.U1 == b.limited.U1 &&
         a.limited.U2 == b.limited.U2 && a.limited.U3 == b.limited.U3;
}

// The largest propeller thrust relative to its own limit (1 = at the limit).
double max_load(const P& p, const AllocationResult<double>& r) {
  double m = 0.0;
  for (double t : r.thrust) m = std::fmax(m, t >= 0 ? t / p.max_forward_thrust() : -t / p.max_reverse_thrust());
  return m;
}

TEST(YawAllocation, ZeroYawIsTodaysAllocationBitForBit) {
  const P p = t200_thrusters();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u1(-300, 300), m(-30, 30);
  for (int k = 0; k < 2000; ++k) {
    const Wrench<double> U{u1(rng), m(rng), m(rng)};
    EXPECT_TRUE(same_bits(allocate(U, 0.0, p), allocate(U, p))) << k;
  }
}

// Every thrust forward: the four rows of (14) with the yaw row C_Q/C_Tf σ are invertible and
// T_i = U1/4 + (r2_i U2 + r3_i U3)/(4d) + σ_i N C_Tf/(4 C_Q).
TEST(YawAllocation, AllForwardIsTheFourRowPseudoInverse) {
  const P p = t200_thrusters();
  const double d = 0.30 * std::sqrt(2.0) / 2.0;
  const double U1 = 120.0, U2 = 6.0, U3 = -4.0, N = 0.8;
  const int r2[4] = {-1, 1, 1, -1}, r3[4] = {-1, -1, 1, 1}, s[4] = {1, -1, 1, -1};
  const AllocationResult<double> r = allocate(Wrench<double>{U1, U2, U3}, N, p);
  EXPECT_EQ(r.flags, 0u);
  for (int i = 0; i < 4; ++i) {
    const double want = U1 / 4 + (r2[i] * U2 + r3[i] * U3) / (4 * d) + s[i] * N * p.C_T_fwd / (4 * p.C_Q);
    EXPECT_GT(want, 0.0);
    EXPECT_NEAR(r.thrust[i], want, 1e-9) << i;
  }
  EXPECT_NEAR(r.yaw_Nm, N, 1e-10);
}

// Demands that fit, some with reverse thrust and mixed signs: the forward map of the speeds gives
// back the whole demand, yaw included.
TEST(YawAllocation, ForwardOfInverseReturnsTheYawDemand) {
  const P p = t200_thrusters();
  const Wrench<double> demands[] = {{0, 0, 0},       {100, 0, 0},   {-100, 0, 0}, {21, 1.9, -1.9},
                                    {0, 5, 0},       {10, 8, 3},    {-30, -6, 9}, {-150, 2, -3},
                                    {120, 11, 13},   {5, 20, -15}};
  const double yaws[] = {-1.5, -0.3, 1e-3, 0.25, 1.0};
  for (const Wrench<double>& U : demands)
    for (double N : yaws) {
      const AllocationResult<double> r = allocate(U, N, p);
      SCOPED_TRACE(::testing::Message() << U.U1 << " " << U.U2 << " " << U.U3 << " N " << N);
      if (r.flags & kAllocYawReduced) {
        // Only where the demand is next to the envelope: some propeller must then be at its limit.
        EXPECT_NEAR(max_load(p, r), 1.0, 1e-9);
        EXPECT_EQ(yaw_limited_side(r, N), N > 0 ? 1 : -1);
      } else {
        EXPECT_EQ(r.flags, 0u);
        const Hand h = hand_forward(p, r.omega);
        EXPECT_NEAR(h.N, N, 1e-9);
        EXPECT_NEAR(r.yaw_Nm, h.N, 1e-12);
      }
      const Hand h = hand_forward(p, r.omega);
      EXPECT_NEAR(h.U1, U.U1, 1e-9);  // U1 and the moments are kept in every case here
      EXPECT_NEAR(h.U2, U.U2, 1e-9);
      EXPECT_NEAR(h.U3, U.U3, 1e-9);
    }
}

// Hovering (U = 0) the yaw capacity is reached with pair A forward and pair B reversed, both at
// the same thrust magnitude T (U1 = 0): the reversed pair reaches −R first, so T = R and
// N_max = C_Q (2R/C_Tf + 2R/C_Tr) = 2 R C_Q (1/C_Tf + 1/C_Tr).
TEST(YawAllocation, YawGivenUpFirstAtHover) {
  const P p = t200_thrusters();
  const double R = p.max_reverse_thrust();
  const double N_max = 2 * R * p.C_Q * (1 / p.C_T_fwd + 1 / p.C_T_rev);
  for (double sign : {+1.0, -1.0}) {
    const AllocationResult<double> r = allocate(Wrench<double>{0, 0, 0}, sign * 10.0, p);
    EXPECT_EQ(r.flags, kAllocYawReduced);
    EXPECT_EQ(yaw_limited_side(r, sign * 10.0), int(sign));
    EXPECT_NEAR(r.yaw_Nm, sign * N_max, 1e-9);
    EXPECT_NEAR(r.achieved.U1, 0.0, 1e-9);
    EXPECT_NEAR(r.achieved.U2, 0.0, 1e-9);
    EXPECT_NEAR(r.achieved.U3, 0.0, 1e-9);
    EXPECT_NEAR(max_load(p, r), 1.0, 1e-9);
    // Just below the capacity nothing is cut.
    const AllocationResult<double> q = allocate(Wrench<double>{0, 0, 0}, sign * N_max * (1 - 1e-6), p);
    EXPECT_EQ(q.flags, 0u);
    EXPECT_NEAR(q.yaw_Nm, sign * N_max * (1 - 1e-6), 1e-9);
  }
}

// U1 out of reach even with zero yaw: the yaw goes entirely, then U1 as today.
TEST(YawAllocation, ThrustOutOfReachDropsTheYaw) {
  const P p = t200_thrusters();
  const Wrench<double> U{400.0, 8.0, 0.0};
  const AllocationResult<double> r = allocate(U, 0.7, p);
  const AllocationResult<double> z = allocate(U, p);
  EXPECT_EQ(r.flags, kAllocThrustReduced | kAllocYawReduced);
  EXPECT_EQ(r.limited.U1, +1);
  EXPECT_NEAR(r.yaw_Nm, 0.0, 1e-12);
  EXPECT_EQ(r.achieved.U1, z.achieved.U1);
  // And the moments too large: scaled, U1 cut, yaw dropped.
  const AllocationResult<double> s = allocate(Wrench<double>{0.0, 60.0, 10.0}, 0.5, p);
  EXPECT_TRUE(s.flags & kAllocMomentsScaled);
  EXPECT_TRUE(s.flags & kAllocYawReduced);
}

// Near the top of U1, the yaw is cut so that U1 stays exactly: the thrusts give U1 to rounding,
// the yaw keeps its sign and a propeller sits at its limit.
TEST(YawAllocation, ThrustKeptBeforeYaw) {
  const P p = t200_thrusters();
  const double F = p.max_forward_thrust();
  const Wrench<double> U{4 * F - 10.0, 0.0, 0.0};  // 10 N below the top, no moment
  const AllocationResult<double> r = allocate(U, 3.0, p);
  EXPECT_EQ(r.flags, kAllocYawReduced);
  const Hand h = hand_forward(p, r.omega);
  EXPECT_NEAR(h.U1, U.U1, 1e-9);
  EXPECT_GT(h.N, 0.0);
  EXPECT_LT(h.N, 3.0);
  // By hand: all forward, pair A at F each (level 2Ω²), pair B at (U1 − 2F)/2 each, so
  // N = C_Q (2F − (U1 − 2F))/C_Tf = C_Q · 10 N / C_Tf.
  EXPECT_NEAR(h.N, p.C_Q * 10.0 / p.C_T_fwd, 1e-9);
  EXPECT_NEAR(max_load(p, r), 1.0, 1e-12);
}

// Random demands: limits never exceeded; U2, U3 kept unless scaled; U1 kept unless flagged; the
// yaw either met or cut toward zero with the flag, and never beyond the demand.
TEST(YawAllocation, RandomDemandsHonourThePriority) {
  const P p = t200_thrusters();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u1(-250, 260), m(-25, 25), n(-5, 5);
  int cut = 0;
  for (int k = 0; k < 5000; ++k) {
    const Wrench<double> U{u1(rng), m(rng), m(rng)};
    const double N = n(rng);
    const AllocationResult<double> r = allocate(U, N, p);
    SCOPED_TRACE(k);
    ASSERT_TRUE(r.ok());
    const Hand h = hand_forward(p, r.omega);
    for (double w : r.omega) EXPECT_LE(std::fabs(w), p.omega_max);
    if (!(r.flags & kAllocMomentsScaled)) {
      EXPECT_NEAR(h.U2, U.U2, 1e-8);
      EXPECT_NEAR(h.U3, U.U3, 1e-8);
    }
    if (!(r.flags & kAllocThrustReduced)) {
      EXPECT_NEAR(h.U1, U.U1, 1e-8);
    }
    if (r.flags & kAllocYawReduced) {
      ++cut;
      EXPECT_LE(std::fabs(h.N), std::fabs(N) + 1e-9);
      EXPECT_GE(h.N * N, -1e-12);
    } else {
      EXPECT_NEAR(h.N, N, 1e-8);
    }
    EXPECT_NEAR(r.achieved.U1, h.U1, 1e-9);
    EXPECT_NEAR(r.yaw_Nm, h.N, 1e-9);
    EXPECT_LE(r.U1_min, h.U1 + 1e-8);
    EXPECT_GE(r.U1_max, h.U1 - 1e-8);
  }
  EXPECT_GT(cut, 100);  // the sweep does reach the yaw limit
}

// The cut yaw is the largest that keeps U1: a little more yaw with the same U needs a thrust
// beyond its limit (checked by asking the unconstrained four-row inverse for it).
TEST(YawAllocation, CutYawIsTheLargestThatFits) {
  const P p = t200_thrusters();
  const Wrench<double> U{60.0, 5.0, -3.0};
  const AllocationResult<double> r = allocate(U, 4.0, p);
  ASSERT_TRUE(r.flags & kAllocYawReduced);
  const double more = r.yaw_Nm * 1.001;
  const AllocationResult<double> q = allocate(U, more, p);
  EXPECT_TRUE(q.flags & kAllocYawReduced);
  EXPECT_NEAR(q.yaw_Nm, r.yaw_Nm, 1e-9);
  const AllocationResult<double> less = allocate(U, r.yaw_Nm * 0.999, p);
  EXPECT_EQ(less.flags, 0u);
}

TEST(YawAllocation, NonFiniteYawOrNoTorqueCoefficient) {
  P p = t200_thrusters();
  const Wrench<double> U{50, 1, 1};
  EXPECT_EQ(allocate(U, std::nan(""), p).flags, kAllocNonFiniteDemand);
  EXPECT_EQ(allocate(U, std::numeric_limits<double>::infinity(), p).flags, kAllocNonFiniteDemand);
  p.C_Q = 0.0;
  const AllocationResult<double> r = allocate(U, 1.0, p);
  EXPECT_EQ(r.flags, kAllocYawReduced);
  EXPECT_TRUE(same_bits(allocate(U, p), [&] {
    AllocationResult<double> c = r;
    c.flags = 0;
    return c;
  }()));
}

TEST(YawAllocation, FloatMatchesDouble) {
  const ThrusterParams<float> pf = t200_thrusters().cast<float>();
  const AllocationResult<float> r = allocate(Wrench<float>{80.f, 3.f, -2.f}, 0.6f, pf);
  EXPECT_EQ(r.flags, 0u);
  EXPECT_NEAR(r.yaw_Nm, 0.6f, 2e-3f);
}

}  // namespace
}  // namespace quv
