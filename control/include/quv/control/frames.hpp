#pragma once
// Frames and kinematics (paper eqs. 3-5, errata E1, E2 and §0).
// Earth frame E-ξηζ with ζ pointing UP; body frame with z along the thrust axis, which is also the
// direction of travel. J1 is the ordinary Z-Y-X (yaw-pitch-roll) rotation body -> earth.
#include <Eigen/Core>

#include "quv/control/scalar_math.hpp"

namespace quv {

template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;

/// J1(φ, θ, ψ): body-frame velocity -> earth-frame velocity (eq. 3 with the E1 correction).
template <class T> Mat3<T> rotation_body_to_earth(T phi, T theta, T psi) {
  const T cf = sm::cos(phi), sf = sm::sin(phi);
  const T ct = sm::cos(theta), st = sm::sin(theta);
  const T cp = sm::cos(psi), sp = sm::sin(psi);
  Mat3<T> r;
  r << cp * ct, -sp * cf + cp * sf * st, sp * sf + cp * cf * st,  //
      sp * ct, cp * cf + sf * st * sp, -sf * cp + cf * st * sp,   //
      -st, ct * sf, ct * cf;
  return r;
}

/// J2(φ, θ): body rates (p, q, r) -> Euler-angle rates (eq. 4). Singular at |θ| = π/2.
template <class T> Mat3<T> euler_rate_matrix(T phi, T theta) {
  const T cf = sm::cos(phi), sf = sm::sin(phi);
  const T ct = sm::cos(theta), tt = sm::tan(theta);
  Mat3<T> j;
  j << T(1), sf * tt, cf * tt,  //
      T(0), cf, -sf,            //
      T(0), sf / ct, cf / ct;
  return j;
}

}  // namespace quv
