// quv-sim: the scenario runner. Runs the paper's scenarios in one process (plant + controller),
// compares the two inner loops, and replays recorded inputs open-loop.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "campaign_command.hpp"
#include "plots.hpp"
#include "quv/cli/cli_support.hpp"
#include "quv/sim/law_scalar_names.hpp"
#include "quv/sim/metrics.hpp"
#include "quv/sim/outer_law_names.hpp"
#include "quv/sim/yaw_options.hpp"
#include "quv/sim/paper_report.hpp"
#include "quv/sim/params_json.hpp"
#include "quv/sim/replay.hpp"
#include "quv/sim/run_output.hpp"
#include "quv/sim/simulation.hpp"

namespace fs = std::filesystem;
using namespace quv;
using namespace quv::sim;

namespace {

// Exit codes: 0 ok, 1 run problem (I/O, plots), 2 bad command line or input.
constexpr int kExitRunError = 1;
constexpr int kExitBadInput = 2;

int fail(int code, const std::string& message) {
  std::cerr << "quv-sim: error: " << message << "\n";
  return code;
}

std::string make_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create output folder " + dir + ": " + ec.message();
  return "";
}

struct CommonOptions {
  std::string scenario = "helix";
  std::string params_file;
  std::string out_dir;
  double duration_s = 800.0;
  double dt_s = 0.01;
  double control_hz = 100.0;
  std::string actuators = "ideal";
  std::string outer_law;  // empty: the parameter file's (the paper's by default)
  std::string scalar;     // empty: the parameter file's (double by default)
  std::string yaw = "held";
  std::string heading;    // empty: the parameter file's (off by default)
  bool no_plots = false;
};

void add_common(CLI::App* cmd, CommonOptions& o, bool with_scenario_default) {
  auto* s = cmd->add_option("--scenario", o.scenario, "helix | aggressive | depth");
  if (!with_scenario_default) s->required();
  cmd->add_option("--duration", o.duration_s, "simulated time, s")->capture_default_str();
  cmd->add_option("--dt", o.dt_s, "plant integration step, s")->capture_default_str();
  cmd->add_option("--control-hz", o.control_hz, "controller rate, Hz (a whole number of plant steps)")
      ->capture_default_str();
  cmd->add_option("--params", o.params_file, "parameter file (JSON, see docs/parameters.md)");
  cmd->add_option("--actuators", o.actuators, "ideal (U acts directly, as in the paper) | thrusters (allocation, ESC, motors)")
      ->capture_default_str();
  cmd->add_option("--outer-law", o.outer_law, "outer law: " + outer_law_names() + " (default: the parameter file's, paper)");
  cmd->add_option("--scalar", o.scalar,
                  "the law's arithmetic: " + law_scalar_names() + " (default: the parameter file's, double)");
  cmd->add_option("--yaw", o.yaw, "held (psi = r = 0, as in the paper) | free (6-DOF yaw, the propellers' reaction torques)")
      ->capture_default_str();
  cmd->add_option("--heading", o.heading, "on | off: the heading loop on a free yaw (default: the parameter file's, off)");
  cmd->add_flag("--no-plots", o.no_plots, "write the CSV and JSON only");
}

// Builds and checks what every simulating command needs. Returns "" or the problem.
std::string prepare(const CommonOptions& o, const std::string& controller, RunConfig& cfg, SimParams& params) {
  const auto scenario = parse_scenario(o.scenario);
  if (!scenario) return "unknown scenario '" + o.scenario + "' (expected helix, aggressive or depth)";
  cfg.scenario = *scenario;
  if (!parse_controller(controller, cfg.controller))
    return "unknown controller '" + controller + "' (expected nitsmc or bsc)";
  if (!parse_actuators(o.actuators, cfg.actuators))
    return "unknown actuators '" + o.actuators + "' (expected ideal or thrusters)";
  cfg.duration_s = o.duration_s;
  cfg.dt_s = o.dt_s;
  cfg.control_hz = o.control_hz;
  if (std::string err = parse_yaw_option(o.yaw, cfg.yaw_free); !err.empty()) return err;
  if (std::string err = validate(cfg); !err.empty()) return err;
  if (!o.params_file.empty())
    if (std::string err = load_params_file(o.params_file, params); !err.empty()) return err;
  if (std::string err = apply_heading_option(o.heading, params); !err.empty()) return err;
  if (std::string err = apply_outer_law_option(o.outer_law, params); !err.empty()) return err;
  return apply_scalar_option(o.scalar, params);
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();  // the buffer reaches the file only here: check after it
  return out.fail() ? "cannot write " + path : "";
}

// A run (or replay) whose state left the physical range at t_s: status 1, what to check, and
// where the trajectory up to there is.
int fail_diverged(const char* what, double t_s, const char* check, const std::string& path) {
  char when[32];
  std::snprintf(when, sizeof when, "%.3f", t_s);
  return fail(kExitRunError, std::string("the ") + what + " diverged at t = " + when +
                                 " s (the vehicle's state is no longer finite or physical; check the " + check + "); " +
                                 path + " holds it up to there");
}

// One closed-loop run into `dir`: trajectory.csv, summary.json and (unless disabled) the plots.
int run_into(const RunConfig& cfg, const SimParams& params, const std::string& dir, bool plots, nlohmann::json* summary) {
  if (std::string err = make_dir(dir); !err.empty()) return fail(kExitRunError, err);
  // A line now and then on a run that takes more than a few seconds of wall time.
  const auto started = std::chrono::steady_clock::now();
  auto last_line = started;
  const RunResult run = run_closed_loop(cfg, params, [&](double t_s) {
    const auto now = std::chrono::steady_clock::now();
    if (now - started < std::chrono::seconds(3) || now - last_line < std::chrono::seconds(5)) return;
    last_line = now;
    std::fprintf(stderr, "quv-sim: %s: t = %.0f of %.0f s (%.0f %%)\n", dir.c_str(), t_s, cfg.duration_s,
                 100.0 * t_s / cfg.duration_s);
  });
  const nlohmann::json doc = summary_to_json(cfg, summarize(cfg.scenario, run));
  if (std::string err = write_trajectory_csv(dir + "/trajectory.csv", run); !err.empty()) return fail(kExitRunError, err);
  if (std::string err = write_json(dir + "/summary.json", doc); !err.empty()) return fail(kExitRunError, err);
  if (summary) *summary = doc;
  if (run.diverged()) return fail_diverged("run", run.diverged_at_s, "parameters", dir + "/trajectory.csv");
  if (run.rejected_steps > 0)
    std::cerr << "quv-sim: warning: the controller rejected " << run.rejected_steps
              << " control steps (zero output); see the flags column of trajectory.csv\n";
  if (plots)
    if (std::string err = run_plot_script("plot_run.py", "'" + dir + "'"); !err.empty()) return fail(kExitRunError, err);
  std::cout << "wrote " << dir << "/trajectory.csv, summary.json" << (plots ? " and plots" : "") << "\n";
  return 0;
}

// Both controllers on one scenario into dir/nitsmc, dir/bsc, plus dir/comparison.{json,md,png}.
int compare_into(RunConfig cfg, const SimParams& params, const std::string& dir, bool plots, nlohmann::json& table) {
  table = nlohmann::json::array();
  for (ControllerKind k : {ControllerKind::Nitsmc, ControllerKind::Bsc}) {
    cfg.controller = k;
    nlohmann::json summary;
    if (int rc = run_into(cfg, params, dir + "/" + controller_name(k), plots, &summary); rc != 0) return rc;
    table.push_back(summary);
  }
  if (std::string err = write_json(dir + "/comparison.json", table); !err.empty()) return fail(kExitRunError, err);
  if (std::string err = write_text(dir + "/comparison.md", comparison_markdown(table)); !err.empty())
    return fail(kExitRunError, err);
  if (plots)
    if (std::string err = run_plot_script("plot_compare.py", "'" + dir + "'"); !err.empty()) return fail(kExitRunError, err);
  std::cout << "wrote " << dir << "/comparison.md" << (plots ? " and comparison.png" : "") << "\n";
  return 0;
}

}  // namespace

namespace {
int run(int argc, char** argv) {
  CLI::App app{"quv-sim: closed-loop simulation of the quadrotor underwater vehicle (NITSMC and BSC)"};
  app.require_subcommand(1);

  CommonOptions run_opt;
  std::string controller = "nitsmc";
  auto* run_cmd = app.add_subcommand("run", "run one scenario with one controller");
  add_common(run_cmd, run_opt, false);
  run_cmd->add_option("--controller", controller, "nitsmc | bsc")->capture_default_str();
  run_cmd->add_option("--out", run_opt.out_dir, "output folder (default out/<scenario>-<controller>)");

  CommonOptions cmp_opt;
  auto* cmp_cmd = app.add_subcommand("compare", "run NITSMC and BSC on one scenario; one plot and table");
  add_common(cmp_cmd, cmp_opt, false);
  cmp_cmd->add_option("--out", cmp_opt.out_dir, "output folder (default out/compare-<scenario>)");

  std::string inputs, x0_text, replay_out;
  double replay_dt = 0.01;
  std::string replay_params;
  auto* rep_cmd = app.add_subcommand("replay", "drive the plant open-loop from a CSV of t,U1,U2,U3");
  rep_cmd->add_option("--inputs", inputs, "CSV with a header naming t,U1,U2,U3")->required();
  rep_cmd->add_option("--x0", x0_text, "initial state xi,eta,zeta,phi,theta,u,v,w,p,q")->required();
  rep_cmd->add_option("--dt", replay_dt, "integration step, s")->capture_default_str();
  rep_cmd->add_option("--params", replay_params, "parameter file (its plant section is used)");
  rep_cmd->add_option("--out", replay_out, "output folder")->required();

  std::string paper_out = "out/paper";
  bool paper_no_plots = false;
  auto* paper_cmd = app.add_subcommand(
      "paper", "the main job: all three scenarios, both controllers, exact and mismatched model; plots and summary.md");
  paper_cmd->add_option("--out", paper_out, "output folder")->capture_default_str();
  paper_cmd->add_flag("--no-plots", paper_no_plots, "write the CSV, JSON and Markdown only");

  auto* par_cmd = app.add_subcommand("params", "print the default parameter file");
  auto* laws_cmd = app.add_subcommand("outer-laws", "list the outer laws --outer-law takes, one a line, the paper's first");

  CampaignOptions campaign_opt;
  MergeOptions merge_opt;
  add_campaign_commands(app, campaign_opt, merge_opt);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return fail(kExitBadInput, e.what());
  }

  if (*laws_cmd) {
    for (OuterLawKind k : kOuterLaws) std::cout << outer_law_name(k) << "\n";
    return 0;
  }

  if (*par_cmd) {
    std::cout << params_to_json(SimParams{}).dump(2) << "\n";
    return 0;
  }

  if (*campaign_opt.cmd) return run_campaign_command(campaign_opt);
  if (*merge_opt.cmd) return run_merge_command(merge_opt);

  if (*run_cmd) {
    RunConfig cfg;
    SimParams params;
    if (std::string err = prepare(run_opt, controller, cfg, params); !err.empty()) return fail(kExitBadInput, err);
    const std::string dir = run_opt.out_dir.empty() ? "out/" + run_opt.scenario + "-" + controller : run_opt.out_dir;
    return run_into(cfg, params, dir, !run_opt.no_plots, nullptr);
  }

  if (*cmp_cmd) {
    RunConfig cfg;
    SimParams params;
    if (std::string err = prepare(cmp_opt, "nitsmc", cfg, params); !err.empty()) return fail(kExitBadInput, err);
    const std::string dir = cmp_opt.out_dir.empty() ? "out/compare-" + cmp_opt.scenario : cmp_opt.out_dir;
    nlohmann::json table;
    return compare_into(cfg, params, dir, !cmp_opt.no_plots, table);
  }

  if (*paper_cmd) {
    if (std::string err = make_dir(paper_out); !err.empty()) return fail(kExitRunError, err);
    nlohmann::json exact = nlohmann::json::array(), mismatch = nlohmann::json::array();
    for (ScenarioKind k : {ScenarioKind::Helix, ScenarioKind::Aggressive, ScenarioKind::Depth}) {
      RunConfig cfg;
      cfg.scenario = k;
      cfg.dt_s = 0.01;
      SimParams params;
      for (bool wrong_model : {false, true}) {
        if (wrong_model) params.controller.model = mismatched_model(params.plant);
        const std::string dir = paper_out + "/" + (wrong_model ? "mismatch-" : "") + scenario_name(k);
        nlohmann::json table;
        if (int rc = compare_into(cfg, params, dir, !paper_no_plots, table); rc != 0) return rc;
        for (const auto& s : table) (wrong_model ? mismatch : exact).push_back(s);
      }
    }
    const std::string path = paper_out + "/summary.md";
    if (std::string err = write_text(path, paper_report_markdown(exact, mismatch)); !err.empty())
      return fail(kExitRunError, err);
    std::cout << "wrote " << path << "\n";
    return 0;
  }

  // replay
  SimParams params;
  if (!replay_params.empty())
    if (std::string err = load_params_file(replay_params, params); !err.empty()) return fail(kExitBadInput, err);
  if (!std::isfinite(replay_dt) || replay_dt <= 0) return fail(kExitBadInput, "dt must be a positive number of seconds");
  NavState<double> x0{};
  if (std::string err = parse_initial_state(x0_text, x0); !err.empty()) return fail(kExitBadInput, err);
  std::vector<InputRow> rows;
  if (std::string err = read_input_csv(inputs, rows); !err.empty()) return fail(kExitBadInput, err);
  const double replay_samples = (rows.back().t_s - rows.front().t_s) / replay_dt + 1.0;
  if (!(replay_samples <= kMaxRunSamples)) {
    char need[96];
    std::snprintf(need, sizeof need, "%.3g samples (%.3g GiB)", replay_samples,
                  replay_samples * double(sizeof(ReplaySample)) / double(1u << 30));
    return fail(kExitBadInput, std::string("the inputs span ") + need + " at this dt; at most " +
                                   std::to_string(long(kMaxRunSamples)) + ": a larger --dt or a shorter file");
  }
  if (std::string err = make_dir(replay_out); !err.empty()) return fail(kExitRunError, err);
  const Plant plant(params.plant, /*hold_yaw=*/true);
  const std::string path = replay_out + "/trajectory.csv";
  const std::vector<ReplaySample> samples = replay_inputs(plant, x0, rows, replay_dt);
  if (std::string err = write_replay_csv(path, samples); !err.empty()) return fail(kExitRunError, err);
  if (samples.size() < size_t(std::floor(replay_samples - 1.0 + 1e-9)) + 1)
    return fail_diverged("replay", samples.empty() ? rows.front().t_s : samples.back().t_s + replay_dt, "inputs", path);
  std::cout << "wrote " << path << "\n";
  return 0;
}
}  // namespace

// What it printed must have reached standard output (a full disk, a closed pipe: status 1).
int main(int argc, char** argv) { return quv::cli::finish(run(argc, argv), "quv-sim"); }
