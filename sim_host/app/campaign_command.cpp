#include "campaign_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "plots.hpp"
#include "quv/sim/campaign_json.hpp"
#include "quv/sim/campaign_summary.hpp"
#include "quv/sim/law_scalar_names.hpp"
#include "quv/sim/outer_law_names.hpp"
#include "quv/sim/yaw_options.hpp"
#include "quv/sim/params_json.hpp"
#include "quv/sim/run_output.hpp"

namespace fs = std::filesystem;

namespace quv::sim {

namespace {
constexpr int kExitRunError = 1;
constexpr int kExitBadInput = 2;
constexpr int kMaxRuns = 1000000;  // a larger campaign is sharded, not held in one process

int fail(int code, const std::string& message) {
  std::cerr << "quv-sim: error: " << message << "\n";
  return code;
}

// A whole number in [lo, hi], digits only (no sign, no spaces, no trailing text).
bool parse_count(const std::string& text, unsigned long long hi, unsigned long long& out) {
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  try {
    out = std::stoull(text);
  } catch (...) {
    return false;
  }
  return out <= hi;
}

// "K/N" with 1 <= K <= N. Returns "" or the problem.
std::string parse_shard(const std::string& text, int& k, int& n) {
  const size_t slash = text.find('/');
  unsigned long long kk = 0, nn = 0;
  if (slash == std::string::npos || !parse_count(text.substr(0, slash), 1000000, kk) ||
      !parse_count(text.substr(slash + 1), 1000000, nn))
    return "--shard must be K/N, two whole numbers (got '" + text + "')";
  if (nn < 1 || kk < 1 || kk > nn) return "--shard " + text + ": K must be between 1 and N";
  k = static_cast<int>(kk);
  n = static_cast<int>(nn);
  return "";
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  return out.fail() ? "cannot write " + path : "";
}

std::string make_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  return ec ? "cannot create output folder " + dir + ": " + ec.message() : "";
}

// campaign.json, summary.md and the plot of a whole campaign, single-machine or merged alike.
int write_campaign(const nlohmann::json& doc, const std::string& dir, bool plots) {
  if (std::string err = make_dir(dir); !err.empty()) return fail(kExitRunError, err);
  if (std::string err = write_json(dir + "/campaign.json", doc); !err.empty()) return fail(kExitRunError, err);
  const std::string md = campaign_summary_markdown(doc);
  if (std::string err = write_text(dir + "/summary.md", md); !err.empty()) return fail(kExitRunError, err);
  if (plots)
    if (std::string err = run_plot_script("plot_campaign.py", "'" + dir + "'"); !err.empty()) return fail(kExitRunError, err);
  std::cout << md << "\nwrote " << dir << "/campaign.json, summary.md" << (plots ? " and campaign_errors.png" : "") << "\n";
  return 0;
}

// Prints "done of total, elapsed, to go" on stderr: over itself on a terminal, else a line now and then.
class ProgressLine {
 public:
  explicit ProgressLine(int total) : total_(total), tty_(isatty(STDERR_FILENO)), start_(Clock::now()), last_(start_) {}
  void update(int done) {
    const auto now = Clock::now();
    if (done < total_ && now - last_ < (tty_ ? std::chrono::milliseconds(500) : std::chrono::seconds(10))) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double left = done > 0 ? elapsed * (total_ - done) / done : 0.0;
    std::fprintf(stderr, "%squv-sim: campaign: %d of %d flights done, %.0f s elapsed, about %.0f s to go%s",
                 tty_ ? "\r" : "", done, total_, elapsed, left, tty_ && done < total_ ? "" : "\n");
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  int total_;
  bool tty_;
  Clock::time_point start_, last_;
};

// Every campaign-part-*.json in a folder, or the file itself.
std::string collect_parts(const std::string& input, std::vector<std::string>& files) {
  std::error_code ec;
  if (fs::is_directory(input, ec)) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(input, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("campaign-part-", 0) == 0 && e.path().extension() == ".json") found.push_back(e.path().string());
    }
    if (ec) return "cannot list " + input + ": " + ec.message();
    if (found.empty()) return "no campaign-part-*.json in " + input;
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
    return "";
  }
  if (!fs::exists(input, ec)) return "no such file or folder: " + input;
  files.push_back(input);
  return "";
}

std::string read_part(const std::string& path, nlohmann::json& doc) {
  std::ifstream in(path);
  if (!in) return "cannot open " + path;
  doc = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return path + " is not JSON";
  return "";
}
}  // namespace

void add_campaign_commands(CLI::App& app, CampaignOptions& c, MergeOptions& m) {
  c.cmd = app.add_subcommand("campaign",
                             "Monte Carlo: NITSMC and BSC under the same drawn wrong model, current, navigation noise and delay");
  c.cmd->add_option("--runs", c.runs, "runs per controller")->capture_default_str();
  c.cmd->add_option("--out", c.out_dir, "output folder")->capture_default_str();
  c.cmd->add_option("--scenario", c.scenario, "helix | aggressive | depth")->capture_default_str();
  c.cmd->add_option("--duration", c.duration_s, "simulated time per run, s")->capture_default_str();
  c.cmd->add_option("--steady-from", c.steady_from_s, "errors and chattering are judged from this time on, s")
      ->capture_default_str();
  c.cmd->add_option("--lost-above", c.lost_above_m, "a run is lost beyond this max |error| on an axis, m")
      ->capture_default_str();
  c.cmd->add_option("--current-max", c.current_max_m_s, "the current's mean speed is drawn in [0, this], m/s")
      ->capture_default_str();
  c.cmd->add_option("--seed", c.seed_text, "campaign seed; run i's conditions depend on (seed, i) only")
      ->capture_default_str();
  c.cmd->add_option("--jobs", c.jobs_text, "threads (default: every core)");
  c.cmd->add_option("--shard", c.shard, "K/N: only the runs with index % N == K-1, into campaign-part-K-of-N.json");
  c.cmd->add_option("--params", c.params_file, "parameter file: the plant and the controller the draws start from");
  c.cmd->add_option("--actuators", c.actuators, "thrusters | ideal")->capture_default_str();
  c.cmd->add_option("--outer-law", c.outer_law, "outer law of both controllers: " + outer_law_names() +
                                                     " (default: the parameter file's, paper)");
  c.cmd->add_option("--scalar", c.scalar, "the law's arithmetic: " + law_scalar_names() +
                                              " (default: the parameter file's, double)");
  c.cmd->add_option("--yaw", c.yaw, "held | free (then each run also draws the propellers' C_Q mismatch)")
      ->capture_default_str();
  c.cmd->add_option("--heading", c.heading, "on | off: the heading loop on a free yaw (default: the parameter file's)");
  c.cmd->add_flag("--no-plots", c.no_plots, "write the JSON and Markdown only");

  m.cmd = app.add_subcommand("campaign-merge", "join the parts of a sharded campaign into campaign.json and summary.md");
  m.cmd->add_option("parts", m.inputs, "part files, or folders holding campaign-part-*.json")->required();
  m.cmd->add_option("--out", m.out_dir, "output folder")->required();
  m.cmd->add_flag("--no-plots", m.no_plots, "write the JSON and Markdown only");
}

int run_campaign_command(const CampaignOptions& c) {
  CampaignSettings s;
  if (c.runs < 1 || c.runs > kMaxRuns)
    return fail(kExitBadInput, "--runs must be from 1 to " + std::to_string(kMaxRuns) + " (got " + std::to_string(c.runs) + ")");
  s.runs = c.runs;
  const auto scenario = parse_scenario(c.scenario);
  if (!scenario) return fail(kExitBadInput, "unknown scenario '" + c.scenario + "' (expected helix, aggressive or depth)");
  s.scenario = *scenario;
  if (!parse_actuators(c.actuators, s.actuators))
    return fail(kExitBadInput, "unknown actuators '" + c.actuators + "' (expected thrusters or ideal)");
  unsigned long long seed = 0;
  if (!parse_count(c.seed_text, ~0ull, seed)) return fail(kExitBadInput, "--seed must be a whole number >= 0 (got '" + c.seed_text + "')");
  s.seed = seed;
  unsigned long long jobs = std::max(1u, std::thread::hardware_concurrency());
  if (!c.jobs_text.empty() && (!parse_count(c.jobs_text, 4096, jobs) || jobs < 1))
    return fail(kExitBadInput, "--jobs must be a whole number from 1 to 4096 (got '" + c.jobs_text + "')");
  int shard_k = 1, shard_n = 0;
  if (!c.shard.empty())
    if (std::string err = parse_shard(c.shard, shard_k, shard_n); !err.empty()) return fail(kExitBadInput, err);
  s.duration_s = c.duration_s;
  s.steady_from_s = c.steady_from_s;
  if (!std::isfinite(c.lost_above_m) || c.lost_above_m <= 0) return fail(kExitBadInput, "--lost-above must be a positive number of metres");
  s.lost_above_m = c.lost_above_m;
  // The plant takes currents up to 5 m/s per axis (docs/parameters.md); the sea beyond 2 m/s is rare.
  if (!(c.current_max_m_s >= 0 && c.current_max_m_s <= 5))
    return fail(kExitBadInput, "--current-max must be a speed from 0 to 5 m/s");
  s.current_max_m_s = c.current_max_m_s;
  if (std::string err = parse_yaw_option(c.yaw, s.yaw_free); !err.empty()) return fail(kExitBadInput, err);
  if (std::string err = validate(run_config(s, ControllerKind::Nitsmc)); !err.empty()) return fail(kExitBadInput, err);
  if (!std::isfinite(c.steady_from_s) || c.steady_from_s < 0 || !(c.steady_from_s < c.duration_s))
    return fail(kExitBadInput, "--steady-from must be a time >= 0 before the end of the run (--duration)");
  SimParams base;
  if (!c.params_file.empty())
    if (std::string err = load_params_file(c.params_file, base); !err.empty()) return fail(kExitBadInput, err);
  if (std::string err = apply_outer_law_option(c.outer_law, base); !err.empty()) return fail(kExitBadInput, err);
  if (std::string err = apply_scalar_option(c.scalar, base); !err.empty()) return fail(kExitBadInput, err);
  if (std::string err = apply_heading_option(c.heading, base); !err.empty()) return fail(kExitBadInput, err);
  if (std::string err = make_dir(c.out_dir); !err.empty()) return fail(kExitRunError, err);

  const int mine = shard_n > 0 ? (s.runs - shard_k + shard_n) / shard_n : s.runs;
  ProgressLine line(2 * mine);
  const std::vector<CampaignRun> runs = run_campaign(s, base, shard_k, std::max(shard_n, 1), static_cast<int>(jobs),
                                                     [&](int done, int) { line.update(done); });
  const nlohmann::json doc = campaign_to_json(settings_to_json(s, base), runs, shard_k, shard_n);
  if (shard_n == 0) return write_campaign(doc, c.out_dir, !c.no_plots);
  const std::string path = c.out_dir + "/" + part_file_name(shard_k, shard_n);
  if (std::string err = write_json(path, doc); !err.empty()) return fail(kExitRunError, err);
  std::cout << "wrote " << path << " (" << runs.size() << " runs); join the parts with quv-sim campaign-merge\n";
  return 0;
}

int run_merge_command(const MergeOptions& m) {
  std::vector<std::string> files;
  for (const std::string& in : m.inputs)
    if (std::string err = collect_parts(in, files); !err.empty()) return fail(kExitBadInput, err);
  std::vector<nlohmann::json> parts(files.size());
  for (size_t i = 0; i < files.size(); ++i)
    if (std::string err = read_part(files[i], parts[i]); !err.empty()) return fail(kExitBadInput, err);
  nlohmann::json merged;
  if (std::string err = merge_parts(parts, merged); !err.empty()) return fail(kExitBadInput, err);
  return write_campaign(merged, m.out_dir, !m.no_plots);
}

}  // namespace quv::sim
