#include "quv/sim/params_json.hpp"

#include "quv/sim/law_scalar_names.hpp"
#include "quv/sim/outer_law_names.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

namespace quv::sim {

using nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A rule a number must satisfy, with the words for the error message.
struct Rule {
  std::function<bool(double)> ok;
  const char* must_be;
};
const Rule kAny{[](double) { return true; }, "a number"};
const Rule kPositive{[](double x) { return x > 0; }, "positive"};
const Rule kNegative{[](double x) { return x < 0; }, "negative"};
const Rule kNonPositive{[](double x) { return x <= 0; }, "zero or negative"};
const Rule kNonNegative{[](double x) { return x >= 0; }, "zero or positive"};

struct Field {
  const char* key;
  double* target;
  Rule rule;
  bool nullable_inf = false;  // null (or absent) means +inf: "no limit"
};

// Reads `obj`'s keys into the fields; rejects keys not listed. `where` is the path for messages.
std::string read_object(const json& obj, const std::string& where, const std::vector<Field>& fields,
                        const std::vector<std::pair<const char*, std::function<std::string(const json&)>>>& nested = {}) {
  if (!obj.is_object()) return where + " must be an object";
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string path = where.empty() ? it.key() : where + "." + it.key();
    bool known = false;
    for (const Field& f : fields) {
      if (it.key() != f.key) continue;
      known = true;
      if (it->is_null() && f.nullable_inf) {
        *f.target = kInf;
      } else if (!it->is_number()) {
        return path + " must be a number" + (f.nullable_inf ? " or null (no limit)" : "");
      } else {
        const double v = it->get<double>();
        if (!std::isfinite(v)) return path + " must be finite";
        if (!f.rule.ok(v)) {
          std::ostringstream s;
          s << path << " must be " << f.rule.must_be << " (got " << v << ")";
          return s.str();
        }
        *f.target = v;
      }
    }
    for (const auto& [key, reader] : nested) {
      if (it.key() != key) continue;
      known = true;
      if (std::string err = reader(*it); !err.empty()) return err;
    }
    if (!known) return "unknown key " + path;
  }
  return "";
}

std::vector<Field> vehicle_fields(VehicleParams<double>& v) {
  return {{"m", &v.m, kPositive},           {"W", &v.W, kPositive},           {"B", &v.B, kPositive},
          {"z_B", &v.z_B, kAny},            {"I_x", &v.I_x, kPositive},       {"I_y", &v.I_y, kPositive},
          {"I_z", &v.I_z, kPositive},       {"X_udot", &v.X_udot, kNonPositive}, {"Y_vdot", &v.Y_vdot, kNonPositive},
          {"Z_wdot", &v.Z_wdot, kNonPositive}, {"K_pdot", &v.K_pdot, kNonPositive}, {"M_qdot", &v.M_qdot, kNonPositive},
          {"N_rdot", &v.N_rdot, kNonPositive}, {"X_u", &v.X_u, kNegative},     {"Y_v", &v.Y_v, kNegative},
          {"Z_w", &v.Z_w, kNegative},       {"K_p", &v.K_p, kNegative},       {"M_q", &v.M_q, kNegative},
          {"N_r", &v.N_r, kNegative}};
}

std::vector<Field> limit_fields(Wrench<double>& w) {
  return {{"U1_N", &w.U1, kPositive, true}, {"U2_Nm", &w.U2, kPositive, true}, {"U3_Nm", &w.U3, kPositive, true}};
}

bool is_odd_integer(double x) { return x >= 1 && std::floor(x) == x && std::fmod(x, 2.0) == 1.0; }

std::string check_nitsmc(const NitsmcChannelGains<double>& g, const std::string& where) {
  if (!is_odd_integer(g.a) || !is_odd_integer(g.b)) return where + ": a and b must be positive odd integers";
  const double r = g.a / g.b;
  if (!(r > 1.0 && r < 2.0)) return where + ": a/b must lie strictly between 1 and 2 (eq. 26)";
  return "";
}

const char* const kChannels[3] = {"w", "p", "q"};

json vehicle_json(const VehicleParams<double>& v) {
  return {{"m", v.m},           {"W", v.W},           {"B", v.B},           {"z_B", v.z_B},
          {"I_x", v.I_x},       {"I_y", v.I_y},       {"I_z", v.I_z},       {"X_udot", v.X_udot},
          {"Y_vdot", v.Y_vdot}, {"Z_wdot", v.Z_wdot}, {"K_pdot", v.K_pdot}, {"M_qdot", v.M_qdot},
          {"N_rdot", v.N_rdot}, {"X_u", v.X_u},       {"Y_v", v.Y_v},       {"Z_w", v.Z_w},
          {"K_p", v.K_p},       {"M_q", v.M_q},       {"N_r", v.N_r}};
}

json limit_value(double x) { return std::isinf(x) ? json(nullptr) : json(x); }
json limit_json(const Wrench<double>& w) {
  return {{"U1_N", limit_value(w.U1)}, {"U2_Nm", limit_value(w.U2)}, {"U3_Nm", limit_value(w.U3)}};
}

}  // namespace

std::string apply_params(const json& doc, SimParams& out) {
  SimParams p = out;
  ControllerConfig<double>& c = p.controller;
  const auto vehicle_reader = [](VehicleParams<double>& v, const std::string& where) {
    return [&v, where](const json& j) { return read_object(j, where, vehicle_fields(v)); };
  };
  const auto nitsmc_reader = [&](const json& j) {
    std::vector<std::pair<const char*, std::function<std::string(const json&)>>> per_channel;
    for (int i = 0; i < 3; ++i) {
      per_channel.push_back({kChannels[i], [&p, i](const json& cj) {
                               NitsmcChannelGains<double>& g = p.nitsmc.ch[i];
                               const std::string where = std::string("controller.nitsmc.") + kChannels[i];
                               std::string err = read_object(cj, where,
                                                             {{"beta", &g.beta, kPositive},
                                                              {"a", &g.a, kPositive},
                                                              {"b", &g.b, kPositive},
                                                              {"h", &g.h, kNonNegative},
                                                              {"boundary", &g.boundary, kPositive}});
                               return err.empty() ? check_nitsmc(g, where) : err;
                             }});
    }
    return read_object(j, "controller.nitsmc", {}, per_channel);
  };
  const auto controller_reader = [&](const json& j) {
    return read_object(
        j, "controller",
        {{"filter_tau_s", &c.filter_tau_s, kPositive},
         {"max_attitude_rad", &c.max_attitude, Rule{[](double x) { return x > 0 && x < M_PI / 2; }, "in (0, pi/2)"}},
         {"min_planar_speed_m_s", &c.reference.min_planar_speed, kPositive},
         {"max_tilt_rad", &c.reference.max_tilt, Rule{[](double x) { return x > 0 && x < M_PI / 2; }, "in (0, pi/2)"}}},
        {{"model", vehicle_reader(c.model, "controller.model")},
         {"outer",
          [&](const json& oj) {
            return read_object(oj, "controller.outer",
                               {{"k1", &c.outer.k1, kPositive},
                                {"k2", &c.outer.k2, kPositive},
                                {"k3", &c.outer.k3, kPositive},
                                {"max_travel_speed_m_s", &c.outer.max_travel_speed, kPositive, true}});
          }},
         {"nitsmc", nitsmc_reader},
         {"outer_law",
          [&](const json& lj) -> std::string {
            if (lj.is_string() && parse_outer_law(lj.get<std::string>(), c.outer_law)) return "";
            return "controller.outer_law must be one of " + outer_law_names() + " (a string)";
          }},
         {"scalar",
          [&](const json& sj) -> std::string {
            if (sj.is_string() && parse_law_scalar(sj.get<std::string>(), p.scalar)) return "";
            return "controller.scalar must be one of " + law_scalar_names() + " (a string)";
          }},
         {"flatness",
          [&](const json& fj) {
            FlatnessGains<double>& f = c.flatness;
            return read_object(fj, "controller.flatness",
                               {{"k_pos", &f.k_pos, kPositive},
                                {"k_vel", &f.k_vel, kPositive},
                                {"observer_rad_s", &f.observer_rate, kNonNegative},
                                {"max_current_m_s", &f.max_current, kNonNegative},
                                {"max_current_rate_m_s2", &f.max_current_rate, kPositive},
                                {"max_offset_rad", &f.max_offset,
                                 Rule{[](double x) { return x > 0 && x < M_PI / 2; }, "in (0, pi/2)"}},
                                {"max_tilt_rad", &f.max_tilt,
                                 Rule{[](double x) { return x > 0 && x < M_PI / 2; }, "in (0, pi/2)"}},
                                {"error_tau_s", &f.error_tau, kNonNegative},
                                {"max_axis_correction_m_s", &f.max_axis_correction, kPositive}});
          }},
         {"bsc",
          [&](const json& bj) {
            return read_object(bj, "controller.bsc",
                               {{"c_w", &p.bsc.c[0], kPositive}, {"c_p", &p.bsc.c[1], kPositive},
                                {"c_q", &p.bsc.c[2], kPositive}});
          }},
         {"output_limit", [&](const json& lj) { return read_object(lj, "controller.output_limit", limit_fields(c.output_limit)); }},
         {"heading",
          [&](const json& hj) {
            HeadingGains<double>& h = p.heading;
            return read_object(hj, "controller.heading",
                               {{"k_psi_rad_s", &h.k_psi, kPositive},
                                {"k_r_rad_s", &h.k_r, kPositive},
                                {"psi_d_rad", &h.psi_d, Rule{[](double x) { return std::fabs(x) <= M_PI; }, "in [-pi, pi]"}}},
                               {{"hold", [&](const json& bj) -> std::string {
                                  if (!bj.is_boolean()) return "controller.heading.hold must be true or false";
                                  p.heading_hold = bj.get<bool>();
                                  return "";
                                }}});
          }}});
  };
  const std::string err = read_object(
      doc, "", {},
      {{"plant", vehicle_reader(p.plant, "plant")},
       {"controller", controller_reader},
       {"actuators",
        [&](const json& aj) {
          return read_object(aj, "actuators", {},
                             {{"limit", [&](const json& lj) {
                                 return read_object(lj, "actuators.limit", limit_fields(p.actuator_limit));
                               }}});
        }},
       {"thrusters",
        [&](const json& tj) {
          ThrusterParams<double>& t = p.thrusters;
          return read_object(tj, "thrusters",
                             {{"C_T_fwd", &t.C_T_fwd, kPositive},
                              {"C_T_rev", &t.C_T_rev, kPositive},
                              {"C_Q", &t.C_Q, kNonNegative},
                              {"b", &t.b, kPositive},
                              {"omega_max_rad_s", &t.omega_max, kPositive},
                              {"tau_m_s", &t.tau_m, kNonNegative}},
                             {{"C_Q_mismatch", [&](const json& mj) -> std::string {
                                // Factors on each propeller's reaction torque (the plant's; the
                                // allocation keeps the nominal C_Q).
                                if (!mj.is_array() || mj.size() != 4)
                                  return "thrusters.C_Q_mismatch must be an array of 4 numbers (M1..M4)";
                                for (size_t i = 0; i < 4; ++i) {
                                  if (!mj[i].is_number() || !std::isfinite(mj[i].get<double>()) ||
                                      !(mj[i].get<double>() > 0.0 && mj[i].get<double>() <= 10.0))
                                    return "thrusters.C_Q_mismatch[" + std::to_string(i) + "] must be a number in (0, 10]";
                                  p.C_Q_mismatch[i] = mj[i].get<double>();
                                }
                                return "";
                              }}});
        }},
       {"current",
        [&](const json& cj) {
          OceanCurrentParams& oc = p.current;
          const auto axes = [](std::array<double, 3>& v, const char* where) {
            return [&v, where](const json& aj) {
              const Rule speed{[](double x) { return std::fabs(x) <= 5.0; }, "within +-5 m/s (no sea runs faster)"};
              return read_object(aj, where, {{"xi", &v[0], speed}, {"eta", &v[1], speed}, {"zeta", &v[2], speed}});
            };
          };
          return read_object(cj, "current", {{"period_s", &oc.period_s, kPositive}},
                             {{"mean_m_s", axes(oc.mean_m_s, "current.mean_m_s")},
                              {"amplitude_m_s", axes(oc.amplitude_m_s, "current.amplitude_m_s")}});
        }},
       {"navigation",
        [&](const json& nj) {
          NavSensorParams& n = p.navigation;
          double seed = double(n.noise.seed);
          const Rule probability{[](double x) { return x >= 0 && x <= 1; }, "in [0, 1]"};
          const Rule seed_rule{[](double x) { return x >= 0 && x <= 9007199254740992.0 && std::floor(x) == x; },
                               "a whole number in [0, 2^53]"};
          std::string problem = read_object(
              nj, "navigation", {{"delay_s", &n.delay_s, kNonNegative}, {"seed", &seed, seed_rule}},
              {{"noise",
                [&](const json& j) {
                  return read_object(j, "navigation.noise",
                                     {{"position_m", &n.noise.position_m, kNonNegative},
                                      {"attitude_rad", &n.noise.attitude_rad, kNonNegative},
                                      {"velocity_m_s", &n.noise.velocity_m_s, kNonNegative},
                                      {"rate_rad_s", &n.noise.rate_rad_s, kNonNegative}});
                }},
               {"outliers",
                [&](const json& j) {
                  return read_object(j, "navigation.outliers",
                                     {{"probability", &n.noise.outlier_probability, probability},
                                      {"jump_m", &n.noise.outlier_m, kNonNegative}});
                }},
               {"bias", [&](const json& j) {
                  return read_object(j, "navigation.bias",
                                     {{"position_m", &n.bias_position_m, kNonNegative},
                                      {"time_constant_s", &n.bias_time_constant_s, kPositive}});
                }}});
          n.noise.seed = static_cast<uint64_t>(seed);
          return problem;
        }},
       {"comment", [](const json&) { return std::string(); }}});
  if (!err.empty()) return err == " must be an object" ? "the parameter file must hold a JSON object" : err;
  out = p;
  return "";
}

std::string load_params_file(const std::string& path, SimParams& params) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "parameter file " + path + " is a directory";
  std::ifstream in(path);
  if (!in) return "cannot open parameter file " + path;
  json doc;
  try {
    doc = json::parse(in, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    return "parameter file " + path + " is not valid JSON: " + e.what();
  } catch (const json::exception& e) {  // a number beyond double's range (1e400), among others
    return "parameter file " + path + " cannot be read as numbers: " + e.what();
  } catch (const std::exception& e) {  // the stream itself failed
    return "cannot read parameter file " + path + ": " + e.what();
  }
  std::string err = apply_params(doc, params);
  return err.empty() ? "" : "parameter file " + path + ": " + err;
}

json params_to_json(const SimParams& p) {
  const ControllerConfig<double>& c = p.controller;
  json nitsmc;
  for (int i = 0; i < 3; ++i) {
    const auto& g = p.nitsmc.ch[i];
    nitsmc[kChannels[i]] = {{"beta", g.beta}, {"a", g.a}, {"b", g.b}, {"h", g.h}, {"boundary", g.boundary}};
  }
  return {{"plant", vehicle_json(p.plant)},
          {"controller",
           {{"model", vehicle_json(c.model)},
            {"outer",
             {{"k1", c.outer.k1},
              {"k2", c.outer.k2},
              {"k3", c.outer.k3},
              {"max_travel_speed_m_s", limit_value(c.outer.max_travel_speed)}}},
            {"nitsmc", nitsmc},
            {"outer_law", outer_law_name(c.outer_law)},
            {"scalar", law_scalar_name(p.scalar)},
            {"flatness",
             {{"k_pos", c.flatness.k_pos},
              {"k_vel", c.flatness.k_vel},
              {"observer_rad_s", c.flatness.observer_rate},
              {"max_current_m_s", c.flatness.max_current},
              {"max_current_rate_m_s2", c.flatness.max_current_rate},
              {"max_offset_rad", c.flatness.max_offset},
              {"max_tilt_rad", c.flatness.max_tilt},
              {"error_tau_s", c.flatness.error_tau},
              {"max_axis_correction_m_s", c.flatness.max_axis_correction}}},
            {"bsc", {{"c_w", p.bsc.c[0]}, {"c_p", p.bsc.c[1]}, {"c_q", p.bsc.c[2]}}},
            {"filter_tau_s", c.filter_tau_s},
            {"output_limit", limit_json(c.output_limit)},
            {"max_attitude_rad", c.max_attitude},
            {"min_planar_speed_m_s", c.reference.min_planar_speed},
            {"max_tilt_rad", c.reference.max_tilt},
            {"heading",
             {{"hold", p.heading_hold},
              {"k_psi_rad_s", p.heading.k_psi},
              {"k_r_rad_s", p.heading.k_r},
              {"psi_d_rad", p.heading.psi_d}}}}},
          {"actuators", {{"limit", limit_json(p.actuator_limit)}}},
          {"thrusters",
           {{"C_T_fwd", p.thrusters.C_T_fwd},
            {"C_T_rev", p.thrusters.C_T_rev},
            {"C_Q", p.thrusters.C_Q},
            {"b", p.thrusters.b},
            {"omega_max_rad_s", p.thrusters.omega_max},
            {"tau_m_s", p.thrusters.tau_m},
            {"C_Q_mismatch", p.C_Q_mismatch}}},
          {"current",
           {{"mean_m_s", {{"xi", p.current.mean_m_s[0]}, {"eta", p.current.mean_m_s[1]}, {"zeta", p.current.mean_m_s[2]}}},
            {"amplitude_m_s",
             {{"xi", p.current.amplitude_m_s[0]}, {"eta", p.current.amplitude_m_s[1]}, {"zeta", p.current.amplitude_m_s[2]}}},
            {"period_s", p.current.period_s}}},
          {"navigation",
           {{"noise",
             {{"position_m", p.navigation.noise.position_m},
              {"attitude_rad", p.navigation.noise.attitude_rad},
              {"velocity_m_s", p.navigation.noise.velocity_m_s},
              {"rate_rad_s", p.navigation.noise.rate_rad_s}}},
            {"outliers", {{"probability", p.navigation.noise.outlier_probability}, {"jump_m", p.navigation.noise.outlier_m}}},
            {"bias", {{"position_m", p.navigation.bias_position_m}, {"time_constant_s", p.navigation.bias_time_constant_s}}},
            {"delay_s", p.navigation.delay_s},
            {"seed", p.navigation.noise.seed}}}};
}

}  // namespace quv::sim
