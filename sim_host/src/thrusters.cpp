#include "quv/sim/thrusters.hpp"

#include <algorithm>
#include <cmath>

namespace quv::sim {

Thrusters::Thrusters(const ThrusterParams<double>& params, double command_timeout_s)
    : p_(params), timeout_s_(command_timeout_s > 0.0 && std::isfinite(command_timeout_s) ? command_timeout_s : 0.0) {}

void Thrusters::command_raw(const int16_t raw[kCount]) {
  for (int i = 0; i < kCount; ++i) {
    const int c = std::clamp<int>(raw[i], -p_.raw_max, p_.raw_max);
    raw_[i] = static_cast<int16_t>(c);
    command_[i] = raw_to_omega(p_, c);
  }
  since_command_s_ = 0.0;
  live_ = true;
}

void Thrusters::step(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  const double left = timeout_s_ - since_command_s_;  // until the timeout
  since_command_s_ += dt_s;
  if (timeout_s_ == 0.0 || !live_ || dt_s <= left) {
    follow(dt_s);
    return;
  }
  const double before = left > 0.0 ? left : 0.0;
  follow(before);
  for (int i = 0; i < kCount; ++i) {
    raw_[i] = 0;
    command_[i] = 0.0;
  }
  live_ = false;
  ++timeouts_;
  follow(dt_s - before);
}

void Thrusters::follow(double dt_s) {
  if (!(dt_s > 0.0)) return;
  // tau_m = 0 is an ideal motor: the speed is the command at once.
  const double decay = p_.tau_m > 0.0 ? std::exp(-dt_s / p_.tau_m) : 0.0;
  for (int i = 0; i < kCount; ++i) {
    const double target = fault_[i] == MotorFault::kStopped ? 0.0 : command_[i];
    const double w = fault_[i] == MotorFault::kStuck ? stuck_[i] : target + (omega_[i] - target) * decay;
    omega_[i] = std::clamp(w, -p_.omega_max, p_.omega_max);
  }
}

void Thrusters::set_motor_fault(int i, MotorFault f, double stuck_speed) {
  if (i < 0 || i >= kCount) return;
  fault_[i] = f;
  stuck_[i] = std::isfinite(stuck_speed) ? std::clamp(stuck_speed, -p_.omega_max, p_.omega_max) : 0.0;
  if (f == MotorFault::kStuck) omega_[i] = stuck_[i];
}

void Thrusters::reset() {
  for (int i = 0; i < kCount; ++i) {
    raw_[i] = 0;
    command_[i] = omega_[i] = 0.0;
  }
  since_command_s_ = 0.0;
  live_ = false;
}

PropellerWrench<double> Thrusters::forward() const {
  PropellerWrench<double> w = forward_from_speed(p_, omega_);
  if (torque_matched_) return w;
  double n = 0.0;  // N = C_Q Σ σ_i k_i Ω_i|Ω_i|
  for (int i = 0; i < kCount; ++i) n += kPropYawSign[i] * torque_factor_[i] * omega_[i] * std::fabs(omega_[i]);
  w.N = p_.C_Q * n;
  return w;
}

void Thrusters::set_torque_factors(const double factor[kCount]) {
  torque_matched_ = true;
  for (int i = 0; i < kCount; ++i) {
    torque_factor_[i] = factor[i];
    if (factor[i] != 1.0) torque_matched_ = false;
  }
}

double Thrusters::thrust(int i) const { return thrust_from_speed(p_, omega_[i]); }

double quantisation_thrust_bound(const ThrusterParams<double>& p, double omega) {
  const double q = p.raw_step();
  const double ct = std::fabs(omega) < 0.5 * q ? std::max(p.C_T_fwd, p.C_T_rev) : thrust_coefficient(p, omega);
  return ct * (std::fabs(omega) * q + 0.25 * q * q);
}

}  // namespace quv::sim
