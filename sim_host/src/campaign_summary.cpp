#include "quv/sim/campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace quv::sim {

using nlohmann::json;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kAxes[3] = {"xi", "eta", "zeta"};
const char* const kAxisNames[3] = {"ξ", "η", "ζ"};
const char* const kControllers[2] = {"nitsmc", "bsc"};
const char* const kControllerNames[2] = {"NITSMC", "BSC"};

// null (no value: diverged before the steady part) counts as infinitely wrong.
double value(const json& v) { return v.is_number() ? v.get<double>() : kInf; }

std::string fmt(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "lost";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double worst_axis(const json& outcome) {
  double w = 0;
  for (const char* a : kAxes) w = std::max(w, value(outcome["max_abs_error_after_steady_m"][a]));
  return w;
}
}  // namespace

double nearest_rank(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(values.size())));
  return values[std::max<size_t>(rank, 1) - 1];
}

// ", the flatness outer law" when the base parameters chose another law than the paper's (whose
// summaries stay as they were), "" otherwise.
static std::string outer_law_words(const json& settings) {
  const json::json_pointer where("/base_params/controller/outer_law");
  if (!settings.is_object() || !settings.contains(where)) return "";
  const json& law = settings.at(where);
  if (!law.is_string() || law == "paper") return "";
  return ", the " + law.get<std::string>() + " outer law";
}

std::string campaign_summary_markdown(const json& campaign) {
  const json& s = campaign["settings"];
  const json& runs = campaign["runs"];
  const size_t n = runs.size();
  std::ostringstream md;
  md << "# Robustness campaign\n\n"
     << n << " paired runs of the " << s["scenario"].get<std::string>() << ", " << s["duration_s"].dump()
     << " s each (dt " << s["dt_s"].dump() << " s, control " << s["control_hz"].dump() << " Hz, "
     << s["actuators"].get<std::string>() << outer_law_words(s) << "), seed " << s["seed"].dump()
     << ". Each run draws the controller's model (every parameter ×" << s["ranges"]["model_factor"][0].dump() << "–"
     << s["ranges"]["model_factor"][1].dump() << ", weight ×" << s["ranges"]["weight_factor"][0].dump() << "–"
     << s["ranges"]["weight_factor"][1].dump() << "), a current up to " << s["ranges"]["current_speed_m_s"][1].dump()
     << " m/s in a horizontal direction, navigation noise (position up to " << s["ranges"]["nav_position_m"][1].dump()
     << " m, bias up to " << s["ranges"]["nav_bias_m"][1].dump() << " m) and a navigation delay up to "
     << s["ranges"]["delay_s"][1].dump() << " s; both controllers fly the same draw. Errors are max |actual − desired| from "
     << s["steady_from_s"].dump() << " s on; a run is lost if it diverged or an axis's error exceeds "
     << s["lost_above_m"].dump() << " m. Percentiles are nearest-rank over all runs (a run with no value counts as worst).\n\n";

  md << "| controller | axis | median [m] | 95th percentile [m] | worst [m] |\n|---|---|---|---|---|\n";
  for (int c = 0; c < 2; ++c) {
    for (int a = 0; a <= 3; ++a) {
      std::vector<double> v;
      for (const json& r : runs)
        v.push_back(a < 3 ? value(r[kControllers[c]]["max_abs_error_after_steady_m"][kAxes[a]])
                          : worst_axis(r[kControllers[c]]));
      md << "| " << kControllerNames[c] << " | " << (a < 3 ? kAxisNames[a] : "worst axis") << " | "
         << fmt(nearest_rank(v, 0.5)) << " | " << fmt(nearest_rank(v, 0.95)) << " | " << fmt(nearest_rank(v, 1.0))
         << " |\n";
    }
  }

  md << "\n| controller | lost runs | runs with rejected steps | median chattering ΔU1 [N/step] | ΔU2 [N m/step] | ΔU3 [N m/step] | median peak \\|U1\\| [N] |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (int c = 0; c < 2; ++c) {
    int lost = 0, rejected = 0;
    std::vector<double> dU[3], peak;
    for (const json& r : runs) {
      const json& o = r[kControllers[c]];
      lost += o["lost"].get<bool>();
      rejected += o["rejected_steps"].get<unsigned>() > 0;
      for (int i = 0; i < 3; ++i) dU[i].push_back(value(o["mean_abs_dU_per_step_after_steady"]["U" + std::to_string(i + 1)]));
      peak.push_back(value(o["peak_abs_U"]["U1"]));
    }
    md << "| " << kControllerNames[c] << " | " << lost << " of " << n << " | " << rejected << " | "
       << fmt(nearest_rank(dU[0], 0.5), "%.2f") << " | " << fmt(nearest_rank(dU[1], 0.5), "%.3f") << " | "
       << fmt(nearest_rank(dU[2], 0.5), "%.3f") << " | " << fmt(nearest_rank(peak, 0.5), "%.1f") << " |\n";
  }

  md << "\nPaired (the same conditions for both): in how many runs NITSMC's max error is below BSC's, and the "
        "median and 95th percentile of BSC − NITSMC (positive: NITSMC better).\n\n"
     << "| axis | NITSMC better | BSC better | median BSC − NITSMC [m] | 95th percentile [m] |\n|---|---|---|---|---|\n";
  for (int a = 0; a <= 3; ++a) {
    int nitsmc = 0, bsc = 0;
    std::vector<double> diff;
    for (const json& r : runs) {
      const double en = a < 3 ? value(r["nitsmc"]["max_abs_error_after_steady_m"][kAxes[a]]) : worst_axis(r["nitsmc"]);
      const double eb = a < 3 ? value(r["bsc"]["max_abs_error_after_steady_m"][kAxes[a]]) : worst_axis(r["bsc"]);
      nitsmc += en < eb;
      bsc += eb < en;
      if (std::isfinite(en) && std::isfinite(eb)) diff.push_back(eb - en);
    }
    md << "| " << (a < 3 ? kAxisNames[a] : "worst axis") << " | " << nitsmc << " of " << n << " | " << bsc << " of " << n
       << " | " << fmt(nearest_rank(diff, 0.5), "%+.4f") << " | " << fmt(nearest_rank(diff, 0.95), "%+.4f") << " |\n";
  }
  return md.str();
}

}  // namespace quv::sim
