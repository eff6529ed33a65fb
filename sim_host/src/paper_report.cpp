#include "quv/sim/paper_report.hpp"

#include <cmath>
#include <cstdio>

#include "quv/sim/paper_figures.hpp"

namespace quv::sim {

VehicleParams<double> mismatched_model(const VehicleParams<double>& t) {
  VehicleParams<double> c = t;
  for (double* d : {&c.X_udot, &c.Y_vdot, &c.Z_wdot, &c.K_pdot, &c.M_qdot, &c.N_rdot, &c.X_u, &c.Y_v, &c.Z_w, &c.K_p,
                    &c.M_q, &c.N_r})
    *d *= 0.8;
  c.W *= 1.02;
  return c;
}

namespace {

using nlohmann::json;

std::string num(double x, const char* spec = "%.3f") {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, spec, x);
  return buf;
}
std::string num(const json& v, const char* spec = "%.3f") { return v.is_number() ? num(v.get<double>(), spec) : "-"; }
std::string band(const json& r) { return "[" + num(r[0]) + ", " + num(r[1]) + "]"; }
std::string band(double lo, double hi) { return "[" + num(lo) + ", " + num(hi) + "]"; }

std::string settling(const json& s) {
  if (!s.contains("settling_s")) return "-";
  std::string out;
  for (const json& v : s["settling_s"]) out += (out.empty() ? "" : ", ") + num(v, "%.2f");
  return out;
}

const paper::Reported* reported(const std::string& scenario, const std::string& controller) {
  if (scenario == "helix") return controller == "nitsmc" ? &paper::kHelix : &paper::kHelixBsc;
  if (scenario == "aggressive") return controller == "nitsmc" ? &paper::kAggressive : &paper::kAggressiveBsc;
  return nullptr;
}

const char* const kHeader =
    "| scenario | controller | source | ξ error [m] | η error [m] | ζ error [m] | φ range [rad] | θ range [rad] | "
    "η within 0.1 m from [s] | depth settling, 2 % [s] |\n"
    "|---|---|---|---|---|---|---|---|---|---|\n";

std::string ours_row(const json& s, const char* source) {
  const json& e = s["error_band_after_100s"];
  return "| " + s["scenario"].get<std::string>() + " | " + s["controller"].get<std::string>() + " | " + source + " | " +
         band(e["xi"]) + " | " + band(e["eta"]) + " | " + band(e["zeta"]) + " | " + band(s["phi_range"]) + " | " +
         band(s["theta_range"]) + " | " + num(s["eta_convergence_s"], "%.1f") + " | " + settling(s) + " |\n";
}

std::string paper_row(const std::string& scenario, const std::string& controller) {
  const paper::Reported* p = reported(scenario, controller);
  if (!p) {
    return scenario == "depth" ? "| depth | " + controller + " | paper | - | - | - | - | - | - | about " +
                                     num(paper::kDepthReachTime_s, "%.0f") + " each |\n"
                               : "";
  }
  std::string row = "| " + scenario + " | " + controller + " | paper | ";
  for (const auto& b : p->error_band) row += band(b[0], b[1]) + " | ";
  row += (std::isfinite(p->phi_min) ? band(p->phi_min, p->phi_max) : "-") + " | ";
  row += (std::isfinite(p->theta_min) ? band(p->theta_min, p->theta_max) : "-") + " | ";
  row += (std::isfinite(p->eta_convergence_s) ? "about " + num(p->eta_convergence_s, "%.0f") : "-") + " | - |\n";
  return row;
}

}  // namespace

std::string paper_report_markdown(const json& exact, const json& mismatch) {
  std::string md = "# Reproduction of the paper's section IV\n\n";
  md += "Errors are actual minus desired in the earth frame, after 100 s; angle ranges over the whole run. "
        "\"paper\" rows are the figures the paper reports (its BSC attitude extremes are not given).\n\n";
  md += "## Exact model (the controller knows the plant's parameters)\n\n";
  md += kHeader;
  for (const json& s : exact) {
    md += ours_row(s, "ours");
    md += paper_row(s["scenario"].get<std::string>(), s["controller"].get<std::string>());
  }
  md += "\n## Model mismatch (controller: added mass and damping x0.8, weight +2 %)\n\n";
  md += kHeader;
  for (const json& s : mismatch) md += ours_row(s, "ours");
  md += "\nRMS errors after 100 s [m] (ξ, η, ζ):\n\n| scenario | controller | exact model | model mismatch |\n|---|---|---|---|\n";
  for (size_t i = 0; i < exact.size() && i < mismatch.size(); ++i) {
    const auto rms = [](const json& s) {
      const json& r = s["rms_after_100s"];
      return num(r["xi"], "%.4f") + ", " + num(r["eta"], "%.4f") + ", " + num(r["zeta"], "%.4f");
    };
    md += "| " + exact[i]["scenario"].get<std::string>() + " | " + exact[i]["controller"].get<std::string>() + " | " +
          rms(exact[i]) + " | " + rms(mismatch[i]) + " |\n";
  }
  return md;
}

}  // namespace quv::sim
