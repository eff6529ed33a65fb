// Open-loop replay: the --x0 parser, the input CSV, the zero-order hold against the closed-form
// heave response, and the replay CSV read back by a parser written here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "quv/control/paper_defaults.hpp"
#include "quv/sim/replay.hpp"

namespace quv::sim {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "quv_replay_" + name; }

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = temp_path(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  return path;
}

NavState<double> sentinel() { return {-1, -2, -3, 0.1, 0.2, -4, -5, -6, -7, -8}; }

void expect_nav_eq(const NavState<double>& a, const NavState<double>& b) {
  EXPECT_EQ(a.xi, b.xi);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.zeta, b.zeta);
  EXPECT_EQ(a.phi, b.phi);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.q, b.q);
}

// ---------------------------------------------------------------- parse_initial_state

TEST(ParseInitialState, TenNumbersInOrder) {
  NavState<double> x{};
  ASSERT_EQ(parse_initial_state("1,2.5,-3,0.1,-0.2,0.5,0.6,0.7,0.8,0.9", x), "");
  expect_nav_eq(x, {1, 2.5, -3, 0.1, -0.2, 0.5, 0.6, 0.7, 0.8, 0.9});
  ASSERT_EQ(parse_initial_state(" 0, 8 ,0 ,0,0.3,0,0,0,0,-1e-3", x), "");
  expect_nav_eq(x, {0, 8, 0, 0, 0.3, 0, 0, 0, 0, -1e-3});
}

TEST(ParseInitialState, WrongCountLeavesStateAlone) {
  for (const char* text : {"", "1,2,3,4,5,6,7,8,9", "1,2,3,4,5,6,7,8,9,10,11", "1,2,3,4,5,6,7,8,9,10,"}) {
    NavState<double> x = sentinel();
    const std::string err = parse_initial_state(text, x);
    EXPECT_TRUE(contains(err, "10 comma-separated numbers")) << "'" << text << "': " << err;
    expect_nav_eq(x, sentinel());
  }
}

TEST(ParseInitialState, BadElementIsNamedByPosition) {
  struct Case {
    const char* text;
    const char* which;
  };
  for (const Case& c : {Case{"a,0,0,0,0,0,0,0,0,0", "element 1 "}, Case{"0,0,x,0,0,0,0,0,0,0", "element 3 "},
                        Case{"0,,0,0,0,0,0,0,0,0", "element 2 "}, Case{"0,0,0,0,0,0,0,0,0,nan", "element 10 "},
                        Case{"0,0,0,0,0,0,inf,0,0,0", "element 7 "}, Case{"0,0,0,0,0,1.0.0,0,0,0,0", "element 6 "}}) {
    NavState<double> x = sentinel();
    const std::string err = parse_initial_state(c.text, x);
    EXPECT_TRUE(contains(err, c.which)) << c.text << ": " << err;
    EXPECT_TRUE(contains(err, "not a finite number")) << err;
    expect_nav_eq(x, sentinel());
  }
}

TEST(ParseInitialState, RollAndPitchMustBeBelowHalfPi) {
  char half_pi[64];
  std::snprintf(half_pi, sizeof half_pi, "%.17g", M_PI / 2);  // parses back to exactly M_PI / 2
  const std::string hp = half_pi;
  for (const std::string& text :
       {"0,0,0," + hp + ",0,0,0,0,0,0", "0,0,0,-" + hp + ",0,0,0,0,0,0", "0,0,0,0," + hp + ",0,0,0,0,0",
        "0,0,0,0,-" + hp + ",0,0,0,0,0", std::string("0,0,0,1.6,0,0,0,0,0,0"), std::string("0,0,0,0,-2,0,0,0,0,0"),
        std::string("0,0,0,4,4,0,0,0,0,0")}) {
    NavState<double> x = sentinel();
    const std::string err = parse_initial_state(text, x);
    EXPECT_TRUE(contains(err, "pi/2")) << text << ": " << err;
    expect_nav_eq(x, sentinel());
  }
  NavState<double> x{};
  EXPECT_EQ(parse_initial_state("0,0,0,1.57,-1.57,0,0,0,0,0", x), "");  // just below π/2 = 1.5708
  EXPECT_EQ(x.phi, 1.57);
  EXPECT_EQ(x.theta, -1.57);
}

// ---------------------------------------------------------------- read_input_csv

TEST(ReadInputCsv, ColumnsInAnyOrderOthersIgnored) {
  const std::string path = write_file("in.csv", "U2,note,t,U3,U1\n2,a,0,3,1\n-2,b,0.5,-3,-1\n0.25,c,1.5,0.5,100\n");
  std::vector<InputRow> rows;
  ASSERT_EQ(read_input_csv(path, rows), "");
  ASSERT_EQ(rows.size(), 3u);
  const double want[3][4] = {{0, 1, 2, 3}, {0.5, -1, -2, -3}, {1.5, 100, 0.25, 0.5}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(rows[i].t_s, want[i][0]);
    EXPECT_EQ(rows[i].U.U1, want[i][1]);
    EXPECT_EQ(rows[i].U.U2, want[i][2]);
    EXPECT_EQ(rows[i].U.U3, want[i][3]);
  }
}

TEST(ReadInputCsv, NeedsAtLeastTwoRows) {
  std::vector<InputRow> rows;
  std::string err = read_input_csv(write_file("one.csv", "t,U1,U2,U3\n0,1,2,3\n"), rows);
  EXPECT_TRUE(contains(err, "at least two rows")) << err;
  err = read_input_csv(write_file("none.csv", "t,U1,U2,U3\n"), rows);
  EXPECT_TRUE(contains(err, "at least two rows")) << err;
  EXPECT_EQ(read_input_csv(write_file("two.csv", "t,U1,U2,U3\n0,1,2,3\n1,1,2,3\n"), rows), "");
  EXPECT_EQ(rows.size(), 2u);
}

TEST(ReadInputCsv, PassesOnTheTableErrors) {
  std::vector<InputRow> rows;
  EXPECT_TRUE(contains(read_input_csv(write_file("nou2.csv", "t,U1,U3\n0,1,3\n1,1,3\n"), rows), "no column U2"));
  EXPECT_TRUE(contains(read_input_csv(write_file("badt.csv", "t,U1,U2,U3\n0,1,2,3\n0,1,2,3\n"), rows), "line 3"));
  EXPECT_TRUE(contains(read_input_csv(temp_path("absent.csv"), rows), "cannot open"));
}

// ---------------------------------------------------------------- replay_inputs

// The paper's vehicle with W = B: at zero attitude there is no net heave force but U1, and a pure
// heave input keeps the motion pure heave (no Coriolis coupling with v = p = q = 0).
VehicleParams<double> neutral_vehicle() {
  VehicleParams<double> v = paper_vehicle();
  v.W = v.B;
  return v;
}

// w(t) = w_ss + (w0 - w_ss) e^(-t/τ), w_ss = U / (-Z_w), τ = (m - Z_ẇ) / (-Z_w); and ζ̇ = w at
// zero attitude, so ζ(t) = ζ0 + w_ss t + (w0 - w_ss) τ (1 - e^(-t/τ)).
struct Heave {
  double w_ss, tau;
  double w(double w0, double t) const { return w_ss + (w0 - w_ss) * std::exp(-t / tau); }
  double zeta(double z0, double w0, double t) const { return z0 + w_ss * t + (w0 - w_ss) * tau * (1 - std::exp(-t / tau)); }
};
Heave heave(const VehicleParams<double>& v, double U1) { return {U1 / -v.Z_w, (v.m - v.Z_wdot) / -v.Z_w}; }

TEST(ReplayInputs, ConstantHeaveFromRestIsTheClosedForm) {
  const VehicleParams<double> vp = neutral_vehicle();
  const Plant plant(vp, true);
  const double U = 50.0;
  const std::vector<InputRow> rows = {{0.0, {U, 0, 0}}, {5.0, {U, 0, 0}}};
  const double dt = 0.01;
  const std::vector<ReplaySample> out = replay_inputs(plant, NavState<double>{}, rows, dt);
  ASSERT_EQ(out.size(), 501u);
  const Heave h = heave(vp, U);
  for (size_t k = 0; k < out.size(); ++k) {
    const double t = k * dt;
    // w = U/(-Z_w) (1 - exp(Z_w t / (m - Z_ẇ)))
    const double w_closed = U / -vp.Z_w * (1.0 - std::exp(vp.Z_w * t / (vp.m - vp.Z_wdot)));
    EXPECT_NEAR(out[k].t_s, t, 1e-12);
    EXPECT_NEAR(out[k].nav.w, w_closed, 1e-6) << "t " << t;
    EXPECT_NEAR(out[k].nav.zeta, h.zeta(0, 0, t), 1e-6) << "t " << t;
    EXPECT_EQ(out[k].nav.xi, 0.0);
    EXPECT_EQ(out[k].nav.eta, 0.0);
    EXPECT_EQ(out[k].nav.phi, 0.0);
    EXPECT_EQ(out[k].nav.theta, 0.0);
    EXPECT_EQ(out[k].nav.u, 0.0);
    EXPECT_EQ(out[k].nav.v, 0.0);
    EXPECT_EQ(out[k].nav.p, 0.0);
    EXPECT_EQ(out[k].nav.q, 0.0);
    EXPECT_EQ(out[k].U.U1, U);
  }
  // 5 s is about 5 time constants (τ = 65.98 / 66.6 = 0.99 s): 99.4 % of 0.751 m/s.
  EXPECT_NEAR(out.back().nav.w, 0.7507507507507507 * (1 - std::exp(-5.0 * 66.6 / 65.98)), 1e-6);
}

TEST(ReplayInputs, RowsAreHeldUntilTheNextRowsTime) {
  const VehicleParams<double> vp = neutral_vehicle();
  const Plant plant(vp, true);
  // 40 N from 0, -30 N from 0.5 s, 10 N from 1.2 s (last row: only its time and U are logged).
  const std::vector<InputRow> rows = {{0.0, {40, 0, 0}}, {0.5, {-30, 0, 0}}, {1.2, {10, 0, 0}}};
  const double dt = 0.01;
  const std::vector<ReplaySample> out = replay_inputs(plant, NavState<double>{}, rows, dt);
  ASSERT_EQ(out.size(), 121u);
  const Heave h1 = heave(vp, 40), h2 = heave(vp, -30);
  const double w_at_switch = h1.w(0, 0.5), z_at_switch = h1.zeta(0, 0, 0.5);
  for (size_t k = 0; k < out.size(); ++k) {
    const double t = k * dt;
    const double U_want = k < 50 ? 40 : k < 120 ? -30 : 10;
    EXPECT_EQ(out[k].U.U1, U_want) << "k " << k;
    EXPECT_EQ(out[k].U.U2, 0.0);
    EXPECT_EQ(out[k].U.U3, 0.0);
    const double w_want = k <= 50 ? h1.w(0, t) : h2.w(w_at_switch, t - 0.5);
    const double z_want = k <= 50 ? h1.zeta(0, 0, t) : h2.zeta(z_at_switch, w_at_switch, t - 0.5);
    EXPECT_NEAR(out[k].nav.w, w_want, 1e-6) << "t " << t;
    EXPECT_NEAR(out[k].nav.zeta, z_want, 1e-6) << "t " << t;
  }
  // The last sample is the state at 1.2 s, before the 10 N row acts: still the -30 N response.
  EXPECT_NEAR(out.back().nav.w, h2.w(w_at_switch, 0.7), 1e-6);
}

TEST(ReplayInputs, RowBetweenGridTimesActsFromTheNextStep) {
  const Plant plant(neutral_vehicle(), true);
  // Switch at 0.055 s on a 0.01 s grid: 0.05 still holds row 0, 0.06 has row 1.
  const std::vector<InputRow> rows = {{0.0, {1, 2, 3}}, {0.055, {4, 5, 6}}, {0.1, {7, 8, 9}}};
  const std::vector<ReplaySample> out = replay_inputs(plant, NavState<double>{}, rows, 0.01);
  ASSERT_EQ(out.size(), 11u);
  for (size_t k = 0; k < out.size(); ++k) {
    const double want = k <= 5 ? 1 : k < 10 ? 4 : 7;
    EXPECT_EQ(out[k].U.U1, want) << k;
    EXPECT_EQ(out[k].U.U2, want + 1) << k;
    EXPECT_EQ(out[k].U.U3, want + 2) << k;
  }
}

TEST(ReplayInputs, OneSamplePerStepFromTheFirstRowToTheLast) {
  const Plant plant(neutral_vehicle(), true);
  {  // starting at 2 s, ending on the grid at 3 s: 2.00, 2.01, ..., 3.00
    const std::vector<ReplaySample> out = replay_inputs(plant, NavState<double>{}, {{2.0, {0, 0, 0}}, {3.0, {0, 0, 0}}}, 0.01);
    ASSERT_EQ(out.size(), 101u);
    EXPECT_DOUBLE_EQ(out.front().t_s, 2.0);
    EXPECT_NEAR(out.back().t_s, 3.0, 1e-12);
    for (size_t k = 1; k < out.size(); ++k) EXPECT_NEAR(out[k].t_s - out[k - 1].t_s, 0.01, 1e-12);
  }
  {  // last row off the grid (1.005 s at 0.01 s): the samples stop at 1.00
    const std::vector<ReplaySample> out = replay_inputs(plant, NavState<double>{}, {{0.0, {0, 0, 0}}, {1.005, {0, 0, 0}}}, 0.01);
    ASSERT_EQ(out.size(), 101u);
    EXPECT_NEAR(out.back().t_s, 1.0, 1e-12);
  }
  {  // a coarser step: 0, 0.25, 0.5, 0.75, 1
    const std::vector<ReplaySample> out = replay_inputs(plant, NavState<double>{}, {{0.0, {0, 0, 0}}, {1.0, {0, 0, 0}}}, 0.25);
    ASSERT_EQ(out.size(), 5u);
    for (size_t k = 0; k < out.size(); ++k) EXPECT_DOUBLE_EQ(out[k].t_s, 0.25 * k);
  }
}

TEST(ReplayInputs, FirstSampleIsTheInitialState) {
  const Plant plant(paper_vehicle(), true);
  const NavState<double> x0 = {1, 2, 3, 0.1, -0.2, 0.3, -0.4, 0.5, 0.06, -0.07};
  const std::vector<ReplaySample> out = replay_inputs(plant, x0, {{0.0, {5, 1, -1}}, {0.1, {0, 0, 0}}}, 0.01);
  expect_nav_eq(out.front().nav, x0);
}

// ---------------------------------------------------------------- write_replay_csv

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<double> parse_row(const std::string& line) {
  std::vector<double> v;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::strtod(cell.c_str(), nullptr));
  return v;
}

TEST(WriteReplayCsv, HeaderAndOneRowPerSampleThatReadBack) {
  std::vector<ReplaySample> samples = {
      {0.0, {1.0 / 3, -2.0 / 7, 12345.678901234, 0.1, -0.2, 1e-9, -3.5, 0.75, 2.0 / 3, -1e-12}, {250, -11.5, 1.0 / 9}},
      {0.01, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0}},
      {123.456789, {-1e6, 2e-5, 3, 4e-3, -5e-4, 6, 7, 8, 9, 10}, {-1, -2, -3}},
  };
  const std::string path = temp_path("out.csv");
  ASSERT_EQ(write_replay_csv(path, samples), "");
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), 1 + samples.size());
  EXPECT_EQ(lines[0], "t,xi,eta,zeta,phi,theta,u,v,w,p,q,U1,U2,U3");
  for (size_t k = 0; k < samples.size(); ++k) {
    const std::vector<double> v = parse_row(lines[k + 1]);
    ASSERT_EQ(v.size(), 14u) << lines[k + 1];
    const ReplaySample& s = samples[k];
    const double want[14] = {s.t_s,   s.nav.xi, s.nav.eta, s.nav.zeta, s.nav.phi, s.nav.theta, s.nav.u,
                             s.nav.v, s.nav.w,  s.nav.p,   s.nav.q,    s.U.U1,    s.U.U2,      s.U.U3};
    // Shortest round-trip text: each value reads back as the same double.
    for (int i = 0; i < 14; ++i) EXPECT_EQ(v[i], want[i]) << "row " << k << " col " << i;
  }
}

TEST(WriteReplayCsv, EmptyGivesTheHeaderOnly) {
  const std::string path = temp_path("empty_out.csv");
  ASSERT_EQ(write_replay_csv(path, {}), "");
  EXPECT_EQ(read_lines(path), (std::vector<std::string>{"t,xi,eta,zeta,phi,theta,u,v,w,p,q,U1,U2,U3"}));
}

TEST(WriteReplayCsv, UnwritablePath) {
  const std::string path = ::testing::TempDir() + "quv_no_such_dir/x/out.csv";
  const std::string err = write_replay_csv(path, {});
  EXPECT_TRUE(contains(err, "cannot write")) << err;
  EXPECT_TRUE(contains(err, path)) << err;
}

TEST(WriteReplayCsv, WriteErrorIsReported) {
  std::FILE* probe = std::fopen("/dev/full", "w");  // Linux: opens, every write fails
  if (!probe) GTEST_SKIP() << "no /dev/full";
  std::fclose(probe);
  const std::vector<ReplaySample> samples = {{0.0, {1, 2, 3, 0, 0, 0, 0, 0, 0, 0}, {1, 2, 3}}};
  const std::string err = write_replay_csv("/dev/full", samples);
  EXPECT_TRUE(contains(err, "error while writing /dev/full")) << "'" << err << "'";
}

}  // namespace
}  // namespace quv::sim
