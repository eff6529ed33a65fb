#include "quv/sim/thrusters.hpp"

#include <algorithm>
#include <cmath>

namespace quv::sim {

Thrusters::Thrusters(const ThrusterParams<double>& params) : p_(params) {}

void Thrusters::command_raw(const int16_t raw[kCount]) {
  for (int i = 0; i < kCount; ++i) {
    const int c = std::clamp<int>(raw[i], -p_.raw_max, p_.raw_max);
    raw_[i] = static_cast<int16_t>(c);
    command_[i] = raw_to_omega(p_, c);
  }
}

void Thrusters::step(double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  // tau_m = 0 is an ideal motor: the speed is the command at once.
  const double decay = p_.tau_m > 0.0 ? std::exp(-dt_s / p_.tau_m) : 0.0;
  for (int i = 0; i < kCount; ++i) {
    const double w = command_[i] + (omega_[i] - command_[i]) * decay;
    omega_[i] = std::clamp(w, -p_.omega_max, p_.omega_max);
  }
}

void Thrusters::reset() {
  for (int i = 0; i < kCount; ++i) {
    raw_[i] = 0;
    command_[i] = omega_[i] = 0.0;
  }
}

PropellerWrench<double> Thrusters::forward() const { return forward_from_speed(p_, omega_); }

double Thrusters::thrust(int i) const { return thrust_from_speed(p_, omega_[i]); }

double quantisation_thrust_bound(const ThrusterParams<double>& p, double omega) {
  const double q = p.raw_step();
  const double ct = std::fabs(omega) < 0.5 * q ? std::max(p.C_T_fwd, p.C_T_rev) : thrust_coefficient(p, omega);
  return ct * (std::fabs(omega) * q + 0.25 * q * q);
}

}  // namespace quv::sim
