#pragma once
// The plant's four ESC + motor + propeller units. Each ESC takes the RawCommand integer it would
// receive on the bus (so the command is already quantised to the int14 resolution), treats it as
// a speed setpoint raw/raw_max * omega_max, and the motor follows it with a first-order lag of
// time constant tau_m, discretised exactly for a command held over the step:
//   Ω(t + dt) = Ω_cmd + (Ω(t) − Ω_cmd) e^(−dt/τ_m),
// clamped to ±omega_max. Thrust T_i = C_T Ω|Ω| (C_T_rev in reverse) and the wrench come from the
// same forward map and geometry as the allocation (quv/control/allocation.hpp).
//
// Like a real DroneCAN ESC, each stops when its commands stop: no RawCommand for more than the
// command timeout (AP_Periph's 50 ms) sets its command to zero, and the motor spins down along the
// same lag, until the next command. A flight controller that goes silent leaves no thrust on.
#include <cstdint>

#include "quv/control/allocation.hpp"
#include "quv/control/state.hpp"
#include "quv/control/thruster_params.hpp"

namespace quv::sim {

/// AP_Periph's ESC command timeout, s.
inline constexpr double kEscCommandTimeout_s = 0.05;
/// A command timeout of zero: the commands are held forever (for studying the motor lag alone).
inline constexpr double kNoCommandTimeout = 0.0;

/// A motor that no longer does what its ESC is told (fault injection, tests/faults).
enum class MotorFault : uint8_t {
  kNone,
  kStopped,  // lost power or its ESC: spins down on its lag and stays at rest
  kStuck,    // holds a speed whatever the command (a seized controller, a fouled propeller)
};

class Thrusters {
 public:
  static constexpr int kCount = 4;

  /// command_timeout_s > 0: the ESCs stop after that long without a command; 0: never.
  explicit Thrusters(const ThrusterParams<double>& params, double command_timeout_s = kEscCommandTimeout_s);

  /// New ESC commands (held until the next call). Values beyond ±raw_max are clamped, as an ESC
  /// would (the int14 end −8192 means −omega_max).
  void command_raw(const int16_t raw[kCount]);
  /// Advances the motor speeds by dt_s (ignored unless finite and positive). A command timeout
  /// inside the step takes effect at its instant: the motors follow the command up to it and zero
  /// after it.
  void step(double dt_s);
  /// Speeds and commands back to zero (motor faults stay).
  void reset();
  /// From now on motor i ignores its commands: kStopped spins it down, kStuck holds it at
  /// stuck_speed (rad/s, clamped to ±omega_max); kNone lets it follow them again.
  void set_motor_fault(int i, MotorFault f, double stuck_speed = 0.0);
  MotorFault motor_fault(int i) const { return fault_[i]; }

  /// U1, U2, U3 of the current speeds.
  Wrench<double> wrench() const { return forward().U; }
  /// Yaw moment of the current speeds, with each propeller's own torque coefficient (the plant
  /// feels it when its yaw is free).
  double yaw_moment() const { return forward().N; }
  PropellerWrench<double> forward() const;
  /// Propeller i's reaction torque is factor[i] times the nominal C_Q Ω|Ω| from now on (a real
  /// set of four never matches exactly; all 1 by default, the allocation's model).
  void set_torque_factors(const double factor[kCount]);
  double torque_factor(int i) const { return torque_factor_[i]; }

  double speed(int i) const { return omega_[i]; }             // rad/s
  double commanded_speed(int i) const { return command_[i]; }  // rad/s, after quantisation
  int16_t raw_command(int i) const { return raw_[i]; }
  double thrust(int i) const;                                  // N
  const ThrusterParams<double>& params() const { return p_; }
  double command_timeout_s() const { return timeout_s_; }
  /// True from a command until the commands stop for longer than the timeout (false before the
  /// first command).
  bool command_live() const { return live_; }
  /// How many times live commands stopped for longer than the timeout.
  uint32_t command_timeouts() const { return timeouts_; }

 private:
  void follow(double dt_s);  // the motor lag toward the held commands

  ThrusterParams<double> p_;
  double timeout_s_;
  double since_command_s_ = 0.0;
  bool live_ = false;
  uint32_t timeouts_ = 0;
  int16_t raw_[kCount]{};
  double command_[kCount]{};
  double omega_[kCount]{};
  MotorFault fault_[kCount]{};
  double stuck_[kCount]{};
  double torque_factor_[kCount] = {1.0, 1.0, 1.0, 1.0};
  bool torque_matched_ = true;  // all factors 1: forward() is the allocation's map itself
};

/// Worst-case |ΔT| of one propeller at speed omega when its command is off by at most half a
/// RawCommand step q/2: C_T (|Ω| q + q²/4), with C_T of the side the speed can reach.
double quantisation_thrust_bound(const ThrusterParams<double>& p, double omega);

}  // namespace quv::sim
