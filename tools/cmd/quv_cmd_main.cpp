// quv-cmd: the operator's tool on the bus. Arms and disarms the flight controller, starts a
// built-in trajectory, streams setpoints from a CSV, reads the controller's status, asks a node who
// it is (uavcan.protocol.GetNodeInfo), lists the nodes on the bus, reads and sets the flight
// controller's parameters and restarts it. It confirms an arm or disarm by the mode the flight
// controller reports in its NodeStatus, and a parameter by the value it answers with, never by
// assuming the command was taken.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bus_link.hpp"
#include "node_queries.hpp"
#include "param_commands.hpp"
#include "quv/cli/cli_support.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"
#include "quv/sim/csv_columns.hpp"

using namespace quv;
using namespace quv::dronecan;
using quv::cmd::FcStatus;
using quv::cmd::Link;
using quv::cmd::kPrioCommand;
using quv::cmd::kPrioSetpoint;

namespace {

int fail(int code, const std::string& msg) {
  std::fprintf(stderr, "quv-cmd: error: %s\n", msg.c_str());
  return code;
}
const char* mode_name(int m) { return cmd::fc_mode_name(m); }

// Sends the ArmCommand (after `before`, if given, every time) until the flight controller reports
// `mode`, or the timeout passes. Repeating both is harmless: until the mode changes, a repeated
// TrajectoryCommand only moves the trajectory's start to the latest one received.
int command_mode(Link& link, uint8_t fc_node, uint8_t mode, double timeout_s,
                 const TrajectoryCommand* before = nullptr) {
  ArmCommand cmd;
  cmd.target_node_id = fc_node;
  cmd.mode = mode;
  const uint64_t deadline = link.now_us() + uint64_t(timeout_s * 1e6);
  int rejected_before = -1;
  uint64_t next_send = 0;
  while (link.now_us() < deadline) {
    if (link.now_us() >= next_send) {
      if (before && !link.send(*before, kPrioCommand)) return fail(1, "the CAN port refused the frame");
      if (!link.send(cmd, kPrioCommand)) return fail(1, "the CAN port refused the frame");
      next_send = link.now_us() + 250'000;
    }
    const FcStatus& s = link.pump(20);
    if (!s.seen) continue;
    if (rejected_before < 0) rejected_before = s.rejected();
    if (s.mode() == mode) {
      std::printf("flight controller %u is %s\n", fc_node, mode_name(mode));
      return 0;
    }
  }
  const FcStatus& s = link.pump(0);
  if (!s.seen) return fail(1, "no NodeStatus from flight controller " + std::to_string(fc_node) + " (is quv-fc running?)");
  return fail(1, std::string("flight controller stays ") + mode_name(s.mode()) + " instead of " + mode_name(mode) +
                     "; its rejected-input count is " + std::to_string(s.rejected()) +
                     " (see quv-fc's status line for the reason; arming needs a fresh navigation state)");
}

bool parse_kind(const std::string& name, uint8_t& kind) {
  if (name == "helix") kind = TrajectoryCommand::kKindHelix;
  else if (name == "aggressive") kind = TrajectoryCommand::kKindAggressive;
  else if (name == "depth") kind = TrajectoryCommand::kKindDepth;
  else return false;
  return true;
}

}  // namespace

namespace {
int run(int argc, char** argv) {
  CLI::App app{"quv-cmd: arm, disarm, start a built-in trajectory or stream setpoints to quv-fc over CAN"};
  app.require_subcommand(1);
  std::string iface;
  int node_id = 100, fc_node = 10;
  double timeout_s = 3.0;
  app.add_option("--can", iface, hal::kCanPortSpecHelp)->required()->check(hal::can_port_spec_problem);
  app.add_option("--node-id", node_id, "this tool's node ID (quv-fc accepts commands from --commander nodes)")
      ->check(CLI::Range(1, 127))->capture_default_str();
  app.add_option("--fc-node", fc_node, "the flight controller's node ID")->check(CLI::Range(1, 127))->capture_default_str();
  app.add_option("--timeout", timeout_s, "how long to wait for the flight controller to confirm, s")
      ->check(cli::positive_finite())->capture_default_str();

  std::string arm_mode = "builtin";
  auto* arm = app.add_subcommand("arm", "arm into a mode and wait until the flight controller reports it");
  arm->add_option("--mode", arm_mode, "hold | setpoint | builtin")->capture_default_str();
  auto* disarm = app.add_subcommand("disarm", "stop the thrusters");

  std::string trajectory = "helix";
  double offset_s = 0.0, amplitude = 1.0, rate = 1.0;
  auto add_traj = [&](CLI::App* c) {
    c->add_option("--trajectory", trajectory, "helix | aggressive | depth")->capture_default_str();
    c->add_option("--offset", offset_s, "start this long after reception, s")->check(cli::finite_range(-86400, 86400))
        ->capture_default_str();
    c->add_option("--amplitude", amplitude, "scale of the displacement")->check(cli::finite_range(1e-6, 100))
        ->capture_default_str();
    c->add_option("--rate", rate, "scale of the trajectory's time")->check(cli::finite_range(1e-6, 100))
        ->capture_default_str();
  };
  auto* start = app.add_subcommand("start", "start a built-in trajectory (then arm --mode builtin)");
  add_traj(start);
  auto* fly = app.add_subcommand("fly", "start a built-in trajectory and arm into it");
  add_traj(fly);

  std::string csv;
  auto* sp = app.add_subcommand("setpoints", "stream quv.TrajectorySetpoint from a CSV at its own times (real time)");
  sp->add_option("--csv", csv, "header t,xi,eta,zeta and optionally v_xi,v_eta,v_zeta,a_xi,a_eta,a_zeta")->required();
  auto* status = app.add_subcommand("status", "print the flight controller's status once");
  auto* info = app.add_subcommand("info", "ask the flight controller who it is (GetNodeInfo): name, version, unique ID");
  double listen_s = 2.0;
  auto* nodes = app.add_subcommand("nodes", "list the nodes heard on the bus (NodeStatus), each with its GetNodeInfo name");
  nodes->add_option("--listen", listen_s, "how long to listen for NodeStatus, s")->check(cli::positive_finite())
      ->capture_default_str();
  auto* param = app.add_subcommand("param", "the flight controller's parameters (uavcan.protocol.param)");
  param->require_subcommand(1);
  std::string param_name, param_value;
  auto* param_list = param->add_subcommand("list", "every parameter: value, default, min, max");
  auto* param_get = param->add_subcommand("get", "one parameter");
  param_get->add_option("NAME", param_name, "its name, as param list prints it")->required();
  auto* param_set = param->add_subcommand("set", "set one parameter (the flight controller takes it only disarmed)");
  param_set->add_option("NAME", param_name, "its name, as param list prints it")->required();
  param_set->add_option("VALUE", param_value, "the new value: an integer or a number, as the parameter's type")->required();
  param->add_subcommand("save", "keep the parameters for the next start (quv-fc --params FILE)");
  auto* param_erase = param->add_subcommand("erase", "forget the saved parameters: the next start takes the defaults");
  auto* restart = app.add_subcommand("restart", "restart the flight controller (uavcan.protocol.RestartNode; only disarmed)");
  if (const int rc = cli::parse(app, argc, argv, "quv-cmd"); rc >= 0) return rc;

  uint8_t kind = 0;
  if ((*start || *fly) && !parse_kind(trajectory, kind))
    return fail(2, "unknown trajectory '" + trajectory + "' (expected helix, aggressive or depth)");
  if ((*start || *fly) && !(std::isfinite(amplitude) && amplitude > 0 && std::isfinite(rate) && rate > 0 && std::isfinite(offset_s)))
    return fail(2, "--amplitude and --rate must be positive, --offset finite");
  std::vector<std::vector<double>> rows;
  if (*sp) {
    if (std::string err = sim::read_csv_columns(csv, {"t", "xi", "eta", "zeta"},
                                                {"v_xi", "v_eta", "v_zeta", "a_xi", "a_eta", "a_zeta"}, rows);
        !err.empty())
      return fail(2, err);
    if (rows.empty()) return fail(2, csv + " has no setpoints");
  }

  const std::unique_ptr<hal::HostCanPort> can = hal::open_can_port(iface);
  if (!can->ok()) return fail(1, can->error());
  Link link(*can, uint8_t(node_id), uint8_t(fc_node));
  const uint8_t fc = uint8_t(fc_node);
  if (*info) return cmd::print_node_info(link, fc, timeout_s);
  if (*nodes) return cmd::print_nodes(link, listen_s, timeout_s);
  if (*restart) return cmd::restart_node(link, fc, timeout_s);
  if (*param) {
    // Its NodeStatus first: a refused set is then told with the mode the flight controller is in.
    link.wait_for_fc(std::min(timeout_s, 1.5));
    if (*param_list) return cmd::param_list(link, fc, timeout_s);
    if (*param_get) return cmd::param_get(link, fc, param_name, timeout_s);
    if (*param_set) return cmd::param_set(link, fc, param_name, param_value, timeout_s);
    return cmd::param_save(link, fc, bool(*param_erase), timeout_s);  // save or erase
  }
  if (!*sp && !link.wait_for_fc(timeout_s))
    return fail(1, "no NodeStatus from flight controller " + std::to_string(fc_node) + " within " +
                       std::to_string(timeout_s) + " s (is quv-fc running on " + iface + "?)");

  if (*arm) {
    const uint8_t m = arm_mode == "hold" ? ArmCommand::kModeArmedHold
                      : arm_mode == "setpoint" ? ArmCommand::kModeTrackSetpoint
                      : arm_mode == "builtin" ? ArmCommand::kModeTrackBuiltin : 255;
    if (m == 255) return fail(2, "unknown mode '" + arm_mode + "' (expected hold, setpoint or builtin)");
    return command_mode(link, uint8_t(fc_node), m, timeout_s);
  }
  if (*disarm) return command_mode(link, uint8_t(fc_node), ArmCommand::kModeDisarmed, timeout_s);
  if (*start || *fly) {
    TrajectoryCommand c;
    c.kind = kind;
    c.start_offset_s = float(offset_s);
    c.amplitude_scale = float(amplitude);
    c.frequency_scale = float(rate);
    std::printf("starting %s (offset %.3f s, amplitude x%.3f, rate x%.3f)\n", trajectory.c_str(), offset_s, amplitude,
                rate);
    if (*fly) return command_mode(link, uint8_t(fc_node), ArmCommand::kModeTrackBuiltin, timeout_s, &c);
    // start alone has no acknowledgement of its own: arming into track-builtin confirms it.
    if (!link.send(c, kPrioCommand)) return fail(1, "the CAN port refused the frame");
    return 0;
  }
  if (*status) {
    const uint64_t deadline = link.now_us() + uint64_t(std::max(timeout_s, 1.5) * 1e6);
    while (link.now_us() < deadline) {
      const FcStatus& s = link.pump(50);
      if (!s.seen) continue;
      const unsigned code = s.msg.vendor_specific_status_code;
      std::printf("mode=%s health=%u uptime=%us nav_fresh=%u setpoint_fresh=%u holding=%u saturated=%u law_rejected=%u rejected_inputs=%u\n",
                  mode_name(s.mode()), s.msg.health, s.msg.uptime_sec, (code >> 3) & 1, (code >> 4) & 1, (code >> 5) & 1,
                  (code >> 6) & 1, (code >> 7) & 1, code >> 8);
      return 0;
    }
    return fail(1, "no NodeStatus from flight controller " + std::to_string(fc_node));
  }
  // setpoints: in real time, at t0 + row time.
  const uint64_t t0 = link.now_us();
  for (const auto& r : rows) {
    link.wait_until(t0 + uint64_t((r[0] - rows.front()[0]) * 1e6));
    TrajectorySetpoint m;
    m.timestamp_usec = link.now_us();
    for (int i = 0; i < 3; ++i) {
      m.position[i] = float(r[1 + i]);
      m.velocity[i] = float(r[4 + i]);
      m.acceleration[i] = float(r[7 + i]);
    }
    if (!link.send(m, kPrioSetpoint)) return fail(1, "the CAN port refused a setpoint frame");
    link.pump(0);
    if (hal::stop_requested()) break;
  }
  std::printf("sent %zu setpoints\n", rows.size());
  return 0;
}
}  // namespace

// What it printed must have reached standard output (a full disk, a closed pipe: status 1).
int main(int argc, char** argv) { return quv::cli::finish(run(argc, argv), "quv-cmd"); }
