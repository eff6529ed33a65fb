#pragma once
// The propellers' forward map written out by hand, independently of allocation.hpp: the
// expectation both allocation test files check the speeds against.
#include <cmath>

#include "quv/control/thruster_params.hpp"

namespace quv::test {

struct HandWrench {
  double U1, U2, U3, N;
};

// Eq. (14) as printed, with Ω_i² replaced by the signed thrust of each propeller over C_T, and
// N from the spin directions: M1, M3 clockwise (+ reaction on the hull), M2, M4 counter-clockwise.
inline HandWrench hand_forward(const ThrusterParams<double>& p, const double om[4]) {
  double t[4], x[4];
  for (int i = 0; i < 4; ++i) {
    x[i] = om[i] * std::fabs(om[i]);
    t[i] = (om[i] >= 0.0 ? p.C_T_fwd : p.C_T_rev) * x[i];
  }
  const double k = std::sqrt(2.0) * p.b / 2.0;
  return {t[0] + t[1] + t[2] + t[3], -k * (t[0] - t[1] - t[2] + t[3]), -k * (t[0] + t[1] - t[2] - t[3]),
          p.C_Q * (x[0] - x[1] + x[2] - x[3])};
}

}  // namespace quv::test
