#pragma once
// Everything one simulated run is made of: the plant's vehicle, the controller's configuration
// (with its own vehicle model), the gains of both inner loops, and the actuator limit.
#include <array>
#include <limits>

#include "quv/control/heading_loop.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/thruster_params.hpp"
#include "quv/sim/nav_sensor.hpp"
#include "quv/sim/ocean_current.hpp"

namespace quv::sim {

/// The heading loop's default gains: k_ψ = 1 /s, k_r = 5 /s, ψ_d = 0 (docs/control.md).
inline HeadingGains<double> default_heading_gains() { return {1.0, 5.0, 0.0}; }

struct SimParams {
  VehicleParams<double> plant = default_plant();
  ControllerConfig<double> controller = default_controller_config();
  NitsmcGains<double> nitsmc = default_nitsmc_gains();
  BacksteppingGains<double> bsc = default_bsc_gains();
  // The scalar the law computes in (the plant is always double).
  LawScalar scalar = LawScalar::Double;
  // |U| the ideal actuators can give (the plant clips to it); +inf for unlimited.
  Wrench<double> actuator_limit = default_actuator_limit();
  // The four thrusters, for runs with --actuators thrusters (docs/allocation.md).
  ThrusterParams<double> thrusters = default_thrusters();
  // The sea around the plant (still by default).
  OceanCurrentParams current{};
  // What the controller's navigation state adds to the truth (quv-sim runs; perfect by default).
  NavSensorParams navigation{};
  // The plant's propellers' reaction torques relative to the nominal C_Q, M1..M4 (all 1: matched;
  // felt only when the plant's yaw is free, RunConfig::yaw_free).
  std::array<double, 4> C_Q_mismatch{1.0, 1.0, 1.0, 1.0};
  // The heading loop (docs/control.md, "Heading hold"): off by default; it acts only on a plant
  // with free yaw.
  bool heading_hold = false;
  HeadingGains<double> heading = default_heading_gains();
};

}  // namespace quv::sim
