#pragma once
// One flight of a paper scenario over the loopback bus with faults set up by the caller, and what
// a user asks of it: the worst and RMS tracking error, the failsafes, and whether every ESC
// command the plant received was finite and within ±8191 (RawCommand's int14 can carry −8192;
// the flight controller must never send it, nor anything for NaN).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

#include "../hil/loopback_rig.hpp"
#include "quv/sim/scenario.hpp"

namespace quv::faults {

struct FaultRun {
  double worst_m = 0, rms_m = 0;  // |position error| over the run
  double worst_after_m = 0;       // ... from `settled_s` on
  uint32_t failsafes = 0, esc_failsafes = 0;
  fw::FlightMode final_mode = fw::FlightMode::Disarmed;
  double failsafe_at_s = -1;      // the first step in a failsafe mode
  int max_abs_raw = 0;
  uint32_t commands_out_of_range = 0;  // beyond ±8191 (the plant clamps, but must never see one)
  uint32_t steps = 0, steps_answered = 0;
  double drift_after_failsafe_m = 0;   // how far the vehicle moved from where the failsafe began
};

using RigSetup = std::function<void(testing::LoopbackRig&)>;
using RigStep = std::function<void(testing::LoopbackRig&, uint64_t t_us)>;

inline FaultRun fly(sim::ScenarioKind kind, double duration_s, const RigSetup& setup, const RigStep& each = nullptr,
                    double settled_s = 20.0) {
  testing::LoopbackRig rig(kind);
  if (setup) setup(rig);
  FaultRun r;
  double sum2 = 0;
  NavState<double> at_failsafe{};
  for (uint64_t t = 0; t <= uint64_t(duration_s * 1e6); t += testing::LoopbackRig::kNavPeriodUs) {
    if (each) each(rig, t);
    r.steps_answered += rig.exchange(t) > 0 ? 1 : 0;
    ++r.steps;
    const fw::StepOutput& out = rig.fc().controller().last_output();
    for (int16_t raw : out.raw) {
      r.max_abs_raw = std::max(r.max_abs_raw, std::abs(int(raw)));
      if (raw > 8191 || raw < -8191) ++r.commands_out_of_range;
    }
    const NavState<double> x = rig.vehicle().nav();
    if (r.failsafe_at_s < 0 && fw::is_failsafe(rig.fc().controller().mode())) {
      r.failsafe_at_s = t * 1e-6;
      at_failsafe = x;
    }
    if (r.failsafe_at_s >= 0) {
      const double d = std::sqrt(std::pow(x.xi - at_failsafe.xi, 2) + std::pow(x.eta - at_failsafe.eta, 2) +
                                 std::pow(x.zeta - at_failsafe.zeta, 2));
      r.drift_after_failsafe_m = std::max(r.drift_after_failsafe_m, d);
    }
    const TrajectoryPoint<double> ref = sim::desired_trajectory(kind, t * 1e-6);
    const double e = std::sqrt(std::pow(x.xi - ref.pos[0], 2) + std::pow(x.eta - ref.pos[1], 2) +
                               std::pow(x.zeta - ref.pos[2], 2));
    r.worst_m = std::max(r.worst_m, e);
    if (t * 1e-6 >= settled_s) r.worst_after_m = std::max(r.worst_after_m, e);
    sum2 += e * e;
    rig.advance();
  }
  r.rms_m = std::sqrt(sum2 / r.steps);
  r.failsafes = rig.fc().controller().counters().failsafe_entries;
  r.esc_failsafes = rig.fc().controller().counters().esc_failsafe_entries;
  r.final_mode = rig.fc().controller().mode();
  return r;
}

inline void print(const char* name, const FaultRun& r) {
  std::printf("fault %-28s worst %.3f m (after 20 s %.3f m), rms %.3f m, failsafes %u (ESC %u) at %.2f s, "
              "mode %s, max |raw| %d, out of range %u, drift after failsafe %.2f m\n",
              name, r.worst_m, r.worst_after_m, r.rms_m, r.failsafes, r.esc_failsafes, r.failsafe_at_s,
              fw::flight_mode_name(r.final_mode), r.max_abs_raw, r.commands_out_of_range, r.drift_after_failsafe_m);
}

}  // namespace quv::faults
