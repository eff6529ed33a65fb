#include "quv/sim/run_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace quv::sim {

using nlohmann::json;

const char* const kTrajectoryCsvHeader =
    "t,xi,eta,zeta,phi,theta,u,v,w,p,q,xi_d,eta_d,zeta_d,phi_d,theta_d,w_d,U1,U2,U3,flags";

const char* const kTrajectoryYawColumns = ",psi,r,N";

char* put_trajectory_row(char* out, const Sample& s) {
  const NavState<double>& n = s.nav;
  const double v[20] = {s.t_s,        n.xi,         n.eta,        n.zeta,  n.phi,     n.theta, n.u,
                        n.v,          n.w,          n.p,          n.q,     s.ref.pos[0], s.ref.pos[1],
                        s.ref.pos[2], s.phi_d,      s.theta_d,    s.w_d,   s.U.U1,    s.U.U2,  s.U.U3};
  for (double x : v) {
    out = put_number(out, x);
    *out++ = ',';
  }
  out = put_count(out, s.flags);
  *out++ = '\n';
  return out;
}

std::string write_trajectory_csv(const std::string& path, const RunResult& run) {
  CsvWriter csv(path);
  if (!csv.ok()) return "cannot write " + path;
  if (!run.yaw_free) {  // the default header and rows, unchanged
    csv.line(kTrajectoryCsvHeader);
    for (const Sample& s : run.samples) csv.commit(put_trajectory_row(csv.reserve(kMaxTrajectoryRowChars), s));
    return csv.finish();
  }
  csv.line((std::string(kTrajectoryCsvHeader) + kTrajectoryYawColumns).c_str());
  for (const Sample& s : run.samples) {
    char* const start = csv.reserve(kMaxTrajectoryRowChars + 3 * (kMaxNumberChars + 1));
    char* out = put_trajectory_row(start, s) - 1;  // over its newline
    for (double x : {s.psi, s.r, s.N}) {
      *out++ = ',';
      out = put_number(out, x);
    }
    *out++ = '\n';
    csv.commit(out);
  }
  return csv.finish();
}

namespace {
// JSON has no NaN: a quantity that does not exist (never converged, never settled) is null.
json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json range(const Range& r) { return json::array({number(r.min), number(r.max)}); }
json per_axis(const std::array<Range, 3>& r) { return {{"xi", range(r[0])}, {"eta", range(r[1])}, {"zeta", range(r[2])}}; }
json per_axis(const std::array<double, 3>& r) {
  return {{"xi", number(r[0])}, {"eta", number(r[1])}, {"zeta", number(r[2])}};
}
}  // namespace

json summary_to_json(const RunConfig& cfg, const RunSummary& s) {
  json doc = {{"scenario", scenario_name(cfg.scenario)},
              {"controller", controller_name(cfg.controller)},
              {"actuators", actuator_name(cfg.actuators)},
              {"duration_s", cfg.duration_s},
              {"dt_s", cfg.dt_s},
              {"control_hz", cfg.control_hz},
              {"error_band_after_100s", per_axis(s.error_band_after_100s)},
              {"rms_after_100s", per_axis(s.rms_after_100s)},
              {"eta_convergence_s", number(s.eta_convergence_s)},
              {"eta_convergence_band_m", kConvergedBand_m},
              {"phi_range", range(s.phi_range)},
              {"theta_range", range(s.theta_range)},
              {"peak_abs_U", json::array({number(s.peak_abs_U[0]), number(s.peak_abs_U[1]), number(s.peak_abs_U[2])})},
              {"mean_abs_dU_per_step_after_100s",
               json::array({number(s.mean_abs_dU_after_100s[0]), number(s.mean_abs_dU_after_100s[1]),
                            number(s.mean_abs_dU_after_100s[2])})},
              {"rejected_control_steps", s.rejected_steps},
              {"scalar", law_scalar_name(s.scalar)},
              {"saturated_control_steps", s.saturated_steps},
              {"bounded_reference_steps", s.bounded_reference_steps}};
  if (cfg.yaw_free) {
    doc["yaw"] = "free";
    doc["psi_abs_max"] = number(s.psi_abs_max);
    doc["psi_abs_max_after_100s"] = number(s.psi_abs_max_after_100s);
    doc["r_abs_max"] = number(s.r_abs_max);
  }
  if (cfg.scenario == ScenarioKind::Depth) {
    json st = json::array();
    for (double x : s.settling_s) st.push_back(number(x));
    doc["settling_s"] = st;
    doc["settling_band_fraction"] = kSettlingFraction;
  }
  return doc;
}

namespace {
std::string fmt(const json& v, const char* spec = "%.3f") {
  if (v.is_null()) return "-";
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + fmt(v[i], spec);
    return out + "]";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, spec, v.get<double>());
  return buf;
}
}  // namespace

std::string comparison_markdown(const json& summaries) {
  std::string md = "| quantity |";
  std::string rule = "|---|";
  for (const json& s : summaries) {
    md += " " + s["controller"].get<std::string>() + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  const auto row = [&](const std::string& name, const auto& get) {
    md += "| " + name + " |";
    for (const json& s : summaries) md += " " + get(s) + " |";
    md += "\n";
  };
  for (const char* axis : {"xi", "eta", "zeta"}) {
    row(std::string("error band after 100 s, ") + axis + " [m]",
        [&](const json& s) { return fmt(s["error_band_after_100s"][axis]); });
    row(std::string("RMS error after 100 s, ") + axis + " [m]",
        [&](const json& s) { return fmt(s["rms_after_100s"][axis], "%.4f"); });
  }
  row("eta converged (within 0.1 m) from [s]", [](const json& s) { return fmt(s["eta_convergence_s"], "%.1f"); });
  row("phi range [rad]", [](const json& s) { return fmt(s["phi_range"]); });
  row("theta range [rad]", [](const json& s) { return fmt(s["theta_range"]); });
  row("peak abs U1, U2, U3", [](const json& s) { return fmt(s["peak_abs_U"], "%.1f"); });
  row("mean abs change of U1, U2, U3 per step after 100 s (chattering)",
      [](const json& s) { return fmt(s["mean_abs_dU_per_step_after_100s"], "%.4f"); });
  if (!summaries.empty() && summaries[0].contains("settling_s"))
    row("settling per step, 2 % [s]", [](const json& s) { return fmt(s["settling_s"], "%.2f"); });
  return md;
}

std::string write_json(const std::string& path, const json& doc) {
  std::ofstream out(path);
  if (!out) return "cannot write " + path;
  out << doc.dump(2) << "\n";
  out.close();  // the buffer reaches the file only here: check after it
  return out.fail() ? "error while writing " + path : "";
}

}  // namespace quv::sim
