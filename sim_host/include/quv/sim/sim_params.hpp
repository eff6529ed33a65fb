#pragma once
// Everything one simulated run is made of: the plant's vehicle, the controller's configuration
// (with its own vehicle model), the gains of both inner loops, and the actuator limit.
#include <limits>

#include "quv/control/paper_defaults.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/thruster_params.hpp"
#include "quv/sim/nav_sensor.hpp"
#include "quv/sim/ocean_current.hpp"

namespace quv::sim {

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
};

}  // namespace quv::sim
