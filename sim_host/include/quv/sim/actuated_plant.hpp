#pragma once
// The plant with its actuators: either ideal (U1..U3 act directly, clipped to a limit, as in the
// paper) or the four thrusters (ESC command -> motor lag -> thrust). One place that says how a
// command becomes a wrench over a plant step, shared by the in-process runner and the plant node,
// so that the two are the same simulation.
#include <cstdint>
#include <string>

#include "quv/control/thruster_params.hpp"
#include "quv/sim/plant.hpp"
#include "quv/sim/thrusters.hpp"

namespace quv::sim {

enum class ActuatorKind { Ideal, Thrusters };
const char* actuator_name(ActuatorKind k);
bool parse_actuators(const std::string& name, ActuatorKind& out);

class ActuatedPlant {
 public:
  /// esc_command_timeout_s: the thrusters' ESCs stop after that long without a command (0: never).
  ActuatedPlant(const Plant& plant, ActuatorKind kind, const Wrench<double>& ideal_limit,
                const ThrusterParams<double>& thrusters, const NavState<double>& x0,
                double esc_command_timeout_s = kEscCommandTimeout_s);

  /// Ideal actuators: the wrench to apply, clipped to the limit (ignored with thrusters). Returns
  /// the channels the limit cut, for the law's anti-windup (none with thrusters).
  SaturationSides command_wrench(const Wrench<double>& U);
  /// Ideal actuators: the yaw moment to apply, N m (an ideal fourth channel; ignored with
  /// thrusters, whose yaw comes from their speeds). Only a plant with free yaw feels it.
  void command_yaw(double N) { ideal_yaw_ = N; }
  /// Thrusters: the ESC RawCommand per propeller (ignored with ideal actuators).
  void command_raw(const int16_t raw[4]);
  /// Thrusters: propeller i's reaction torque is factor[i] times the nominal one.
  void set_torque_factors(const double factor[4]) { thrusters_.set_torque_factors(factor); }
  /// Advances by dt_s: the plant sees the wrench of the actuators at the start of the step
  /// (held over it, RK4), then the motors follow their commands for the same dt_s.
  void step(double dt_s);

  /// What the actuators produce now.
  Wrench<double> wrench() const;
  /// The yaw moment they produce now, N m (the thrusters' reaction torques, or the ideal one).
  double yaw_moment() const;
  NavState<double> nav() const { return state_.nav(); }
  const PlantState& state() const { return state_; }
  const Thrusters& thrusters() const { return thrusters_; }
  /// Fault injection: motor i stops or sticks (Thrusters::set_motor_fault).
  void set_motor_fault(int i, MotorFault f, double stuck_speed = 0.0) { thrusters_.set_motor_fault(i, f, stuck_speed); }
  /// The sea's current from now on (ocean_current.hpp; still water until set). Its time is the
  /// plant's: the sum of the steps taken. Held over each step (it varies over minutes).
  void set_current(const OceanCurrentParams& c) { current_ = c; }
  double time_s() const { return time_s_; }
  ActuatorKind kind() const { return kind_; }

 private:
  const Plant& plant_;
  ActuatorKind kind_;
  Wrench<double> limit_;
  Wrench<double> ideal_{0, 0, 0};
  double ideal_yaw_ = 0.0;
  Thrusters thrusters_;
  PlantState state_;
  OceanCurrentParams current_{};
  double time_s_ = 0.0;
};

}  // namespace quv::sim
