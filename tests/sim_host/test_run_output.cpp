// What a run leaves on disk: the trajectory CSV (read back by a parser written here, to the bit), the summary
// JSON (every key and value of a hand-filled RunSummary), the comparison table (golden rows) and
// write_json.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quv/sim/run_output.hpp"

namespace quv::sim {
namespace {

using nlohmann::json;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
std::string temp_path(const std::string& name) { return ::testing::TempDir() + "quv_run_output_" + name; }

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

uint64_t bits_of(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, sep);) out.push_back(cell);
  return out;
}

// ---------------------------------------------------------------- write_trajectory_csv

TEST(TrajectoryCsv, HeaderIsTheDocumentedOne) {
  EXPECT_STREQ(kTrajectoryCsvHeader,
               "t,xi,eta,zeta,phi,theta,u,v,w,p,q,xi_d,eta_d,zeta_d,phi_d,theta_d,w_d,U1,U2,U3,flags");
}

Sample sample(double t, double base, unsigned flags) {
  Sample s{};
  s.t_s = t;
  s.nav = {base + 1.0 / 3, base - 2.0 / 7, base * 3.0 + 0.123456789123, 0.1 + base * 1e-3, -0.2, 1e-7, -3.5, 0.75,
           2.0 / 3, -1e-12};
  s.ref.pos[0] = base + 10.0 / 3;
  s.ref.pos[1] = -base;
  s.ref.pos[2] = 1e5 + base;
  s.ref.vel[0] = 99;  // not written
  s.phi_d = 0.0123;
  s.theta_d = -0.0456;
  s.w_d = 1.75;
  s.U = {249.999999999, -11.0 / 3, 1e-4};
  s.flags = flags;
  return s;
}

TEST(TrajectoryCsv, OneRowPerSampleValuesReadBack) {
  RunResult run;
  run.samples = {sample(0.0, 0.0, 0), sample(0.01, 1.5, (1u << 10) | 3u), sample(799.99, -42.0, 0xFFFFFFFFu)};
  const std::string path = temp_path("traj.csv");
  ASSERT_EQ(write_trajectory_csv(path, run), "");
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), 1 + run.samples.size());
  EXPECT_EQ(lines[0], kTrajectoryCsvHeader);
  for (size_t k = 0; k < run.samples.size(); ++k) {
    const std::vector<std::string> cells = split(lines[k + 1], ',');
    ASSERT_EQ(cells.size(), 21u) << lines[k + 1];
    const Sample& s = run.samples[k];
    const double want[20] = {s.t_s,      s.nav.xi,  s.nav.eta,    s.nav.zeta,   s.nav.phi,    s.nav.theta, s.nav.u,
                             s.nav.v,    s.nav.w,   s.nav.p,      s.nav.q,      s.ref.pos[0], s.ref.pos[1], s.ref.pos[2],
                             s.phi_d,    s.theta_d, s.w_d,        s.U.U1,       s.U.U2,       s.U.U3};
    for (int i = 0; i < 20; ++i) {
      // Shortest round-trip text: the same double, not just a near one.
      EXPECT_EQ(bits_of(std::strtod(cells[i].c_str(), nullptr)), bits_of(want[i]))
          << "row " << k << " column " << i << " '" << cells[i] << "'";
    }
    EXPECT_EQ(std::strtoul(cells[20].c_str(), nullptr, 10), s.flags) << cells[20];
  }
}

// A simulated run (every column moves, the first steps saturate U1 and set flags) read back from
// its CSV with std::from_chars is the in-memory trajectory, bit for bit, row for row.
TEST(TrajectoryCsv, SimulatedRunReadsBackBitForBit) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Helix;
  cfg.duration_s = 20.0;
  cfg.dt_s = 0.01;
  ASSERT_EQ(validate(cfg), "");
  const RunResult run = run_closed_loop(cfg, SimParams{});
  const std::string path = temp_path("traj_sim.csv");
  ASSERT_EQ(write_trajectory_csv(path, run), "");
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), 1 + run.samples.size());
  int flagged = 0;
  for (size_t k = 0; k < run.samples.size(); ++k) {
    const Sample& s = run.samples[k];
    const double want[20] = {s.t_s,   s.nav.xi,  s.nav.eta, s.nav.zeta, s.nav.phi,    s.nav.theta,  s.nav.u,
                             s.nav.v, s.nav.w,   s.nav.p,   s.nav.q,    s.ref.pos[0], s.ref.pos[1], s.ref.pos[2],
                             s.phi_d, s.theta_d, s.w_d,     s.U.U1,     s.U.U2,       s.U.U3};
    const char* at = lines[k + 1].data();
    const char* const end = at + lines[k + 1].size();
    for (int i = 0; i < 20; ++i) {
      double got = 0;
      const auto r = std::from_chars(at, end, got);
      ASSERT_EQ(r.ec, std::errc()) << lines[k + 1];
      ASSERT_EQ(bits_of(got), bits_of(want[i])) << "row " << k << " column " << i;
      ASSERT_EQ(*r.ptr, ',');
      at = r.ptr + 1;
    }
    unsigned flags = 0;
    const auto r = std::from_chars(at, end, flags);
    ASSERT_EQ(r.ptr, end) << lines[k + 1];
    ASSERT_EQ(flags, s.flags);
    flagged += flags != 0;
  }
  EXPECT_GT(flagged, 0);  // the saturated start is in the file
}

TEST(TrajectoryCsv, EmptyRunGivesTheHeaderOnly) {
  const std::string path = temp_path("traj_empty.csv");
  ASSERT_EQ(write_trajectory_csv(path, RunResult{}), "");
  EXPECT_EQ(read_lines(path), (std::vector<std::string>{kTrajectoryCsvHeader}));
}

TEST(TrajectoryCsv, UnwritablePath) {
  const std::string path = ::testing::TempDir() + "quv_no_such_dir/traj.csv";
  const std::string err = write_trajectory_csv(path, RunResult{});
  EXPECT_TRUE(contains(err, "cannot write")) << err;
  EXPECT_TRUE(contains(err, path)) << err;
}

// ---------------------------------------------------------------- summary_to_json

RunSummary hand_summary() {
  RunSummary s{};
  s.error_band_after_100s = {Range{-0.25, 0.5}, Range{-0.125, kNaN}, Range{0.0, 0.0625}};
  s.rms_after_100s = {0.1, kNaN, 0.03125};
  s.eta_convergence_s = 97.5;
  s.phi_range = {-0.324, 0.3};
  s.theta_range = {kNaN, 0.329};
  s.peak_abs_U = {250.0, 11.5, kInf};
  s.mean_abs_dU_after_100s = {0.5, kNaN, 0.001};
  s.settling_s = {1.25, kNaN, 2.5, 0.75};
  s.rejected_steps = 3;
  s.scalar = LawScalar::Fixed;
  s.saturated_steps = 5;
  s.bounded_reference_steps = 7;
  return s;
}

TEST(SummaryToJson, KeysAndValuesNaNIsNull) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Helix;
  cfg.controller = ControllerKind::Nitsmc;
  cfg.duration_s = 800;
  cfg.dt_s = 0.001;
  cfg.control_hz = 100;
  cfg.actuators = ActuatorKind::Ideal;
  const json doc = summary_to_json(cfg, hand_summary());

  const json want = json::parse(R"({
    "scenario": "helix", "controller": "nitsmc", "actuators": "ideal",
    "duration_s": 800.0, "dt_s": 0.001, "control_hz": 100.0,
    "error_band_after_100s": {"xi": [-0.25, 0.5], "eta": [-0.125, null], "zeta": [0.0, 0.0625]},
    "rms_after_100s": {"xi": 0.1, "eta": null, "zeta": 0.03125},
    "eta_convergence_s": 97.5,
    "eta_convergence_band_m": 0.1,
    "phi_range": [-0.324, 0.3],
    "theta_range": [null, 0.329],
    "peak_abs_U": [250.0, 11.5, null],
    "mean_abs_dU_per_step_after_100s": [0.5, null, 0.001],
    "rejected_control_steps": 3,
    "scalar": "fixed", "saturated_control_steps": 5, "bounded_reference_steps": 7
  })");
  EXPECT_EQ(doc, want) << doc.dump(2);
  EXPECT_FALSE(doc.contains("settling_s"));  // settling is for depth only
  EXPECT_FALSE(doc.contains("settling_band_fraction"));
}

TEST(SummaryToJson, NeverConvergedIsNull) {
  RunSummary s = hand_summary();
  s.eta_convergence_s = kNaN;
  const json doc = summary_to_json(RunConfig{}, s);
  ASSERT_TRUE(doc.contains("eta_convergence_s"));
  EXPECT_TRUE(doc["eta_convergence_s"].is_null());
}

TEST(SummaryToJson, DepthAddsSettling) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Depth;
  cfg.controller = ControllerKind::Bsc;
  cfg.duration_s = 30;
  cfg.dt_s = 0.002;
  cfg.control_hz = 50;
  cfg.actuators = ActuatorKind::Thrusters;
  const json doc = summary_to_json(cfg, hand_summary());
  EXPECT_EQ(doc["scenario"], "depth");
  EXPECT_EQ(doc["controller"], "bsc");
  EXPECT_EQ(doc["actuators"], "thrusters");
  EXPECT_EQ(doc["duration_s"], 30.0);
  EXPECT_EQ(doc["dt_s"], 0.002);
  EXPECT_EQ(doc["control_hz"], 50.0);
  EXPECT_EQ(doc["settling_s"], json::parse("[1.25, null, 2.5, 0.75]"));
  EXPECT_EQ(doc["settling_band_fraction"], 0.02);
  EXPECT_EQ(doc.size(), 20u);  // the 18 keys of every summary and these two
}

TEST(SummaryToJson, AggressiveScenarioName) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Aggressive;
  EXPECT_EQ(summary_to_json(cfg, hand_summary())["scenario"], "aggressive");
}

// ---------------------------------------------------------------- comparison_markdown

json summary_doc(const char* controller, bool depth) {
  json s = {{"controller", controller},
            {"error_band_after_100s", {{"xi", {-0.1234, 0.25}}, {"eta", {nullptr, 0.0706}}, {"zeta", {0.0, 0.05}}}},
            {"rms_after_100s", {{"xi", 0.01234}, {"eta", nullptr}, {"zeta", 0.5}}},
            {"eta_convergence_s", 98.76},
            {"phi_range", {-0.3241, 0.3239}},
            {"theta_range", {-0.33, 0.329}},
            {"peak_abs_U", {250, 11.55, 0.04}},
            {"mean_abs_dU_per_step_after_100s", {0.00123, 0.1, nullptr}}};
  if (depth) s["settling_s"] = {1.234, nullptr, 2.0, 0.005};
  return s;
}

TEST(ComparisonMarkdown, OneRowPerQuantityOneColumnPerSummary) {
  json b = summary_doc("bsc", false);
  b["error_band_after_100s"]["xi"] = {-0.5, 0.46};
  b["eta_convergence_s"] = nullptr;
  b["peak_abs_U"] = {249.96, 12.04, 13.0};
  const std::string md = comparison_markdown(json::array({summary_doc("nitsmc", false), b}));
  const std::string want =
      "| quantity | nitsmc | bsc |\n"
      "|---|---|---|\n"
      "| error band after 100 s, xi [m] | [-0.123, 0.250] | [-0.500, 0.460] |\n"
      "| RMS error after 100 s, xi [m] | 0.0123 | 0.0123 |\n"
      "| error band after 100 s, eta [m] | [-, 0.071] | [-, 0.071] |\n"
      "| RMS error after 100 s, eta [m] | - | - |\n"
      "| error band after 100 s, zeta [m] | [0.000, 0.050] | [0.000, 0.050] |\n"
      "| RMS error after 100 s, zeta [m] | 0.5000 | 0.5000 |\n"
      "| eta converged (within 0.1 m) from [s] | 98.8 | - |\n"
      "| phi range [rad] | [-0.324, 0.324] | [-0.324, 0.324] |\n"
      "| theta range [rad] | [-0.330, 0.329] | [-0.330, 0.329] |\n"
      "| peak abs U1, U2, U3 | [250.0, 11.6, 0.0] | [250.0, 12.0, 13.0] |\n"
      "| mean abs change of U1, U2, U3 per step after 100 s (chattering) | [0.0012, 0.1000, -] | [0.0012, 0.1000, -] |\n";
  EXPECT_EQ(md, want) << md;
}

TEST(ComparisonMarkdown, DepthAddsASettlingRow) {
  const std::string md = comparison_markdown(json::array({summary_doc("nitsmc", true)}));
  EXPECT_TRUE(contains(md, "| quantity | nitsmc |\n|---|---|\n")) << md;
  EXPECT_TRUE(contains(md, "| settling per step, 2 % [s] | [1.23, -, 2.00, 0.01] |\n")) << md;
  // 11 quantity rows + the settling row + header and rule.
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 14);
}

TEST(ComparisonMarkdown, ThreeColumns) {
  const std::string md =
      comparison_markdown(json::array({summary_doc("nitsmc", false), summary_doc("bsc", false), summary_doc("x", false)}));
  EXPECT_TRUE(contains(md, "| quantity | nitsmc | bsc | x |\n|---|---|---|---|\n")) << md;
  EXPECT_TRUE(contains(md, "| eta converged (within 0.1 m) from [s] | 98.8 | 98.8 | 98.8 |\n")) << md;
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 13);
}

// ---------------------------------------------------------------- write_json

TEST(WriteJson, PrettyPrintedAndReadsBack) {
  const json doc = {{"a", 1.5}, {"b", {1, 2, 3}}, {"c", {{"d", nullptr}, {"e", "text"}}}};
  const std::string path = temp_path("doc.json");
  ASSERT_EQ(write_json(path, doc), "");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  EXPECT_EQ(json::parse(text), doc);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_TRUE(contains(text, "\n  \"a\": 1.5,\n")) << text;  // two-space indent, one key a line
}

TEST(WriteJson, UnwritablePath) {
  const std::string path = ::testing::TempDir() + "quv_no_such_dir/doc.json";
  const std::string err = write_json(path, json::object());
  EXPECT_TRUE(contains(err, "cannot write")) << err;
  EXPECT_TRUE(contains(err, path)) << err;
}

// A device that takes the open but fails every write (Linux). Each writer must notice that the
// data never reached the file, though a small document fits in the stream's buffer and the
// failure only comes when the buffer is flushed at the close.
bool have_dev_full() {
  std::FILE* f = std::fopen("/dev/full", "w");
  if (!f) return false;
  std::fclose(f);
  return true;
}

TEST(TrajectoryCsv, WriteErrorIsReported) {
  if (!have_dev_full()) GTEST_SKIP() << "no /dev/full";
  RunResult run;
  run.samples = {sample(0.0, 0.0, 0)};
  const std::string err = write_trajectory_csv("/dev/full", run);
  EXPECT_TRUE(contains(err, "error while writing /dev/full")) << "'" << err << "'";
}

// A write that fails when the buffer goes out (disk full, I/O error) is reported, as
// write_trajectory_csv and write_replay_csv report it. (This pinned a defect, since fixed:
// write_json checked the stream before it was flushed, and /dev/full came back as success.)
TEST(WriteJson, WriteErrorIsReported) {
  if (!have_dev_full()) GTEST_SKIP() << "no /dev/full";
  const std::string err = write_json("/dev/full", json{{"a", 1}});
  EXPECT_NE(err, "") << "a failed write was reported as success";
}

}  // namespace
}  // namespace quv::sim
