// quv-fc, host target: the flight-controller app on a Linux SocketCAN interface or an SLCAN
// adapter (hal/host_port). The same app code (firmware/app) runs on the MCU; this file only
// supplies the port, the clock and the loop.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "param_file.hpp"
#include "quv/cli/cli_support.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/fw/unique_id.hpp"
#include "quv/hal/candump_log.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"

using namespace quv;

namespace {

void print_status(const fw::FcNode& node, const hal::HostCanPort& can, uint64_t now_us) {
  const fw::FlightController& fc = node.controller();
  const fw::FcCounters& c = fc.counters();
  std::fprintf(stderr, "quv-fc: t=%.3f s mode=%s nav=%u setpoints=%u commands=%u steps=%u rejected=%u", now_us * 1e-6,
               fw::flight_mode_name(fc.mode()), c.nav_accepted, c.setpoints_accepted, c.commands_accepted,
               c.control_steps, c.total_rejected());
  for (int i = 1; i < fw::kRejectionCount; ++i)
    if (c.rejected[i]) std::fprintf(stderr, " %s=%u", fw::rejection_name(static_cast<fw::Rejection>(i)), c.rejected[i]);
  const auto& rx = node.node().rx_stats();
  std::fprintf(stderr, " bus_rejected=%u", rx.total_rejected());
  for (size_t i = 0; i < dronecan::kRxRejectCount; ++i)
    if (rx.rejected[i]) std::fprintf(stderr, " %s=%u", dronecan::rx_reject_name(static_cast<dronecan::RxReject>(i)), rx.rejected[i]);
  const hal::CanPortStats ps = node.node().port_stats();
  std::fprintf(stderr, " allocation_saturated=%u arithmetic=%s arithmetic_saturated=%u", c.allocation_saturated_steps,
               QUV_FC_LAW_FIXED != 0 ? "fixed" : "float", c.arithmetic_saturated_steps);
  std::fprintf(stderr, " error_frames=%llu tx_dropped=%llu failsafes=%u esc_failsafes=%u escs_seen=0x%X%s\n",
               (unsigned long long)ps.error_frames, (unsigned long long)ps.tx_dropped, c.failsafe_entries,
               c.esc_failsafe_entries, unsigned(fc.escs().seen_mask()), can.link_counters().c_str());
}

// GetNodeInfo's unique ID: this machine's /etc/machine-id folded with the node ID (two quv-fc on
// one machine differ). Without a machine ID, zeros ("unknown", as the DSDL allows), and a note.
void set_host_unique_id(fw::FcNode& node, uint8_t node_id) {
  std::ifstream f("/etc/machine-id");
  std::string id;
  if (!(f >> id) || id.empty()) {
    std::fprintf(stderr, "quv-fc: note: no /etc/machine-id; GetNodeInfo reports an all-zero unique ID\n");
    return;
  }
  uint8_t uid[fw::kUniqueIdLen];
  fw::derive_unique_id(id.data(), id.size(), node_id, uid);
  node.set_unique_id(uid);
}

// The parameter file, telling the operator at the console what each save or erase did.
class ToldParamFile final : public fw::ParamStore {
 public:
  explicit ToldParamFile(const std::string& path) : file_(path) {}
  bool save(const fw::FcConfig& cfg) override { return tell(file_.save(cfg), "saved to"); }
  bool erase() override { return tell(file_.erase(), "erased: the next start takes the build's defaults,"); }

 private:
  bool tell(bool ok, const char* what) {
    if (ok) std::fprintf(stderr, "quv-fc: parameters %s %s\n", what, file_.path().c_str());
    else std::fprintf(stderr, "quv-fc: error: %s\n", file_.error().c_str());
    return ok;
  }
  fwhost::ParamFile file_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quv-fc: flight controller for the quadrotor underwater vehicle (host target, SocketCAN or SLCAN)"};
  std::string iface, log_path, params_path;
  int node_id = 10, nav_node = 20, esc_node = 20;
  std::vector<int> commanders{100};
  double rate_hz = 100.0, duration_s = 0.0, status_every_s = 5.0, lockstep_timeout_s = 5.0;
  bool lockstep = false;
  app.add_option("--can", iface, hal::kCanPortSpecHelp)->required()->check(hal::can_port_spec_problem);
  app.add_option("--node-id", node_id, "this node's DroneCAN node ID")->check(CLI::Range(1, 127))->capture_default_str();
  app.add_option("--params", params_path,
                 "parameter file (JSON, DroneCAN names): read at the start if it exists, written by a param save "
                 "(quv-cmd param save); without it, a save is refused");
  // Given on the command line, the node IDs override the parameter file's.
  auto* nav_opt = app.add_option("--nav-node", nav_node, "node whose NavigationState is used")
                      ->check(CLI::Range(1, 127))->capture_default_str();
  auto* esc_opt = app.add_option("--esc-node", esc_node, "node whose ESC Status is used")
                      ->check(CLI::Range(1, 127))->capture_default_str();
  auto* commander_opt = app.add_option("--commander", commanders, "node(s) allowed to send setpoints and commands (up to 4)")
                            ->check(CLI::Range(1, 127))->capture_default_str();
  app.add_option("--rate", rate_hz, "control loop rate, Hz")->check(cli::finite_range(1.0, 2000.0))->capture_default_str();
  app.add_flag("--lockstep", lockstep, "step once per navigation state, with its timestamp as the time");
  app.add_option("--lockstep-timeout", lockstep_timeout_s, "lockstep: give up after this long without a navigation state, s")
      ->check(cli::positive_finite())->capture_default_str();
  app.add_option("--duration", duration_s, "exit after this much node time, s (0: run until SIGINT)")
      ->check(cli::non_negative_finite())->capture_default_str();
  app.add_option("--log", log_path, "write the bus traffic to FILE in candump log format");
  app.add_option("--status-every", status_every_s, "print a status line every S wall seconds (0: only at exit)")
      ->check(cli::non_negative_finite())->capture_default_str();
  if (const int rc = cli::parse(app, argc, argv, "quv-fc"); rc >= 0) return rc;
  if (commanders.size() > 4) return cli::bad_usage("quv-fc", "at most 4 --commander nodes");
  // Defaults, then the parameter file, then the node IDs given here.
  fw::FcConfig cfg = fw::default_fc_config();
  std::unique_ptr<ToldParamFile> param_file;
  if (!params_path.empty()) {
    std::ifstream exists(params_path);
    if (exists) {
      if (std::string err = fwhost::load_param_file(params_path, cfg); !err.empty()) return cli::bad_usage("quv-fc", err);
      std::fprintf(stderr, "quv-fc: parameters from %s\n", params_path.c_str());
    }
    param_file = std::make_unique<ToldParamFile>(params_path);
  }
  cfg.nodes.flight_controller = static_cast<uint8_t>(node_id);
  if (nav_opt->count() || params_path.empty()) cfg.nodes.navigation = static_cast<uint8_t>(nav_node);
  if (esc_opt->count() || params_path.empty()) cfg.nodes.escs = static_cast<uint8_t>(esc_node);
  if (commander_opt->count() || params_path.empty())
    for (size_t i = 0; i < 4; ++i) cfg.nodes.commanders[i] = i < commanders.size() ? uint8_t(commanders[i]) : 0;

  const std::unique_ptr<hal::HostCanPort> can = hal::open_can_port(iface);
  if (!can->ok()) {
    std::fprintf(stderr, "quv-fc: error: %s\n", can->error().c_str());
    return 1;
  }
  hal::MonotonicClock wall;
  hal::SimulatedClock sim;
  // Log lines carry the wall clock (as candump -l), in lockstep too: the simulated time of a
  // step is in its NavigationState's timestamp.
  const hal::RealTimeClock log_clock;
  std::unique_ptr<hal::CandumpLogPort> logged;
  hal::CanPort* port = hal::with_optional_log(*can, log_clock, log_path, can->name(), logged);
  if (!port) {
    std::fprintf(stderr, "quv-fc: error: cannot write log %s\n", log_path.c_str());
    return 1;
  }

  cfg.loop_period_us = static_cast<uint32_t>(std::lround(1e6 / rate_hz));
  fw::FcNode node(*port, cfg);
  set_host_unique_id(node, cfg.nodes.flight_controller);
  if (param_file) node.set_param_store(param_file.get());
  hal::install_stop_handlers();

  const uint64_t start_wall = wall.now_us();
  uint64_t next_status = start_wall + uint64_t(status_every_s * 1e6);
  const uint64_t end_us = duration_s > 0 ? uint64_t(duration_s * 1e6) : 0;
  int rc = 0;
  if (lockstep) {
    // The plant's time: one control step per new navigation state, at its timestamp.
    uint64_t last_nav_wall = wall.now_us();
    while (!hal::stop_requested()) {
      hal::wait_readable(can->native_handle(), 100);
      uint64_t now = sim.now_us();
      const bool stepped = fw::step_on_navigation(node, now);
      if (node.restart_requested()) break;
      if (stepped) {
        sim.set(now);
        last_nav_wall = wall.now_us();
        if (end_us && sim.now_us() >= end_us) break;
      } else if (wall.now_us() - last_nav_wall > uint64_t(lockstep_timeout_s * 1e6)) {
        std::fprintf(stderr, "quv-fc: error: lockstep: no navigation state for %.1f s\n", lockstep_timeout_s);
        rc = 1;
        break;
      }
      node.keep_alive(wall.now_us());  // the plant's time stands still while it waits
      if (status_every_s > 0 && wall.now_us() >= next_status) {
        print_status(node, *can, sim.now_us());
        next_status += uint64_t(status_every_s * 1e6);
      }
    }
  } else {
    // An absolute schedule: period k starts at start + k T, whatever the previous one took.
    const uint64_t period_us = cfg.loop_period_us;
    uint64_t next = wall.now_us();
    uint32_t overruns = 0;
    while (!hal::stop_requested()) {
      const uint64_t now = wall.now_us();
      node.poll(now);
      if (node.restart_requested()) break;  // answered ok by poll; the shutdown below stops the ESCs
      node.tick(now);
      if (end_us && now - start_wall >= end_us) break;
      next += period_us;
      if (wall.now_us() > next + period_us) {  // more than a period late: count it, do not burst
        ++overruns;
        node.report_overrun();
        next = wall.now_us();
      }
      hal::sleep_until_us(next);
      if (status_every_s > 0 && wall.now_us() >= next_status) {
        print_status(node, *can, now - start_wall);
        next_status += uint64_t(status_every_s * 1e6);
      }
    }
    if (overruns) std::fprintf(stderr, "quv-fc: %u loop overruns\n", overruns);
  }
  // However the loop ended (SIGINT, SIGTERM, --duration, a lockstep timeout): disarmed, and the
  // ESCs told to stop now rather than at their command timeout.
  node.shutdown(lockstep ? sim.now_us() : wall.now_us());
  print_status(node, *can, lockstep ? sim.now_us() : wall.now_us() - start_wall);
  // A RestartNode request (only accepted while disarmed): exit 0 for the supervisor (systemd,
  // a shell loop) to start the program again. The response went out in the poll that took it.
  if (node.restart_requested()) {
    std::fprintf(stderr, "quv-fc: restart requested\n");
    return 0;
  }
  return rc;
}
