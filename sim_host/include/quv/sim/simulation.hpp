#pragma once
// Closed-loop run in one process: RK4 plant at a fixed step, controller at its own rate with a
// zero-order hold on U between control steps.
#include <string>
#include <functional>
#include <vector>

#include "quv/sim/actuated_plant.hpp"
#include "quv/sim/scenario.hpp"
#include "quv/sim/sim_params.hpp"

namespace quv::sim {

enum class ControllerKind { Nitsmc, Bsc };
const char* controller_name(ControllerKind k);
bool parse_controller(const std::string& name, ControllerKind& out);

struct RunConfig {
  ScenarioKind scenario = ScenarioKind::Helix;
  ControllerKind controller = ControllerKind::Nitsmc;
  double duration_s = 800.0;
  double dt_s = 0.001;       // plant integration step
  double control_hz = 100.0;
  ActuatorKind actuators = ActuatorKind::Ideal;
  double esc_command_timeout_s = kEscCommandTimeout_s;  // thrusters: the ESCs stop after this (0: never)
  bool yaw_free = false;  // the plant's ψ, r evolve (6-DOF) instead of being held at zero
};

/// One row of the log, taken at each control step (the U is the one held until the next).
struct Sample {
  double t_s;
  NavState<double> nav;
  TrajectoryPoint<double> ref;
  double phi_d, theta_d, w_d;
  Wrench<double> U;
  unsigned flags;
  double psi = 0.0, r = 0.0;  // the plant's yaw and yaw rate (zero when yaw is held)
  double N = 0.0;             // the actuators' yaw moment, N m
};

struct RunResult {
  std::vector<Sample> samples;  // up to the divergence, if there was one
  unsigned rejected_steps = 0;  // control steps the controller refused (flagged, zero output)
  unsigned saturated_steps = 0;  // steps a saturation of the law's or the allocation's scalar fed (fixed point only)
  unsigned bounded_reference_steps = 0;  // steps whose reference the law's scalar could not hold
  LawScalar scalar = LawScalar::Double;  // what the law computed in
  bool yaw_free = false;        // the run's plant had free yaw (the CSV then has psi, r, N)
  double diverged_at_s = -1.0;  // when the plant's state left the finite, physical range (-1: never)
  bool diverged() const { return diverged_at_s >= 0.0; }
};

/// The most samples a run keeps in memory (about 1 GiB of Sample): a longer run is refused
/// before it starts, with the size it would need, rather than failing to allocate mid-way.
inline constexpr double kMaxRunSamples = 5e6;

/// Checks a run configuration; returns an empty string when it is fine, else the problem.
std::string validate(const RunConfig& cfg);

/// Finite, and within what any vehicle could do (10,000 km, 1 km/s, 10,000 rad/s): a run whose
/// state leaves this range has diverged.
bool physical_state(const NavState<double>& x);

/// Called now and then during a run with the simulated time reached (for a progress line).
using RunProgress = std::function<void(double t_s)>;

/// Runs the closed loop. The configuration must have passed validate(). `progress`, if given,
/// is called every 1,000 control steps.
RunResult run_closed_loop(const RunConfig& cfg, const SimParams& params, const RunProgress& progress = {});

}  // namespace quv::sim
