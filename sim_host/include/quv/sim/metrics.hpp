#pragma once
// Figures of merit of a run, as the paper reports them (section IV).
#include <array>
#include <vector>

#include "quv/sim/scenario.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {

struct Range {
  double min, max;
};

struct RunSummary {
  std::array<Range, 3> error_band_after_100s;  // ξ, η, ζ earth-frame error (actual - desired), m
  std::array<double, 3> rms_after_100s;        // m
  double eta_convergence_s;  // from then on |η_e| <= kConvergedBand_m; NaN if never
  Range phi_range, theta_range;                // rad, whole run
  std::array<double, 3> peak_abs_U;            // whole run
  std::array<double, 3> mean_abs_dU_after_100s;  // mean |U(k) - U(k-1)| per control step: chattering
  std::vector<double> settling_s;              // depth only: per step, 2 % band; NaN if it never settles
  unsigned rejected_steps;
  LawScalar scalar;
  unsigned saturated_steps;          // steps a fixed-point saturation fed (kCtrlSaturated)
  unsigned bounded_reference_steps;  // steps whose reference the law's scalar could not hold
  // Yaw (zero when it is held): max |ψ| over the run and after 100 s, max |r| over the run.
  double psi_abs_max, psi_abs_max_after_100s, r_abs_max;
};

inline constexpr double kSteadyFrom_s = 100.0;    // "after the QUV runs stably (approximately 100 s)"
inline constexpr double kConvergedBand_m = 0.1;   // η error counts as converged inside ±0.1 m
inline constexpr double kSettlingFraction = 0.02;  // 2 % of the step size

/// The "after 100 s" figures are taken from steady_from_s on (100 s unless asked otherwise: the
/// campaign's tests fly shorter runs).
RunSummary summarize(ScenarioKind scenario, const RunResult& run, double steady_from_s = kSteadyFrom_s);

}  // namespace quv::sim
