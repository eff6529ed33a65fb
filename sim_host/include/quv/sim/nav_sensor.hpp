#pragma once
// What the navigation system tells the controller, as opposed to the truth: white noise on every
// field, outliers (a sample whose position jumps), a slowly wandering position bias (a first-order
// Gauss-Markov process, as an INS drifts between DVL or USBL fixes), and a delay of whole sample
// periods. quv-sim's runs take it from the parameter file ("navigation"; none by default, so the
// paper's runs see the truth); quv-plant's fault injection uses the same white noise and outliers.
// Seeded: one seed, one sequence, on every platform (hal::SeededRandom).
#include <cstdint>
#include <deque>

#include "quv/control/state.hpp"
#include "quv/hal/seeded_random.hpp"

namespace quv::sim {

/// White noise of these standard deviations, and outliers: with outlier_probability a sample's
/// position jumps by outlier_m on every axis (the sign drawn per axis).
struct NavNoise {
  double position_m = 0.0;
  double attitude_rad = 0.0;
  double velocity_m_s = 0.0;
  double rate_rad_s = 0.0;
  double outlier_probability = 0.0;
  double outlier_m = 0.0;
  uint64_t seed = 1;
};
bool any_nav_noise(const NavNoise& n);
/// x with one sample of the noise. The draws are the same in number for every sample, so a seed
/// gives one sequence whatever the values.
NavState<double> add_nav_noise(const NavState<double>& x, const NavNoise& n, hal::SeededRandom& r);

struct NavSensorParams {
  NavNoise noise;
  double bias_position_m = 0.0;        // the bias's standard deviation once settled, per axis
  double bias_time_constant_s = 60.0;  // how slowly it wanders (> 0)
  double delay_s = 0.0;                // the state given is this old: the nearest whole number of periods
  bool perfect() const { return !any_nav_noise(noise) && bias_position_m == 0.0 && delay_s == 0.0; }
};

class NavSensor {
 public:
  /// One measure() per sample_period_s.
  NavSensor(const NavSensorParams& p, double sample_period_s);
  /// What the navigation system reports now, of the vehicle whose true state is `truth`. Before
  /// the delay has filled, the oldest state there is (the first one).
  NavState<double> measure(const NavState<double>& truth);
  /// The delay in samples.
  int delay_samples() const { return delay_samples_; }

 private:
  NavSensorParams p_;
  int delay_samples_;
  double bias_decay_, bias_drive_;  // b' = decay b + drive n, n ~ N(0, 1)
  double bias_[3] = {0.0, 0.0, 0.0};
  hal::SeededRandom noise_random_, bias_random_;
  std::deque<NavState<double>> history_;
};

}  // namespace quv::sim
