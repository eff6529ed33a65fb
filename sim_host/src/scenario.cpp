#include "quv/sim/scenario.hpp"

#include "quv/control/trajectories.hpp"

namespace quv::sim {

std::optional<ScenarioKind> parse_scenario(const std::string& name) {
  if (name == "helix") return ScenarioKind::Helix;
  if (name == "aggressive") return ScenarioKind::Aggressive;
  if (name == "depth") return ScenarioKind::Depth;
  return std::nullopt;
}

const char* scenario_name(ScenarioKind k) {
  switch (k) {
    case ScenarioKind::Helix: return "helix";
    case ScenarioKind::Aggressive: return "aggressive";
    case ScenarioKind::Depth: return "depth";
  }
  return "?";
}

TrajectoryPoint<double> desired_trajectory(ScenarioKind k, double t) {
  switch (k) {
    case ScenarioKind::Helix: return builtin_trajectory(BuiltinTrajectory::Helix, t);
    case ScenarioKind::Aggressive: return builtin_trajectory(BuiltinTrajectory::Aggressive, t);
    case ScenarioKind::Depth: return builtin_trajectory(BuiltinTrajectory::Depth, t);
  }
  return {};
}

NavState<double> initial_state(ScenarioKind k) {
  NavState<double> x{};
  switch (k) {
    case ScenarioKind::Helix:
      x.eta = 8.0;
      x.theta = 0.3;
      break;
    case ScenarioKind::Aggressive:
      x.xi = 5.0;
      x.eta = 5.0;
      break;
    case ScenarioKind::Depth: break;
  }
  return x;
}

}  // namespace quv::sim
