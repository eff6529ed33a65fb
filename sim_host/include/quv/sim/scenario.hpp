#pragma once
// The paper's three scenarios: desired trajectory (analytic first and second derivatives) and the
// initial state of each.
#include <optional>
#include <string>

#include "quv/control/state.hpp"

namespace quv::sim {

enum class ScenarioKind { Helix, Aggressive, Depth };

std::optional<ScenarioKind> parse_scenario(const std::string& name);
const char* scenario_name(ScenarioKind k);

/// Eq. (39) helix, eq. (40) aggressive curve, eq. (38) depth steps (the last piece held after 20 s).
TrajectoryPoint<double> desired_trajectory(ScenarioKind k, double t_s);

/// Initial state of section IV (errata E17 for the aggressive case).
NavState<double> initial_state(ScenarioKind k);

/// Times at which the depth reference steps, and where it steps to.
struct DepthStep {
  double t_s, from_m, to_m;
};
inline constexpr DepthStep kDepthSteps[] = {{0.0, 0.0, 5.0}, {5.0, 5.0, 10.0}, {10.0, 10.0, -5.0}, {15.0, -5.0, 0.0}};

}  // namespace quv::sim
