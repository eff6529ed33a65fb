// A current of 0.3 m/s does not make either law diverge (issue 10). The paper's outer law has no
// integral of the position error, so a steady current leaves a steady offset, metres with these
// gains: a neutral vehicle whose only thrust is along its body z axis must tilt far into the
// current to push against its drag, and the tilt comes from the error. Measured here (printed):
// 8-10 m of worst position error and up to 1.15 rad of attitude, both laws, both curves. What must
// hold: the run stays physical to the end, the attitude stays inside the reference's 1.4 rad tilt
// limit, and the error neither grows (two windows of one period of the turning current each,
// 60-180 s and 180-300 s) nor leaves a bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "quv/sim/simulation.hpp"

namespace quv::sim {
namespace {

struct CurrentRun {
  bool physical = true;
  double worst_attitude = 0;  // |φ|, |θ| over the run, rad
  double worst_error[2] = {0, 0};  // largest position error, in [60, 180) s and [180, 300] s, m
};

CurrentRun fly_in_current(ScenarioKind s, ControllerKind c, const OceanCurrentParams& current) {
  SimParams p;
  p.current = current;
  RunConfig cfg;
  cfg.scenario = s;
  cfg.controller = c;
  cfg.dt_s = 0.01;
  cfg.duration_s = 300;
  const RunResult r = run_closed_loop(cfg, p);
  CurrentRun out;
  out.physical = r.diverged_at_s < 0 && r.samples.size() == 30001;
  for (const Sample& k : r.samples) {
    out.worst_attitude = std::max({out.worst_attitude, std::fabs(k.nav.phi), std::fabs(k.nav.theta)});
    if (k.t_s < 60) continue;
    const double e = std::hypot(k.nav.xi - k.ref.pos[0], k.nav.eta - k.ref.pos[1], k.nav.zeta - k.ref.pos[2]);
    double& w = out.worst_error[k.t_s < 180 ? 0 : 1];
    w = std::max(w, e);
  }
  return out;
}

TEST(OceanCurrentClosedLoop, ThreeTenthsOfAMetreASecondLosesNeitherLaw) {
  OceanCurrentParams steady;
  steady.mean_m_s = {0.3, 0.0, 0.0};
  OceanCurrentParams turning;  // 0.3 m/s that swings round over two minutes, with a vertical part
  turning.mean_m_s = {0.2, 0.0, 0.0};
  turning.amplitude_m_s = {0.1, 0.2, 0.05};
  turning.period_s = 120;
  for (const OceanCurrentParams& current : {steady, turning})
    for (ControllerKind c : {ControllerKind::Nitsmc, ControllerKind::Bsc})
      for (ScenarioKind s : {ScenarioKind::Helix, ScenarioKind::Aggressive}) {
        const CurrentRun r = fly_in_current(s, c, current);
        SCOPED_TRACE(std::string(controller_name(c)) + " " + scenario_name(s) +
                     (current.period_s == 120 ? " turning" : " steady"));
        EXPECT_TRUE(r.physical);
        EXPECT_LT(r.worst_attitude, 1.3) << "the reference's tilt limit is 1.4 rad, the model's 1.5";
        EXPECT_LT(r.worst_error[1], 12.0);
        EXPECT_LT(r.worst_error[1], r.worst_error[0] + 1.0) << "the offset does not grow";
        std::printf("%s %s %s: worst |error| %.2f m (60-180 s), %.2f m (180-300 s), |attitude| %.2f rad\n",
                    controller_name(c), scenario_name(s), current.period_s == 120 ? "turning" : "steady",
                    r.worst_error[0], r.worst_error[1], r.worst_attitude);
      }
}

}  // namespace
}  // namespace quv::sim
