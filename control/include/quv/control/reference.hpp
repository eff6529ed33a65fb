#pragma once
// Desired travel speed, attitude and body rates from a trajectory point: the corrected eq. (16)
// (errata E6-E8) with the singular cases of errata §2.
//
// The vehicle travels along its thrust axis, so v_d = J1(φ_d, θ_d, 0) [0, 0, w_d]^T. A signed w_d
// keeps the thrust axis pointing up (|θ_d|, |φ_d| < π/2) and descends by reversing thrust.
#include "quv/control/scalar_math.hpp"
#include "quv/control/state.hpp"

namespace quv {

enum ReferenceFlag : unsigned {
  kRefOk = 0,
  kRefHover = 1u << 0,       // no commanded speed: level attitude, zero rates (errata §2 rule 2)
  kRefDescending = 1u << 1,  // ζ̇_d < 0: w_d < 0, thrust reversed (errata §2 rule 1)
  kRefTiltLimit = 1u << 2,   // the travel direction needs a tilt beyond the limit: outputs level
  kRefNonFinite = 1u << 3,   // NaN/Inf in the trajectory point: outputs zero
};

template <class T> struct DesiredMotion {
  T w_d;            // signed travel speed along the body z axis, m/s
  T phi_d, theta_d;  // rad
  // Their sines, cosines and tangent, from the velocity without trig calls (attitude_trig.hpp).
  T sphi_d, cphi_d, stheta_d, ctheta_d, ttheta_d;
  T phi_d_dot, theta_d_dot;  // rad/s
  T p_d, q_d;       // rad/s
  unsigned flags;   // ReferenceFlag bits
  bool usable() const { return (flags & (kRefTiltLimit | kRefNonFinite)) == 0; }
};

template <class T> struct ReferenceLimits {
  T min_planar_speed;  // ρ below this is hover, m/s (errata §2 suggests 1e-9)
  T max_tilt;          // largest |θ_d| or |φ_d| the reference may ask for, rad
};

template <class T> ReferenceLimits<T> default_reference_limits() {
  // 1.4 rad (80°): beyond this tθ_d in p_d grows without bound as the thrust axis turns horizontal.
  return {T(1e-9), T(1.4)};
}

template <class T>
DesiredMotion<T> desired_motion(const TrajectoryPoint<T>& ref, const ReferenceLimits<T>& lim) {
  DesiredMotion<T> d{};
  d.cphi_d = d.ctheta_d = T(1);  // level unless set below
  const T xd = ref.vel[0], yd = ref.vel[1], zd = ref.vel[2];
  const T xdd = ref.acc[0], ydd = ref.acc[1], zdd = ref.acc[2];
  for (int i = 0; i < 3; ++i) {
    if (!sm::isfinite(ref.pos[i]) || !sm::isfinite(ref.vel[i]) || !sm::isfinite(ref.acc[i])) {
      d.flags = kRefNonFinite;
      return d;
    }
  }
  const T rho2 = xd * xd + zd * zd;
  const T rho = sm::sqrt(rho2);
  const T speed2 = rho2 + yd * yd;
  const T sigma = zd < T(0) ? T(-1) : T(1);
  if (zd < T(0)) d.flags |= kRefDescending;

  // Not `rho < min`: in fixed point the errata's 1e-9 m/s is 0, and ρ = 0 must still be hover.
  if (!(rho > lim.min_planar_speed)) {
    // Pure sway (or rest): level attitude; only ζ̇_d survives as w_d (errata §2 rule 2). A nonzero
    // η̇_d here cannot be flown with the thrust axis up, so flag it rather than hide it.
    d.w_d = zd;
    d.flags |= kRefHover;
    if (sm::abs(yd) > lim.min_planar_speed) d.flags |= kRefTiltLimit;
    return d;
  }

  const T speed = sm::sqrt(speed2);
  d.w_d = sigma * speed;
  d.theta_d = sm::atan2(sigma * xd, sigma * zd);
  d.phi_d = -sm::atan2(sigma * yd, rho);
  if (sm::abs(d.theta_d) > lim.max_tilt || sm::abs(d.phi_d) > lim.max_tilt) {
    d.flags |= kRefTiltLimit;
    d.theta_d = d.phi_d = T(0);
    return d;
  }
  // sin and cos of atan2(y, x) are y/r and x/r: θ_d from (σξ̇, σζ̇) with r = ρ, φ_d from (-σ η̇, ρ)
  // with r = |v|. Below the tilt limit ζ̇ ≠ 0, so tan θ_d = ξ̇/ζ̇ is finite.
  const T xd_rho = xd / rho, zd_rho = zd / rho;  // the direction in the ξζ plane, |.| <= 1
  d.stheta_d = sigma * xd_rho;
  d.ctheta_d = sigma * zd_rho;
  d.ttheta_d = xd / zd;
  d.sphi_d = -sigma * yd / speed;
  d.cphi_d = rho / speed;
  // E8: θ̇_d = (ξ̈ ζ̇ - ξ̇ ζ̈)/ρ²; E7: φ̇_d = σ[η̇(ξ̇ξ̈ + ζ̇ζ̈) - η̈ρ²]/(ρ (ρ² + η̇²)). Written with the
  // direction (ξ̇, ζ̇)/ρ and the planar acceleration ρ̇ = (ξ̇ξ̈ + ζ̇ζ̈)/ρ, so that no product of a
  // velocity with an acceleration is formed: those overflow a fixed-point format long before the
  // rates do (a 10 m/s, 10 m/s² reference gives 100), and every scalar takes this one form:
  //   θ̇_d = (ξ̈ ζ̇/ρ - ζ̈ ξ̇/ρ)/ρ,  φ̇_d = σ(η̇ ρ̇ - η̈ ρ)/|v|² = (-sφ_d ρ̇ - σ η̈ cφ_d)/|v|.
  const T rho_dot = xd_rho * xdd + zd_rho * zdd;
  d.theta_d_dot = (xdd * zd_rho - xd_rho * zdd) / rho;
  d.phi_d_dot = (-d.sphi_d * rho_dot - sigma * ydd * d.cphi_d) / speed;
  // Invert the kinematics (5): θ̇ = q cφ, φ̇ = p + q sφ tθ.
  d.q_d = d.theta_d_dot / d.cphi_d;
  d.p_d = d.phi_d_dot - d.q_d * d.sphi_d * d.ttheta_d;
  return d;
}

}  // namespace quv
