// quv-plant: the simulated vehicle on a CAN bus. It acts as the four ESCs and the navigation
// sensor of the flight controller (quv-fc), integrates the 6-DOF plant with the thruster model,
// and writes the same trajectory.csv and summary.json as quv-sim.
//
// Clocks: real time (default), or --lockstep, where simulated time advances by one navigation
// period only after the flight controller has answered the last navigation state with an ESC
// command, so a run is deterministic and as fast as the bus allows.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "quv/cli/cli_support.hpp"
#include "quv/hal/candump_log.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"
#include "quv/sim/metrics.hpp"
#include "quv/sim/params_json.hpp"
#include "quv/sim/plant_node.hpp"
#include "quv/sim/run_output.hpp"
#include "quv/sim/scenario.hpp"

using namespace quv;
using namespace quv::sim;

namespace {

int fail(int code, const std::string& msg) {
  std::cerr << "quv-plant: error: " << msg << "\n";
  return code;
}

bool fc_armed(int mode) { return mode >= 1 && mode <= 3; }

Sample sample_now(double t_s, ScenarioKind scenario, const ActuatedPlant& vehicle) {
  const TrajectoryPoint<double> ref = desired_trajectory(scenario, t_s);
  const DesiredMotion<double> d = desired_motion(ref, default_reference_limits<double>());
  return {t_s, vehicle.nav(), ref, d.phi_d, d.theta_d, d.w_d, vehicle.wrench(), 0u};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quv-plant: the simulated QUV as a CAN node (four ESCs and the navigation sensor)"};
  std::string iface, scenario_name = "helix", out_dir, log_path, params_file, nav_message = "full";
  int node_id = 20, fc_node = 10;
  double dt_s = 0.001, nav_hz = 100.0, esc_status_hz = 10.0, duration_s = 0.0, answer_timeout_s = 5.0,
         esc_timeout_s = kEscCommandTimeout_s;
  bool lockstep = false, start_on_arm = false;
  app.add_option("--can", iface, hal::kCanPortSpecHelp)->required()->check(hal::can_port_spec_problem);
  app.add_option("--node-id", node_id, "this node's ID (navigation and ESCs)")->check(CLI::Range(1, 127))->capture_default_str();
  app.add_option("--fc-node", fc_node, "the flight controller's node ID")->check(CLI::Range(1, 127))->capture_default_str();
  app.add_option("--scenario", scenario_name, "helix | aggressive | depth: the initial state, and the reference the log compares with")
      ->capture_default_str();
  app.add_option("--nav-message", nav_message,
                 "full | compact: quv.NavigationState (8 frames) or quv.CompactNavigationState (4 frames)")
      ->capture_default_str();
  app.add_option("--dt", dt_s, "plant integration step, s")->check(cli::positive_finite())->capture_default_str();
  app.add_option("--nav-hz", nav_hz, "navigation state rate, Hz (a whole number of plant steps)")
      ->check(cli::positive_finite())->capture_default_str();
  app.add_option("--esc-status-hz", esc_status_hz, "ESC Status rate per ESC, Hz")->check(cli::positive_finite())
      ->capture_default_str();
  app.add_option("--esc-timeout", esc_timeout_s, "the ESCs stop after this long without a RawCommand, s (0: never)")
      ->check(cli::non_negative_finite())->capture_default_str();
  app.add_option("--duration", duration_s, "simulated time to run, s (0: until SIGINT)")
      ->check(cli::non_negative_finite())->capture_default_str();
  app.add_flag("--lockstep", lockstep, "advance simulated time only after each ESC answer");
  app.add_flag("--start-on-arm", start_on_arm, "hold the vehicle and time at 0 until the flight controller reports armed");
  app.add_option("--answer-timeout", answer_timeout_s, "lockstep: give up when an answer takes longer than this, wall s")
      ->check(cli::positive_finite())->capture_default_str();
  app.add_option("--out", out_dir, "write trajectory.csv and summary.json here");
  app.add_option("--log", log_path, "write the bus traffic to FILE in candump log format");
  app.add_option("--params", params_file, "parameter file (its plant and thrusters)");
  std::string esc_dropout;
  app.add_option("--esc-dropout", esc_dropout,
                 "fault injection: ESC@SECONDS, that ESC (0-3) drops out at that simulated time (its motor stops, "
                 "it sends no more Status)");
  if (const int rc = cli::parse(app, argc, argv, "quv-plant"); rc >= 0) return rc;
  int dropout_esc = -1;
  double dropout_at_s = 0.0;
  if (!esc_dropout.empty()) {
    char rest = 0;
    if (std::sscanf(esc_dropout.c_str(), "%d@%lf%c", &dropout_esc, &dropout_at_s, &rest) != 2 || dropout_esc < 0 ||
        dropout_esc > 3 || !std::isfinite(dropout_at_s) || dropout_at_s < 0)
      return fail(2, "--esc-dropout wants ESC@SECONDS with ESC 0-3 and a time >= 0, e.g. 2@10 (got '" + esc_dropout + "')");
  }

  const auto scenario = parse_scenario(scenario_name);
  if (!scenario) return fail(2, "unknown scenario '" + scenario_name + "' (expected helix, aggressive or depth)");
  if (nav_message != "full" && nav_message != "compact")
    return fail(2, "unknown --nav-message '" + nav_message + "' (expected full or compact)");
  RunConfig cfg;  // for validation and the summary: the plant step and the navigation rate
  cfg.scenario = *scenario;
  cfg.dt_s = dt_s;
  cfg.control_hz = nav_hz;
  cfg.duration_s = duration_s > 0 ? duration_s : 1.0;
  cfg.actuators = ActuatorKind::Thrusters;
  cfg.esc_command_timeout_s = esc_timeout_s;
  if (std::string err = validate(cfg); !err.empty()) return fail(2, err);
  SimParams params;
  if (!params_file.empty())
    if (std::string err = load_params_file(params_file, params); !err.empty()) return fail(2, err);

  // The output folder first: a run must not end in an error it could have told at the start.
  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec || !std::filesystem::is_directory(out_dir)) return fail(1, "cannot create the output folder " + out_dir);
  }
  const std::unique_ptr<hal::HostCanPort> can = hal::open_can_port(iface);
  if (!can->ok()) return fail(1, can->error());
  hal::MonotonicClock wall;
  hal::SimulatedClock sim;
  // Log lines carry the wall clock (as candump -l), in lockstep too: the simulated time of a
  // state is in its NavigationState's timestamp.
  const hal::RealTimeClock log_clock;
  std::unique_ptr<hal::CandumpLogPort> logged;
  hal::CanPort* port = hal::with_optional_log(*can, log_clock, log_path, can->name(), logged);
  if (!port) return fail(1, "cannot write log " + log_path);

  const Plant plant(params.plant, /*hold_yaw=*/true);
  ActuatedPlant vehicle(plant, ActuatorKind::Thrusters, params.actuator_limit, params.thrusters, initial_state(*scenario),
                        esc_timeout_s);
  vehicle.set_current(params.current);
  PlantNode node(*port,
                 {uint8_t(node_id), uint8_t(fc_node), nav_message == "compact" ? NavMessage::kCompact : NavMessage::kFull},
                 vehicle);
  hal::install_stop_handlers();

  const long steps_per_nav = std::lround(1.0 / (nav_hz * dt_s));
  const uint64_t nav_period_us = uint64_t(std::llround(1e6 / nav_hz));
  const uint64_t esc_period_us = uint64_t(std::llround(1e6 / esc_status_hz));
  const uint64_t end_us = duration_s > 0 ? uint64_t(std::llround(duration_s * 1e6)) : UINT64_MAX;
  RunResult run;
  uint64_t t_us = 0, next_esc_us = 0, next_status_us = 0;
  // NodeStatus at 1 Hz of simulated time or of wall time, whichever comes first: in lockstep
  // either can run ahead (before the start simulated time stands still), and DroneCAN tools call
  // a node offline after 3 s of their clock.
  uint64_t next_status_wall_us = 0;
  auto heartbeat = [&](uint64_t sim_us) {
    if (sim_us < next_status_us && wall.now_us() < next_status_wall_us) return;
    node.publish_node_status(sim_us);
    next_status_us = sim_us + 1'000'000;
    next_status_wall_us = wall.now_us() + 1'000'000;
  };

  // Before the start: time stands at 0 and the navigation state is repeated, so the flight
  // controller can be armed against a fresh state.
  if (start_on_arm) {
    const uint64_t give_up = wall.now_us() + 120'000'000;
    while (!fc_armed(node.fc_mode())) {
      if (hal::stop_requested()) return fail(1, "stopped before the flight controller armed");
      if (wall.now_us() > give_up) return fail(1, "the flight controller did not arm within 120 s");
      node.publish_nav(0);
      heartbeat(0);
      const uint64_t until = wall.now_us() + 20'000;
      while (wall.now_us() < until) {
        hal::wait_readable(can->native_handle(), 5);
        node.poll(0);
      }
    }
    // Lockstep: let the answers to the repeated states die out, so the first answer taken is to
    // t = 0. In real time the flight controller commands every period whatever it hears, so the
    // bus never goes quiet (waiting for it hung the run, the navigation going stale meanwhile).
    uint64_t quiet_since = wall.now_us();
    while (lockstep && wall.now_us() - quiet_since < 200'000) {
      if (hal::wait_readable(can->native_handle(), 20) && node.poll(0) >= 0) quiet_since = wall.now_us();
    }
  }

  int rc = 0;
  const uint64_t wall_start = wall.now_us();
  next_status_us = next_status_wall_us = 0;  // the run's first period says so at once
  while (!hal::stop_requested() && t_us <= end_us) {
    sim.set(t_us);
    if (!lockstep) {  // real time: wait for this period's start on the wall clock
      hal::sleep_until_us(wall_start + t_us);
      node.poll(wall.now_us());
    }
    if (dropout_esc >= 0 && t_us == uint64_t(std::llround(dropout_at_s * 1e6 / nav_period_us)) * nav_period_us) {
      vehicle.set_motor_fault(dropout_esc, MotorFault::kStopped);
      node.set_esc_report(dropout_esc, EscReport::kSilent);
      std::fprintf(stderr, "quv-plant: t=%.3f s: ESC %d drops out (fault injection)\n", t_us * 1e-6, dropout_esc);
    }
    node.publish_nav(t_us);
    if (t_us >= next_esc_us) {
      node.publish_esc_status();
      next_esc_us += esc_period_us;
    }
    heartbeat(t_us);
    if (lockstep) {
      const uint64_t deadline = wall.now_us() + uint64_t(answer_timeout_s * 1e6);
      while (node.poll(t_us) == 0) {
        if (hal::stop_requested()) break;
        if (wall.now_us() > deadline) {
          std::fprintf(stderr, "quv-plant: error: no ESC command within %.1f s of the state at t = %.3f s\n",
                       answer_timeout_s, t_us * 1e-6);
          rc = 1;
          break;
        }
        hal::wait_readable(can->native_handle(), 50);
        heartbeat(t_us);  // simulated time stands still while the flight controller thinks
      }
      if (rc) break;
    }
    run.samples.push_back(sample_now(t_us * 1e-6, *scenario, vehicle));
    if (t_us + nav_period_us > end_us) break;
    for (long i = 0; i < steps_per_nav; ++i) {
      if (!lockstep && i > 0) {
        // Real time: each plant step at its own wall time, taking the commands that came meanwhile.
        hal::sleep_until_us(wall_start + t_us + uint64_t(std::llround(i * dt_s * 1e6)));
        node.poll(wall.now_us());
      }
      vehicle.step(dt_s);
    }
    t_us += nav_period_us;
  }

  std::fprintf(stderr, "quv-plant: t=%.3f s esc_commands=%u rejected=%u esc_timeouts=%u bus_rejected=%u fc_mode=%d\n",
               t_us * 1e-6, node.counters().esc_commands, node.counters().esc_commands_rejected,
               vehicle.thrusters().command_timeouts(), node.node().rx_stats().total_rejected(), node.fc_mode());
  if (!out_dir.empty() && !run.samples.empty()) {
    cfg.duration_s = run.samples.back().t_s;
    if (std::string err = write_trajectory_csv(out_dir + "/trajectory.csv", run); !err.empty()) return fail(1, err);
    nlohmann::json doc = summary_to_json(cfg, summarize(cfg.scenario, run));
    doc["source"] = lockstep ? "quv-plant --lockstep" : "quv-plant";
    if (std::string err = write_json(out_dir + "/summary.json", doc); !err.empty()) return fail(1, err);
  }
  return rc;
}
