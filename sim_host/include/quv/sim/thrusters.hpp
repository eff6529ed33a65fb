#pragma once
// The plant's four ESC + motor + propeller units. Each ESC takes the RawCommand integer it would
// receive on the bus (so the command is already quantised to the int14 resolution), treats it as
// a speed setpoint raw/raw_max * omega_max, and the motor follows it with a first-order lag of
// time constant tau_m, discretised exactly for a command held over the step:
//   Ω(t + dt) = Ω_cmd + (Ω(t) − Ω_cmd) e^(−dt/τ_m),
// clamped to ±omega_max. Thrust T_i = C_T Ω|Ω| (C_T_rev in reverse) and the wrench come from the
// same forward map and geometry as the allocation (quv/control/allocation.hpp).
#include <cstdint>

#include "quv/control/allocation.hpp"
#include "quv/control/state.hpp"
#include "quv/control/thruster_params.hpp"

namespace quv::sim {

class Thrusters {
 public:
  static constexpr int kCount = 4;

  explicit Thrusters(const ThrusterParams<double>& params);

  /// New ESC commands (held until the next call). Values beyond ±raw_max are clamped, as an ESC
  /// would (the int14 end −8192 means −omega_max).
  void command_raw(const int16_t raw[kCount]);
  /// Advances the motor speeds by dt_s (ignored unless finite and positive).
  void step(double dt_s);
  /// Speeds and commands back to zero.
  void reset();

  /// U1, U2, U3 of the current speeds.
  Wrench<double> wrench() const { return forward().U; }
  /// Yaw moment of the current speeds (the plant holds yaw, so this is for completeness).
  double yaw_moment() const { return forward().N; }
  PropellerWrench<double> forward() const;

  double speed(int i) const { return omega_[i]; }             // rad/s
  double commanded_speed(int i) const { return command_[i]; }  // rad/s, after quantisation
  int16_t raw_command(int i) const { return raw_[i]; }
  double thrust(int i) const;                                  // N
  const ThrusterParams<double>& params() const { return p_; }

 private:
  ThrusterParams<double> p_;
  int16_t raw_[kCount]{};
  double command_[kCount]{};
  double omega_[kCount]{};
};

/// Worst-case |ΔT| of one propeller at speed omega when its command is off by at most half a
/// RawCommand step q/2: C_T (|Ω| q + q²/4), with C_T of the side the speed can reach.
double quantisation_thrust_bound(const ThrusterParams<double>& p, double omega);

}  // namespace quv::sim
