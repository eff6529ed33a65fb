// Scenario trajectories (eqs. 38-40) and initial states (section IV), checked against the paper's
// formulas written out here, central finite differences, and continuity of the depth pieces.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "quv/sim/scenario.hpp"

namespace quv::sim {
namespace {

// Central differences of pos -> vel and vel -> acc at t, step h.
void expect_fd_consistent(ScenarioKind k, double t, double h, double rel, double abs) {
  const TrajectoryPoint<double> r = desired_trajectory(k, t);
  const TrajectoryPoint<double> rp = desired_trajectory(k, t + h);
  const TrajectoryPoint<double> rm = desired_trajectory(k, t - h);
  for (int i = 0; i < 3; ++i) {
    const double vel_fd = (rp.pos[i] - rm.pos[i]) / (2 * h);
    const double acc_fd = (rp.vel[i] - rm.vel[i]) / (2 * h);
    EXPECT_NEAR(r.vel[i], vel_fd, abs + rel * std::fabs(r.vel[i]))
        << scenario_name(k) << " t=" << t << " axis " << i << " vel";
    EXPECT_NEAR(r.acc[i], acc_fd, abs + rel * std::fabs(r.acc[i]))
        << scenario_name(k) << " t=" << t << " axis " << i << " acc";
  }
}

TEST(Scenario, HelixIsEq39) {
  for (double t : {0.0, 1.0, 37.5, 123.0, 400.0, 799.0, 800.0}) {
    const TrajectoryPoint<double> r = desired_trajectory(ScenarioKind::Helix, t);
    EXPECT_DOUBLE_EQ(r.pos[0], 10.0 * std::sin(0.01 * t));
    EXPECT_DOUBLE_EQ(r.pos[1], 10.0 * std::cos(0.01 * t));
    EXPECT_DOUBLE_EQ(r.pos[2], 0.3 * t);
    EXPECT_EQ(r.acc[2], 0.0);
    EXPECT_EQ(r.vel[2], 0.3);
  }
}

TEST(Scenario, AggressiveIsEq40) {
  for (double t : {0.0, 1.0, 37.5, 123.0, 400.0, 799.0, 800.0}) {
    const TrajectoryPoint<double> r = desired_trajectory(ScenarioKind::Aggressive, t);
    EXPECT_DOUBLE_EQ(r.pos[0], 10.0 * std::sin(0.02 * t));
    EXPECT_DOUBLE_EQ(r.pos[1], 8.0 * std::cos(0.03 * t));
    EXPECT_DOUBLE_EQ(r.pos[2], 0.3 * t);
  }
}

TEST(Scenario, DepthIsEq38) {
  // ξ_d = η_d = 0 always (errata E16); ζ_d per piece.
  const auto zeta = [](double t) {
    if (t <= 5) return 5 * std::tanh(100 * t);
    if (t <= 10) return 5 * std::tanh(100 * (t - 5)) + 5;
    if (t <= 15) return -15 * std::tanh(100 * (t - 10)) + 10;
    return 5 * std::tanh(100 * (t - 15)) - 5;
  };
  for (double t : {0.0, 0.004, 0.01, 2.5, 5.0, 5.003, 7.5, 10.0, 10.02, 12.0, 15.0, 15.001, 18.0, 20.0, 30.0}) {
    const TrajectoryPoint<double> r = desired_trajectory(ScenarioKind::Depth, t);
    EXPECT_EQ(r.pos[0], 0.0);
    EXPECT_EQ(r.pos[1], 0.0);
    EXPECT_EQ(r.vel[0], 0.0);
    EXPECT_EQ(r.vel[1], 0.0);
    EXPECT_EQ(r.acc[0], 0.0);
    EXPECT_EQ(r.acc[1], 0.0);
    EXPECT_NEAR(r.pos[2], zeta(t), 1e-14) << "t=" << t;
  }
  // Settled values of each piece and the step table.
  const double settled[][2] = {{4.9, 5.0}, {9.9, 10.0}, {14.9, -5.0}, {19.9, 0.0}, {100.0, 0.0}};
  for (const auto& s : settled) EXPECT_NEAR(desired_trajectory(ScenarioKind::Depth, s[0]).pos[2], s[1], 1e-12);
  for (const DepthStep& st : kDepthSteps) {
    EXPECT_NEAR(desired_trajectory(ScenarioKind::Depth, st.t_s).pos[2], st.from_m, 1e-12) << st.t_s;
    EXPECT_NEAR(desired_trajectory(ScenarioKind::Depth, st.t_s + 4.9).pos[2], st.to_m, 1e-12) << st.t_s;
  }
}

TEST(Scenario, VelAndAccAreDerivativesHelixAggressive) {
  for (ScenarioKind k : {ScenarioKind::Helix, ScenarioKind::Aggressive})
    for (double t : {0.5, 10.0, 77.7, 157.08, 314.0, 500.0, 799.0})
      expect_fd_consistent(k, t, 1e-3, 1e-6, 1e-9);
}

TEST(Scenario, VelAndAccAreDerivativesDepth) {
  // Inside the tanh fronts the rates are large (ζ̇ up to 1500 m/s, ζ̈ ~ 1e5 m/s²): a small h and a
  // relative tolerance. Points stay more than h away from the piece boundaries.
  const double h = 1e-7;
  for (double t : {0.001, 0.003, 0.008, 0.02, 1.0, 5.0005, 5.004, 5.012, 7.0, 10.001, 10.006, 10.015, 12.0,
                   15.002, 15.005, 15.03, 19.0, 25.0})
    expect_fd_consistent(ScenarioKind::Depth, t, h, 1e-5, 1e-5);
}

TEST(Scenario, DepthPiecesJoinContinuously) {
  for (double tb : {5.0, 10.0, 15.0}) {
    const double before = desired_trajectory(ScenarioKind::Depth, tb).pos[2];
    const double after =
        desired_trajectory(ScenarioKind::Depth, std::nextafter(tb, std::numeric_limits<double>::infinity())).pos[2];
    EXPECT_LE(std::fabs(after - before), 1e-12 * std::fabs(before)) << "t=" << tb << " " << before << " -> " << after;
    // Left side: the previous piece has settled onto the joining value (its tanh tail is e^-1000 away).
    const double left = desired_trajectory(ScenarioKind::Depth, tb - 1e-6).pos[2];
    EXPECT_LE(std::fabs(left - before), 1e-12 * std::fabs(before)) << "t=" << tb;
    // Right side: the new piece leaves the joining value no faster than its own slope (no jump).
    const double dt = 1e-12;
    const TrajectoryPoint<double> r = desired_trajectory(ScenarioKind::Depth, tb + dt);
    EXPECT_LE(std::fabs(r.pos[2] - before), 1.01 * std::fabs(r.vel[2]) * dt + 1e-12 * std::fabs(before))
        << "t=" << tb;
  }
}

TEST(Scenario, InitialStatesPerSectionIV) {
  const NavState<double> h = initial_state(ScenarioKind::Helix);
  const double helix[10] = {0, 8, 0, 0, 0.3, 0, 0, 0, 0, 0};
  const NavState<double> a = initial_state(ScenarioKind::Aggressive);
  const double aggr[10] = {5, 5, 0, 0, 0, 0, 0, 0, 0, 0};
  const NavState<double> d = initial_state(ScenarioKind::Depth);
  const double depth[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const auto as_array = [](const NavState<double>& s) {
    return std::vector<double>{s.xi, s.eta, s.zeta, s.phi, s.theta, s.u, s.v, s.w, s.p, s.q};
  };
  EXPECT_EQ(as_array(h), std::vector<double>(helix, helix + 10));
  EXPECT_EQ(as_array(a), std::vector<double>(aggr, aggr + 10));
  EXPECT_EQ(as_array(d), std::vector<double>(depth, depth + 10));
}

TEST(Scenario, NamesRoundTrip) {
  for (ScenarioKind k : {ScenarioKind::Helix, ScenarioKind::Aggressive, ScenarioKind::Depth}) {
    const auto parsed = parse_scenario(scenario_name(k));
    ASSERT_TRUE(parsed.has_value());
    EXPECT_EQ(*parsed, k);
  }
  EXPECT_FALSE(parse_scenario("Helix").has_value());
  EXPECT_FALSE(parse_scenario("").has_value());
}

}  // namespace
}  // namespace quv::sim
