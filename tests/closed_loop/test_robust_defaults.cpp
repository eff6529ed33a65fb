// The default gains keep the vehicle when the controller's model is wrong. Over-estimating the roll
// damping K_p by a factor s leaves (s - 1) |K_p| / (I_x - K_pdot) = (s - 1) 79 /s of negative roll
// damping that the inner loop must out-damp (docs/control.md, "A roll channel that survives a wrong
// model"); with the paper-matched gains of before (NITSMC beta_p 10, BSC c_p 5) a 20 % error lost
// the vehicle. Here: K_p over-estimated by 20 and 30 %, and every parameter of the controller's copy
// drawn in +-20 % (B - W +-2 %) from fixed seeds, both controllers, helix and aggressive curve: no
// run may be lost, and the nominal error bands hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "quv/sim/metrics.hpp"
#include "quv/sim/model_draw.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {
namespace {

// The largest |error| of any axis after 100 s, m.
double worst_error(ScenarioKind s, ControllerKind c, const SimParams& p) {
  RunConfig cfg;
  cfg.scenario = s;
  cfg.controller = c;
  cfg.dt_s = 0.01;
  cfg.duration_s = 800;
  const RunSummary r = summarize(s, run_closed_loop(cfg, p));
  double worst = 0;
  for (const Range& band : r.error_band_after_100s) worst = std::max({worst, std::fabs(band.min), std::fabs(band.max)});
  return std::isfinite(worst) ? worst : 1e9;
}

constexpr ControllerKind kControllers[] = {ControllerKind::Nitsmc, ControllerKind::Bsc};
constexpr ScenarioKind kCurves[] = {ScenarioKind::Helix, ScenarioKind::Aggressive};
// The nominal bands are 0.20 m (helix) and 0.87 m (aggressive, BSC's largest); a lost vehicle is
// metres off. 1.0 m tells the two apart with room.
constexpr double kLostAbove_m = 1.0;

TEST(RobustDefaults, RollDampingOverEstimatedByTwentyAndThirtyPercent) {
  for (double s : {1.2, 1.3}) {
    SimParams p;
    p.controller.model.K_p *= s;
    for (ControllerKind c : kControllers) {
      for (ScenarioKind curve : kCurves) {
        SimParams nominal;
        const double e = worst_error(curve, c, p), e0 = worst_error(curve, c, nominal);
        EXPECT_LT(e, kLostAbove_m) << controller_name(c) << " K_p x" << s;
        // And not merely kept: within 5 % of the nominal run's band.
        EXPECT_LT(e, 1.05 * e0) << controller_name(c) << " K_p x" << s;
      }
    }
  }
}

TEST(RobustDefaults, NoRunLostWithEveryModelParameterWithinTwentyPercent) {
  int runs = 0;
  for (unsigned seed = 0; seed < 10; ++seed) {
    // The campaign's draw (quv-sim campaign), so that a seed is the same model on every platform.
    hal::SeededRandom rng(seed);
    SimParams p;
    p.controller.model = apply_model_mismatch(p.controller.model, draw_model_mismatch(rng, 0.20, 0.02));
    for (ControllerKind c : kControllers) {
      for (ScenarioKind curve : kCurves) {
        EXPECT_LT(worst_error(curve, c, p), kLostAbove_m) << controller_name(c) << " seed " << seed;
        ++runs;
      }
    }
  }
  EXPECT_EQ(runs, 40);
}

}  // namespace
}  // namespace quv::sim
