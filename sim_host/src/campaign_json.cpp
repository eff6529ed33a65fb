#include "quv/sim/campaign_json.hpp"

#include <algorithm>
#include <set>

#include "quv/sim/params_json.hpp"

namespace quv::sim {

using nlohmann::json;

namespace {
json triple(const std::array<double, 3>& v) { return {{"xi", v[0]}, {"eta", v[1]}, {"zeta", v[2]}}; }
json wrench(const std::array<double, 3>& v) { return {{"U1", v[0]}, {"U2", v[1]}, {"U3", v[2]}}; }

json outcome_to_json(const ControllerOutcome& o) {
  return {{"max_abs_error_after_steady_m", triple(o.max_abs_error_m)},
          {"peak_abs_U", wrench(o.peak_abs_U)},
          {"mean_abs_dU_per_step_after_steady", wrench(o.chattering)},
          {"diverged_at_s", o.diverged_at_s < 0 ? json(nullptr) : json(o.diverged_at_s)},
          {"rejected_steps", o.rejected_steps},
          {"lost", o.lost}};
}
}  // namespace

json settings_to_json(const CampaignSettings& s, const SimParams& base) {
  json doc = {{"runs", s.runs},
          {"seed", s.seed},
          {"scenario", scenario_name(s.scenario)},
          {"duration_s", s.duration_s},
          {"dt_s", s.dt_s},
          {"control_hz", s.control_hz},
          {"actuators", s.actuators == ActuatorKind::Thrusters ? "thrusters" : "ideal"},
          {"steady_from_s", s.steady_from_s},
          {"lost_above_m", s.lost_above_m},
          {"ranges",
           {{"model_factor", {1 - s.model_spread, 1 + s.model_spread}},
            {"weight_factor", {1 - s.weight_spread, 1 + s.weight_spread}},
            {"current_speed_m_s", {0, s.current_max_m_s}},
            {"nav_position_m", {0, s.nav_position_max_m}},
            {"nav_attitude_rad", {0, s.nav_attitude_max_rad}},
            {"nav_velocity_m_s", {0, s.nav_velocity_max_m_s}},
            {"nav_rate_rad_s", {0, s.nav_rate_max_rad_s}},
            {"nav_bias_m", {0, s.nav_bias_max_m}},
            {"delay_s", {0, s.delay_max_s}}}},
          {"base_params", params_to_json(base)}};
  if (s.yaw_free) {  // a yaw-held campaign's JSON stays as it was
    doc["yaw"] = "free";
    doc["ranges"]["C_Q_factor"] = {1 - s.C_Q_spread, 1 + s.C_Q_spread};
  }
  return doc;
}

json run_to_json(const CampaignRun& r) {
  const RunConditions& c = r.conditions;
  json model;
  for (int i = 0; i < kModelFieldCount; ++i) model[kModelFields[i].name] = c.model.factor[i];
  model["W"] = c.model.weight_factor;
  json doc = {{"index", r.index},
              {"seed", c.seed},
              {"conditions",
               {{"model_factor", model},
                {"current_speed_m_s", c.current_speed_m_s},
                {"current_direction_rad", c.current_direction_rad},
                {"nav_position_m", c.nav_position_m},
                {"nav_attitude_rad", c.nav_attitude_rad},
                {"nav_velocity_m_s", c.nav_velocity_m_s},
                {"nav_rate_rad_s", c.nav_rate_rad_s},
                {"nav_bias_m", c.nav_bias_m},
                {"delay_s", c.delay_s}}}};
  for (int k = 0; k < 2; ++k) doc[controller_name(kCampaignControllers[k])] = outcome_to_json(r.outcome[k]);
  if (c.yaw_free) {
    doc["conditions"]["C_Q_factor"] = c.C_Q_factor;
    for (int k = 0; k < 2; ++k) doc[controller_name(kCampaignControllers[k])]["psi_abs_max_rad"] = r.outcome[k].psi_abs_max_rad;
  }
  return doc;
}

json campaign_to_json(const json& settings, const std::vector<CampaignRun>& runs, int shard_k, int shard_n) {
  json doc = {{"settings", settings}, {"runs", json::array()}};
  for (const CampaignRun& r : runs) doc["runs"].push_back(run_to_json(r));
  if (shard_n > 0) doc["shard"] = {{"k", shard_k}, {"n", shard_n}};
  return doc;
}

std::string part_file_name(int shard_k, int shard_n) {
  return "campaign-part-" + std::to_string(shard_k) + "-of-" + std::to_string(shard_n) + ".json";
}

namespace {
// What summary.md and the plot read, checked before they read it: a part edited by hand or cut
// short gives a line naming what is wrong, never a read of a key that is not there.
bool numbers(const json& o, std::initializer_list<const char*> keys, bool null_allowed) {
  if (!o.is_object()) return false;
  for (const char* k : keys)
    if (!o.contains(k) || !(o[k].is_number() || (null_allowed && o[k].is_null()))) return false;
  return true;
}

std::string settings_problem(const json& s) {
  if (!s.is_object() || !s.contains("scenario") || !s["scenario"].is_string() || !s.contains("actuators") ||
      !s["actuators"].is_string() || !s.contains("runs") || !s["runs"].is_number_unsigned() ||
      !numbers(s, {"seed", "duration_s", "dt_s", "control_hz", "steady_from_s", "lost_above_m"}, false) ||
      !s.contains("ranges") || !s["ranges"].is_object())
    return "the settings are not a campaign's";
  for (const char* k : {"model_factor", "weight_factor", "current_speed_m_s", "nav_position_m", "nav_bias_m", "delay_s"}) {
    const json& r = s["ranges"];
    if (!r.contains(k) || !r[k].is_array() || r[k].size() != 2 || !r[k][0].is_number() || !r[k][1].is_number())
      return std::string("the settings' range ") + k + " is not two numbers";
  }
  return "";
}

std::string run_problem(const json& r) {
  if (!r.is_object() || !r.contains("index") || !r["index"].is_number_unsigned()) return "a run without an index";
  const std::string which = "run " + r["index"].dump();
  if (!r.contains("conditions") || !numbers(r["conditions"], {"current_speed_m_s", "delay_s"}, false))
    return which + ": its conditions are incomplete";
  for (ControllerKind k : kCampaignControllers) {
    const char* name = controller_name(k);
    const json* o = r.contains(name) ? &r[name] : nullptr;
    if (!o || !o->is_object() || !o->contains("max_abs_error_after_steady_m") ||
        !numbers((*o)["max_abs_error_after_steady_m"], {"xi", "eta", "zeta"}, true) || !o->contains("peak_abs_U") ||
        !numbers((*o)["peak_abs_U"], {"U1", "U2", "U3"}, true) || !o->contains("mean_abs_dU_per_step_after_steady") ||
        !numbers((*o)["mean_abs_dU_per_step_after_steady"], {"U1", "U2", "U3"}, true) || !o->contains("lost") ||
        !(*o)["lost"].is_boolean() || !o->contains("rejected_steps") || !(*o)["rejected_steps"].is_number_unsigned())
      return which + ": " + name + "'s results are incomplete";
  }
  return "";
}
}  // namespace

std::string merge_parts(const std::vector<json>& parts, json& merged) {
  if (parts.empty()) return "no campaign parts to merge";
  const auto shaped = [](const json& p) {
    return p.is_object() && p.contains("settings") && p.contains("runs") && p["runs"].is_array() &&
           p.contains("shard") && p["shard"].contains("k") && p["shard"].contains("n") &&
           p["shard"]["k"].is_number_integer() && p["shard"]["n"].is_number_integer() &&
           p["settings"].contains("runs") && p["settings"]["runs"].is_number_integer();
  };
  for (const json& p : parts) {
    if (!shaped(p)) return "not a campaign part (settings, runs and shard expected)";
    if (std::string why = settings_problem(p["settings"]); !why.empty()) return why;
    for (const json& r : p["runs"])
      if (std::string why = run_problem(r); !why.empty()) return why;
  }
  const json& settings = parts[0]["settings"];
  const int n = parts[0]["shard"]["n"].get<int>();
  if (static_cast<int>(parts.size()) != n)
    return "the campaign has " + std::to_string(n) + " shards and " + std::to_string(parts.size()) + " parts were given";
  std::set<int> shards;
  json runs = json::array();
  for (const json& p : parts) {
    if (p["settings"] != settings) return "the parts are of different campaigns (their settings differ)";
    const int k = p["shard"]["k"].get<int>();
    if (p["shard"]["n"].get<int>() != n || k < 1 || k > n) return "the parts disagree on the number of shards";
    if (!shards.insert(k).second) return "shard " + std::to_string(k) + "/" + std::to_string(n) + " is given twice";
    for (const json& r : p["runs"]) {
      if (!r.contains("index") || !r["index"].is_number_integer() || r["index"].get<int>() % n != k - 1)
        return "shard " + std::to_string(k) + "/" + std::to_string(n) + " holds a run that is not its own";
      runs.push_back(r);
    }
  }
  std::sort(runs.begin(), runs.end(), [](const json& a, const json& b) { return a["index"] < b["index"]; });
  const int total = settings["runs"].get<int>();
  if (static_cast<int>(runs.size()) != total) return "the parts hold " + std::to_string(runs.size()) + " runs, not " + std::to_string(total);
  for (int i = 0; i < total; ++i)
    if (runs[i]["index"].get<int>() != i) return "run " + std::to_string(i) + " is missing";
  merged = {{"settings", settings}, {"runs", std::move(runs)}};
  return "";
}

}  // namespace quv::sim
