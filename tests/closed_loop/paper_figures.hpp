#pragma once
// The paper's reported NITSMC figures (section IV), in one place for the closed-loop tests.
#include <array>

namespace quv::paper {

struct Reported {
  std::array<double, 3> largest_abs_error_after_100s;  // ξ, η, ζ, m
  double phi_min, phi_max, theta_min, theta_max;       // rad
};

// Helix (fig. 7, 8): errors in [-0.28, 0.28], [-0.07, 0.07], [0, 0.05]; φ ±0.324, θ +0.329/-0.330.
inline constexpr Reported kHelix{{0.28, 0.07, 0.05}, -0.324, 0.324, -0.330, 0.329};
// Aggressive (fig. 11, 12): [-0.81, 0.83], [-0.31, 0.30], [-0.01, 0.43]; φ ±0.670, θ +0.630/-0.635.
inline constexpr Reported kAggressive{{0.83, 0.31, 0.43}, -0.670, 0.670, -0.635, 0.630};

inline constexpr double kErrorFactor = 1.15;     // largest |error| may be at most 1.15x the paper's
inline constexpr double kAngleTolerance = 0.03;  // rad, on each attitude extreme
inline constexpr double kHelixEtaConvergedBy_s = 110.0;
inline constexpr double kDepthSettleWithin_s = 3.0;

}  // namespace quv::paper
