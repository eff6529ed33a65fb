#pragma once
// Thrust allocation: the wrench (U1, U2, U3) of the control law -> four signed propeller speeds,
// with zero yaw moment, within ±omega_max, and with a stated priority when the demand does not
// fit. Header-only, templated on the scalar, no heap, no exceptions, no I/O; math only through
// quv::sm. Geometry and signs: thruster_params.hpp. Derivation: docs/allocation.md.
//
// Forward map (eq. 14 with signed speeds, reversible thrusters as errata E19 asks, and the
// reaction torque):
//   T_i = C_T(Ω_i) Ω_i|Ω_i|,  C_T = C_T_fwd for Ω_i ≥ 0, C_T_rev for Ω_i < 0
//   U1 = T1 + T2 + T3 + T4
//   U2 = d (−T1 + T2 + T3 − T4),  U3 = d (−T1 − T2 + T3 + T4),  d = (√2/2) b
//   N  = C_Q (x1 − x2 + x3 − x4),  x_i = Ω_i|Ω_i| = T_i / C_T(T_i)
// In terms of thrust, N's coefficients are C_Q / C_T(T_i): they depend on each thrust's sign
// because reverse thrust has its own C_T. We keep that exact instead of a mean ratio.
//
// Inverse with N = 0. The three thrust rows are orthogonal and their null space is
// σ = (1, −1, 1, −1), which is exactly the yaw direction. Per diagonal pair:
//   CW pair  A = {M1, M3}: T3 − T1 = D_A = (U2 + U3)/(2d),  S_A = T1 + T3
//   CCW pair B = {M2, M4}: T2 − T4 = D_B = (U2 − U3)/(2d),  S_B = T2 + T4
//   U1 = S_A + S_B, and N = 0  <=>  x1 + x3 = x2 + x4 =: y (the pairs' common "yaw level").
// For a fixed difference D, a pair's level y = G(S) is strictly increasing and piecewise linear
// in S (breaks where one of its thrusts changes sign), so S_A(y), S_B(y) and U1(y) = S_A + S_B
// are strictly increasing in y. Allocation is a one-dimensional monotone problem in y.
//
// Limits. T_i ∈ [−R, F], F = C_T_fwd Ω_max², R = C_T_rev Ω_max². A pair fits iff |D| ≤ F + R, and
// then its feasible levels form an interval containing 0; so the moments fit (with N = 0 and
// some U1) iff |U2| + |U3| ≤ 2d(F + R), and the attainable U1 is an interval [U1(y_lo), U1(y_hi)].
// Priority (as PX4's sequential desaturation and ArduSub's motors library do, "keep attitude"):
//   1. yaw stays exactly zero, always;
//   2. the moments U2, U3 are kept exactly; U1 is given up first: it is moved to the nearest
//      attainable value (y clamped to [y_lo, y_hi]);
//   3. only if the moments cannot be met with any U1, both are scaled by the largest feasible
//      factor k = 2d(F + R)/(|U2| + |U3|), and U1 is again the nearest attainable value.
// The achieved wrench is the forward map of the final speeds. Which channels priorities 2 and 3 cut,
// and to which side, is in `limited`: pass it to the law's report_saturation() (achieved differs from
// the demand by rounding even when nothing was cut, so it cannot tell).
#include <cstdint>

#include "quv/control/scalar_math.hpp"
#include "quv/control/state.hpp"
#include "quv/control/thruster_params.hpp"

namespace quv {

/// The wrench the four propellers produce, with the yaw moment the control law does not use.
template <class T> struct PropellerWrench {
  Wrench<T> U;  // U1 (N), U2, U3 (N m)
  T N;          // yaw moment about +z_B, N m
};

enum AllocFlag : unsigned {
  kAllocThrustReduced = 1u << 0,    // priority 2: U1 moved to the nearest attainable value
  kAllocMomentsScaled = 1u << 1,    // priority 3: U2, U3 scaled down by moment_scale < 1
  kAllocNonFiniteDemand = 1u << 2,  // NaN/Inf in the demand: all speeds zero
  kAllocInvalidParams = 1u << 3,    // thruster_params_valid() failed: all speeds zero
  // The achieved yaw moment is smaller in magnitude than a demanded one (yaw_allocation.hpp:
  // priority 3, or priority 2 giving the yaw up, or C_Q = 0).
  kAllocYawReduced = 1u << 4,
  // A fixed-point saturation fed the speeds (allocation_bridge.hpp; never in floating point).
  kAllocScalarSaturated = 1u << 5,
};

inline constexpr unsigned kAllocRejected = kAllocNonFiniteDemand | kAllocInvalidParams;

template <class T> struct AllocationResult {
  T omega[4];               // signed propeller speeds, rad/s, |omega| <= omega_max
  T thrust[4];              // T_i = C_T(Ω_i) Ω_i|Ω_i|, N
  Wrench<T> achieved;       // forward map of omega (what to report to the controller)
  T yaw_Nm;                 // forward-map yaw moment of omega (zero up to rounding)
  T moment_scale;           // 1, or the factor U2 and U3 were scaled by
  T U1_min, U1_max;         // attainable U1 for the achieved moments with zero yaw, N
  SaturationSides limited;  // the channels priorities 2 and 3 cut, and to which side
  unsigned flags;
  bool saturated() const { return (flags & (kAllocThrustReduced | kAllocMomentsScaled)) != 0; }
  bool ok() const { return (flags & kAllocRejected) == 0; }
};

/// Yaw-moment sign of each propeller's Ω|Ω| (+1 clockwise M1, M3; −1 counter-clockwise M2, M4).
inline constexpr int kPropYawSign[4] = {+1, -1, +1, -1};

/// Thrust coefficient for a thrust or speed of the given sign.
template <class T> T thrust_coefficient(const ThrusterParams<T>& p, T signed_value) {
  return signed_value < T(0) ? p.C_T_rev : p.C_T_fwd;
}

/// T = C_T Ω|Ω| (C_T_rev for Ω < 0).
template <class T> T thrust_from_speed(const ThrusterParams<T>& p, T omega) {
  return thrust_coefficient(p, omega) * omega * sm::abs(omega);
}

/// The inverse of thrust_from_speed (no limit applied).
template <class T> T speed_from_thrust(const ThrusterParams<T>& p, T thrust) {
  const T x = thrust / thrust_coefficient(p, thrust);  // Ω|Ω|
  return sm::sgn(x) * sm::sqrt(sm::abs(x));
}

/// Forward map from four signed thrusts (N). The yaw row uses C_Q / C_T(T_i) per propeller.
template <class T> PropellerWrench<T> forward_from_thrust(const ThrusterParams<T>& p, const T thrust[4]) {
  const T d = p.lever();
  PropellerWrench<T> w{};
  w.U.U1 = thrust[0] + thrust[1] + thrust[2] + thrust[3];
  w.U.U2 = d * (-thrust[0] + thrust[1] + thrust[2] - thrust[3]);
  w.U.U3 = d * (-thrust[0] - thrust[1] + thrust[2] + thrust[3]);
  T n = T(0);
  for (int i = 0; i < 4; ++i) n += T(kPropYawSign[i]) * thrust[i] / thrust_coefficient(p, thrust[i]);
  w.N = p.C_Q * n;
  return w;
}

/// Forward map from four signed speeds (rad/s).
template <class T> PropellerWrench<T> forward_from_speed(const ThrusterParams<T>& p, const T omega[4]) {
  T t[4];
  for (int i = 0; i < 4; ++i) t[i] = thrust_from_speed(p, omega[i]);
  return forward_from_thrust(p, t);
}

/// The effectiveness matrix A with [U1, U2, U3, N]ᵀ = A T for thrusts of the given signs
/// (reverse[i] true for T_i < 0). Rows 1-3 are constant; row 4 is σ_i C_Q / C_T(sign_i).
template <class T> struct Effectiveness {
  T a[4][4];
};

template <class T> Effectiveness<T> effectiveness_matrix(const ThrusterParams<T>& p, const bool reverse[4]) {
  const T d = p.lever();
  Effectiveness<T> e{};
  const int r2[4] = {-1, 1, 1, -1};
  const int r3[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; ++i) {
    e.a[0][i] = T(1);
    e.a[1][i] = d * T(r2[i]);
    e.a[2][i] = d * T(r3[i]);
    e.a[3][i] = T(kPropYawSign[i]) * p.C_Q / (reverse[i] ? p.C_T_rev : p.C_T_fwd);
  }
  return e;
}

namespace alloc_detail {

// g(T) = Ω|Ω| for a thrust T.
template <class T> T level_of_thrust(const ThrusterParams<T>& p, T thrust) {
  return thrust / thrust_coefficient(p, thrust);
}

// A pair with thrust difference D (either sign) at level y = x_a + x_b: its thrust sum S.
// G(S) = g((S − |D|)/2) + g((S + |D|)/2) is linear on three pieces with breaks at S = ±|D|,
// i.e. at y = |D|/C_T_fwd (both thrusts ≥ 0 above) and y = −|D|/C_T_rev (both ≤ 0 below).
template <class T> T pair_sum(const ThrusterParams<T>& p, T y, T D) {
  const T a = sm::abs(D);
  const T inv_f = T(1) / p.C_T_fwd;
  const T inv_r = T(1) / p.C_T_rev;
  if (y >= a * inv_f) return p.C_T_fwd * y;
  if (y <= -a * inv_r) return p.C_T_rev * y;
  // one thrust (S + a)/2 ≥ 0, the other (S − a)/2 ≤ 0: y = (S + a)/(2 C_Tf) + (S − a)/(2 C_Tr)
  return (T(2) * y - a * (inv_f - inv_r)) / (inv_f + inv_r);
}

// U1 at level y for the pair differences D_A, D_B.
template <class T> T thrust_at_level(const ThrusterParams<T>& p, T y, T D_A, T D_B) {
  return pair_sum(p, y, D_A) + pair_sum(p, y, D_B);
}

// Four breakpoints in increasing order (an insertion sort of four values).
template <class T> void sort_breakpoints(T (&bp)[4]) {
  for (int i = 1; i < 4; ++i)
    for (int j = i; j > 0 && bp[j - 1] > bp[j]; --j) {
      const T t = bp[j];
      bp[j] = bp[j - 1];
      bp[j - 1] = t;
    }
}

// The level y with U1(y) = U1 for a U1(y) strictly increasing and linear between the sorted
// breakpoints bp, where it is f, with slope 2 C_T_fwd above all of them (all four thrusts ≥ 0) and
// 2 C_T_rev below (all four ≤ 0).
template <class T> T level_between_breakpoints(const ThrusterParams<T>& p, T U1, const T (&bp)[4], const T (&f)[4]) {
  if (U1 >= f[3]) return U1 / (T(2) * p.C_T_fwd);
  if (U1 <= f[0]) return U1 / (T(2) * p.C_T_rev);
  for (int i = 0; i < 3; ++i) {
    if (U1 <= f[i + 1]) {
      const T df = f[i + 1] - f[i];
      if (!(df > T(0))) return bp[i];
      return bp[i] + (U1 - f[i]) * (bp[i + 1] - bp[i]) / df;
    }
  }
  return bp[3];  // not reached
}

// The level y with U1(y) = U1 (no limits): the breakpoints are where a thrust changes sign.
template <class T> T level_for_thrust(const ThrusterParams<T>& p, T U1, T D_A, T D_B) {
  const T a = sm::abs(D_A), b = sm::abs(D_B);
  T bp[4] = {-a / p.C_T_rev, -b / p.C_T_rev, a / p.C_T_fwd, b / p.C_T_fwd};
  sort_breakpoints(bp);
  T f[4];
  for (int i = 0; i < 4; ++i) f[i] = thrust_at_level(p, bp[i], D_A, D_B);
  return level_between_breakpoints(p, U1, bp, f);
}

// Feasible levels of one pair with difference D (|D| ≤ F + R): its larger thrust at +F (upper
// end) or its smaller one at −R (lower end).
template <class T> void pair_level_range(const ThrusterParams<T>& p, T D, T& lo, T& hi) {
  const T a = sm::abs(D);
  const T w2 = p.omega_max * p.omega_max;
  lo = -w2 + level_of_thrust(p, a - p.max_reverse_thrust());
  hi = w2 + level_of_thrust(p, p.max_forward_thrust() - a);
}

template <class T> AllocationResult<T> zero_result(unsigned flags) {
  AllocationResult<T> r{};
  for (int i = 0; i < 4; ++i) r.omega[i] = r.thrust[i] = T(0);
  r.achieved = {T(0), T(0), T(0)};
  r.yaw_Nm = T(0);
  r.moment_scale = T(0);
  r.U1_min = r.U1_max = T(0);
  r.limited = SaturationSides{};
  r.flags = flags;
  return r;
}

// Thrusts from a level and the pair differences.
template <class T> void thrusts_at_level(const ThrusterParams<T>& p, T y, T D_A, T D_B, T thrust[4]) {
  const T S_A = pair_sum(p, y, D_A);
  const T S_B = pair_sum(p, y, D_B);
  thrust[0] = (S_A - D_A) / T(2);
  thrust[2] = (S_A + D_A) / T(2);
  thrust[1] = (S_B + D_B) / T(2);
  thrust[3] = (S_B - D_B) / T(2);
}

// The pseudo-inverse thrusts T_i = U1/4 + (r2_i U2 + r3_i U3)/(4d). True when all are forward and
// within the forward limit: then they are the zero-yaw inverse itself (zero_yaw_thrusts), and the
// demand is met without the level search (the common case: flying forward, nothing saturated).
template <class T> bool forward_pseudo_inverse(const ThrusterParams<T>& p, const Wrench<T>& U, T thrust[4]) {
  const T quarter = U.U1 / T(4);
  const T per_moment = T(1) / (T(4) * p.lever());
  const T a = U.U2 * per_moment, b = U.U3 * per_moment;
  thrust[0] = quarter - a - b;  // M1: r2 = -1, r3 = -1
  thrust[1] = quarter + a - b;  // M2: +1, -1
  thrust[2] = quarter + a + b;  // M3: +1, +1
  thrust[3] = quarter - a + b;  // M4: -1, +1
  const T F = p.max_forward_thrust();
  for (int i = 0; i < 4; ++i)
    if (!(thrust[i] >= T(0) && thrust[i] <= F)) return false;
  return true;
}

// Priority 2: the level of U1, or of the nearest attainable U1 when it is out of reach (U1(y) is
// increasing, so clamping y is clamping U1; the test is on U1 itself, so a demand on the boundary
// is not flagged).
template <class T>
T level_of_nearest_thrust(const ThrusterParams<T>& p, T U1, T D_A, T D_B, T y_lo, T y_hi, AllocationResult<T>& r) {
  if (U1 > r.U1_max) {
    r.flags |= kAllocThrustReduced;
    r.limited.U1 = +1;
    return y_hi;
  }
  if (U1 < r.U1_min) {
    r.flags |= kAllocThrustReduced;
    r.limited.U1 = -1;
    return y_lo;
  }
  return sm::clamp(level_for_thrust(p, U1, D_A, D_B), y_lo, y_hi);
}

// The speeds of the thrusts, and the wrench those speeds give.
template <class T> void set_speeds(const ThrusterParams<T>& p, const T thrust[4], AllocationResult<T>& r) {
  for (int i = 0; i < 4; ++i) {
    // Rounding may put a thrust a few ulp past its limit; the speed limit is a hard one.
    r.omega[i] = sm::clamp(speed_from_thrust(p, thrust[i]), -p.omega_max, p.omega_max);
    r.thrust[i] = thrust_from_speed(p, r.omega[i]);
  }
  const PropellerWrench<T> w = forward_from_thrust(p, r.thrust);
  r.achieved = w.U;
  r.yaw_Nm = w.N;
}

}  // namespace alloc_detail

/// The exact zero-yaw inverse without limits: four thrusts with forward_from_thrust() =
/// (U, N = 0). For demands that need no reverse thrust it equals the pseudo-inverse
/// T_i = U1/4 + (r2_i U2 + r3_i U3)/(4d).
template <class T> void zero_yaw_thrusts(const ThrusterParams<T>& p, const Wrench<T>& U, T thrust[4]) {
  const T two_d = T(2) * p.lever();
  const T D_A = (U.U2 + U.U3) / two_d;
  const T D_B = (U.U2 - U.U3) / two_d;
  const T y = alloc_detail::level_for_thrust(p, U.U1, D_A, D_B);
  alloc_detail::thrusts_at_level(p, y, D_A, D_B, thrust);
}

/// Allocation with limits and the priority stated at the top of this file.
template <class T> AllocationResult<T> allocate(const Wrench<T>& demand, const ThrusterParams<T>& p) {
  using namespace alloc_detail;
  // One named result on every return (nothing copied on the way out), not zeroed up front: every
  // field is set below.
  AllocationResult<T> r;
  if (!sm::isfinite(demand.U1) || !sm::isfinite(demand.U2) || !sm::isfinite(demand.U3)) {
    r = zero_result<T>(kAllocNonFiniteDemand);
    return r;
  }
  if (!thruster_params_valid(p)) {
    r = zero_result<T>(kAllocInvalidParams);
    return r;
  }
  r.flags = 0;
  r.limited = SaturationSides{};
  r.moment_scale = T(1);
  const T F = p.max_forward_thrust();
  const T R = p.max_reverse_thrust();
  const T two_d = T(2) * p.lever();

  // Priority 3: the moments alone must fit, |U2| + |U3| <= 2d (F + R).
  T U2 = demand.U2, U3 = demand.U3;
  const T moment_sum = sm::abs(U2) + sm::abs(U3);
  const T moment_cap = two_d * (F + R);
  if (moment_sum > moment_cap) {
    r.moment_scale = moment_cap / moment_sum;
    U2 *= r.moment_scale;
    U3 *= r.moment_scale;
    r.flags |= kAllocMomentsScaled;
    r.limited.U2 = int(sm::sgn(demand.U2));
    r.limited.U3 = int(sm::sgn(demand.U3));
  }
  // After scaling one pair sits on |D| = F + R; clamp away the rounding.
  const T D_A = sm::clamp((U2 + U3) / two_d, -(F + R), F + R);
  const T D_B = sm::clamp((U2 - U3) / two_d, -(F + R), F + R);

  // Feasible levels: the intersection of both pairs' intervals (it always contains 0).
  T a_lo, a_hi, b_lo, b_hi;
  pair_level_range(p, D_A, a_lo, a_hi);
  pair_level_range(p, D_B, b_lo, b_hi);
  T y_lo = a_lo > b_lo ? a_lo : b_lo;
  T y_hi = a_hi < b_hi ? a_hi : b_hi;
  if (y_lo > y_hi) y_lo = y_hi = (y_lo + y_hi) / T(2);  // degenerate: only rounding apart

  r.U1_min = thrust_at_level(p, y_lo, D_A, D_B);
  r.U1_max = thrust_at_level(p, y_hi, D_A, D_B);
  T thrust[4];
  if (r.flags != 0 || !forward_pseudo_inverse(p, demand, thrust))
    thrusts_at_level(p, level_of_nearest_thrust(p, demand.U1, D_A, D_B, y_lo, y_hi, r), D_A, D_B, thrust);
  set_speeds(p, thrust, r);
  return r;
}

/// Signed speed -> ESC RawCommand: round(omega / omega_max * raw_max) to nearest (halves away
/// from zero), clamped to ±raw_max. NaN gives 0.
template <class T> int16_t omega_to_raw(const ThrusterParams<T>& p, T omega) {
  if (!(omega >= T(0)) && !(omega < T(0))) return 0;  // NaN; ±Inf clamps below
  const T lim = T(p.raw_max);
  const T v = sm::clamp(omega / p.omega_max * lim, -lim, lim);
  int n = static_cast<int>(v);  // toward zero; v − n is exact
  const T frac = v - T(n);
  if (frac >= T(0.5)) ++n;
  else if (frac <= T(-0.5)) --n;
  return static_cast<int16_t>(n);
}

/// ESC RawCommand -> signed speed setpoint, raw clamped to ±raw_max first (−8192 is −omega_max).
template <class T> T raw_to_omega(const ThrusterParams<T>& p, int raw) {
  const int c = raw > p.raw_max ? p.raw_max : (raw < -p.raw_max ? -p.raw_max : raw);
  return T(c) * p.omega_max / T(p.raw_max);
}

}  // namespace quv
