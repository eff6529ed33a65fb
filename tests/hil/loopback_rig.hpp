#pragma once
// The flight controller, the plant node and a commander on one in-process loopback bus, started
// into a built-in trajectory at t = 0, and stepped in lockstep by hand: what host-in-the-loop does
// over SocketCAN, without processes or a kernel. Shared by test_bus_in_the_loop, the fault tests
// (tests/faults) and quv-bench. The links into the flight controller and into the plant pass
// through fault-injecting ports, which pass everything until faults are set.
#include <cstdint>

#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/hal/dronecan_node.hpp"
#include "quv/hal/fault_injection_port.hpp"
#include "quv/hal/loopback_bus.hpp"
#include "quv/hal/posix_time.hpp"
#include "quv/sim/plant_node.hpp"
#include "quv/sim/scenario.hpp"
#include "quv/sim/sim_params.hpp"

namespace quv::testing {

class LoopbackRig {
 public:
  static constexpr uint64_t kNavPeriodUs = 10000;  // 100 Hz
  static constexpr int kPlantStepsPerNav = 10;    // 1 ms plant steps
  static constexpr uint64_t kEscStatusPeriodUs = 100000;  // 10 Hz per ESC, as quv-plant
  static constexpr uint8_t kFcNode = 10, kPlantNode = 20, kCommanderNode = 100, kFloodNode = 77;

  /// Started in `kind`'s initial state, armed into its built-in trajectory, or (with
  /// kModeTrackSetpoint) into setpoint tracking with no setpoints sent.
  explicit LoopbackRig(sim::ScenarioKind kind, uint8_t arm_mode = dronecan::ArmCommand::kModeTrackBuiltin)
      : LoopbackRig(kind, arm_mode, sim::initial_state(kind)) {}
  LoopbackRig(sim::ScenarioKind kind, uint8_t arm_mode, const NavState<double>& start_state,
              sim::NavMessage nav_message = sim::NavMessage::kFull)
      : fc_port_(bus_.attach()),
        plant_port_(bus_.attach()),
        cmd_port_(bus_.attach()),
        flood_port_(bus_.attach()),
        fc_link_(fc_port_, clock_, {}),
        plant_link_(plant_port_, clock_, {}),
        fc_(fc_link_, fw::default_fc_config()),
        plant_(params_.plant, true),
        vehicle_(plant_, sim::ActuatorKind::Thrusters, params_.actuator_limit, params_.thrusters,
                 start_state),
        plant_node_(plant_link_, {kPlantNode, kFcNode, nav_message}, vehicle_),
        cmd_(cmd_port_, kCommanderNode) {
    // At t = 0: a navigation state, the trajectory, the arm command.
    plant_node_.publish_nav(0);
    dronecan::TrajectoryCommand start;
    start.kind = static_cast<uint8_t>(kind);
    cmd_.publish(start, 6);
    dronecan::ArmCommand arm;
    arm.target_node_id = kFcNode;
    arm.mode = arm_mode;
    cmd_.publish(arm, 6);
    fc_.poll(0);
  }

  /// One navigation period at t_us: the state goes out (at t = 0 it already has), with the ESC
  /// Status every 100 ms, the FC answers, the plant applies the answer. Returns the ESC commands
  /// the plant applied (1 when all is well). Call advance() after it to integrate the period.
  int exchange(uint64_t t_us) {
    clock_.set(t_us);
    if (t_us > 0) plant_node_.publish_nav(t_us);
    if (t_us % kEscStatusPeriodUs == 0) plant_node_.publish_esc_status();
    flood();
    fc_.poll(t_us);
    fc_.tick(t_us);
    return plant_node_.poll(t_us);
  }
  /// The same period with the flight controller silent (stopped, crashed, cut off the bus): the
  /// state goes out and nothing answers. Returns the ESC commands the plant applied (0).
  int exchange_without_fc(uint64_t t_us) {
    clock_.set(t_us);
    plant_node_.publish_nav(t_us);
    return plant_node_.poll(t_us);
  }
  void advance() {
    for (int i = 0; i < kPlantStepsPerNav; ++i) vehicle_.step(0.001);
  }

  // Fault injection.
  /// Faults on what the flight controller hears (navigation, ESC Status, commands) ...
  void set_fc_link_faults(const hal::LinkFaults& f) { fc_link_.set_faults(f); }
  /// ... and on what the plant hears (the ESC commands).
  void set_plant_link_faults(const hal::LinkFaults& f) { plant_link_.set_faults(f); }
  /// A node that sends `frames_per_period` lowest-priority single frames of a type nobody uses
  /// every period, as much as a 1 Mbit/s bus has left beside the flight's traffic.
  void set_flood(int frames_per_period) { flood_per_period_ = frames_per_period; }
  sim::PlantNode& plant_node() { return plant_node_; }
  /// Another node's port on the bus (a DroneCAN tool, in a test).
  hal::LoopbackPort& attach_port() { return bus_.attach(); }
  /// A command from the commander node, taken at the next exchange.
  void command(const dronecan::ArmCommand& c) { cmd_.publish(c, 6); }
  sim::ActuatedPlant& vehicle_for_faults() { return vehicle_; }

  const fw::FcNode& fc() const { return fc_; }
  const sim::ActuatedPlant& vehicle() const { return vehicle_; }
  const sim::PlantNode& plant() const { return plant_node_; }
  const hal::FaultInjectionPort& fc_link() const { return fc_link_; }
  const hal::FaultInjectionPort& plant_link() const { return plant_link_; }

 private:
  void flood() {
    for (int i = 0; i < flood_per_period_; ++i) {
      hal::CanFrame f;
      f.id = dronecan::make_message_can_id(dronecan::kPriorityLowest, 1999, kFloodNode);
      f.len = 8;
      for (int b = 0; b < 7; ++b) f.data[b] = uint8_t(0x5A ^ (i + b));
      f.data[7] = uint8_t(0xC0 | (flood_tid_++ & 31u));
      flood_port_.send(f);
    }
  }

  hal::LoopbackBus bus_;
  hal::LoopbackPort &fc_port_, &plant_port_, &cmd_port_, &flood_port_;
  hal::SimulatedClock clock_;
  hal::FaultInjectionPort fc_link_, plant_link_;
  fw::FcNode fc_;
  const sim::SimParams params_;
  const sim::Plant plant_;
  sim::ActuatedPlant vehicle_;
  sim::PlantNode plant_node_;
  hal::DronecanNode cmd_;
  int flood_per_period_ = 0;
  uint8_t flood_tid_ = 0;
};

}  // namespace quv::testing
