#pragma once
// What a run leaves on disk: the trajectory CSV and the summary JSON.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "quv/sim/csv_writer.hpp"
#include "quv/sim/metrics.hpp"
#include "quv/sim/simulation.hpp"

namespace quv::sim {

/// Header of trajectory.csv (SI units; flags are the controller's ControlFlag bits).
extern const char* const kTrajectoryCsvHeader;
/// What a run with free yaw adds to each row: ψ (rad), r (rad/s), the actuators' yaw moment (N m).
extern const char* const kTrajectoryYawColumns;

/// The most characters put_trajectory_row writes: 20 numbers, the flags, separators, newline.
inline constexpr std::size_t kMaxTrajectoryRowChars = 20 * (kMaxNumberChars + 1) + kMaxCountChars + 1;

/// One row of trajectory.csv at `out` (kMaxTrajectoryRowChars free), newline included; returns
/// its end. Every number is written so that it reads back to the same double (csv_writer.hpp).
char* put_trajectory_row(char* out, const Sample& s);

/// Writes the log; returns "" or the problem.
std::string write_trajectory_csv(const std::string& path, const RunResult& run);

nlohmann::json summary_to_json(const RunConfig& cfg, const RunSummary& s);

/// A Markdown table of summaries (one column per run): what `quv-sim compare` writes.
std::string comparison_markdown(const nlohmann::json& summaries);

/// Writes `doc` pretty-printed; returns "" or the problem.
std::string write_json(const std::string& path, const nlohmann::json& doc);

}  // namespace quv::sim
