#pragma once
// Thrust allocation with a yaw-moment demand N_d (the fourth channel, for the heading loop).
// Derivation: docs/allocation.md, "A yaw demand". Header-only, templated on the scalar, no heap,
// no exceptions, no I/O; math only through quv::sm.
//
// With N_d the diagonal pairs no longer share one level: x1 + x3 = y_A = y + n and
// x2 + x4 = y_B = y − n with n = N_d/(2 C_Q), since N = C_Q (y_A − y_B). For a fixed n,
// U1(y) = S_A(y + n) + S_B(y − n) is still strictly increasing and piecewise linear in y (the pairs'
// breakpoints move by ∓n), so the inverse stays a one-dimensional monotone search.
//
// Priority when the demand does not fit (PX4 and ArduSub keep roll/pitch and thrust before yaw):
//   1. the moments U2, U3 as in allocate(): kept, or scaled as a pair if they alone cannot fit;
//   2. U1: if it is out of reach even with zero yaw, the yaw is given up entirely and the result
//      is allocate()'s (U1 moved to the nearest attainable value);
//   3. the yaw: n is clamped to the interval [n_lo, n_hi] of yaws with which U1 stays exactly
//      attainable (it contains 0), flag kAllocYawReduced. The yaw is only ever cut toward zero,
//      so the side cut is sgn(N_d) (yaw_limited_side()).
// N_d = 0 is allocate() itself, bit for bit (and costs one comparison more).
#include "quv/control/allocation.hpp"

namespace quv {

/// The side the yaw channel was cut to: sgn(N_d) when kAllocYawReduced is set, else 0.
template <class T> int yaw_limited_side(const AllocationResult<T>& r, T N_d) {
  return (r.flags & kAllocYawReduced) != 0 ? int(sm::sgn(N_d)) : 0;
}

namespace alloc_detail {

// The inverse of pair_sum(): the level of a pair with difference D and thrust sum S,
// G(S) = g((S − |D|)/2) + g((S + |D|)/2).
template <class T> T pair_level(const ThrusterParams<T>& p, T S, T D) {
  const T a = sm::abs(D);
  return level_of_thrust(p, (S - a) / T(2)) + level_of_thrust(p, (S + a) / T(2));
}

// U1 with the pairs at levels y + n (A) and y − n (B).
template <class T> T thrust_at_level_yaw(const ThrusterParams<T>& p, T y, T n, T D_A, T D_B) {
  return pair_sum(p, y + n, D_A) + pair_sum(p, y - n, D_B);
}

// The y with U1(y; n) = U1 (no limits): level_for_thrust() with A's breakpoints moved by −n and
// B's by +n. Above all of them every thrust is forward and U1 = C_Tf (y + n) + C_Tf (y − n).
template <class T> T level_for_thrust_yaw(const ThrusterParams<T>& p, T U1, T n, T D_A, T D_B) {
  const T a = sm::abs(D_A), b = sm::abs(D_B);
  T bp[4] = {-a / p.C_T_rev - n, -b / p.C_T_rev + n, a / p.C_T_fwd - n, b / p.C_T_fwd + n};
  sort_breakpoints(bp);
  T f[4];
  for (int i = 0; i < 4; ++i) f[i] = thrust_at_level_yaw(p, bp[i], n, D_A, D_B);
  return level_between_breakpoints(p, U1, bp, f);
}

// The yaws n = (y_A − y_B)/2 with which U1 is exactly attainable inside the box
// [a_lo, a_hi] × [b_lo, b_hi]. Along S_A(y_A) + S_B(y_B) = U1 y_B falls as y_A rises, so n is
// monotone on that curve and its ends are where the curve leaves the box: the largest n at
// y_A = a_hi or, if that would need y_B < b_lo, at y_B = b_lo; the smallest symmetrically.
// Requires U1 attainable with n = 0 (so the curve crosses the box's diagonal).
template <class T>
void yaw_interval(const ThrusterParams<T>& p, T U1, T D_A, T D_B, T a_lo, T a_hi, T b_lo, T b_hi, T& n_lo, T& n_hi) {
  T yB = pair_level(p, U1 - pair_sum(p, a_hi, D_A), D_B);
  if (yB >= b_lo) n_hi = (a_hi - yB) / T(2);
  else n_hi = (pair_level(p, U1 - pair_sum(p, b_lo, D_B), D_A) - b_lo) / T(2);
  yB = pair_level(p, U1 - pair_sum(p, a_lo, D_A), D_B);
  if (yB <= b_hi) n_lo = (a_lo - yB) / T(2);
  else n_lo = (pair_level(p, U1 - pair_sum(p, b_hi, D_B), D_A) - b_hi) / T(2);
  // Rounding must not exclude zero yaw, which is attainable by the precondition.
  if (n_lo > T(0)) n_lo = T(0);
  if (n_hi < T(0)) n_hi = T(0);
}

// The thrusts of the pairs at levels y_A and y_B.
template <class T> void thrusts_at_levels(const ThrusterParams<T>& p, T y_A, T y_B, T D_A, T D_B, T thrust[4]) {
  const T S_A = pair_sum(p, y_A, D_A);
  const T S_B = pair_sum(p, y_B, D_B);
  thrust[0] = (S_A - D_A) / T(2);
  thrust[2] = (S_A + D_A) / T(2);
  thrust[1] = (S_B + D_B) / T(2);
  thrust[3] = (S_B - D_B) / T(2);
}

// The part of allocate() with a yaw demand, out of line: a caller that passes N_d = 0 (the
// heading loop off) does not carry it in its hot path.
template <class T>
[[gnu::noinline]] AllocationResult<T> allocate_with_yaw(const Wrench<T>& demand, T N_d, const ThrusterParams<T>& p) {
  AllocationResult<T> r = allocate(demand, p);  // moments, U1, and the zero-yaw answer
  if (!r.ok()) return r;
  if (!sm::isfinite(N_d)) {
    r = zero_result<T>(kAllocNonFiniteDemand);
    return r;
  }
  // U1 out of reach even with zero yaw, or no reaction torque to use: the yaw is given up.
  if ((r.flags & kAllocThrustReduced) != 0 || !(p.C_Q > T(0))) {
    r.flags |= kAllocYawReduced;
    return r;
  }
  const T F = p.max_forward_thrust();
  const T R = p.max_reverse_thrust();
  const T two_d = T(2) * p.lever();
  const T U2 = demand.U2 * r.moment_scale, U3 = demand.U3 * r.moment_scale;
  const T D_A = sm::clamp((U2 + U3) / two_d, -(F + R), F + R);
  const T D_B = sm::clamp((U2 - U3) / two_d, -(F + R), F + R);
  T a_lo, a_hi, b_lo, b_hi;
  pair_level_range(p, D_A, a_lo, a_hi);
  pair_level_range(p, D_B, b_lo, b_hi);
  // The U1 to keep: the demand (attainable with zero yaw, checked above).
  const T U1 = demand.U1;
  T n_lo, n_hi;
  yaw_interval(p, U1, D_A, D_B, a_lo, a_hi, b_lo, b_hi, n_lo, n_hi);
  const T n_d = N_d / (T(2) * p.C_Q);
  T n = n_d;
  if (n > n_hi || n < n_lo) {
    n = sm::clamp(n, n_lo, n_hi);
    r.flags |= kAllocYawReduced;
  }
  // The levels y with both pairs inside their ranges for this n.
  const T lo_a = a_lo - n, lo_b = b_lo + n, hi_a = a_hi - n, hi_b = b_hi + n;
  T y_lo = lo_a > lo_b ? lo_a : lo_b;
  T y_hi = hi_a < hi_b ? hi_a : hi_b;
  if (y_lo > y_hi) y_lo = y_hi = (y_lo + y_hi) / T(2);  // n at an end: only rounding apart
  r.U1_min = thrust_at_level_yaw(p, y_lo, n, D_A, D_B);
  r.U1_max = thrust_at_level_yaw(p, y_hi, n, D_A, D_B);
  const T y = sm::clamp(level_for_thrust_yaw(p, U1, n, D_A, D_B), y_lo, y_hi);
  T thrust[4];
  thrusts_at_levels(p, y + n, y - n, D_A, D_B, thrust);
  set_speeds(p, thrust, r);
  return r;
}

}  // namespace alloc_detail

/// allocate() with a yaw-moment demand N_d (N m about +z_B), with the priority at the top of this
/// file. U1_min and U1_max are the attainable U1 for the achieved moments and the achieved yaw.
/// N_d = 0 returns allocate(demand, p) bit for bit.
template <class T> AllocationResult<T> allocate(const Wrench<T>& demand, T N_d, const ThrusterParams<T>& p) {
  if (N_d == T(0)) return allocate(demand, p);
  return alloc_detail::allocate_with_yaw(demand, N_d, p);
}

}  // namespace quv
