#pragma once
// campaign.json and its parts: the settings (with the base parameter set, so the file says all
// that was flown), and per run its index, seed, conditions and what each controller did. A part
// (quv-sim campaign --shard K/N) adds "shard"; merging the parts gives the single-machine file
// byte for byte: the runs are sorted by index and the numbers, written shortest round-trip by
// nlohmann::json, read back to the same doubles.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quv/sim/campaign.hpp"

namespace quv::sim {

nlohmann::json settings_to_json(const CampaignSettings& s, const SimParams& base);
nlohmann::json run_to_json(const CampaignRun& r);
/// The whole document; shard_n > 0 makes it part k of n (--shard given, even 1/1).
nlohmann::json campaign_to_json(const nlohmann::json& settings, const std::vector<CampaignRun>& runs, int shard_k,
                                int shard_n);

/// The file name of shard k of n inside its --out folder.
std::string part_file_name(int shard_k, int shard_n);

/// Joins parts into the single-machine document. Returns "" or the problem (parts of different
/// campaigns, a shard missing or given twice, runs that do not belong to their shard).
std::string merge_parts(const std::vector<nlohmann::json>& parts, nlohmann::json& merged);

}  // namespace quv::sim
