#pragma once
// Heading hold: the yaw moment N_d for the allocation's fourth channel, so that a vehicle whose
// yaw is free (propellers with mismatched torque coefficients, the Munk moment of its sideslip)
// keeps ψ near ψ_d (0 for the paper's curves, whose law assumes ψ = 0). Derivation and stability:
// docs/control.md, "Heading hold". Header-only, templated on the scalar, no heap, no exceptions,
// no I/O, no globals; math only through quv::sm. Off by default: the paper's runs never call it.
//
//   e_ψ = wrap(ψ − ψ_d)
//   r_d = (−k_ψ e_ψ cθ − q sφ)/cφ         so that ψ̇ = (q sφ + r cφ)/cθ = −k_ψ e_ψ when r = r_d
//   N_d = (I_z − N_ṙ)(−k_r (r − r_d)) + c_r(ν) − N_r r
// with c_r(ν) the yaw row of C(ν)ν (rigid body and added mass) and N_r r the linear damping, both
// from the controller's own model: with that model exact, ṙ = −k_r (r − r_d).
#include "quv/control/scalar_math.hpp"
#include "quv/control/state.hpp"
#include "quv/control/vehicle_params.hpp"

namespace quv {

template <class T> struct HeadingGains {
  T k_psi;  // 1/s: the heading error's rate of decay
  T k_r;    // 1/s: the yaw-rate loop's bandwidth (faster than k_psi)
  T psi_d;  // rad: the heading to hold
};

/// The yaw the navigation system gives beside NavState (which the paper's law uses without it).
template <class T> struct YawState {
  T psi;  // rad
  T r;    // rad/s, body frame
};

/// a wrapped into [−π, π) (for |a| < 129π; beyond that, a shifted by 64 turns toward the range).
template <class T> T wrap_angle(T a) {
  const T pi = T(3.14159265358979323846);
  const T two_pi = T(2) * pi;
  // Shift by whole turns. A heading is within a turn or two of the range; the loops are bounded so
  // that a non-finite or absurd angle costs at most 64 turns (and comes back non-finite or large,
  // which makes N_d large or NaN: the allocation cuts or rejects it).
  for (int i = 0; i < 64 && a >= pi; ++i) a -= two_pi;
  for (int i = 0; i < 64 && a < -pi; ++i) a += two_pi;
  return a;
}

/// The yaw row of C(ν)ν = (C_RB + C_A)(ν)ν for the CG at the origin and diagonal added mass:
/// (X_u̇ − Y_v̇) u v + ((I_y − M_q̇) − (I_x − K_ṗ)) p q. With r free, the body's own motion puts
/// this moment on the yaw axis (the first term is the Munk moment of the sideslip).
template <class T> T yaw_coriolis(const VehicleParams<T>& m, const NavState<T>& x) {
  return (m.X_udot - m.Y_vdot) * x.u * x.v + ((m.I_y - m.M_qdot) - (m.I_x - m.K_pdot)) * x.p * x.q;
}

/// The yaw rate that makes ψ̇ = −k_ψ wrap(ψ − ψ_d) through ψ̇ = (q sφ + r cφ)/cθ (Z-Y-X Euler).
template <class T> T heading_rate_demand(const HeadingGains<T>& g, const NavState<T>& x, T psi) {
  const sm::SinCos<T> phi = sm::sincos(x.phi);
  const T ctheta = sm::cos(x.theta);
  return (-g.k_psi * wrap_angle(psi - g.psi_d) * ctheta - x.q * phi.s) / phi.c;
}

/// N_d, N m about +z_B, for the allocation (allocate(U, N_d, p) in yaw_allocation.hpp). A
/// non-finite input gives a non-finite N_d, which the allocation rejects.
template <class T>
[[gnu::noinline]] T heading_moment(const HeadingGains<T>& g, const VehicleParams<T>& model, const NavState<T>& x,
                                   const YawState<T>& yaw) {
  const T r_d = heading_rate_demand(g, x, yaw.psi);
  const T inertia = model.I_z - model.N_rdot;
  return inertia * (-g.k_r * (yaw.r - r_d)) + yaw_coriolis(model, x) - model.N_r * yaw.r;
}

}  // namespace quv
