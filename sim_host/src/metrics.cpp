#include "quv/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace quv::sim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void widen(Range& r, double v) {
  r.min = std::min(r.min, v);
  r.max = std::max(r.max, v);
}
Range empty_range() { return {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}; }

// Time, from the step, after which |ζ - target| stays inside the band until the next step (or the
// end of the run); NaN if it is outside at the window's last sample.
double settling_time(const RunResult& run, const DepthStep& step, double window_end_s) {
  const double band = kSettlingFraction * std::fabs(step.to_m - step.from_m);
  double first_inside_after = kNaN;
  for (const Sample& s : run.samples) {
    if (s.t_s < step.t_s || s.t_s >= window_end_s) continue;
    if (std::fabs(s.nav.zeta - step.to_m) > band) {
      first_inside_after = kNaN;
    } else if (std::isnan(first_inside_after)) {
      first_inside_after = s.t_s;
    }
  }
  return first_inside_after - step.t_s;  // NaN when it is outside at the window's last sample
}
}  // namespace

RunSummary summarize(ScenarioKind scenario, const RunResult& run, double steady_from_s) {
  RunSummary sum{};
  sum.rejected_steps = run.rejected_steps;
  sum.scalar = run.scalar;
  sum.saturated_steps = run.saturated_steps;
  sum.bounded_reference_steps = run.bounded_reference_steps;
  for (auto& r : sum.error_band_after_100s) r = empty_range();
  sum.phi_range = sum.theta_range = empty_range();
  std::array<double, 3> sq{0, 0, 0};
  long n_steady = 0;
  std::array<double, 3> dU{0, 0, 0};
  long n_dU = 0;
  const Sample* prev = nullptr;
  bool eta_inside = false;  // inside the band since the last sample outside it
  double eta_inside_from = kNaN;
  for (const Sample& s : run.samples) {
    const double e[3] = {s.nav.xi - s.ref.pos[0], s.nav.eta - s.ref.pos[1], s.nav.zeta - s.ref.pos[2]};
    if (s.t_s >= steady_from_s) {
      for (int i = 0; i < 3; ++i) {
        widen(sum.error_band_after_100s[i], e[i]);
        sq[i] += e[i] * e[i];
      }
      ++n_steady;
    }
    if (prev && s.t_s >= steady_from_s) {
      dU[0] += std::fabs(s.U.U1 - prev->U.U1);
      dU[1] += std::fabs(s.U.U2 - prev->U.U2);
      dU[2] += std::fabs(s.U.U3 - prev->U.U3);
      ++n_dU;
    }
    prev = &s;
    if (std::fabs(e[1]) > kConvergedBand_m) {
      eta_inside = false;
    } else if (!eta_inside) {
      eta_inside = true;
      eta_inside_from = s.t_s;
    }
    sum.psi_abs_max = std::max(sum.psi_abs_max, std::fabs(s.psi));
    if (s.t_s >= steady_from_s) sum.psi_abs_max_after_100s = std::max(sum.psi_abs_max_after_100s, std::fabs(s.psi));
    sum.r_abs_max = std::max(sum.r_abs_max, std::fabs(s.r));
    widen(sum.phi_range, s.nav.phi);
    widen(sum.theta_range, s.nav.theta);
    sum.peak_abs_U[0] = std::max(sum.peak_abs_U[0], std::fabs(s.U.U1));
    sum.peak_abs_U[1] = std::max(sum.peak_abs_U[1], std::fabs(s.U.U2));
    sum.peak_abs_U[2] = std::max(sum.peak_abs_U[2], std::fabs(s.U.U3));
  }
  for (int i = 0; i < 3; ++i) {
    sum.rms_after_100s[i] = n_steady ? std::sqrt(sq[i] / n_steady) : kNaN;
    sum.mean_abs_dU_after_100s[i] = n_dU ? dU[i] / n_dU : kNaN;
    if (!n_steady) sum.error_band_after_100s[i] = {kNaN, kNaN};
  }
  sum.eta_convergence_s = eta_inside ? eta_inside_from : kNaN;

  if (scenario == ScenarioKind::Depth) {
    const size_t n = std::size(kDepthSteps);
    for (size_t i = 0; i < n; ++i) {
      const double end = i + 1 < n ? kDepthSteps[i + 1].t_s : std::numeric_limits<double>::infinity();
      sum.settling_s.push_back(settling_time(run, kDepthSteps[i], end));
    }
  }
  return sum;
}

}  // namespace quv::sim
