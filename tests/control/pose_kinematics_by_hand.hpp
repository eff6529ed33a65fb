#pragma once
// The pose rates of eq. (5) with the E2 correction and ψ ≡ 0, written out by hand (independent of
// rotation_body_to_earth), for tests that move a state along its body velocities.
#include <Eigen/Core>

#include <cmath>

#include "quv/control/state.hpp"

namespace quv::testing {

using Pose = Eigen::Matrix<double, 5, 1>;  // ξ, η, ζ, φ, θ

/// d/dt (ξ, η, ζ, φ, θ) at pose s for the body velocities u, v, w, p, q of x.
inline Pose pose_rate_eq5(const NavState<double>& x, const Pose& s) {
  const double cf = std::cos(s(3)), sf = std::sin(s(3)), ct = std::cos(s(4)), st = std::sin(s(4));
  Pose d;
  d << x.u * ct + x.v * sf * st + x.w * cf * st, x.v * cf - x.w * sf, -x.u * st + x.v * ct * sf + x.w * cf * ct,
      x.p + x.q * sf * std::tan(s(4)), x.q * cf;
  return d;
}

}  // namespace quv::testing
