#pragma once
// The outer laws by name, for the parameter file's controller.outer_law and quv-sim's --outer-law.
#include <string>

#include "quv/control/flat_outer_law.hpp"
#include "quv/sim/sim_params.hpp"

namespace quv::sim {

/// Sets `out` and returns true when `name` is one of the laws' names (outer_law_name()).
bool parse_outer_law(const std::string& name, OuterLawKind& out);

/// "paper, flatness": the valid names, the paper's first, for error messages.
std::string outer_law_names();

/// --outer-law NAME over the parameter file's choice: "" leaves `params` as it is. Returns "" or
/// the problem, naming the valid names.
std::string apply_outer_law_option(const std::string& name, SimParams& params);

}  // namespace quv::sim
