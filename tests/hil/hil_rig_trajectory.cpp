// hil-rig-trajectory: the reference a host-in-the-loop run is compared with byte for byte. It
// flies the in-process loopback rig (the app, the plant node and the commander on one
// LoopbackBus, stepped in lockstep by hand) and writes trajectory.csv exactly as quv-plant
// --lockstep writes it: one sample per navigation period, taken after the period's ESC command
// was applied, with the same reference columns.
//
// usage: hil-rig-trajectory SCENARIO DURATION_S OUT.csv
// Exit 0 when written, 1 if the rig missed an ESC command or the file could not be written, 2 on
// bad usage.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "loopback_rig.hpp"
#include "quv/control/reference.hpp"
#include "quv/sim/run_output.hpp"

using namespace quv;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: hil-rig-trajectory SCENARIO DURATION_S OUT.csv\n");
    return 2;
  }
  const std::optional<sim::ScenarioKind> kind = sim::parse_scenario(argv[1]);
  char* end = nullptr;
  const double duration_s = std::strtod(argv[2], &end);
  if (!kind || end == argv[2] || *end != '\0' || !(duration_s > 0 && duration_s <= 3600)) {
    std::fprintf(stderr, "hil-rig-trajectory: error: expected a scenario and a duration in (0, 3600] s\n");
    return 2;
  }
  testing::LoopbackRig rig(*kind);
  sim::RunResult run;
  const uint64_t end_us = uint64_t(std::llround(duration_s * 1e6));
  for (uint64_t t_us = 0; t_us <= end_us; t_us += testing::LoopbackRig::kNavPeriodUs) {
    if (rig.exchange(t_us) != 1) {
      std::fprintf(stderr, "hil-rig-trajectory: error: no ESC command for the state at t = %.3f s\n", t_us * 1e-6);
      return 1;
    }
    const double t_s = t_us * 1e-6;
    const TrajectoryPoint<double> ref = sim::desired_trajectory(*kind, t_s);
    const DesiredMotion<double> d = desired_motion(ref, default_reference_limits<double>());
    run.samples.push_back({t_s, rig.vehicle().nav(), ref, d.phi_d, d.theta_d, d.w_d, rig.vehicle().wrench(), 0u});
    if (t_us + testing::LoopbackRig::kNavPeriodUs > end_us) break;
    rig.advance();
  }
  if (std::string err = sim::write_trajectory_csv(argv[3], run); !err.empty()) {
    std::fprintf(stderr, "hil-rig-trajectory: error: %s\n", err.c_str());
    return 1;
  }
  return 0;
}
