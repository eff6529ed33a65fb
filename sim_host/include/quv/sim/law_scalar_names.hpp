#pragma once
// The law's scalars by name, for the parameter file's controller.scalar and quv-sim's --scalar.
#include <string>

#include "quv/control/scalar_bridge.hpp"
#include "quv/sim/sim_params.hpp"

namespace quv::sim {

/// Sets `out` and returns true when `name` is one of law_scalar_name()'s.
bool parse_law_scalar(const std::string& name, LawScalar& out);

/// "double, float, fixed": the valid names, the default first.
std::string law_scalar_names();

/// --scalar NAME over the parameter file's choice: "" leaves `params` as it is. Returns "" or the
/// problem, naming the valid names.
std::string apply_scalar_option(const std::string& name, SimParams& params);

}  // namespace quv::sim
