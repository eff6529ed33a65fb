// summary.md of a campaign: nearest-rank percentiles, and a lost run that has no error to give
// counted as the worst, not dropped (dropping it would flatter the controller that lost it).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "quv/sim/campaign_summary.hpp"

namespace quv::sim {
namespace {

TEST(CampaignSummary, NearestRankPercentiles) {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i) v.push_back(i);  // 1..20, unsorted
  EXPECT_EQ(nearest_rank(v, 0.5), 10.0);   // ceil(0.5 * 20) = 10th
  EXPECT_EQ(nearest_rank(v, 0.95), 19.0);  // ceil(0.95 * 20) = 19th
  EXPECT_EQ(nearest_rank(v, 1.0), 20.0);
  EXPECT_EQ(nearest_rank({3, 1, 2}, 0.5), 2.0);  // ceil(1.5) = 2nd
  EXPECT_EQ(nearest_rank({5}, 0.0), 5.0);
  EXPECT_TRUE(std::isinf(nearest_rank({1, std::numeric_limits<double>::infinity()}, 1.0)));
  EXPECT_TRUE(std::isnan(nearest_rank({}, 0.5)));
}

nlohmann::json outcome(nlohmann::json xi, double eta, double zeta, bool lost) {
  return {{"max_abs_error_after_steady_m", {{"xi", xi}, {"eta", eta}, {"zeta", zeta}}},
          {"peak_abs_U", {{"U1", 100.0}, {"U2", 1.0}, {"U3", 1.0}}},
          {"mean_abs_dU_per_step_after_steady", {{"U1", 1.0}, {"U2", 0.1}, {"U3", 0.1}}},
          {"diverged_at_s", nullptr},
          {"rejected_steps", 0},
          {"lost", lost}};
}

TEST(CampaignSummary, ALostRunIsTheWorstAndCounted) {
  const nlohmann::json settings = nlohmann::json::parse(R"({"scenario": "helix", "duration_s": 30, "dt_s": 0.01,
      "control_hz": 100, "actuators": "thrusters", "seed": 1, "steady_from_s": 10, "lost_above_m": 20,
      "ranges": {"model_factor": [0.8, 1.2], "weight_factor": [0.98, 1.02], "current_speed_m_s": [0, 0.3],
                 "nav_position_m": [0, 0.01], "nav_bias_m": [0, 0.05], "delay_s": [0, 0.05]}})");
  nlohmann::json doc = {{"settings", settings}, {"runs", nlohmann::json::array()}};
  doc["runs"].push_back({{"index", 0}, {"nitsmc", outcome(0.1, 0.2, 0.3, false)}, {"bsc", outcome(0.2, 0.1, 0.3, false)}});
  doc["runs"].push_back({{"index", 1}, {"nitsmc", outcome(0.5, 0.2, 0.3, false)}, {"bsc", outcome(nullptr, 0.1, 0.3, true)}});
  const std::string md = campaign_summary_markdown(doc);
  EXPECT_NE(md.find("| NITSMC | ξ | 0.100 | 0.500 | 0.500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| BSC | ξ | 0.200 | lost | lost |"), std::string::npos) << md;
  EXPECT_NE(md.find("| BSC | 1 of 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| NITSMC | 0 of 2 |"), std::string::npos) << md;
  // Paired on ξ: NITSMC smaller in both (the lost run counts), BSC in neither.
  EXPECT_NE(md.find("| ξ | 2 of 2 | 0 of 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| η | 0 of 2 | 2 of 2 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace quv::sim
