// The flight-controller app and the plant node on an in-process loopback bus, stepped in
// lockstep by hand: the same messages, codec, app and plant code as host-in-the-loop over
// SocketCAN, without processes or a kernel. Compared with the in-process simulation.
#include <gtest/gtest.h>

#include <cmath>

#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/hal/dronecan_node.hpp"
#include "quv/hal/loopback_bus.hpp"
#include "quv/sim/metrics.hpp"
#include "quv/sim/plant_node.hpp"
#include "quv/sim/simulation.hpp"

namespace quv {
namespace {

using sim::ScenarioKind;

struct BusRun {
  sim::RunResult run;
  fw::FcCounters fc;
};

// Flies `kind` for duration_s over the loopback bus with a 100 Hz navigation state and 1 ms plant steps.
BusRun fly_over_bus(ScenarioKind kind, double duration_s) {
  hal::LoopbackBus bus;
  hal::LoopbackPort &fc_port = bus.attach(), &plant_port = bus.attach(), &cmd_port = bus.attach();
  fw::FcNode fc(fc_port, fw::default_fc_config());
  const sim::SimParams params;
  const sim::Plant plant(params.plant, true);
  sim::ActuatedPlant vehicle(plant, sim::ActuatorKind::Thrusters, params.actuator_limit, params.thrusters,
                             sim::initial_state(kind));
  sim::PlantNode plant_node(plant_port, {20, 10}, vehicle);
  hal::DronecanNode cmd(cmd_port, 100);

  // At t = 0: a navigation state, the trajectory, the arm command.
  plant_node.publish_nav(0);
  dronecan::TrajectoryCommand start;
  start.kind = static_cast<uint8_t>(kind);
  cmd.publish(start, 6);
  dronecan::ArmCommand arm;
  arm.target_node_id = 10;
  arm.mode = dronecan::ArmCommand::kModeTrackBuiltin;
  cmd.publish(arm, 6);
  fc.poll(0);
  EXPECT_EQ(fc.controller().mode(), fw::FlightMode::TrackBuiltin);

  BusRun out;
  const uint64_t period_us = 10000;
  for (uint64_t t_us = 0; t_us <= uint64_t(duration_s * 1e6); t_us += period_us) {
    if (t_us > 0) plant_node.publish_nav(t_us);
    fc.poll(t_us);
    fc.tick(t_us);
    EXPECT_EQ(plant_node.poll(t_us), 1) << "one ESC command per navigation state at t = " << t_us;
    const TrajectoryPoint<double> ref = sim::desired_trajectory(kind, t_us * 1e-6);
    out.run.samples.push_back({t_us * 1e-6, vehicle.nav(), ref, 0, 0, 0, vehicle.wrench(), 0});
    for (int i = 0; i < 10; ++i) vehicle.step(0.001);
  }
  out.fc = fc.controller().counters();
  return out;
}

TEST(BusInTheLoop, HelixOverTheBusTracksLikeTheInProcessRun) {
  const double duration = 200.0;
  const BusRun bus = fly_over_bus(ScenarioKind::Helix, duration);
  sim::RunConfig cfg;
  cfg.scenario = ScenarioKind::Helix;
  cfg.actuators = sim::ActuatorKind::Thrusters;
  cfg.dt_s = 0.001;
  cfg.duration_s = duration;
  const sim::RunResult ref = sim::run_closed_loop(cfg, sim::SimParams{});
  ASSERT_EQ(bus.run.samples.size(), ref.samples.size());
  double worst[3] = {0, 0, 0}, worst_after_100s[3] = {0, 0, 0};
  for (size_t k = 0; k < ref.samples.size(); ++k) {
    const auto& a = bus.run.samples[k];
    const auto& b = ref.samples[k];
    ASSERT_NEAR(a.t_s, b.t_s, 1e-9);
    const double ea[3] = {a.nav.xi - a.ref.pos[0], a.nav.eta - a.ref.pos[1], a.nav.zeta - a.ref.pos[2]};
    const double eb[3] = {b.nav.xi - b.ref.pos[0], b.nav.eta - b.ref.pos[1], b.nav.zeta - b.ref.pos[2]};
    for (int i = 0; i < 3; ++i) {
      worst[i] = std::max(worst[i], std::fabs(ea[i] - eb[i]));
      if (a.t_s >= 100.0) worst_after_100s[i] = std::max(worst_after_100s[i], std::fabs(ea[i] - eb[i]));
    }
  }
  std::printf("largest |e_bus - e_inproc|: xi %.3g m, eta %.3g m, zeta %.3g m; after 100 s %.3g, %.3g, %.3g m\n",
              worst[0], worst[1], worst[2], worst_after_100s[0], worst_after_100s[1], worst_after_100s[2]);
  EXPECT_EQ(bus.fc.total_rejected(), 0u);
  EXPECT_EQ(bus.fc.failsafe_entries, 0u);
  // float app and float32 bus against the double in-process run (hil.helix_lockstep's tolerances).
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(worst[i], 0.05) << i;
    EXPECT_LT(worst_after_100s[i], 0.001) << i;
  }
}

}  // namespace
}  // namespace quv
