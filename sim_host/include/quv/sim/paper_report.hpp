#pragma once
// The main job: the paper's three scenarios with both controllers, with the exact model and with
// the model-mismatch case, and one table that sets our figures beside the paper's.
#include <string>

#include <nlohmann/json.hpp>

#include "quv/sim/sim_params.hpp"

namespace quv::sim {

/// The controller's model for the mismatch run: added mass and damping x0.8, weight +2 %
/// (tools/params/model_mismatch.json holds the same as a parameter file).
VehicleParams<double> mismatched_model(const VehicleParams<double>& truth);

/// The Markdown report: `exact` and `mismatch` are arrays of run summaries (summary.json
/// documents), as `quv-sim paper` collects them.
std::string paper_report_markdown(const nlohmann::json& exact, const nlohmann::json& mismatch);

}  // namespace quv::sim
