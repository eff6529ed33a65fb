// The parameter file: params_to_json -> apply_params round trip over every field, the documented
// defaults (docs/parameters.md) written out here, each kind of error with the full key path and
// the params left unchanged, and load_params_file on files written here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quv/sim/params_json.hpp"

namespace quv::sim {
namespace {

using nlohmann::json;
const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Every field of SimParams, bit for bit (EXPECT_EQ on doubles: no tolerance).
#define QUV_EXPECT_FIELD(a, b, f) EXPECT_EQ((a).f, (b).f) << #f
void expect_vehicle_eq(const VehicleParams<double>& a, const VehicleParams<double>& b, const char* which) {
  SCOPED_TRACE(which);
  QUV_EXPECT_FIELD(a, b, m);
  QUV_EXPECT_FIELD(a, b, W);
  QUV_EXPECT_FIELD(a, b, B);
  QUV_EXPECT_FIELD(a, b, z_B);
  QUV_EXPECT_FIELD(a, b, I_x);
  QUV_EXPECT_FIELD(a, b, I_y);
  QUV_EXPECT_FIELD(a, b, I_z);
  QUV_EXPECT_FIELD(a, b, X_udot);
  QUV_EXPECT_FIELD(a, b, Y_vdot);
  QUV_EXPECT_FIELD(a, b, Z_wdot);
  QUV_EXPECT_FIELD(a, b, K_pdot);
  QUV_EXPECT_FIELD(a, b, M_qdot);
  QUV_EXPECT_FIELD(a, b, N_rdot);
  QUV_EXPECT_FIELD(a, b, X_u);
  QUV_EXPECT_FIELD(a, b, Y_v);
  QUV_EXPECT_FIELD(a, b, Z_w);
  QUV_EXPECT_FIELD(a, b, K_p);
  QUV_EXPECT_FIELD(a, b, M_q);
  QUV_EXPECT_FIELD(a, b, N_r);
}

void expect_params_eq(const SimParams& a, const SimParams& b) {
  expect_vehicle_eq(a.plant, b.plant, "plant");
  expect_vehicle_eq(a.controller.model, b.controller.model, "controller.model");
  QUV_EXPECT_FIELD(a, b, controller.outer.k1);
  QUV_EXPECT_FIELD(a, b, controller.outer.k2);
  QUV_EXPECT_FIELD(a, b, controller.outer.k3);
  QUV_EXPECT_FIELD(a, b, controller.outer.max_travel_speed);
  QUV_EXPECT_FIELD(a, b, controller.reference.min_planar_speed);
  QUV_EXPECT_FIELD(a, b, controller.reference.max_tilt);
  QUV_EXPECT_FIELD(a, b, controller.filter_tau_s);
  QUV_EXPECT_FIELD(a, b, controller.output_limit.U1);
  QUV_EXPECT_FIELD(a, b, controller.output_limit.U2);
  QUV_EXPECT_FIELD(a, b, controller.output_limit.U3);
  QUV_EXPECT_FIELD(a, b, controller.max_attitude);
  EXPECT_EQ(a.controller.outer_law, b.controller.outer_law) << "controller.outer_law";
  QUV_EXPECT_FIELD(a, b, controller.flatness.k_pos);
  QUV_EXPECT_FIELD(a, b, controller.flatness.k_vel);
  QUV_EXPECT_FIELD(a, b, controller.flatness.observer_rate);
  QUV_EXPECT_FIELD(a, b, controller.flatness.max_current);
  QUV_EXPECT_FIELD(a, b, controller.flatness.max_current_rate);
  QUV_EXPECT_FIELD(a, b, controller.flatness.max_offset);
  QUV_EXPECT_FIELD(a, b, controller.flatness.max_tilt);
  QUV_EXPECT_FIELD(a, b, controller.flatness.error_tau);
  QUV_EXPECT_FIELD(a, b, controller.flatness.max_axis_correction);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("nitsmc channel " + std::to_string(i));
    QUV_EXPECT_FIELD(a, b, nitsmc.ch[i].beta);
    QUV_EXPECT_FIELD(a, b, nitsmc.ch[i].a);
    QUV_EXPECT_FIELD(a, b, nitsmc.ch[i].b);
    QUV_EXPECT_FIELD(a, b, nitsmc.ch[i].h);
    QUV_EXPECT_FIELD(a, b, nitsmc.ch[i].boundary);
    QUV_EXPECT_FIELD(a, b, bsc.c[i]);
  }
  QUV_EXPECT_FIELD(a, b, actuator_limit.U1);
  QUV_EXPECT_FIELD(a, b, actuator_limit.U2);
  QUV_EXPECT_FIELD(a, b, actuator_limit.U3);
  QUV_EXPECT_FIELD(a, b, thrusters.C_T_fwd);
  QUV_EXPECT_FIELD(a, b, thrusters.C_T_rev);
  QUV_EXPECT_FIELD(a, b, thrusters.C_Q);
  QUV_EXPECT_FIELD(a, b, thrusters.b);
  QUV_EXPECT_FIELD(a, b, thrusters.omega_max);
  QUV_EXPECT_FIELD(a, b, thrusters.tau_m);
  QUV_EXPECT_FIELD(a, b, thrusters.raw_max);
  for (int i = 0; i < 3; ++i) {
    QUV_EXPECT_FIELD(a, b, current.mean_m_s[i]);
    QUV_EXPECT_FIELD(a, b, current.amplitude_m_s[i]);
  }
  QUV_EXPECT_FIELD(a, b, current.period_s);
  QUV_EXPECT_FIELD(a, b, navigation.noise.position_m);
  QUV_EXPECT_FIELD(a, b, navigation.noise.attitude_rad);
  QUV_EXPECT_FIELD(a, b, navigation.noise.velocity_m_s);
  QUV_EXPECT_FIELD(a, b, navigation.noise.rate_rad_s);
  QUV_EXPECT_FIELD(a, b, navigation.noise.outlier_probability);
  QUV_EXPECT_FIELD(a, b, navigation.noise.outlier_m);
  QUV_EXPECT_FIELD(a, b, navigation.noise.seed);
  QUV_EXPECT_FIELD(a, b, navigation.bias_position_m);
  QUV_EXPECT_FIELD(a, b, navigation.bias_time_constant_s);
  QUV_EXPECT_FIELD(a, b, navigation.delay_s);
}

// A vehicle with every field different from the defaults and from each other (valid signs).
VehicleParams<double> odd_vehicle(double k) {
  return {31.1 * k, 301.7 * k, 298.3 * k, -0.0123 * k, 0.181 * k, 3.51 * k, 3.47 * k,
          -35.1 * k, -0.97 * k, -36.2 * k, -0.0711 * k, -4.91 * k, -4.83 * k, -13.7 * k,
          -45.1 * k, -66.9 * k, -19.9 * k, -6.81 * k, -77.3 * k};
}

// Every field of the file different from its default (raw_max, the ESC protocol's resolution,
// is not a parameter).
SimParams odd_params() {
  SimParams p;
  p.plant = odd_vehicle(1.0);
  p.controller.model = odd_vehicle(1.1);
  p.controller.model.X_udot = 0.0;  // zero is allowed for added mass
  p.controller.outer = {4.25, 3.125, 3.375, 2.5};
  p.controller.reference = {2e-9, 1.3};
  p.controller.filter_tau_s = 0.045;
  p.controller.output_limit = {240.0, kInf, 12.5};
  p.controller.max_attitude = 1.45;
  p.controller.outer_law = OuterLawKind::Flatness;
  p.controller.flatness = {0.07, 0.45, 1.25, 0.75, 0.025, 0.125, 1.05, 0.25, 0.4};
  p.nitsmc.ch[0] = {11.0, 5.0, 3.0, 2.5, 0.2};
  p.nitsmc.ch[1] = {12.0, 7.0, 5.0, 0.0, 0.15};
  p.nitsmc.ch[2] = {13.0, 11.0, 7.0, 4.5, 0.05};
  p.bsc = {{5.5, 6.5, 7.5}};
  p.actuator_limit = {kInf, 9.75, 10.25};
  p.thrusters.C_T_fwd = 4.5e-4;
  p.thrusters.C_T_rev = 3.25e-4;
  p.thrusters.C_Q = 0.0;  // zero is allowed for the reaction torque
  p.thrusters.b = 0.275;
  p.thrusters.omega_max = 400.0;
  p.thrusters.tau_m = 0.0625;
  p.current = {{0.3, -0.125, 0.0625}, {0.05, 0.2, -0.01}, 240.0};
  p.navigation.noise = {0.02, 0.003, 0.01, 0.004, 0.001, 2.5, 42};
  p.navigation.bias_position_m = 0.3;
  p.navigation.bias_time_constant_s = 45.0;
  p.navigation.delay_s = 0.05;
  return p;
}

// ---------------------------------------------------------------- round trip and defaults

TEST(ParamsJson, RoundTripOnFreshDefaultsGivesTheSameParams) {
  const SimParams want = odd_params();
  const json doc = params_to_json(want);
  SimParams got;
  ASSERT_EQ(apply_params(doc, got), "");
  expect_params_eq(got, want);
  // Through text too (what `quv-sim params > file` and `--params file` do).
  SimParams from_text;
  ASSERT_EQ(apply_params(json::parse(doc.dump()), from_text), "");
  expect_params_eq(from_text, want);
}

TEST(ParamsJson, RoundTripOfTheDefaults) {
  SimParams got = odd_params();
  ASSERT_EQ(apply_params(params_to_json(SimParams{}), got), "");
  expect_params_eq(got, SimParams{});
}

TEST(ParamsJson, DefaultsDocumentIsTheDocumentedOne) {
  const json doc = params_to_json(SimParams{});
  // docs/parameters.md, with VEHICLE = the Table 2 defaults and CHANNEL = {10, 9, 7, 3, 0.1} (beta
  // 30 for roll, docs/control.md).
  const json vehicle = {{"m", 30.48},     {"W", 30.48 * 9.81}, {"B", 299.0},     {"z_B", 0.0196},  {"I_x", 0.177},
                        {"I_y", 3.45},    {"I_z", 3.45},       {"X_udot", -35.5}, {"Y_vdot", -0.93}, {"Z_wdot", -35.5},
                        {"K_pdot", -0.0704}, {"M_qdot", -4.88}, {"N_rdot", -4.88}, {"X_u", -13.5},   {"Y_v", -44.96},
                        {"Z_w", -66.6},   {"K_p", -19.54},     {"M_q", -6.87},    {"N_r", -76.82}};
  const json channel = {{"beta", 10.0}, {"a", 9.0}, {"b", 7.0}, {"h", 3.0}, {"boundary", 0.1}};
  json roll = channel;
  roll["beta"] = 30.0;
  const json limit = {{"U1_N", 250.0}, {"U2_Nm", nullptr}, {"U3_Nm", nullptr}};
  const json want = {{"plant", vehicle},
                     {"controller",
                      {{"model", vehicle},
                       {"outer", {{"k1", 4.0}, {"k2", 3.0}, {"k3", 3.5}, {"max_travel_speed_m_s", 2.75}}},
                       {"nitsmc", {{"w", channel}, {"p", roll}, {"q", channel}}},
                       {"bsc", {{"c_w", 5.0}, {"c_p", 25.0}, {"c_q", 5.0}}},
                       {"filter_tau_s", 0.05},
                       {"output_limit", limit},
                       {"max_attitude_rad", 1.5},
                       {"min_planar_speed_m_s", 1e-9},
                       {"max_tilt_rad", 1.4},
                       {"outer_law", "paper"},
                       {"scalar", "double"},
                       {"flatness",
                        {{"k_pos", 0.08},
                         {"k_vel", 0.5},
                         {"observer_rad_s", 1.5},
                         {"max_current_m_s", 1.0},
                         {"max_current_rate_m_s2", 0.03},
                         {"max_offset_rad", 0.15},
                         {"max_tilt_rad", 1.1},
                         {"error_tau_s", 0.3},
                         {"max_axis_correction_m_s", 0.3}}},
                       // The heading loop, off (docs/control.md, "Heading hold").
                       {"heading", {{"hold", false}, {"k_psi_rad_s", 1.0}, {"k_r_rad_s", 5.0}, {"psi_d_rad", 0.0}}}}},
                     {"actuators", {{"limit", limit}}},
                     // T200 at 20 V (docs/allocation.md): 3900 rev/min, 6.7 / 5.05 kgf, 1.10 N m, b = 0.30 m.
                     {"thrusters",
                      {{"C_T_fwd", 6.7 * 9.80665 / std::pow(3900.0 * 2.0 * M_PI / 60.0, 2)},
                       {"C_T_rev", 5.05 * 9.80665 / std::pow(3900.0 * 2.0 * M_PI / 60.0, 2)},
                       {"C_Q", 1.10 / std::pow(3900.0 * 2.0 * M_PI / 60.0, 2)},
                       {"b", 0.30},
                       {"omega_max_rad_s", 3900.0 * 2.0 * M_PI / 60.0},
                       {"tau_m_s", 0.05},
                       {"C_Q_mismatch", {1.0, 1.0, 1.0, 1.0}}}},  // the plant's propellers matched
                     // Still water (sim_host/ocean_current.hpp).
                     {"current",
                      {{"mean_m_s", {{"xi", 0.0}, {"eta", 0.0}, {"zeta", 0.0}}},
                       {"amplitude_m_s", {{"xi", 0.0}, {"eta", 0.0}, {"zeta", 0.0}}},
                       {"period_s", 600.0}}},
                     // A perfect navigation state (sim_host/nav_sensor.hpp).
                     {"navigation",
                      {{"noise", {{"position_m", 0.0}, {"attitude_rad", 0.0}, {"velocity_m_s", 0.0}, {"rate_rad_s", 0.0}}},
                       {"outliers", {{"probability", 0.0}, {"jump_m", 0.0}}},
                       {"bias", {{"position_m", 0.0}, {"time_constant_s", 60.0}}},
                       {"delay_s", 0.0},
                       {"seed", 1}}}};
  ASSERT_EQ(doc.size(), want.size());
  for (const auto& [key, value] : want.items()) {
    if (key != "thrusters") {
      EXPECT_EQ(doc[key], value) << key;
      continue;
    }
    for (const auto& [k, v] : value.items()) {
      if (v.is_array()) {
        EXPECT_EQ(doc[key][k], v) << k;
        continue;
      }
      EXPECT_NEAR(doc[key][k].get<double>(), v.get<double>(), 1e-12 * std::fabs(v.get<double>())) << k;
    }
  }
}

// The shipped file the build compiles its defaults from (tools/params/params_header.py) and the
// loader agree: loading it gives the compiled defaults bit for bit, and the defaults written out
// are the file (its comment aside).
TEST(ParamsJson, ShippedDefaultsFileIsTheCompiledDefaults) {
  const std::string path = std::string(QUV_SOURCE_DIR) + "/tools/params/defaults.json";
  SimParams loaded = odd_params();
  ASSERT_EQ(load_params_file(path, loaded), "");
  expect_params_eq(loaded, SimParams{});
  std::ifstream in(path);
  json file = json::parse(in);
  ASSERT_TRUE(file.contains("comment"));
  file.erase("comment");
  EXPECT_EQ(file, params_to_json(SimParams{}));
}

TEST(ParamsJson, EmptyDocumentAndCommentChangeNothing) {
  SimParams p = odd_params();
  EXPECT_EQ(apply_params(json::object(), p), "");
  expect_params_eq(p, odd_params());
  EXPECT_EQ(apply_params(json{{"comment", "why this file exists"}}, p), "");
  expect_params_eq(p, odd_params());
}

TEST(ParamsJson, PartialOverridesTouchOnlyTheirFields) {
  SimParams p;
  ASSERT_EQ(apply_params(json::parse(R"({"plant": {"m": 40}, "controller": {"nitsmc": {"q": {"a": 5, "b": 3}},
                                         "output_limit": {"U2_Nm": 12}},
                                         "actuators": {"limit": {"U1_N": null}}})"),
                         p),
            "");
  SimParams want;
  want.plant.m = 40;
  want.nitsmc.ch[2].a = 5;
  want.nitsmc.ch[2].b = 3;
  want.controller.output_limit.U2 = 12;
  want.actuator_limit.U1 = kInf;
  expect_params_eq(p, want);
}

TEST(ParamsJson, NullMeansNoLimitWhereALimitIsAllowed) {
  SimParams p;
  ASSERT_EQ(apply_params(json::parse(R"({"controller": {"outer": {"max_travel_speed_m_s": null},
                                         "output_limit": {"U1_N": null, "U2_Nm": null, "U3_Nm": null}},
                                         "actuators": {"limit": {"U1_N": null, "U2_Nm": null, "U3_Nm": null}}})"),
                         p),
            "");
  EXPECT_EQ(p.controller.outer.max_travel_speed, kInf);
  EXPECT_EQ(p.controller.output_limit.U1, kInf);
  EXPECT_EQ(p.controller.output_limit.U2, kInf);
  EXPECT_EQ(p.controller.output_limit.U3, kInf);
  EXPECT_EQ(p.actuator_limit.U1, kInf);
  EXPECT_EQ(p.actuator_limit.U2, kInf);
  EXPECT_EQ(p.actuator_limit.U3, kInf);
}

TEST(ParamsJson, BoundaryValuesThatAreAllowed) {
  SimParams p;
  ASSERT_EQ(apply_params(json::parse(R"({"plant": {"z_B": -0.5, "X_udot": 0, "K_pdot": 0},
                                         "controller": {"nitsmc": {"w": {"h": 0, "a": 15, "b": 13}}}})"),
                         p),
            "");
  EXPECT_EQ(p.plant.z_B, -0.5);
  EXPECT_EQ(p.plant.X_udot, 0.0);
  EXPECT_EQ(p.plant.K_pdot, 0.0);
  EXPECT_EQ(p.nitsmc.ch[0].h, 0.0);
  EXPECT_EQ(p.nitsmc.ch[0].a, 15.0);  // 15/13 = 1.15: odd, in (1, 2)
  EXPECT_EQ(p.nitsmc.ch[0].b, 13.0);
}

// ---------------------------------------------------------------- errors

struct ErrorCase {
  std::string doc;   // JSON text
  std::string want;  // the message must contain this
};

void expect_error_leaves_params(const json& doc, const std::string& want) {
  SimParams p = odd_params();
  const std::string err = apply_params(doc, p);
  EXPECT_TRUE(contains(err, want)) << doc.dump() << "\n  gave: '" << err << "'\n  want: '" << want << "'";
  expect_params_eq(p, odd_params());
}

void run_cases(const std::vector<ErrorCase>& cases) {
  for (const ErrorCase& c : cases) {
    SCOPED_TRACE(c.doc);
    expect_error_leaves_params(json::parse(c.doc), c.want);
  }
}

TEST(ParamsJsonErrors, UnknownKeyAtEachLevel) {
  run_cases({
      {R"({"plnt": {}})", "unknown key plnt"},
      {R"({"plant": {"mass": 1}})", "unknown key plant.mass"},
      {R"({"plant": {"comment": "x"}})", "unknown key plant.comment"},
      {R"({"controller": {"gain": 1}})", "unknown key controller.gain"},
      {R"({"controller": {"model": {"Z_ww": -1}}})", "unknown key controller.model.Z_ww"},
      {R"({"controller": {"outer": {"k4": 1}}})", "unknown key controller.outer.k4"},
      {R"({"controller": {"nitsmc": {"r": {}}}})", "unknown key controller.nitsmc.r"},
      {R"({"controller": {"nitsmc": {"p": {"alpha": 1}}}})", "unknown key controller.nitsmc.p.alpha"},
      {R"({"controller": {"bsc": {"c_r": 1}}})", "unknown key controller.bsc.c_r"},
      {R"({"controller": {"output_limit": {"U4_Nm": 1}}})", "unknown key controller.output_limit.U4_Nm"},
      {R"({"actuators": {"thrust": 1}})", "unknown key actuators.thrust"},
      {R"({"actuators": {"limit": {"U1": 1}}})", "unknown key actuators.limit.U1"},
      {R"({"current": {"speed": 1}})", "unknown key current.speed"},
      {R"({"current": {"mean_m_s": {"x": 0.1}}})", "unknown key current.mean_m_s.x"},
      {R"({"navigation": {"noise": {"heading_rad": 0.1}}})", "unknown key navigation.noise.heading_rad"},
  });
}

TEST(ParamsJsonErrors, WrongType) {
  run_cases({
      {R"({"plant": {"m": "30"}})", "plant.m must be a number"},
      {R"({"plant": {"m": null}})", "plant.m must be a number"},
      {R"({"plant": {"W": [300]}})", "plant.W must be a number"},
      {R"({"controller": {"filter_tau_s": true}})", "controller.filter_tau_s must be a number"},
      {R"({"controller": {"outer": {"k1": null}}})", "controller.outer.k1 must be a number"},
      {R"({"controller": {"nitsmc": {"q": {"beta": {}}}}})", "controller.nitsmc.q.beta must be a number"},
      {R"({"controller": {"bsc": {"c_p": "5"}}})", "controller.bsc.c_p must be a number"},
      {R"({"controller": {"output_limit": {"U3_Nm": "none"}}})",
       "controller.output_limit.U3_Nm must be a number or null (no limit)"},
      {R"({"actuators": {"limit": {"U1_N": false}}})", "actuators.limit.U1_N must be a number or null (no limit)"},
      {R"({"plant": 5})", "plant must be an object"},
      {R"({"controller": []})", "controller must be an object"},
      {R"({"controller": {"model": "paper"}})", "controller.model must be an object"},
      {R"({"controller": {"nitsmc": {"w": [10, 9, 7]}}})", "controller.nitsmc.w must be an object"},
      {R"({"actuators": {"limit": 250}})", "actuators.limit must be an object"},
      {R"({"current": {"mean_m_s": [0.3, 0, 0]}})", "current.mean_m_s must be an object"},
      {R"({"current": {"period_s": "10"}})", "current.period_s must be a number"},
      {R"([1, 2])", "the parameter file must hold a JSON object"},
      {R"(3)", "the parameter file must hold a JSON object"},
  });
  // Only limits take null: "or null" is not offered for other keys.
  SimParams p;
  EXPECT_FALSE(contains(apply_params(json::parse(R"({"plant": {"m": null}})"), p), "null"));
}

TEST(ParamsJsonErrors, NonFinite) {
  // JSON text cannot hold NaN or infinity, but a document built in code can.
  const std::vector<std::pair<json, std::string>> cases = {
      {json{{"plant", {{"m", kNaN}}}}, "plant.m must be finite"},
      {json{{"controller", {{"model", {{"Z_w", -kInf}}}}}}, "controller.model.Z_w must be finite"},
      {json{{"controller", {{"outer", {{"max_travel_speed_m_s", kInf}}}}}}, "controller.outer.max_travel_speed_m_s must be finite"},
      {json{{"actuators", {{"limit", {{"U2_Nm", kInf}}}}}}, "actuators.limit.U2_Nm must be finite"},
      {json{{"controller", {{"nitsmc", {{"w", {{"h", kNaN}}}}}}}}, "controller.nitsmc.w.h must be finite"},
  };
  for (const auto& [doc, want] : cases) expect_error_leaves_params(doc, want);
}

TEST(ParamsJsonErrors, OutOfRangePerRule) {
  run_cases({
      // positive
      {R"({"plant": {"m": 0}})", "plant.m must be positive (got 0)"},
      {R"({"plant": {"I_y": -3.45}})", "plant.I_y must be positive (got -3.45)"},
      {R"({"controller": {"filter_tau_s": 0}})", "controller.filter_tau_s must be positive"},
      {R"({"controller": {"min_planar_speed_m_s": 0}})", "controller.min_planar_speed_m_s must be positive"},
      {R"({"controller": {"outer": {"k2": -1}}})", "controller.outer.k2 must be positive"},
      {R"({"controller": {"outer": {"max_travel_speed_m_s": 0}}})", "controller.outer.max_travel_speed_m_s must be positive"},
      {R"({"controller": {"nitsmc": {"w": {"beta": 0}}}})", "controller.nitsmc.w.beta must be positive"},
      {R"({"controller": {"nitsmc": {"p": {"boundary": 0}}}})", "controller.nitsmc.p.boundary must be positive"},
      {R"({"controller": {"bsc": {"c_q": 0}}})", "controller.bsc.c_q must be positive"},
      {R"({"current": {"period_s": 0}})", "current.period_s must be positive (got 0)"},
      {R"({"current": {"mean_m_s": {"xi": 5.5}}})", "current.mean_m_s.xi must be within +-5 m/s (no sea runs faster) (got 5.5)"},
      {R"({"current": {"amplitude_m_s": {"zeta": -6}}})", "current.amplitude_m_s.zeta must be within +-5 m/s"},
      {R"({"navigation": {"delay_s": -0.01}})", "navigation.delay_s must be zero or positive"},
      {R"({"navigation": {"noise": {"position_m": -1}}})", "navigation.noise.position_m must be zero or positive"},
      {R"({"navigation": {"outliers": {"probability": 1.5}}})", "navigation.outliers.probability must be in [0, 1]"},
      {R"({"navigation": {"bias": {"time_constant_s": 0}}})", "navigation.bias.time_constant_s must be positive"},
      {R"({"navigation": {"seed": 1.5}})", "navigation.seed must be a whole number in [0, 2^53]"},
      {R"({"navigation": {"seed": -1}})", "navigation.seed must be a whole number"},
      {R"({"controller": {"output_limit": {"U1_N": 0}}})", "controller.output_limit.U1_N must be positive"},
      {R"({"actuators": {"limit": {"U3_Nm": -1}}})", "actuators.limit.U3_Nm must be positive (got -1)"},
      // negative (damping)
      {R"({"plant": {"Z_w": 0}})", "plant.Z_w must be negative (got 0)"},
      {R"({"controller": {"model": {"N_r": 1}}})", "controller.model.N_r must be negative"},
      // zero or negative (added mass)
      {R"({"plant": {"Z_wdot": 0.5}})", "plant.Z_wdot must be zero or negative (got 0.5)"},
      {R"({"controller": {"model": {"M_qdot": 1e-9}}})", "controller.model.M_qdot must be zero or negative"},
      // zero or positive
      {R"({"controller": {"nitsmc": {"q": {"h": -0.1}}}})", "controller.nitsmc.q.h must be zero or positive (got -0.1)"},
      // (0, pi/2)
      {R"({"controller": {"max_attitude_rad": 0}})", "controller.max_attitude_rad must be in (0, pi/2)"},
      {R"({"controller": {"max_attitude_rad": 1.5707963267948966}})", "controller.max_attitude_rad must be in (0, pi/2)"},
      {R"({"controller": {"max_attitude_rad": 2}})", "controller.max_attitude_rad must be in (0, pi/2)"},
      {R"({"controller": {"max_tilt_rad": -0.1}})", "controller.max_tilt_rad must be in (0, pi/2)"},
      {R"({"controller": {"max_tilt_rad": 1.6}})", "controller.max_tilt_rad must be in (0, pi/2)"},
  });
}

TEST(ParamsJsonErrors, NitsmcExponents) {
  run_cases({
      {R"({"controller": {"nitsmc": {"w": {"a": 8}}}})", "controller.nitsmc.w: a and b must be positive odd integers"},
      {R"({"controller": {"nitsmc": {"p": {"a": 9.5}}}})", "controller.nitsmc.p: a and b must be positive odd integers"},
      {R"({"controller": {"nitsmc": {"q": {"b": 6}}}})", "controller.nitsmc.q: a and b must be positive odd integers"},
      {R"({"controller": {"nitsmc": {"w": {"a": -9}}}})", "controller.nitsmc.w.a must be positive"},
      {R"({"controller": {"nitsmc": {"w": {"a": 7, "b": 7}}}})", "controller.nitsmc.w: a/b must lie strictly between 1 and 2"},
      {R"({"controller": {"nitsmc": {"p": {"a": 3, "b": 5}}}})", "controller.nitsmc.p: a/b must lie strictly between 1 and 2"},
      {R"({"controller": {"nitsmc": {"q": {"a": 7, "b": 3}}}})", "controller.nitsmc.q: a/b must lie strictly between 1 and 2"},
      {R"({"controller": {"nitsmc": {"w": {"a": 3, "b": 1}}}})", "controller.nitsmc.w: a/b must lie strictly between 1 and 2"},
      {R"({"controller": {"nitsmc": {"w": {"a": 1, "b": 1}}}})", "controller.nitsmc.w: a/b must lie strictly between 1 and 2"},
      // Only b given: checked against the a already there (odd_params: p has a = 7, and 7/3 > 2).
      {R"({"controller": {"nitsmc": {"p": {"b": 3}}}})", "controller.nitsmc.p: a/b must lie strictly between 1 and 2"},
  });
  SimParams p;
  ASSERT_EQ(apply_params(json::parse(R"({"controller": {"nitsmc": {"w": {"a": 5, "b": 3}, "p": {"a": 15, "b": 13}}}})"), p), "");
  EXPECT_EQ(p.nitsmc.ch[0].a, 5.0);
  EXPECT_EQ(p.nitsmc.ch[1].b, 13.0);
}

TEST(ParamsJsonErrors, AnErrorAfterValidOverridesUndoesThemAll) {
  // Keys are read in order ("actuators" < "controller" < "plant", "B" < "m"): the valid overrides
  // before the error have been read into the working copy when the error comes.
  run_cases({
      {R"({"actuators": {"limit": {"U1_N": 100}}, "controller": {"filter_tau_s": 0.5}, "plant": {"B": 250, "m": -1}})",
       "plant.m must be positive"},
      {R"({"controller": {"bsc": {"c_w": 1}, "nitsmc": {"w": {"a": 5, "b": 3}, "q": {"a": 2}}}})",
       "controller.nitsmc.q: a and b must be positive odd integers"},
      {R"({"plant": {"m": 50}, "zzz": 1})", "unknown key zzz"},
  });
}

TEST(ParamsJsonErrors, OnlyTheFirstProblemIsReported) {
  SimParams p;
  const std::string err = apply_params(json::parse(R"({"plant": {"B": -1, "m": -1}})"), p);
  EXPECT_EQ(err, "plant.B must be positive (got -1)");
}

// ---------------------------------------------------------------- load_params_file

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "quv_params_" + name;
  std::ofstream out(path, std::ios::trunc);
  out << text;
  return path;
}

TEST(LoadParamsFile, MissingFile) {
  const std::string path = ::testing::TempDir() + "quv_params_does_not_exist.json";
  std::remove(path.c_str());
  SimParams p = odd_params();
  const std::string err = load_params_file(path, p);
  EXPECT_EQ(err, "cannot open parameter file " + path);
  expect_params_eq(p, odd_params());
}

TEST(LoadParamsFile, InvalidJson) {
  for (const char* text : {"{\"plant\": ", "", "{\"plant\": {\"m\": 30,}}", "plant = 3"}) {
    const std::string path = write_file("invalid.json", text);
    SimParams p = odd_params();
    const std::string err = load_params_file(path, p);
    EXPECT_TRUE(contains(err, "parameter file " + path + " is not valid JSON")) << "'" << text << "': " << err;
    expect_params_eq(p, odd_params());
  }
}

TEST(LoadParamsFile, CommentsAllowed) {
  const std::string path = write_file("comments.json",
                                      "// a line comment\n"
                                      "{\n"
                                      "  \"comment\": \"top-level comment string\",\n"
                                      "  /* a block\n     comment */\n"
                                      "  \"plant\": {\"m\": 40.5},  // trailing\n"
                                      "  \"actuators\": {\"limit\": {\"U2_Nm\": 7}}\n"
                                      "}\n");
  SimParams p;
  ASSERT_EQ(load_params_file(path, p), "");
  SimParams want;
  want.plant.m = 40.5;
  want.actuator_limit.U2 = 7;
  expect_params_eq(p, want);
}

TEST(LoadParamsFile, ErrorsNameTheFileAndTheKey) {
  const std::string path = write_file("bad_value.json", R"({"actuators": {"limit": {"U1_N": 9}}, "plant": {"Z_w": 3}})");
  SimParams p = odd_params();
  EXPECT_EQ(load_params_file(path, p), "parameter file " + path + ": plant.Z_w must be negative (got 3)");
  expect_params_eq(p, odd_params());
}

TEST(LoadParamsFile, WhatParamsToJsonWritesLoadsBack) {
  const std::string path = write_file("full.json", params_to_json(odd_params()).dump(2));
  SimParams p;
  ASSERT_EQ(load_params_file(path, p), "");
  expect_params_eq(p, odd_params());
}

}  // namespace
}  // namespace quv::sim
