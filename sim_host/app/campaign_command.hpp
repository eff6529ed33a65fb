#pragma once
// quv-sim campaign and quv-sim campaign-merge (README, "Robustness campaign").
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace quv::sim {

struct CampaignOptions {
  CLI::App* cmd = nullptr;
  int runs = 200;
  std::string out_dir = "out/campaign";
  std::string scenario = "helix";
  double duration_s = 800.0;
  double steady_from_s = 100.0;
  double lost_above_m = 20.0;
  double current_max_m_s = 0.3;
  std::string seed_text = "1";
  std::string jobs_text;  // default: every core
  std::string shard;      // K/N
  std::string params_file;
  std::string actuators = "thrusters";
  std::string outer_law;  // empty: the parameter file's
  std::string scalar;     // empty: the parameter file's
  std::string yaw = "held";
  std::string heading;    // empty: the parameter file's
  bool no_plots = false;
};

struct MergeOptions {
  CLI::App* cmd = nullptr;
  std::vector<std::string> inputs;  // part files, or folders holding them
  std::string out_dir;
  bool no_plots = false;
};

void add_campaign_commands(CLI::App& app, CampaignOptions& c, MergeOptions& m);
/// Exit status: 0, 1 (I/O, plots), 2 (bad usage or input, one line).
int run_campaign_command(const CampaignOptions& c);
int run_merge_command(const MergeOptions& m);

}  // namespace quv::sim
