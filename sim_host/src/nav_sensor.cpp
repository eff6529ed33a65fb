#include "quv/sim/nav_sensor.hpp"

#include <cmath>

namespace quv::sim {

bool any_nav_noise(const NavNoise& n) {
  return n.position_m > 0 || n.attitude_rad > 0 || n.velocity_m_s > 0 || n.rate_rad_s > 0 || n.outlier_probability > 0;
}

NavState<double> add_nav_noise(const NavState<double>& x, const NavNoise& n, hal::SeededRandom& r) {
  NavState<double> y = x;
  y.xi += n.position_m * r.normal();
  y.eta += n.position_m * r.normal();
  y.zeta += n.position_m * r.normal();
  y.phi += n.attitude_rad * r.normal();
  y.theta += n.attitude_rad * r.normal();
  y.u += n.velocity_m_s * r.normal();
  y.v += n.velocity_m_s * r.normal();
  y.w += n.velocity_m_s * r.normal();
  y.p += n.rate_rad_s * r.normal();
  y.q += n.rate_rad_s * r.normal();
  const bool outlier = r.uniform() < n.outlier_probability;
  const double s[3] = {r.uniform() < 0.5 ? -1.0 : 1.0, r.uniform() < 0.5 ? -1.0 : 1.0, r.uniform() < 0.5 ? -1.0 : 1.0};
  if (outlier) {
    y.xi += s[0] * n.outlier_m;
    y.eta += s[1] * n.outlier_m;
    y.zeta += s[2] * n.outlier_m;
  }
  return y;
}

// The bias: b_{k+1} = a b_k + σ sqrt(1 − a²) n_k with a = exp(−T/τ), whose stationary standard
// deviation is σ and whose autocorrelation falls as exp(−lag/τ). It starts at zero (a system
// that has just had its fix), and draws from a stream of its own, so that turning it on does not
// change the white noise's sequence.
NavSensor::NavSensor(const NavSensorParams& p, double sample_period_s)
    : p_(p),
      delay_samples_(static_cast<int>(std::lround(p.delay_s / sample_period_s))),
      bias_decay_(std::exp(-sample_period_s / p.bias_time_constant_s)),
      bias_drive_(p.bias_position_m * std::sqrt(1.0 - bias_decay_ * bias_decay_)),
      noise_random_(p.noise.seed),
      bias_random_(p.noise.seed ^ 0xB1A5B1A5B1A5B1A5ull) {}

NavState<double> NavSensor::measure(const NavState<double>& truth) {
  if (p_.perfect()) return truth;  // the paper's runs: no history to keep, every control step
  history_.push_back(truth);
  while (static_cast<int>(history_.size()) > delay_samples_ + 1) history_.pop_front();
  NavState<double> y = history_.front();
  if (p_.bias_position_m > 0) {
    for (double& b : bias_) b = bias_decay_ * b + bias_drive_ * bias_random_.normal();
    y.xi += bias_[0];
    y.eta += bias_[1];
    y.zeta += bias_[2];
  }
  return any_nav_noise(p_.noise) ? add_nav_noise(y, p_.noise, noise_random_) : y;
}

}  // namespace quv::sim
