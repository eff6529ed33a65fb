#pragma once
// quv-sim's --yaw free|held and --heading on|off, shared by run, compare and campaign.
#include <string>

#include "quv/sim/sim_params.hpp"

namespace quv::sim {

/// --yaw NAME: "held" (ψ = r = 0, the paper's assumption; the default) or "free" (6-DOF yaw driven
/// by the propellers' reaction torques). Returns "" or the problem.
std::string parse_yaw_option(const std::string& name, bool& yaw_free);

/// --heading NAME over the parameter file's controller.heading.hold: "" leaves it, "on", "off".
std::string apply_heading_option(const std::string& name, SimParams& params);

}  // namespace quv::sim
