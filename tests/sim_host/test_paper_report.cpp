// The paper job: mismatched_model field by field against a vehicle whose every field differs, the
// shipped tools/params/model_mismatch.json against it, and paper_report_markdown against the
// paper's figures (section IV) typed in here and summaries built by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "quv/control/paper_defaults.hpp"
#include "quv/sim/paper_report.hpp"
#include "quv/sim/params_json.hpp"

namespace quv::sim {
namespace {

using nlohmann::json;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

size_t count(const std::string& s, const std::string& part) {
  size_t n = 0;
  for (size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
  return n;
}

// ---------------------------------------------------------------- mismatched_model

TEST(MismatchedModel, ScalesTheTwelveHydrodynamicTermsAndTheWeightOnly) {
  const VehicleParams<double> t = {31.0, 305.0, 299.5, 0.021, 0.18, 3.4, 3.6, -35.0, -0.9, -36.0,
                                   -0.07, -4.9, -4.7, -13.0, -45.0, -67.0, -19.0, -6.9, -77.0};
  const VehicleParams<double> c = mismatched_model(t);
  // Unchanged: mass, buoyancy, its lever, the rigid-body inertias.
  EXPECT_EQ(c.m, 31.0);
  EXPECT_EQ(c.B, 299.5);
  EXPECT_EQ(c.z_B, 0.021);
  EXPECT_EQ(c.I_x, 0.18);
  EXPECT_EQ(c.I_y, 3.4);
  EXPECT_EQ(c.I_z, 3.6);
  // Weight +2 %.
  EXPECT_DOUBLE_EQ(c.W, 311.1);
  // Added mass and damping x0.8.
  EXPECT_DOUBLE_EQ(c.X_udot, -28.0);
  EXPECT_DOUBLE_EQ(c.Y_vdot, -0.72);
  EXPECT_DOUBLE_EQ(c.Z_wdot, -28.8);
  EXPECT_DOUBLE_EQ(c.K_pdot, -0.056);
  EXPECT_DOUBLE_EQ(c.M_qdot, -3.92);
  EXPECT_DOUBLE_EQ(c.N_rdot, -3.76);
  EXPECT_DOUBLE_EQ(c.X_u, -10.4);
  EXPECT_DOUBLE_EQ(c.Y_v, -36.0);
  EXPECT_DOUBLE_EQ(c.Z_w, -53.6);
  EXPECT_DOUBLE_EQ(c.K_p, -15.2);
  EXPECT_DOUBLE_EQ(c.M_q, -5.52);
  EXPECT_DOUBLE_EQ(c.N_r, -61.6);
}

TEST(MismatchedModel, MatchesTheShippedParameterFile) {
  SimParams p;
  ASSERT_EQ(load_params_file(QUV_SOURCE_DIR "/tools/params/model_mismatch.json", p), "");
  const VehicleParams<double> want = mismatched_model(paper_vehicle());
  const VehicleParams<double>& got = p.controller.model;
  const double g[19] = {got.m,      got.W,      got.B,      got.z_B,    got.I_x, got.I_y, got.I_z,
                        got.X_udot, got.Y_vdot, got.Z_wdot, got.K_pdot, got.M_qdot, got.N_rdot, got.X_u,
                        got.Y_v,    got.Z_w,    got.K_p,    got.M_q,    got.N_r};
  const double w[19] = {want.m,      want.W,      want.B,      want.z_B,    want.I_x, want.I_y, want.I_z,
                        want.X_udot, want.Y_vdot, want.Z_wdot, want.K_pdot, want.M_qdot, want.N_rdot, want.X_u,
                        want.Y_v,    want.Z_w,    want.K_p,    want.M_q,    want.N_r};
  for (int i = 0; i < 19; ++i) EXPECT_NEAR(g[i], w[i], 1e-12 * std::fabs(w[i])) << "field " << i;
}

// ---------------------------------------------------------------- paper_report_markdown

json summary(const char* scenario, const char* controller, double k, bool depth = false) {
  json s = {{"scenario", scenario},
            {"controller", controller},
            {"error_band_after_100s", {{"xi", {-0.25 * k, 0.2501 * k}}, {"eta", {-0.07, nullptr}}, {"zeta", {0.0, 0.0444}}}},
            {"rms_after_100s", {{"xi", 0.01234 * k}, {"eta", 0.005}, {"zeta", nullptr}}},
            {"eta_convergence_s", 98.76},
            {"phi_range", {-0.3214, 0.3216}},
            {"theta_range", {-0.33, 0.329}},
            {"peak_abs_U", {250, 11.5, 13.0}}};
  if (depth) {
    s["eta_convergence_s"] = nullptr;
    s["settling_s"] = {1.234, nullptr, 2.0, 0.5};
  }
  return s;
}

const char* const kHeader =
    "| scenario | controller | source | ξ error [m] | η error [m] | ζ error [m] | φ range [rad] | θ range [rad] | "
    "η within 0.1 m from [s] | depth settling, 2 % [s] |\n"
    "|---|---|---|---|---|---|---|---|---|---|\n";

TEST(PaperReport, PaperRowsAreTheReportedFigures) {
  const json exact = json::array({summary("helix", "nitsmc", 1), summary("helix", "bsc", 2),
                                  summary("aggressive", "nitsmc", 3), summary("aggressive", "bsc", 4),
                                  summary("depth", "nitsmc", 1, true), summary("depth", "bsc", 1, true)});
  const std::string md = paper_report_markdown(exact, json::array());
  // Fig. 7, 8: helix NITSMC.
  EXPECT_TRUE(contains(md, "| helix | nitsmc | paper | [-0.280, 0.280] | [-0.070, 0.070] | [0.000, 0.050] | "
                           "[-0.324, 0.324] | [-0.330, 0.329] | about 100 | - |\n"))
      << md;
  // Fig. 7: helix BSC (no attitude extremes reported).
  EXPECT_TRUE(contains(md, "| helix | bsc | paper | [-0.500, 0.460] | [-0.490, 0.460] | [0.000, 0.170] | - | - | "
                           "about 120 | - |\n"))
      << md;
  // Fig. 11, 12: aggressive NITSMC.
  EXPECT_TRUE(contains(md, "| aggressive | nitsmc | paper | [-0.810, 0.830] | [-0.310, 0.300] | [-0.010, 0.430] | "
                           "[-0.670, 0.670] | [-0.635, 0.630] | - | - |\n"))
      << md;
  // Fig. 11: aggressive BSC.
  EXPECT_TRUE(contains(md, "| aggressive | bsc | paper | [-1.040, 1.020] | [-0.340, 0.340] | [0.000, 0.640] | - | - | "
                           "- | - |\n"))
      << md;
  // Fig. 3, 4: depth, "approximately 2 seconds".
  EXPECT_TRUE(contains(md, "| depth | nitsmc | paper | - | - | - | - | - | - | about 2 each |\n")) << md;
  EXPECT_TRUE(contains(md, "| depth | bsc | paper | - | - | - | - | - | - | about 2 each |\n")) << md;
  EXPECT_EQ(count(md, " | paper | "), 6u);
}

TEST(PaperReport, OneOursRowPerSummaryGiven) {
  const json exact = json::array({summary("helix", "nitsmc", 1), summary("aggressive", "bsc", 2),
                                  summary("depth", "nitsmc", 1, true)});
  const json mismatch = json::array({summary("helix", "nitsmc", 3), summary("aggressive", "bsc", 4)});
  const std::string md = paper_report_markdown(exact, mismatch);
  EXPECT_EQ(count(md, " | ours | "), 5u) << md;
  EXPECT_EQ(count(md, " | paper | "), 3u) << md;  // one after each exact-model row, none for the mismatch runs

  // The exact-model rows, each followed by the paper's.
  EXPECT_TRUE(contains(md, "| helix | nitsmc | ours | [-0.250, 0.250] | [-0.070, -] | [0.000, 0.044] | "
                           "[-0.321, 0.322] | [-0.330, 0.329] | 98.8 | - |\n| helix | nitsmc | paper | "))
      << md;
  EXPECT_TRUE(contains(md, "| aggressive | bsc | ours | [-0.500, 0.500] | [-0.070, -] | [0.000, 0.044] | "
                           "[-0.321, 0.322] | [-0.330, 0.329] | 98.8 | - |\n| aggressive | bsc | paper | "))
      << md;
  EXPECT_TRUE(contains(md, "| depth | nitsmc | ours | [-0.250, 0.250] | [-0.070, -] | [0.000, 0.044] | "
                           "[-0.321, 0.322] | [-0.330, 0.329] | - | 1.23, -, 2.00, 0.50 |\n| depth | nitsmc | paper | "))
      << md;
  // The mismatch rows.
  EXPECT_TRUE(contains(md, "| helix | nitsmc | ours | [-0.750, 0.750] |")) << md;
  EXPECT_TRUE(contains(md, "| aggressive | bsc | ours | [-1.000, 1.000] |")) << md;
}

TEST(PaperReport, SectionsAndRmsTable) {
  const json exact = json::array({summary("helix", "nitsmc", 1), summary("helix", "bsc", 2)});
  const json mismatch = json::array({summary("helix", "nitsmc", 3), summary("helix", "bsc", 4)});
  const std::string md = paper_report_markdown(exact, mismatch);
  const size_t exact_at = md.find("## Exact model");
  const size_t mismatch_at = md.find("## Model mismatch");
  const size_t rms_at = md.find("RMS errors after 100 s");
  ASSERT_NE(exact_at, std::string::npos);
  ASSERT_NE(mismatch_at, std::string::npos);
  ASSERT_NE(rms_at, std::string::npos);
  EXPECT_LT(exact_at, mismatch_at);
  EXPECT_LT(mismatch_at, rms_at);
  EXPECT_EQ(count(md, kHeader), 2u);  // one table per model
  // No paper rows in the mismatch table.
  EXPECT_EQ(md.substr(mismatch_at, rms_at - mismatch_at).find(" | paper | "), std::string::npos);
  EXPECT_EQ(count(md.substr(mismatch_at, rms_at - mismatch_at), " | ours | "), 2u);
  // RMS: exact and mismatch side by side, per run; null is "-".
  EXPECT_TRUE(contains(md, "| scenario | controller | exact model | model mismatch |\n|---|---|---|---|\n")) << md;
  EXPECT_TRUE(contains(md, "| helix | nitsmc | 0.0123, 0.0050, - | 0.0370, 0.0050, - |\n")) << md;
  EXPECT_TRUE(contains(md, "| helix | bsc | 0.0247, 0.0050, - | 0.0494, 0.0050, - |\n")) << md;
}

TEST(PaperReport, EmptyInputsGiveTheFrame) {
  const std::string md = paper_report_markdown(json::array(), json::array());
  EXPECT_EQ(md.rfind("# Reproduction of the paper's section IV\n", 0), 0u);
  EXPECT_EQ(count(md, kHeader), 2u);
  EXPECT_EQ(count(md, " | ours | "), 0u);
  EXPECT_EQ(count(md, " | paper | "), 0u);
}

}  // namespace
}  // namespace quv::sim
