#include "quv/sim/campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "quv/sim/metrics.hpp"

namespace quv::sim {

uint64_t run_seed(uint64_t campaign_seed, int index) {
  // One splitmix64 output of a state that differs per run: neighbouring runs get unrelated seeds.
  // 53 bits, so that the seed is exact in any JSON reader and in a parameter file's
  // navigation.seed (a run can be flown again alone with quv-sim run --params).
  hal::SeededRandom r(campaign_seed ^ (0xD1B54A32D192ED03ull * (static_cast<uint64_t>(index) + 1)));
  return r.next() >> 11;
}

RunConditions draw_conditions(const CampaignSettings& s, int index) {
  RunConditions c{};
  c.seed = run_seed(s.seed, index);
  hal::SeededRandom r(c.seed);
  // A fixed number of draws in a fixed order: changing a range moves no other condition.
  c.model = draw_model_mismatch(r, s.model_spread, s.weight_spread);
  c.current_speed_m_s = s.current_max_m_s * r.uniform();
  c.current_direction_rad = 6.283185307179586 * r.uniform();
  c.nav_position_m = s.nav_position_max_m * r.uniform();
  c.nav_attitude_rad = s.nav_attitude_max_rad * r.uniform();
  c.nav_velocity_m_s = s.nav_velocity_max_m_s * r.uniform();
  c.nav_rate_rad_s = s.nav_rate_max_rad_s * r.uniform();
  c.nav_bias_m = s.nav_bias_max_m * r.uniform();
  c.delay_s = s.delay_max_s * r.uniform();
  // Last, and only with free yaw: a yaw-held campaign draws exactly what it drew before.
  c.yaw_free = s.yaw_free;
  for (double& k : c.C_Q_factor) k = s.yaw_free ? 1.0 + s.C_Q_spread * (2.0 * r.uniform() - 1.0) : 1.0;
  return c;
}

SimParams apply_conditions(const SimParams& base, const RunConditions& c) {
  SimParams p = base;
  p.controller.model = apply_model_mismatch(base.controller.model, c.model);
  p.current.mean_m_s = {c.current_speed_m_s * std::cos(c.current_direction_rad),
                        c.current_speed_m_s * std::sin(c.current_direction_rad), 0.0};
  NavSensorParams& n = p.navigation;
  n.noise.position_m = c.nav_position_m;
  n.noise.attitude_rad = c.nav_attitude_rad;
  n.noise.velocity_m_s = c.nav_velocity_m_s;
  n.noise.rate_rad_s = c.nav_rate_rad_s;
  n.noise.seed = c.seed;
  n.bias_position_m = c.nav_bias_m;
  n.delay_s = c.delay_s;
  p.C_Q_mismatch = c.C_Q_factor;
  return p;
}

RunConfig run_config(const CampaignSettings& s, ControllerKind k) {
  RunConfig cfg;
  cfg.scenario = s.scenario;
  cfg.controller = k;
  cfg.duration_s = s.duration_s;
  cfg.dt_s = s.dt_s;
  cfg.control_hz = s.control_hz;
  cfg.actuators = s.actuators;
  cfg.yaw_free = s.yaw_free;
  return cfg;
}

ControllerOutcome fly(const CampaignSettings& s, const SimParams& params, ControllerKind k) {
  const RunResult run = run_closed_loop(run_config(s, k), params);
  const RunSummary sum = summarize(s.scenario, run, s.steady_from_s);
  ControllerOutcome o{};
  o.diverged_at_s = run.diverged_at_s;
  o.rejected_steps = run.rejected_steps;
  o.peak_abs_U = sum.peak_abs_U;
  o.chattering = sum.mean_abs_dU_after_100s;
  o.psi_abs_max_rad = sum.psi_abs_max;
  o.lost = run.diverged();
  for (int i = 0; i < 3; ++i) {
    const Range& b = sum.error_band_after_100s[i];
    o.max_abs_error_m[i] = std::max(std::fabs(b.min), std::fabs(b.max));  // NaN stays NaN
    if (!(o.max_abs_error_m[i] <= s.lost_above_m)) o.lost = true;
  }
  return o;
}

std::vector<CampaignRun> run_campaign(const CampaignSettings& s, const SimParams& base, int shard_k, int shard_n,
                                      int jobs, const CampaignProgress& progress) {
  std::vector<CampaignRun> runs;
  for (int i = shard_k - 1; i < s.runs; i += shard_n) runs.push_back({i, draw_conditions(s, i), {}});
  // One work item per (run, controller), taken in turn by the threads: each writes only its own
  // slot, so the result does not depend on which thread flew what, or when.
  const int total = static_cast<int>(runs.size()) * 2;
  std::atomic<int> next{0};
  std::mutex progress_mutex;
  int done = 0;
  auto worker = [&] {
    for (int item; (item = next.fetch_add(1)) < total;) {
      CampaignRun& r = runs[item / 2];
      r.outcome[item % 2] = fly(s, apply_conditions(base, r.conditions), kCampaignControllers[item % 2]);
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (progress) progress(done, total);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < std::min(jobs, total); ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  return runs;
}

}  // namespace quv::sim
