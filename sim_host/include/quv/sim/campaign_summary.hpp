#pragma once
// summary.md of a campaign, from campaign.json alone (so a merged campaign gets the same table):
// per controller and axis the median, 95th percentile and worst of the runs' max |error|, the
// lost runs, the chattering, and the paired comparison (same conditions, NITSMC against BSC).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace quv::sim {

/// Nearest-rank percentile (the smallest value with at least p of the values at or below it) of
/// values that may hold +inf (a lost run whose error has no value ranks above every other).
double nearest_rank(std::vector<double> values, double p);

std::string campaign_summary_markdown(const nlohmann::json& campaign);

}  // namespace quv::sim
