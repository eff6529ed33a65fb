#pragma once
// The robustness campaign (quv-sim campaign): Monte Carlo over what the paper never tried. Run i
// draws its conditions from (seed, i) alone: a wrong controller model, an ocean current, navigation
// noise and a delay; NITSMC and BSC then fly the same conditions (a paired comparison). The draws
// use hal::SeededRandom, so a campaign is the same on every platform, whatever the job count or
// the sharding.
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "quv/sim/model_draw.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {

/// What a campaign is: the runs, how each is flown, and the ranges the conditions are drawn from.
struct CampaignSettings {
  int runs = 200;
  uint64_t seed = 1;
  ScenarioKind scenario = ScenarioKind::Helix;
  double duration_s = 800.0;
  double dt_s = 0.01;
  double control_hz = 100.0;
  ActuatorKind actuators = ActuatorKind::Thrusters;
  double steady_from_s = 100.0;  // errors and chattering are judged from here on
  // Lost: diverged, or a max |error| on some axis above this. A current of 0.3 m/s alone puts the
  // paper's law 8-10 m off the curve (docs/parameters.md, "The current"): far, but kept.
  double lost_above_m = 20.0;
  // The ranges: each drawn uniformly in [0, max] or [1 - spread, 1 + spread].
  double model_spread = 0.20;
  double weight_spread = 0.02;
  double current_max_m_s = 0.30;       // mean, horizontal, in a direction drawn in [0, 2 pi)
  double nav_position_max_m = 0.01;    // white-noise standard deviations
  double nav_attitude_max_rad = 0.002;
  double nav_velocity_max_m_s = 0.01;
  double nav_rate_max_rad_s = 0.002;
  double nav_bias_max_m = 0.05;        // settled standard deviation of the wandering bias (60 s)
  double delay_max_s = 0.05;           // navigation delay (rounded to whole control periods)
  // Free yaw (off: ψ = r = 0 as in the paper). With it each run also draws the four propellers'
  // reaction-torque factors in [1 - C_Q_spread, 1 + C_Q_spread], after every other draw.
  bool yaw_free = false;
  double C_Q_spread = 0.10;
};

/// The conditions of one run.
struct RunConditions {
  uint64_t seed;  // of this run: everything below, and the navigation noise's sequence
  ModelMismatch model;
  double current_speed_m_s, current_direction_rad;
  double nav_position_m, nav_attitude_rad, nav_velocity_m_s, nav_rate_rad_s, nav_bias_m;
  double delay_s;
  std::array<double, 4> C_Q_factor;  // all 1 unless the yaw is free
  bool yaw_free;
};

/// Run i's seed: a function of (seed, i) only, below 2^53.
uint64_t run_seed(uint64_t campaign_seed, int index);
RunConditions draw_conditions(const CampaignSettings& s, int index);
/// `base` (the plant, the controller, its gains) with run c's conditions on it: they replace the
/// controller's model, the current's mean and the navigation's noise, bias, delay and seed; the
/// rest of `base` (a varying current, outliers, the bias's time constant) stays as --params gave it.
SimParams apply_conditions(const SimParams& base, const RunConditions& c);
RunConfig run_config(const CampaignSettings& s, ControllerKind k);

/// What one controller did in one run.
struct ControllerOutcome {
  std::array<double, 3> max_abs_error_m;   // ξ, η, ζ after steady_from_s (NaN: it diverged before)
  std::array<double, 3> peak_abs_U;        // whole run
  std::array<double, 3> chattering;        // mean |ΔU| per control step after steady_from_s
  double diverged_at_s;                    // -1: never
  unsigned rejected_steps;
  double psi_abs_max_rad;  // whole run (0 when yaw is held)
  bool lost;
};
inline constexpr ControllerKind kCampaignControllers[2] = {ControllerKind::Nitsmc, ControllerKind::Bsc};

ControllerOutcome fly(const CampaignSettings& s, const SimParams& params, ControllerKind k);

struct CampaignRun {
  int index;
  RunConditions conditions;
  std::array<ControllerOutcome, 2> outcome;  // kCampaignControllers order
};

/// Called (from any thread, one at a time) after each flight with flights done and in all.
using CampaignProgress = std::function<void(int done, int total)>;

/// The runs of shard k of n (index % n == k - 1; 1/1 for all), on `jobs` threads, in index order.
std::vector<CampaignRun> run_campaign(const CampaignSettings& s, const SimParams& base, int shard_k, int shard_n,
                                      int jobs, const CampaignProgress& progress = {});

}  // namespace quv::sim
