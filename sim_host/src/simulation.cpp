#include "quv/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <variant>

#include "quv/control/allocation.hpp"
#include "quv/control/allocation_bridge.hpp"
#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/heading_loop.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/yaw_allocation.hpp"
#include "quv/sim/nav_sensor.hpp"
#include "quv/sim/plant.hpp"

namespace quv::sim {

const char* controller_name(ControllerKind k) { return k == ControllerKind::Nitsmc ? "nitsmc" : "bsc"; }

bool parse_controller(const std::string& name, ControllerKind& out) {
  if (name == "nitsmc") out = ControllerKind::Nitsmc;
  else if (name == "bsc") out = ControllerKind::Bsc;
  else return false;
  return true;
}

namespace {
constexpr double kMaxSteps = 2e9;  // plant steps a run may take before it is refused

// Control period as a whole number of plant steps, or 0 if it is not one.
long steps_per_control(const RunConfig& c) {
  const double ratio = 1.0 / (c.control_hz * c.dt_s);
  const long n = std::lround(ratio);
  return (n >= 1 && std::fabs(ratio - n) < 1e-6 * ratio) ? n : 0;
}
}  // namespace

std::string validate(const RunConfig& c) {
  std::ostringstream why;
  if (!std::isfinite(c.dt_s) || c.dt_s <= 0) why << "dt must be a positive number of seconds (got " << c.dt_s << ")";
  else if (!std::isfinite(c.control_hz) || c.control_hz <= 0)
    why << "control rate must be a positive number of Hz (got " << c.control_hz << ")";
  else if (!std::isfinite(c.duration_s) || c.duration_s <= 0)
    why << "duration must be a positive number of seconds (got " << c.duration_s << ")";
  else if (steps_per_control(c) == 0)
    why << "the control period 1/" << c.control_hz << " s is not a whole number of plant steps of " << c.dt_s
        << " s";
  else if (c.duration_s / c.dt_s > kMaxSteps)
    why << "duration " << c.duration_s << " s at dt " << c.dt_s << " s is more than " << kMaxSteps
        << " plant steps";
  else if (c.duration_s * c.control_hz < 1.0)
    why << "duration " << c.duration_s << " s is shorter than one control period";
  else if (c.duration_s * c.control_hz + 1.0 > kMaxRunSamples)
    why << "the run would keep " << std::llround(c.duration_s * c.control_hz + 1.0) << " samples ("
        << std::setprecision(3) << (c.duration_s * c.control_hz + 1.0) * sizeof(Sample) / double(1u << 30)
        << " GiB); at most " << kMaxRunSamples << ": shorten the duration or lower the control rate";
  else if (!(c.esc_command_timeout_s >= 0) || !std::isfinite(c.esc_command_timeout_s))
    why << "the ESC command timeout must be a number of seconds >= 0 (got " << c.esc_command_timeout_s << ")";
  else if (c.actuators == ActuatorKind::Thrusters && c.esc_command_timeout_s > 0 &&
           1.0 / c.control_hz >= c.esc_command_timeout_s)
    why << "the control period 1/" << c.control_hz << " s is not shorter than the ESCs' command timeout of "
        << c.esc_command_timeout_s << " s: they would stop between commands (use more than "
        << 1.0 / c.esc_command_timeout_s << " Hz with thrusters)";
  return why.str();
}

// Finite, and within what any vehicle could do: 10,000 km, 1 km/s, 10,000 rad/s. Beyond that the
// numbers still compute but mean nothing (a weight of 1e300 N gives ζ = −7.6e293 m in 10 ms).
bool physical_state(const NavState<double>& x) {
  const double v[10] = {x.xi, x.eta, x.zeta, x.phi, x.theta, x.u, x.v, x.w, x.p, x.q};
  const double limit[10] = {1e7, 1e7, 1e7, 1e6, 1e6, 1e3, 1e3, 1e3, 1e4, 1e4};
  for (int i = 0; i < 10; ++i)
    if (!(std::fabs(v[i]) <= limit[i])) return false;  // NaN fails too
  return true;
}

namespace {
// The law in each scalar, with either inner loop (scalar_bridge.hpp).
using AnyLaw = std::variant<ScalarBridge<double, NitsmcInnerLoop>, ScalarBridge<double, BacksteppingInnerLoop>,
                            ScalarBridge<float, NitsmcInnerLoop>, ScalarBridge<float, BacksteppingInnerLoop>,
                            ScalarBridge<LawFixed, NitsmcInnerLoop>, ScalarBridge<LawFixed, BacksteppingInnerLoop>>;

template <class S> AnyLaw law_in(ControllerKind k, const SimParams& p) {
  if (k == ControllerKind::Nitsmc) return ScalarBridge<S, NitsmcInnerLoop>(p.controller, p.nitsmc);
  return ScalarBridge<S, BacksteppingInnerLoop>(p.controller, p.bsc);
}

using AnyAllocation = std::variant<AllocationIn<double>, AllocationIn<float>, AllocationIn<LawFixed>>;

// The allocation in the law's scalar (allocation_bridge.hpp): the flight controller's, on the MCU.
AnyAllocation make_allocation(const SimParams& p) {
  switch (p.scalar) {
    case LawScalar::Float: return AllocationIn<float>(p.thrusters);
    case LawScalar::Fixed: return AllocationIn<LawFixed>(p.thrusters);
    case LawScalar::Double: break;
  }
  return AllocationIn<double>(p.thrusters);
}

AnyLaw make_law(ControllerKind k, const SimParams& p) {
  switch (p.scalar) {
    case LawScalar::Float: return law_in<float>(k, p);
    case LawScalar::Fixed: return law_in<LawFixed>(k, p);
    case LawScalar::Double: break;
  }
  return law_in<double>(k, p);
}
}  // namespace

RunResult run_closed_loop(const RunConfig& cfg, const SimParams& params, const RunProgress& progress) {
  AnyLaw controller = make_law(cfg.controller, params);
  const AnyAllocation allocation = make_allocation(params);
  const Plant plant(params.plant, /*hold_yaw=*/!cfg.yaw_free);
  ActuatedPlant vehicle(plant, cfg.actuators, params.actuator_limit, params.thrusters, initial_state(cfg.scenario),
                        cfg.esc_command_timeout_s);
  vehicle.set_current(params.current);
  vehicle.set_torque_factors(params.C_Q_mismatch.data());
  // The heading loop flies only a vehicle that can yaw; the paper's runs never reach it.
  const bool heading = cfg.yaw_free && params.heading_hold;

  const long per_control = steps_per_control(cfg);
  const double control_dt = per_control * cfg.dt_s;
  const long n_control = static_cast<long>(std::floor(cfg.duration_s / control_dt + 1e-9));

  NavSensor sensor(params.navigation, control_dt);
  RunResult result;
  result.scalar = params.scalar;
  result.yaw_free = cfg.yaw_free;
  result.samples.reserve(static_cast<size_t>(n_control) + 1);
  for (long k = 0; k <= n_control; ++k) {
    const double t = k * control_dt;
    const NavState<double> nav = vehicle.nav();  // the truth: what the metrics judge
    if (!physical_state(nav)) {  // nothing after this means anything: stop, and say when
      result.diverged_at_s = t;
      break;
    }
    const NavState<double> measured = sensor.measure(nav);
    const TrajectoryPoint<double> ref = desired_trajectory(cfg.scenario, t);
    const ControlOutput<double> out =
        std::visit([&](auto& c) { return c.step(measured, ref, control_dt); }, controller);
    if (!out.ok()) ++result.rejected_steps;
    bool saturated = (out.flags & kCtrlSaturated) != 0;
    // ψ and r from the truth: the navigation model (nav_sensor.hpp) does not cover them yet.
    const YawState<double> yaw{vehicle.state().x(5), vehicle.state().x(11)};
    const double N_d =
        heading && out.ok() ? heading_moment(params.heading, params.controller.model, measured, yaw) : 0.0;
    if (cfg.actuators == ActuatorKind::Ideal) {
      const SaturationSides cut = vehicle.command_wrench(out.U);
      vehicle.command_yaw(N_d);
      std::visit([&](auto& c) { c.report_saturation(cut); }, controller);
    } else {
      // What the flight controller does on the vehicle: allocate, quantise to the ESC command.
      const AllocationResult<double> a =
          std::visit([&](const auto& alloc) { return alloc(out.U, N_d); }, allocation);
      if ((a.flags & kAllocScalarSaturated) != 0) saturated = true;
      int16_t raw[4] = {0, 0, 0, 0};
      if (a.ok())
        for (int i = 0; i < 4; ++i) raw[i] = omega_to_raw(params.thrusters, a.omega[i]);
      vehicle.command_raw(raw);
      std::visit([&](auto& c) { c.report_saturation(a.limited); }, controller);
    }
    if (saturated) ++result.saturated_steps;
    result.samples.push_back({t, nav, ref, out.desired.phi_d, out.desired.theta_d, out.desired.w_d, vehicle.wrench(),
                              out.flags, yaw.psi, yaw.r, vehicle.yaw_moment()});
    if (k == n_control) break;
    if (progress && k % 1000 == 999) progress(t);
    for (long i = 0; i < per_control; ++i) vehicle.step(cfg.dt_s);
  }
  std::visit([&](const auto& c) { result.bounded_reference_steps = c.bounded_steps(); }, controller);
  return result;
}

}  // namespace quv::sim
