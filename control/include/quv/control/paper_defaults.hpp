#pragma once
// Default gains and limits: one place per build. The paper gives no gains; these were chosen as
// docs/control.md explains so that the closed loop reproduces the paper's figures.
#include <limits>

#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/vehicle_params.hpp"

namespace quv {

/// |U1| the ideal actuators give by default: four T200-class thrusters at about 62 N each. The depth
/// steps of eq. (38) need a limit (exact tracking would take ~1e6 N, errata E16); the helix and
/// aggressive runs touch it only in their first second.
inline constexpr double kDefaultThrustLimit_N = 250.0;

inline OuterGains<double> default_outer_gains() { return {4.0, 3.0, 3.5, 2.75}; }

inline NitsmcGains<double> default_nitsmc_gains() {
  const NitsmcChannelGains<double> ch{10.0, 9.0, 7.0, 3.0, 0.1};
  return {{ch, ch, ch}};
}

inline BacksteppingGains<double> default_bsc_gains() { return {{5.0, 5.0, 5.0}}; }

inline ControllerConfig<double> default_controller_config() {
  ControllerConfig<double> c{};
  c.model = paper_vehicle();
  c.outer = default_outer_gains();
  c.reference = default_reference_limits<double>();
  c.filter_tau_s = 0.05;
  const double inf = std::numeric_limits<double>::infinity();
  c.output_limit = {kDefaultThrustLimit_N, inf, inf};
  c.max_attitude = 1.5;  // just short of π/2, where eq. (4) and α_q's 1/cφ are singular
  return c;
}

}  // namespace quv
