#pragma once
// What a run leaves on disk: the trajectory CSV and the summary JSON.
#include <string>

#include <nlohmann/json.hpp>

#include "quv/sim/metrics.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {

/// Header of trajectory.csv (SI units; flags are the controller's ControlFlag bits).
extern const char* const kTrajectoryCsvHeader;

/// Writes the log; returns "" or the problem.
std::string write_trajectory_csv(const std::string& path, const RunResult& run);

nlohmann::json summary_to_json(const RunConfig& cfg, const RunSummary& s);

/// A Markdown table of summaries (one column per run): what `quv-sim compare` writes.
std::string comparison_markdown(const nlohmann::json& summaries);

/// Writes `doc` pretty-printed; returns "" or the problem.
std::string write_json(const std::string& path, const nlohmann::json& doc);

}  // namespace quv::sim
