#pragma once
// The build's default parameters, as the structs the code takes. The values are not here: they
// come from the JSON parameter file the build was configured with (tools/params/defaults.json, or
// QUV_PARAMS_FILE), turned into quv/params/defaults.hpp at configure time, so the host programs
// and the MCU images share one source. The shipped defaults are the paper's vehicle, the gains
// chosen in docs/control.md and four T200 thrusters (tests/control/test_paper_defaults.cpp holds
// them to Table 2 and to the published T200 figures).
#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/thruster_params.hpp"
#include "quv/control/vehicle_params.hpp"
#include "quv/params/defaults.hpp"

namespace quv {

/// |U1| the ideal actuators give by default: four T200-class thrusters at about 62 N each. The depth
/// steps of eq. (38) need a limit (exact tracking would take ~1e6 N, errata E16); the helix and
/// aggressive runs touch it only in their first second.
inline constexpr double kDefaultThrustLimit_N = params::kActuatorLimit.U1;

constexpr VehicleParams<double> default_plant() { return params::kPlant; }
constexpr OuterGains<double> default_outer_gains() { return params::kOuter; }
constexpr NitsmcGains<double> default_nitsmc_gains() { return params::kNitsmc; }
constexpr BacksteppingGains<double> default_bsc_gains() { return params::kBsc; }
constexpr FlatnessGains<double> default_flatness_gains() { return params::kFlatness; }
constexpr ThrusterParams<double> default_thrusters() { return params::kThrusters; }
constexpr Wrench<double> default_actuator_limit() { return params::kActuatorLimit; }

constexpr ControllerConfig<double> default_controller_config() {
  ControllerConfig<double> c{};
  c.model = params::kControllerModel;
  c.outer = params::kOuter;
  c.reference = {params::kMinPlanarSpeed_m_s, params::kMaxTilt_rad};
  c.filter_tau_s = params::kFilterTau_s;
  c.output_limit = params::kOutputLimit;
  c.max_attitude = params::kMaxAttitude_rad;  // just short of π/2, where eq. (4) and α_q's 1/cφ are singular
  c.outer_law = params::kOuterLaw;
  c.flatness = params::kFlatness;
  return c;
}

}  // namespace quv
