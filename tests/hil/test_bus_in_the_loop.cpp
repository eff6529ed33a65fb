// The flight-controller app and the plant node on an in-process loopback bus, stepped in
// lockstep by hand: the same messages, codec, app and plant code as host-in-the-loop over
// SocketCAN, without processes or a kernel. Compared with the in-process simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "loopback_rig.hpp"
#include "quv/sim/metrics.hpp"
#include "quv/sim/simulation.hpp"

namespace quv {
namespace {

using sim::ScenarioKind;

struct BusRun {
  sim::RunResult run;
  fw::FcCounters fc;
  uint8_t escs_seen = 0;  // the ESCs whose Status reached the FC's ESC checks
};

// Flies `kind` for duration_s over the loopback bus with a 100 Hz navigation state and 1 ms plant steps.
BusRun fly_over_bus(ScenarioKind kind, double duration_s, sim::NavMessage nav = sim::NavMessage::kFull) {
  testing::LoopbackRig rig(kind, dronecan::ArmCommand::kModeTrackBuiltin, sim::initial_state(kind), nav);
  EXPECT_EQ(rig.fc().controller().mode(), fw::FlightMode::TrackBuiltin);
  BusRun out;
  for (uint64_t t_us = 0; t_us <= uint64_t(duration_s * 1e6); t_us += testing::LoopbackRig::kNavPeriodUs) {
    EXPECT_EQ(rig.exchange(t_us), 1) << "one ESC command per navigation state at t = " << t_us;
    const TrajectoryPoint<double> ref = sim::desired_trajectory(kind, t_us * 1e-6);
    out.run.samples.push_back({t_us * 1e-6, rig.vehicle().nav(), ref, 0, 0, 0, rig.vehicle().wrench(), 0});
    rig.advance();
  }
  out.fc = rig.fc().controller().counters();
  out.escs_seen = rig.fc().controller().escs().seen_mask();
  return out;
}

// The largest |error over the bus - error in process| per axis, over the whole run and after 100 s.
struct ErrorGap {
  double worst[3] = {0, 0, 0}, after_100s[3] = {0, 0, 0};
};
ErrorGap gap_to_in_process(const BusRun& bus, ScenarioKind kind, double duration) {
  sim::RunConfig cfg;
  cfg.scenario = kind;
  cfg.actuators = sim::ActuatorKind::Thrusters;
  cfg.dt_s = 0.001;
  cfg.duration_s = duration;
  const sim::RunResult ref = sim::run_closed_loop(cfg, sim::SimParams{});
  EXPECT_EQ(bus.run.samples.size(), ref.samples.size());
  ErrorGap g;
  for (size_t k = 0; k < ref.samples.size() && k < bus.run.samples.size(); ++k) {
    const auto& a = bus.run.samples[k];
    const auto& b = ref.samples[k];
    EXPECT_NEAR(a.t_s, b.t_s, 1e-9);
    const double ea[3] = {a.nav.xi - a.ref.pos[0], a.nav.eta - a.ref.pos[1], a.nav.zeta - a.ref.pos[2]};
    const double eb[3] = {b.nav.xi - b.ref.pos[0], b.nav.eta - b.ref.pos[1], b.nav.zeta - b.ref.pos[2]};
    for (int i = 0; i < 3; ++i) {
      g.worst[i] = std::max(g.worst[i], std::fabs(ea[i] - eb[i]));
      if (a.t_s >= 100.0) g.after_100s[i] = std::max(g.after_100s[i], std::fabs(ea[i] - eb[i]));
    }
  }
  std::printf("largest |e_bus - e_inproc|: xi %.3g m, eta %.3g m, zeta %.3g m; after 100 s %.3g, %.3g, %.3g m\n",
              g.worst[0], g.worst[1], g.worst[2], g.after_100s[0], g.after_100s[1], g.after_100s[2]);
  return g;
}

TEST(BusInTheLoop, HelixOverTheBusTracksLikeTheInProcessRun) {
  const double duration = 200.0;
  const BusRun bus = fly_over_bus(ScenarioKind::Helix, duration);
  const ErrorGap g = gap_to_in_process(bus, ScenarioKind::Helix, duration);
  EXPECT_EQ(bus.fc.total_rejected(), 0u);
  EXPECT_EQ(bus.fc.failsafe_entries, 0u);
  // The plant's ESCs, with their lag, always agree with the commands (no false ESC failsafe).
  EXPECT_EQ(bus.escs_seen, 0xF);
  EXPECT_EQ(bus.fc.esc_failsafe_entries, 0u);
  // float app and float32 bus against the double in-process run (hil.helix_lockstep's tolerances).
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(g.worst[i], 0.05) << i;
    EXPECT_LT(g.after_100s[i], 0.001) << i;
  }
}

// The compact navigation message (1 mm, 0.1 mrad, 1 mm/s, 1 mrad/s) flies the helix within millimetres
// of the in-process run (measured: 3.2 mm at most, 0.8 mm after 100 s, against a steady band of
// 0.2 m), and its 24-bit stamp wraps eleven times in 200 s without a sample lost.
TEST(BusInTheLoop, HelixOnTheCompactNavigationMessage) {
  const double duration = 200.0;
  const BusRun bus = fly_over_bus(ScenarioKind::Helix, duration, sim::NavMessage::kCompact);
  const ErrorGap g = gap_to_in_process(bus, ScenarioKind::Helix, duration);
  EXPECT_EQ(bus.fc.total_rejected(), 0u);
  EXPECT_EQ(bus.fc.failsafe_entries, 0u);
  EXPECT_EQ(bus.fc.nav_accepted, 20001u) << "every state, through every wrap of the stamp";
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(g.worst[i], 0.01) << i;
    EXPECT_LT(g.after_100s[i], 0.002) << i;
  }
}

// The ESC checks judge the plant's ESCs, lag and all, in every scenario of the paper and never
// stop a good flight: the aggressive curve's fast thrust changes are the hardest case.
TEST(BusInTheLoop, NoFalseEscFailsafeInThePapersScenarios) {
  for (ScenarioKind kind : {ScenarioKind::Aggressive, ScenarioKind::Depth}) {
    const BusRun bus = fly_over_bus(kind, 200.0);
    EXPECT_EQ(bus.escs_seen, 0xF) << sim::scenario_name(kind);
    EXPECT_EQ(bus.fc.failsafe_entries, 0u) << sim::scenario_name(kind);
  }
}

// Armed into track-setpoint 10 m down and no setpoint ever comes (the operator's link is gone):
// the position at arming is held for 30 s, then the vehicle rises at 0.25 m/s to 0.5 m below the
// surface (ζ = 0) and holds there (fc_config.hpp, SetpointLoss; README failsafe table).
TEST(BusInTheLoop, SetpointsLostForLongTheVehicleSurfaces) {
  NavState<double> start{};
  start.zeta = -10.0;
  testing::LoopbackRig rig(ScenarioKind::Depth, dronecan::ArmCommand::kModeTrackSetpoint, start);
  double zeta_at[4] = {0, 0, 0, 0};  // at 29 s, 50 s, 80 s, 120 s
  const uint64_t marks[4] = {29'000'000, 50'000'000, 80'000'000, 120'000'000};
  double highest = -1e9;
  for (uint64_t t_us = 0; t_us <= marks[3]; t_us += testing::LoopbackRig::kNavPeriodUs) {
    EXPECT_EQ(rig.exchange(t_us), 1);
    for (int i = 0; i < 4; ++i)
      if (t_us == marks[i]) zeta_at[i] = rig.vehicle().nav().zeta;
    highest = std::max(highest, rig.vehicle().nav().zeta);
    rig.advance();
  }
  std::printf("zeta at 29 s %.3f m, 50 s %.3f m, 80 s %.3f m, 120 s %.3f m; highest %.3f m\n", zeta_at[0], zeta_at[1],
              zeta_at[2], zeta_at[3], highest);
  EXPECT_NEAR(zeta_at[0], -10.0, 0.05) << "held where it was armed";
  EXPECT_NEAR(zeta_at[1], -10.0 + 0.25 * 20.0, 0.3) << "rising at 0.25 m/s from 30 s";
  EXPECT_NEAR(zeta_at[2], -0.5, 0.1) << "arrived (at 68 s)";
  EXPECT_NEAR(zeta_at[3], -0.5, 0.02) << "and holds there";
  EXPECT_LT(highest, -0.3) << "it does not break the surface";
  EXPECT_EQ(rig.fc().controller().mode(), fw::FlightMode::TrackSetpoint);
  EXPECT_TRUE(rig.fc().controller().surfacing());
  EXPECT_EQ(rig.fc().controller().counters().surfacing_entries, 1u);
  EXPECT_EQ(rig.fc().controller().counters().failsafe_entries, 0u);
}

// A flight controller that goes silent mid-flight (the review's case: stopped 5 s into the helix)
// leaves no thrust on: the plant's ESCs time out 50 ms after the last command and the motors spin
// down, as real DroneCAN ESCs do. With commands held for ever the vehicle climbed 8 m in 30 s.
TEST(BusInTheLoop, EscsStopWhenTheFlightControllerGoesSilent) {
  testing::LoopbackRig rig(ScenarioKind::Helix);
  uint64_t t_us = 0;
  for (; t_us <= 5'000'000; t_us += testing::LoopbackRig::kNavPeriodUs) {
    ASSERT_EQ(rig.exchange(t_us), 1);
    rig.advance();
  }
  const sim::Thrusters& th = rig.vehicle().thrusters();
  ASSERT_TRUE(th.command_live());
  bool running = false;
  for (int i = 0; i < 4; ++i) running = running || th.raw_command(i) != 0;
  ASSERT_TRUE(running) << "the helix needs thrust at 5 s";
  const double zeta_at_stop = rig.vehicle().nav().zeta;
  const uint64_t last_command_us = t_us - testing::LoopbackRig::kNavPeriodUs;
  for (; t_us <= 35'000'000; t_us += testing::LoopbackRig::kNavPeriodUs) {
    ASSERT_EQ(rig.exchange_without_fc(t_us), 0);
    const uint64_t silent_us = t_us - last_command_us;  // the last command was applied at last_command_us
    if (silent_us <= 40'000) {
      EXPECT_TRUE(th.command_live()) << "stopped early, " << silent_us << " us after";
    }
    if (silent_us >= 60'000) {
      ASSERT_FALSE(th.command_live()) << silent_us << " us after the last command";
      for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(th.raw_command(i), 0);
      }
    }
    rig.advance();
  }
  EXPECT_EQ(th.command_timeouts(), 1u);
  const Wrench<double> w = rig.vehicle().wrench();
  EXPECT_LT(std::fabs(w.U1), 1e-6);
  EXPECT_LT(std::fabs(w.U2) + std::fabs(w.U3), 1e-6);
  const double climbed = rig.vehicle().nav().zeta - zeta_at_stop;
  std::printf("30 s after the flight controller went silent: zeta moved %.3f m\n", climbed);
  EXPECT_LT(std::fabs(climbed), 2.0);
}

}  // namespace
}  // namespace quv
