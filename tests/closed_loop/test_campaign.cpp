// quv-sim campaign: a run's result depends on (seed, index) only, so the campaign is the same
// JSON whatever the job count or the sharding; its draws stay in their stated ranges; and NITSMC
// and BSC fly the very conditions the JSON records. Short runs (30 s at dt 0.01, judged from 10 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "quv/sim/campaign.hpp"
#include "quv/sim/campaign_json.hpp"
#include "quv/sim/metrics.hpp"
#include "quv/sim/params_json.hpp"

namespace quv::sim {
namespace {

CampaignSettings short_campaign() {
  CampaignSettings s;
  s.runs = 5;
  s.seed = 7;
  s.duration_s = 30;
  s.steady_from_s = 10;
  return s;
}

std::string campaign_text(const CampaignSettings& s, int k, int n, int jobs) {
  const SimParams base;
  return campaign_to_json(settings_to_json(s, base), run_campaign(s, base, k, n, jobs), k, n == 1 ? 0 : n).dump(2);
}

TEST(Campaign, SameJsonWithOneJobTwoJobsAndShardedThenMerged) {
  const CampaignSettings s = short_campaign();
  const std::string one = campaign_text(s, 1, 1, 1);
  EXPECT_EQ(campaign_text(s, 1, 1, 2), one);
  EXPECT_EQ(campaign_text(s, 1, 1, 7), one);  // more threads than flights

  // Each part goes through its text, as it does between machines.
  std::vector<nlohmann::json> parts;
  for (int k : {2, 1}) parts.push_back(nlohmann::json::parse(campaign_text(s, k, 2, 2)));
  EXPECT_EQ(parts[0]["runs"].size() + parts[1]["runs"].size(), 5u);
  nlohmann::json merged;
  ASSERT_EQ(merge_parts(parts, merged), "");
  EXPECT_EQ(merged.dump(2), one);

  // Not the same because nothing differs: the runs' conditions and results do.
  const nlohmann::json doc = nlohmann::json::parse(one);
  EXPECT_NE(doc["runs"][0]["conditions"], doc["runs"][1]["conditions"]);
  EXPECT_NE(doc["runs"][0]["nitsmc"], doc["runs"][1]["nitsmc"]);
}

TEST(Campaign, MergeRefusesIncompleteOrMixedParts) {
  const CampaignSettings s = short_campaign();
  const nlohmann::json p1 = nlohmann::json::parse(campaign_text(s, 1, 2, 1));
  const nlohmann::json p2 = nlohmann::json::parse(campaign_text(s, 2, 2, 1));
  nlohmann::json merged;
  EXPECT_NE(merge_parts({p1}, merged), "");      // 2/2 missing
  EXPECT_NE(merge_parts({p1, p1}, merged), "");  // 1/2 twice
  CampaignSettings other = s;
  other.seed = 8;
  const nlohmann::json q2 = nlohmann::json::parse(campaign_text(other, 2, 2, 1));
  EXPECT_NE(merge_parts({p1, q2}, merged), "");  // two campaigns
  EXPECT_EQ(merge_parts({p1, p2}, merged), "");

  // A part cut or edited by hand: refused with the reason, before anything reads what is missing.
  nlohmann::json cut = p2;
  cut["runs"][0].erase("bsc");
  EXPECT_EQ(merge_parts({p1, cut}, merged), "run 1: bsc's results are incomplete");
  cut = p2;
  cut["runs"][0]["nitsmc"]["max_abs_error_after_steady_m"]["eta"] = "far";
  EXPECT_EQ(merge_parts({p1, cut}, merged), "run 1: nitsmc's results are incomplete");
  cut = p2;
  cut["settings"]["ranges"].erase("delay_s");
  nlohmann::json cut1 = p1;
  cut1["settings"] = cut["settings"];
  EXPECT_EQ(merge_parts({cut1, cut}, merged), "the settings' range delay_s is not two numbers");
}

TEST(Campaign, DrawnConditionsLieInTheirStatedRanges) {
  const CampaignSettings s;  // the defaults quv-sim campaign uses
  double lo = 2, hi = 0, speed_hi = 0, delay_hi = 0;
  std::set<uint64_t> seeds;
  for (int i = 0; i < 500; ++i) {
    const RunConditions c = draw_conditions(s, i);
    for (double f : c.model.factor) {
      ASSERT_GE(f, 0.8);
      ASSERT_LE(f, 1.2);
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    ASSERT_GE(c.model.weight_factor, 0.98);
    ASSERT_LE(c.model.weight_factor, 1.02);
    ASSERT_GE(c.current_speed_m_s, 0.0);
    ASSERT_LE(c.current_speed_m_s, 0.3);
    ASSERT_GE(c.current_direction_rad, 0.0);
    ASSERT_LT(c.current_direction_rad, 2 * M_PI);
    for (double v : {c.nav_position_m, c.nav_velocity_m_s, c.nav_bias_m / 5}) {
      ASSERT_GE(v, 0.0);
      ASSERT_LE(v, 0.01);
    }
    for (double v : {c.nav_attitude_rad, c.nav_rate_rad_s}) {
      ASSERT_GE(v, 0.0);
      ASSERT_LE(v, 0.002);
    }
    ASSERT_GE(c.delay_s, 0.0);
    ASSERT_LE(c.delay_s, 0.05);
    speed_hi = std::max(speed_hi, c.current_speed_m_s);
    delay_hi = std::max(delay_hi, c.delay_s);
    ASSERT_LT(c.seed, uint64_t(1) << 53);
    seeds.insert(c.seed);
    // The same (seed, index), the same draw: nothing else enters it.
    ASSERT_EQ(draw_conditions(s, i).model.factor, c.model.factor);
  }
  EXPECT_EQ(seeds.size(), 500u);
  // The ranges are used, not only respected.
  EXPECT_LT(lo, 0.81);
  EXPECT_GT(hi, 1.19);
  EXPECT_GT(speed_hi, 0.29);
  EXPECT_GT(delay_hi, 0.049);
}

// The conditions the JSON records, turned into a parameter file by this test's own reading of
// them, give both controllers exactly the campaign's figures: both flew what is recorded.
TEST(Campaign, BothControllersFlyTheRecordedConditions) {
  CampaignSettings s = short_campaign();
  s.runs = 2;
  const SimParams base;
  const nlohmann::json doc = campaign_to_json(settings_to_json(s, base), run_campaign(s, base, 1, 1, 2), 1, 0);
  const nlohmann::json defaults = params_to_json(base);
  for (const nlohmann::json& run : doc["runs"]) {
    const nlohmann::json& c = run["conditions"];
    nlohmann::json file;
    for (const auto& [name, factor] : c["model_factor"].items())
      file["controller"]["model"][name] = defaults["controller"]["model"][name].get<double>() * factor.get<double>();
    const double speed = c["current_speed_m_s"], dir = c["current_direction_rad"];
    file["current"]["mean_m_s"] = {{"xi", speed * std::cos(dir)}, {"eta", speed * std::sin(dir)}, {"zeta", 0.0}};
    file["navigation"] = {{"noise",
                           {{"position_m", c["nav_position_m"]},
                            {"attitude_rad", c["nav_attitude_rad"]},
                            {"velocity_m_s", c["nav_velocity_m_s"]},
                            {"rate_rad_s", c["nav_rate_rad_s"]}}},
                          {"bias", {{"position_m", c["nav_bias_m"]}}},
                          {"delay_s", c["delay_s"]},
                          {"seed", run["seed"]}};
    SimParams p;
    ASSERT_EQ(apply_params(file, p), "");
    for (ControllerKind k : kCampaignControllers) {
      RunConfig cfg;
      cfg.controller = k;
      cfg.duration_s = 30;
      cfg.dt_s = 0.01;
      cfg.actuators = ActuatorKind::Thrusters;
      const RunSummary sum = summarize(ScenarioKind::Helix, run_closed_loop(cfg, p), 10.0);
      const nlohmann::json& got = run[controller_name(k)];
      const char* axes[3] = {"xi", "eta", "zeta"};
      for (int i = 0; i < 3; ++i) {
        const Range& b = sum.error_band_after_100s[i];
        EXPECT_EQ(got["max_abs_error_after_steady_m"][axes[i]].get<double>(), std::max(-b.min, b.max))
            << controller_name(k) << " run " << run["index"] << " " << axes[i];
      }
      EXPECT_FALSE(got["lost"].get<bool>());
    }
  }
}

// Run 37 of the 200-run campaign (seed 1) on the aggressive curve: BSC on the paper's law, a
// 0.26 m/s current. It tumbles at 319 s (the paper's law sits metres off in such a current and
// its pitch runs off, docs/control.md) and comes to rest upright with its integrated roll at
// -2 pi. Before the navigation state wrapped the angles, the controller rejected every step from
// there on (47,933 of 80,001) and the run was lost 130 m away; now it takes up the curve again.
TEST(Campaign, AVehicleThatTumbledIsFlownAgainOnceUpright) {
  CampaignSettings s;
  s.scenario = ScenarioKind::Aggressive;
  const SimParams base;
  const RunConditions c = draw_conditions(s, 37);
  ASSERT_NEAR(c.current_speed_m_s, 0.26, 0.005) << "the campaign's run 37";
  const ControllerOutcome o = fly(s, apply_conditions(base, c), ControllerKind::Bsc);
  EXPECT_FALSE(o.lost);
  EXPECT_GT(o.rejected_steps, 0u) << "the tumble itself is still rejected";
  EXPECT_LT(o.rejected_steps, 10000u);
  for (int i = 0; i < 3; ++i) EXPECT_LT(o.max_abs_error_m[i], 15.0) << i;
}

}  // namespace
}  // namespace quv::sim
