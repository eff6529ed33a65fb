#pragma once
// Frames and kinematics (paper eqs. 3-5, errata E1, E2 and §0).
// Earth frame E-ξηζ with ζ pointing UP; body frame with z along the thrust axis, which is also the
// direction of travel. J1 is the ordinary Z-Y-X (yaw-pitch-roll) rotation body -> earth.
#include <Eigen/Core>

#include "quv/control/scalar_math.hpp"

namespace quv {

template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;

/// J1 from the sines and cosines of φ, θ, ψ: for a caller that needs them for more than J1 (the
/// plant's derivative takes them once for J1, J2 and g(η)).
template <class T>
Mat3<T> rotation_body_to_earth(const sm::SinCos<T>& phi, const sm::SinCos<T>& theta, const sm::SinCos<T>& psi) {
  const T cf = phi.c, sf = phi.s;
  const T ct = theta.c, st = theta.s;
  const T cp = psi.c, sp = psi.s;
  Mat3<T> r;
  r << cp * ct, -sp * cf + cp * sf * st, sp * sf + cp * cf * st,  //
      sp * ct, cp * cf + sf * st * sp, -sf * cp + cf * st * sp,   //
      -st, ct * sf, ct * cf;
  return r;
}

/// J1(φ, θ, ψ): body-frame velocity -> earth-frame velocity (eq. 3 with the E1 correction).
template <class T> Mat3<T> rotation_body_to_earth(T phi, T theta, T psi) {
  return rotation_body_to_earth(sm::SinCos<T>{sm::sin(phi), sm::cos(phi)}, sm::SinCos<T>{sm::sin(theta), sm::cos(theta)},
                                sm::SinCos<T>{sm::sin(psi), sm::cos(psi)});
}

/// J2 from sin φ, cos φ, cos θ and tan θ (tan θ itself, not sin θ / cos θ: the two differ in the
/// last bit).
template <class T> Mat3<T> euler_rate_matrix(const sm::SinCos<T>& phi, T ctheta, T ttheta) {
  const T cf = phi.c, sf = phi.s;
  const T ct = ctheta, tt = ttheta;
  Mat3<T> j;
  j << T(1), sf * tt, cf * tt,  //
      T(0), cf, -sf,            //
      T(0), sf / ct, cf / ct;
  return j;
}

/// J2(φ, θ): body rates (p, q, r) -> Euler-angle rates (eq. 4). Singular at |θ| = π/2.
template <class T> Mat3<T> euler_rate_matrix(T phi, T theta) {
  return euler_rate_matrix(sm::SinCos<T>{sm::sin(phi), sm::cos(phi)}, sm::cos(theta), sm::tan(theta));
}

}  // namespace quv
