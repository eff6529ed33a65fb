#pragma once
// The parameter file: one JSON document for the plant's vehicle, the controller (its own vehicle
// model, gains, limits) and the actuators. Every key is optional and overrides the default; an
// unknown key, a wrong type, a non-finite number or a value outside its range is an error naming
// the key. null means "no limit" where a limit is allowed. Format: docs/parameters.md.
#include <string>

#include <nlohmann/json.hpp>

#include "quv/sim/sim_params.hpp"

namespace quv::sim {

/// Applies the overrides in `doc` to `params`. Returns "" on success, else the first problem; on
/// error `params` is left unchanged.
std::string apply_params(const nlohmann::json& doc, SimParams& params);

/// Reads a parameter file over the defaults. Returns "" on success, else the problem.
std::string load_params_file(const std::string& path, SimParams& params);

/// The full parameter set as a document apply_params accepts (`quv-sim params` prints it).
nlohmann::json params_to_json(const SimParams& params);

}  // namespace quv::sim
