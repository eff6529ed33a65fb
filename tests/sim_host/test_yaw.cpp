// The free yaw: the heading loop's functions (heading_loop.hpp) against the plant's own equations,
// the thrusters' torque mismatch against a hand-written reaction torque, and the plant feeling the
// actuators' yaw moment only when its yaw is free.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "quv/control/heading_loop.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/sim/actuated_plant.hpp"
#include "quv/sim/campaign.hpp"
#include "quv/sim/params_json.hpp"
#include "quv/sim/run_output.hpp"
#include "quv/sim/yaw_options.hpp"
#include "quv/sim/plant.hpp"
#include "quv/sim/sim_params.hpp"
#include "quv/sim/thrusters.hpp"

namespace quv::sim {
namespace {

TEST(HeadingLoop, WrapAngle) {
  const double pi = M_PI;
  EXPECT_DOUBLE_EQ(wrap_angle(0.3), 0.3);
  EXPECT_DOUBLE_EQ(wrap_angle(-0.3), -0.3);
  EXPECT_NEAR(wrap_angle(pi + 0.1), -pi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-pi - 0.1), pi - 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(7 * pi + 0.2), -pi + 0.2, 1e-12);
  EXPECT_NEAR(wrap_angle(pi), -pi, 1e-12);  // [−π, π)
  EXPECT_NEAR(wrap_angle(-pi), -pi, 1e-12);
  EXPECT_TRUE(std::isinf(wrap_angle(std::numeric_limits<double>::infinity())));  // bounded work, no hang
  EXPECT_TRUE(std::isnan(wrap_angle(std::nan(""))));
}

// The yaw row of C(ν)ν is the plant's 6×6 matrix product's sixth entry (Fossen's skew forms,
// built as matrices there).
TEST(HeadingLoop, YawCoriolisIsThePlantsMatrixRow) {
  const VehicleParams<double> v = paper_vehicle();
  const Plant plant(v, false);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int k = 0; k < 50; ++k) {
    Vec6 nu;
    for (int i = 0; i < 6; ++i) nu(i) = d(rng);
    const NavState<double> x{0, 0, 0, 0, 0, nu(0), nu(1), nu(2), nu(3), nu(4)};
    const Vec6 cnu = plant.coriolis(nu) * nu;
    EXPECT_NEAR(yaw_coriolis(v, x), cnu(5), 1e-12) << k;
  }
}

// r = r_d makes the Euler kinematics ψ̇ = (q sφ + r cφ)/cθ equal −k_ψ wrap(ψ − ψ_d).
TEST(HeadingLoop, RateDemandGivesTheHeadingDecay) {
  const HeadingGains<double> g{1.3, 5.0, 0.2};
  const double phi = 0.31, theta = -0.27, q = 0.11, psi = -2.9;
  const NavState<double> x{0, 0, 0, phi, theta, 0, 0, 0, 0.05, q};
  const double r_d = heading_rate_demand(g, x, psi);
  const double psi_dot = (q * std::sin(phi) + r_d * std::cos(phi)) / std::cos(theta);
  double e = psi - 0.2;
  if (e < -M_PI) e += 2 * M_PI;
  EXPECT_NEAR(psi_dot, -1.3 * e, 1e-12);
}

// With the controller's model equal to the plant's, the plant's own ṙ under N_d is the designed
// −k_r (r − r_d) (the derivative's yaw row, free yaw, still water).
TEST(HeadingLoop, MomentGivesTheDesignedYawAcceleration) {
  const VehicleParams<double> v = paper_vehicle();
  const Plant plant(v, false);
  const HeadingGains<double> g{1.0, 5.0, 0.0};
  Vec12 s;
  s << 1, 2, 3, 0.2, -0.3, 0.4, 0.1, -0.2, 0.4, 0.05, -0.07, 0.3;
  const NavState<double> x{s(0), s(1), s(2), s(3), s(4), s(6), s(7), s(8), s(9), s(10)};
  const YawState<double> yaw{s(5), s(11)};
  const double N_d = heading_moment(g, v, x, yaw);
  Vec6 tau = Vec6::Zero();
  tau(5) = N_d;
  const Vec12 dx = plant.derivative(s, tau);
  const double r_d = heading_rate_demand(g, x, yaw.psi);
  EXPECT_NEAR(dx(11), -5.0 * (yaw.r - r_d), 1e-12);
}

// The loop is a template on the scalar like the rest of the core: float gives double's value.
TEST(HeadingLoop, FloatMatchesDouble) {
  const VehicleParams<double> v = paper_vehicle();
  const HeadingGains<double> g{1.0, 5.0, 0.1};
  const NavState<double> x{0, 0, 0, 0.3, -0.2, 0.1, -0.05, 0.4, 0.02, -0.03};
  const double nd = heading_moment(g, v, x, YawState<double>{0.05, -0.01});
  const float nf = heading_moment(HeadingGains<float>{1.f, 5.f, 0.1f}, v.cast<float>(),
                                  NavState<float>{0, 0, 0, 0.3f, -0.2f, 0.1f, -0.05f, 0.4f, 0.02f, -0.03f},
                                  YawState<float>{0.05f, -0.01f});
  EXPECT_NEAR(nf, nd, 1e-5 * std::fabs(nd) + 1e-6);
}

TEST(Thrusters, TorqueMismatchScalesEachReactionTorque) {
  const ThrusterParams<double> p = t200_thrusters();
  Thrusters t(p, kNoCommandTimeout);
  const int16_t raw[4] = {4000, -3000, 2000, 5000};
  t.command_raw(raw);
  t.step(10.0);  // settled
  const double matched = t.yaw_moment();
  const double k[4] = {1.1, 0.9, 1.05, 0.95};
  t.set_torque_factors(k);
  double want = 0.0, nominal = 0.0;
  const int sign[4] = {+1, -1, +1, -1};  // M1, M3 clockwise: + reaction on the hull
  for (int i = 0; i < 4; ++i) {
    const double w = t.speed(i);
    want += sign[i] * k[i] * p.C_Q * w * std::fabs(w);
    nominal += sign[i] * p.C_Q * w * std::fabs(w);
  }
  EXPECT_NEAR(matched, nominal, 1e-12);
  EXPECT_NEAR(t.yaw_moment(), want, 1e-12);
  // The thrust wrench does not depend on the torque coefficients.
  const Wrench<double> U = t.wrench();
  const double one[4] = {1, 1, 1, 1};
  t.set_torque_factors(one);
  EXPECT_EQ(t.wrench().U1, U.U1);
  EXPECT_EQ(t.yaw_moment(), matched);
}

// The ideal yaw channel moves ψ only when the plant's yaw is free: N/(I_z − N_ṙ) is ṙ at rest.
TEST(ActuatedPlant, YawMomentReachesOnlyAFreeYaw) {
  const VehicleParams<double> v = paper_vehicle();
  const NavState<double> x0{};
  const Wrench<double> lim{1e9, 1e9, 1e9};
  for (bool held : {true, false}) {
    const Plant plant(v, held);
    ActuatedPlant a(plant, ActuatorKind::Ideal, lim, t200_thrusters(), x0);
    a.command_wrench({v.W - v.B, 0, 0});  // weight against buoyancy: no heave
    a.command_yaw(0.5);
    a.step(1e-3);
    if (held) {
      EXPECT_EQ(a.state().x(11), 0.0);
      EXPECT_EQ(a.state().x(5), 0.0);
    } else {
      EXPECT_NEAR(a.state().x(11) / 1e-3, 0.5 / (v.I_z - v.N_rdot), 1e-3 * 0.5 / (v.I_z - v.N_rdot) * 10);
      // Steady state: r = N/|N_r| (the damping balances the moment), reached with τ = M/|N_r|.
    }
  }
  const Plant plant(v, false);
  ActuatedPlant a(plant, ActuatorKind::Ideal, lim, t200_thrusters(), x0);
  a.command_wrench({v.W - v.B, 0, 0});
  a.command_yaw(0.5);
  for (int i = 0; i < 2000; ++i) a.step(1e-3);  // 2 s, about 18 time constants
  EXPECT_NEAR(a.state().x(11), 0.5 / -v.N_r, 1e-6);
}

TEST(YawParams, FileFieldsAndTheirRules) {
  SimParams p;
  EXPECT_EQ(p.C_Q_mismatch, (std::array<double, 4>{1, 1, 1, 1}));
  EXPECT_FALSE(p.heading_hold);
  ASSERT_EQ(apply_params(nlohmann::json::parse(R"({"thrusters": {"C_Q_mismatch": [1.1, 0.9, 1.05, 0.95]},
      "controller": {"heading": {"hold": true, "k_psi_rad_s": 2, "k_r_rad_s": 8, "psi_d_rad": 0.5}}})"),
                         p),
            "");
  EXPECT_EQ(p.C_Q_mismatch, (std::array<double, 4>{1.1, 0.9, 1.05, 0.95}));
  EXPECT_TRUE(p.heading_hold);
  EXPECT_EQ(p.heading.k_psi, 2.0);
  EXPECT_EQ(p.heading.k_r, 8.0);
  EXPECT_EQ(p.heading.psi_d, 0.5);
  // The round trip through quv-sim params' JSON.
  SimParams q;
  ASSERT_EQ(apply_params(params_to_json(p), q), "");
  EXPECT_EQ(q.C_Q_mismatch, p.C_Q_mismatch);
  EXPECT_TRUE(q.heading_hold);
  EXPECT_EQ(q.heading.k_r, 8.0);
  SimParams r;
  EXPECT_NE(apply_params(nlohmann::json::parse(R"({"thrusters": {"C_Q_mismatch": [1, 1, 1]}})"), r), "");
  EXPECT_NE(apply_params(nlohmann::json::parse(R"({"thrusters": {"C_Q_mismatch": [1, 1, 1, 0]}})"), r), "");
  EXPECT_NE(apply_params(nlohmann::json::parse(R"({"controller": {"heading": {"hold": 1}}})"), r), "");
  EXPECT_NE(apply_params(nlohmann::json::parse(R"({"controller": {"heading": {"k_r_rad_s": -1}}})"), r), "");
  EXPECT_NE(apply_params(nlohmann::json::parse(R"({"controller": {"heading": {"psi_d_rad": 4}}})"), r), "");
  EXPECT_EQ(r.C_Q_mismatch, (std::array<double, 4>{1, 1, 1, 1}));  // a refused file changes nothing
}

TEST(YawOptions, YawAndHeadingSwitches) {
  bool free = true;
  EXPECT_EQ(parse_yaw_option("held", free), "");
  EXPECT_FALSE(free);
  EXPECT_EQ(parse_yaw_option("free", free), "");
  EXPECT_TRUE(free);
  EXPECT_NE(parse_yaw_option("loose", free), "");
  SimParams p;
  EXPECT_EQ(apply_heading_option("", p), "");
  EXPECT_FALSE(p.heading_hold);
  EXPECT_EQ(apply_heading_option("on", p), "");
  EXPECT_TRUE(p.heading_hold);
  EXPECT_EQ(apply_heading_option("off", p), "");
  EXPECT_FALSE(p.heading_hold);
  EXPECT_NE(apply_heading_option("yes", p), "");
}

// The CSV of a free-yaw run is the default one with psi, r, N appended to every row.
TEST(YawCsv, FreeYawAppendsThreeColumns) {
  RunResult run;
  Sample s{};
  s.t_s = 0.5;
  s.psi = -0.25;
  s.r = 0.125;
  s.N = 0.0625;
  run.samples.push_back(s);
  const std::string held = testing::TempDir() + "yaw_held.csv", free = testing::TempDir() + "yaw_free.csv";
  ASSERT_EQ(write_trajectory_csv(held, run), "");
  run.yaw_free = true;
  ASSERT_EQ(write_trajectory_csv(free, run), "");
  std::ifstream a(held), b(free);
  std::string ha, ra, hb, rb;
  std::getline(a, ha);
  std::getline(a, ra);
  std::getline(b, hb);
  std::getline(b, rb);
  EXPECT_EQ(ha, kTrajectoryCsvHeader);
  EXPECT_EQ(hb, ha + ",psi,r,N");
  EXPECT_EQ(rb, ra + ",-0.25,0.125,0.0625");
  std::remove(held.c_str());
  std::remove(free.c_str());
}

// A yaw-held campaign draws what it drew before the torque factors existed (they come last);
// a free-yaw one draws them in [0.9, 1.1] and leaves every other draw as it was.
TEST(YawCampaign, TorqueFactorsAreDrawnLastAndOnlyWithFreeYaw) {
  CampaignSettings held, free;
  free.yaw_free = true;
  for (int i = 0; i < 20; ++i) {
    const RunConditions a = draw_conditions(held, i), b = draw_conditions(free, i);
    EXPECT_EQ(a.C_Q_factor, (std::array<double, 4>{1, 1, 1, 1}));
    EXPECT_EQ(a.delay_s, b.delay_s);
    EXPECT_EQ(a.current_direction_rad, b.current_direction_rad);
    EXPECT_EQ(a.model.weight_factor, b.model.weight_factor);
    for (double k : b.C_Q_factor) {
      EXPECT_GE(k, 0.9);
      EXPECT_LE(k, 1.1);
    }
    EXPECT_EQ(apply_conditions(SimParams{}, b).C_Q_mismatch, b.C_Q_factor);
    EXPECT_TRUE(run_config(free, ControllerKind::Nitsmc).yaw_free);
    EXPECT_FALSE(run_config(held, ControllerKind::Nitsmc).yaw_free);
  }
}

}  // namespace
}  // namespace quv::sim
