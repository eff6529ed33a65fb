// validate() and run_closed_loop(): configuration checks, the sample log's timing, the zero-order
// hold, and bit-for-bit determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "quv/sim/plant.hpp"
#include "quv/sim/rk4.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

RunConfig cfg_with(double dt, double hz, double duration) {
  RunConfig c;
  c.dt_s = dt;
  c.control_hz = hz;
  c.duration_s = duration;
  return c;
}

TEST(Validate, AcceptsGoodConfigurations) {
  EXPECT_EQ(validate(RunConfig{}), "");
  EXPECT_EQ(validate(cfg_with(0.01, 100, 800)), "");   // one plant step per control step
  EXPECT_EQ(validate(cfg_with(0.001, 100, 800)), "");  // ten
  EXPECT_EQ(validate(cfg_with(0.002, 100, 1)), "");    // five
  EXPECT_EQ(validate(cfg_with(0.001, 50, 0.02)), "");  // exactly one control period
  EXPECT_EQ(validate(cfg_with(0.0005, 200, 3)), "");
}

// The thrusters' ESCs stop after 50 ms without a command: a slower loop would stop them between
// its commands, so it is refused with thrusters (ideal actuators hold their wrench).
TEST(Validate, RejectsAControlPeriodTheEscsWouldTimeOutIn) {
  RunConfig c = cfg_with(0.001, 25, 10);
  c.actuators = ActuatorKind::Thrusters;
  EXPECT_EQ(validate(c), "");  // 40 ms
  c.control_hz = 20;  // 50 ms: the timeout itself
  const std::string why = validate(c);
  EXPECT_NE(why.find("command timeout"), std::string::npos) << why;
  c.control_hz = 10;
  EXPECT_NE(validate(c), "");
  c.esc_command_timeout_s = 0;  // off: any rate
  EXPECT_EQ(validate(c), "");
  c.esc_command_timeout_s = kEscCommandTimeout_s;
  c.actuators = ActuatorKind::Ideal;
  EXPECT_EQ(validate(c), "");
  for (double bad : {-0.01, kNaN, kInf}) {
    c.esc_command_timeout_s = bad;
    EXPECT_NE(validate(c), "") << bad;
  }
}

TEST(Validate, RejectsBadStep) {
  for (double dt : {0.0, -0.0, -0.001, kNaN, kInf, -kInf})
    EXPECT_NE(validate(cfg_with(dt, 100, 10)), "") << "dt=" << dt;
}

TEST(Validate, RejectsControlPeriodNotAMultipleOfDt) {
  EXPECT_NE(validate(cfg_with(0.003, 100, 10)), "");   // 3.33 plant steps
  EXPECT_NE(validate(cfg_with(0.004, 100, 10)), "");   // 2.5
  EXPECT_NE(validate(cfg_with(0.0015, 100, 10)), "");  // 6.67
  EXPECT_NE(validate(cfg_with(0.02, 100, 10)), "");    // plant step longer than the control period
  EXPECT_NE(validate(cfg_with(0.001, 300, 10)), "");   // 3.33
}

TEST(Validate, RejectsBadDurationAndRate) {
  for (double d : {0.0, -1.0, kNaN, kInf}) EXPECT_NE(validate(cfg_with(0.001, 100, d)), "") << "duration=" << d;
  for (double hz : {0.0, -100.0, kNaN, kInf}) EXPECT_NE(validate(cfg_with(0.001, hz, 10)), "") << "hz=" << hz;
  EXPECT_NE(validate(cfg_with(0.001, 100, 0.005)), "");  // shorter than one control period
}

size_t expected_samples(double duration, double hz) { return static_cast<size_t>(std::floor(duration * hz + 1e-9)) + 1; }

TEST(RunClosedLoop, OneSamplePerControlStepSpacedByThePeriod) {
  struct Case {
    ScenarioKind s;
    ControllerKind c;
    double dt, hz, duration;
  };
  const Case cases[] = {{ScenarioKind::Helix, ControllerKind::Nitsmc, 0.001, 100, 3.0},
                        {ScenarioKind::Depth, ControllerKind::Bsc, 0.002, 50, 2.0},
                        {ScenarioKind::Aggressive, ControllerKind::Nitsmc, 0.01, 100, 2.505}};
  for (const Case& k : cases) {
    RunConfig cfg = cfg_with(k.dt, k.hz, k.duration);
    cfg.scenario = k.s;
    cfg.controller = k.c;
    ASSERT_EQ(validate(cfg), "");
    const RunResult run = run_closed_loop(cfg, SimParams{});
    ASSERT_EQ(run.samples.size(), expected_samples(k.duration, k.hz)) << scenario_name(k.s);
    const double period = 1.0 / k.hz;
    for (size_t i = 0; i < run.samples.size(); ++i) {
      EXPECT_NEAR(run.samples[i].t_s, i * period, 1e-12 * (1 + i * period)) << i;
      if (i > 0) {
        EXPECT_NEAR(run.samples[i].t_s - run.samples[i - 1].t_s, period, 1e-12) << i;
      }
    }
    EXPECT_EQ(run.samples.front().t_s, 0.0);
    EXPECT_EQ(run.rejected_steps, 0u);
    // The first sample is the section-IV initial state and the reference at t = 0.
    const NavState<double> x0 = initial_state(k.s);
    const NavState<double>& n0 = run.samples.front().nav;
    EXPECT_EQ(n0.xi, x0.xi);
    EXPECT_EQ(n0.eta, x0.eta);
    EXPECT_EQ(n0.theta, x0.theta);
    EXPECT_EQ(run.samples.front().ref.pos[2], desired_trajectory(k.s, 0.0).pos[2]);
  }
}

TEST(RunClosedLoop, LoggedWrenchIsHeldUntilTheNextSample) {
  // Re-integrate each interval independently with the logged U (zero-order hold, yaw held): the next
  // logged state must follow.
  RunConfig cfg = cfg_with(0.001, 100, 2.0);
  const SimParams params;
  const RunResult run = run_closed_loop(cfg, params);
  const Plant plant(params.plant, true);
  for (size_t k = 0; k + 1 < run.samples.size(); ++k) {
    const Sample& s = run.samples[k];
    EXPECT_LE(std::fabs(s.U.U1), params.actuator_limit.U1);
    Vec12 x = PlantState::from_nav(s.nav).x;
    const Vec6 tau = wrench_to_tau(s.U);
    for (int i = 0; i < 10; ++i) x = rk4_step([&](const Vec12& y) { return plant.derivative(y, tau); }, x, 0.001);
    const NavState<double>& n = run.samples[k + 1].nav;
    const double want[10] = {n.xi, n.eta, n.zeta, n.phi, n.theta, n.u, n.v, n.w, n.p, n.q};
    const int idx[10] = {0, 1, 2, 3, 4, 6, 7, 8, 9, 10};
    for (int j = 0; j < 10; ++j) EXPECT_NEAR(x(idx[j]), want[j], 1e-12 * (1 + std::fabs(want[j]))) << k << "/" << j;
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

::testing::AssertionResult IdenticalSamples(const Sample& a, const Sample& b) {
  const double va[] = {a.t_s,      a.nav.xi,   a.nav.eta,  a.nav.zeta, a.nav.phi,  a.nav.theta, a.nav.u,
                       a.nav.v,    a.nav.w,    a.nav.p,    a.nav.q,    a.ref.pos[0], a.ref.pos[1], a.ref.pos[2],
                       a.ref.vel[0], a.ref.vel[1], a.ref.vel[2], a.ref.acc[0], a.ref.acc[1], a.ref.acc[2],
                       a.phi_d,    a.theta_d,  a.w_d,      a.U.U1,     a.U.U2,     a.U.U3};
  const double vb[] = {b.t_s,      b.nav.xi,   b.nav.eta,  b.nav.zeta, b.nav.phi,  b.nav.theta, b.nav.u,
                       b.nav.v,    b.nav.w,    b.nav.p,    b.nav.q,    b.ref.pos[0], b.ref.pos[1], b.ref.pos[2],
                       b.ref.vel[0], b.ref.vel[1], b.ref.vel[2], b.ref.acc[0], b.ref.acc[1], b.ref.acc[2],
                       b.phi_d,    b.theta_d,  b.w_d,      b.U.U1,     b.U.U2,     b.U.U3};
  for (size_t i = 0; i < sizeof va / sizeof va[0]; ++i)
    if (!same_bits(va[i], vb[i])) return ::testing::AssertionFailure() << "field " << i << ": " << va[i] << " vs " << vb[i];
  if (a.flags != b.flags) return ::testing::AssertionFailure() << "flags " << a.flags << " vs " << b.flags;
  return ::testing::AssertionSuccess();
}

TEST(RunClosedLoop, DeterministicBitForBit) {
  for (ScenarioKind s : {ScenarioKind::Helix, ScenarioKind::Aggressive, ScenarioKind::Depth})
    for (ControllerKind c : {ControllerKind::Nitsmc, ControllerKind::Bsc}) {
      RunConfig cfg = cfg_with(0.001, 100, s == ScenarioKind::Depth ? 20.0 : 5.0);
      cfg.scenario = s;
      cfg.controller = c;
      const RunResult a = run_closed_loop(cfg, SimParams{});
      const RunResult b = run_closed_loop(cfg, SimParams{});
      ASSERT_EQ(a.samples.size(), b.samples.size());
      EXPECT_EQ(a.rejected_steps, b.rejected_steps);
      for (size_t i = 0; i < a.samples.size(); ++i)
        ASSERT_TRUE(IdenticalSamples(a.samples[i], b.samples[i])) << scenario_name(s) << "/" << controller_name(c) << " sample " << i;
    }
}

TEST(RunClosedLoop, ControllerNamesRoundTrip) {
  for (ControllerKind k : {ControllerKind::Nitsmc, ControllerKind::Bsc}) {
    ControllerKind out = k == ControllerKind::Nitsmc ? ControllerKind::Bsc : ControllerKind::Nitsmc;
    ASSERT_TRUE(parse_controller(controller_name(k), out));
    EXPECT_EQ(out, k);
  }
  ControllerKind out = ControllerKind::Nitsmc;
  EXPECT_FALSE(parse_controller("NITSMC", out));
}

// A vehicle whose weight is absurd (W = 1e300 N, accepted as a finite parameter) leaves any
// physical range within a step: the run stops there, says when, and keeps what came before.
TEST(RunClosedLoop, ADivergedRunStopsAndSaysWhen) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Depth;
  cfg.duration_s = 5.0;
  SimParams p;
  p.plant.W = 1e300;
  const RunResult r = run_closed_loop(cfg, p);
  ASSERT_TRUE(r.diverged());
  EXPECT_GE(r.diverged_at_s, 0.0);
  EXPECT_LT(r.diverged_at_s, 5.0);
  ASSERT_FALSE(r.samples.empty());
  for (const Sample& s : r.samples) {
    const double v[10] = {s.nav.xi, s.nav.eta, s.nav.zeta, s.nav.phi, s.nav.theta, s.nav.u, s.nav.v, s.nav.w, s.nav.p, s.nav.q};
    for (double x : v) EXPECT_LT(std::fabs(x), 1e7) << "t=" << s.t_s << ": only physical samples are kept";
  }
  EXPECT_LE(r.samples.back().t_s, r.diverged_at_s);
  // A sound run does not.
  const RunResult ok = run_closed_loop(cfg, SimParams{});
  EXPECT_FALSE(ok.diverged());
  EXPECT_NEAR(ok.samples.back().t_s, 5.0, 1e-9);
}

TEST(RunClosedLoop, ProgressIsReportedEveryThousandControlSteps) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Helix;
  cfg.duration_s = 35.0;  // 3,500 control steps at 100 Hz
  std::vector<double> seen;
  run_closed_loop(cfg, SimParams{}, [&](double t_s) { seen.push_back(t_s); });
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_NEAR(seen[0], 9.99, 1e-9);
  EXPECT_NEAR(seen[1], 19.99, 1e-9);
  EXPECT_NEAR(seen[2], 29.99, 1e-9);
}

}  // namespace
}  // namespace quv::sim
