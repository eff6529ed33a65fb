#pragma once
// The paper's reported figures (section IV), for the report and the closed-loop tests.
#include <array>
#include <limits>

namespace quv::paper {

inline constexpr double kNotReported = std::numeric_limits<double>::quiet_NaN();

struct Reported {
  std::array<double, 3> largest_abs_error_after_100s;  // ξ, η, ζ, m
  double phi_min, phi_max, theta_min, theta_max;       // rad (NaN: not reported)
  std::array<std::array<double, 2>, 3> error_band;     // ξ, η, ζ [min, max] after 100 s, m
  double eta_convergence_s;                            // NaN: not reported
};

// Helix NITSMC (fig. 7, 8): errors in [-0.28, 0.28], [-0.07, 0.07], [0, 0.05]; φ ±0.324,
// θ +0.329/-0.330; η converged after about 100 s.
inline constexpr Reported kHelix{{0.28, 0.07, 0.05}, -0.324, 0.324, -0.330, 0.329,
                                 {{{-0.28, 0.28}, {-0.07, 0.07}, {0.0, 0.05}}}, 100.0};
// Helix BSC (fig. 7): [-0.50, 0.46], [-0.49, 0.46], [0, 0.17]; η after about 120 s.
inline constexpr Reported kHelixBsc{{0.50, 0.49, 0.17}, kNotReported, kNotReported, kNotReported,
                                    kNotReported, {{{-0.50, 0.46}, {-0.49, 0.46}, {0.0, 0.17}}}, 120.0};
// Aggressive NITSMC (fig. 11, 12): [-0.81, 0.83], [-0.31, 0.30], [-0.01, 0.43]; φ ±0.670,
// θ +0.630/-0.635.
inline constexpr Reported kAggressive{{0.83, 0.31, 0.43}, -0.670, 0.670, -0.635, 0.630,
                                      {{{-0.81, 0.83}, {-0.31, 0.30}, {-0.01, 0.43}}}, kNotReported};
// Aggressive BSC (fig. 11): [-1.04, 1.02], [-0.34, 0.34], [0, 0.64].
inline constexpr Reported kAggressiveBsc{{1.04, 0.34, 0.64}, kNotReported, kNotReported, kNotReported,
                                         kNotReported, {{{-1.04, 1.02}, {-0.34, 0.34}, {0.0, 0.64}}},
                                         kNotReported};
// Depth (fig. 3, 4): "approximately 2 seconds to reach the given position".
inline constexpr double kDepthReachTime_s = 2.0;

inline constexpr double kErrorFactor = 1.15;     // largest |error| may be at most 1.15x the paper's
inline constexpr double kAngleTolerance = 0.03;  // rad, on each attitude extreme
inline constexpr double kHelixEtaConvergedBy_s = 110.0;
inline constexpr double kDepthSettleWithin_s = 3.0;

}  // namespace quv::paper
