// quv-cmd: the operator's tool on the bus. Arms and disarms the flight controller, starts a
// built-in trajectory, streams setpoints from a CSV, reads the controller's status, asks it who it
// is (uavcan.protocol.GetNodeInfo) and lists the nodes on the bus. It
// confirms an arm or disarm by the mode the flight controller reports in its NodeStatus,
// never by assuming the command was taken.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quv/cli/cli_support.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/hal/dronecan_node.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"
#include "quv/sim/csv_columns.hpp"

using namespace quv;
using namespace quv::dronecan;

namespace {

constexpr uint8_t kPrioCommand = 6;
constexpr uint8_t kPrioSetpoint = 10;
constexpr uint8_t kPrioNodeStatus = 31;
constexpr uint8_t kPrioNodeInfo = 30;  // a tool's question, below every control message
const char* const kModeNames[] = {"disarmed", "hold", "track-setpoint", "track-builtin", "failsafe-nav", "failsafe-esc", "failsafe-attitude"};

int fail(int code, const std::string& msg) {
  std::fprintf(stderr, "quv-cmd: error: %s\n", msg.c_str());
  return code;
}

struct FcStatus {
  bool seen = false;
  NodeStatus msg;
  int mode() const { return msg.vendor_specific_status_code & 0x7; }
  int rejected() const { return msg.vendor_specific_status_code >> 8; }
};

// What the bus told us of one node: its latest NodeStatus, and its GetNodeInfo once it answered.
struct PeerInfo {
  NodeStatus status;
  bool info_known = false;
  GetNodeInfoResponse info;
  bool info_pending = false;
  uint8_t info_tid = 0;  // of the latest request: only its response is taken
};

class Link {
 public:
  Link(hal::HostCanPort& can, uint8_t node_id, uint8_t fc_node) : can_(can), node_(can, node_id), fc_node_(fc_node) {
    // Transfer IDs from the clock, one step per 65.5 ms: 32 steps span the 2 s in which the
    // flight controller takes a repeated ID from us for a duplicate, so a run right after the
    // last one does not start where that one did.
    node_.start_transfer_ids_at(static_cast<uint8_t>((clock_.now_us() >> 16) & 31u));
    node_.subscribe<NodeStatus>();
    node_.accept_responses<GetNodeInfoResponse>();
  }
  template <class T> bool send(const T& msg, uint8_t prio) { return node_.publish(msg, prio); }
  /// Sends a GetNodeInfo request to `server`; its response lands in peers()[server].
  bool ask_node_info(uint8_t server) {
    PeerInfo& p = peers_[server];
    if (!node_.request(GetNodeInfoRequest{}, server, kPrioNodeInfo, &p.info_tid)) return false;
    p.info_pending = true;
    return true;
  }
  /// Every node heard from (NodeStatus or a response), by node ID.
  const std::map<uint8_t, PeerInfo>& peers() const { return peers_; }
  // Reads what arrived within wait_ms; returns the latest flight-controller status. Every call
  // keeps this node's NodeStatus going.
  const FcStatus& pump(int wait_ms) {
    heartbeat();
    hal::wait_readable(can_.native_handle(), wait_ms);
    heartbeat();
    hal::ToolDronecanNode::Transfer t;
    while (node_.next_transfer(clock_.now_us(), t)) take(t);
    return status_;
  }
  uint64_t now_us() const { return clock_.now_us(); }
  // Sleeps until the wall clock reads t_us, still reading the bus and beating.
  void wait_until(uint64_t t_us) {
    for (uint64_t now = now_us(); now < t_us && !hal::stop_requested(); now = now_us()) pump(int(std::min<uint64_t>((t_us - now) / 1000 + 1, 50)));
  }

 private:
  // A DroneCAN node sends NodeStatus at least once a second (tools call it offline after 3 s):
  // from the start, while this tool runs, on the wall clock.
  void heartbeat() {
    const uint64_t now = now_us();
    if (beats_ > 0 && now - last_beat_us_ < 1'000'000) return;
    NodeStatus s;
    s.uptime_sec = static_cast<uint32_t>((now - start_us_) / 1'000'000);
    s.health = NodeStatus::kHealthOk;
    s.mode = NodeStatus::kModeOperational;
    node_.publish(s, kPrioNodeStatus);
    last_beat_us_ = now;
    ++beats_;
  }

  void take(const hal::ToolDronecanNode::Transfer& t) {
    const uint8_t src = t.source_node_id;
    if (src == node_.node_id()) return;  // our own frames, on an adapter that echoes them
    NodeStatus s;
    if (decode_transfer(t, s)) {
      peers_[src].status = s;
      if (src == fc_node_) {
        status_.msg = s;
        status_.seen = true;
      }
      return;
    }
    GetNodeInfoResponse info;
    const auto p = peers_.find(src);
    if (p == peers_.end() || !p->second.info_pending || t.transfer_id != p->second.info_tid) return;  // not ours
    if (!decode_transfer(t, info)) return;
    p->second.info = info;
    p->second.info_known = true;
    p->second.info_pending = false;
  }

  hal::HostCanPort& can_;
  hal::ToolDronecanNode node_;
  uint8_t fc_node_;
  hal::MonotonicClock clock_;
  FcStatus status_;
  std::map<uint8_t, PeerInfo> peers_;
  const uint64_t start_us_ = clock_.now_us();
  uint64_t last_beat_us_ = 0;
  uint64_t beats_ = 0;
};

const char* mode_name(int m) { return m >= 0 && m < int(std::size(kModeNames)) ? kModeNames[m] : "?"; }

// Commands sent before the flight controller is on the bus would be lost: wait for its first
// NodeStatus.
bool wait_for_fc(Link& link, double timeout_s) {
  const uint64_t deadline = link.now_us() + uint64_t(timeout_s * 1e6);
  while (link.now_us() < deadline)
    if (link.pump(20).seen) return true;
  return false;
}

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

const char* health_name(unsigned h) {
  static const char* const names[] = {"ok", "warning", "error", "critical"};
  return h < 4 ? names[h] : "?";
}
const char* uavcan_mode_name(unsigned m) {
  static const char* const names[] = {"operational", "initialization", "maintenance", "software_update",
                                      "?", "?", "?", "offline"};
  return m < 8 ? names[m] : "?";
}
std::string node_name(const GetNodeInfoResponse& r) { return std::string(r.name, r.name_len); }
std::string unique_id_hex(const GetNodeInfoResponse& r) {
  std::string s;
  char b[3];
  for (uint8_t x : r.hardware_version.unique_id) {
    std::snprintf(b, sizeof b, "%02x", x);
    s += b;
  }
  return s;
}
std::string software_version(const SoftwareVersion& v) {
  char b[48];
  if (v.optional_field_flags & SoftwareVersion::kOptionalFieldFlagVcsCommit)
    std::snprintf(b, sizeof b, "%u.%u commit %08x", v.major, v.minor, unsigned(v.vcs_commit));
  else
    std::snprintf(b, sizeof b, "%u.%u commit unknown", v.major, v.minor);
  return b;
}

// Asks `server` for its GetNodeInfo, again every second (a lost frame), until it answers or the
// timeout passes.
const PeerInfo* ask_until_answered(Link& link, uint8_t server, double timeout_s) {
  const uint64_t deadline = link.now_us() + uint64_t(timeout_s * 1e6);
  uint64_t next_ask = 0;
  while (link.now_us() < deadline && !hal::stop_requested()) {
    if (link.now_us() >= next_ask) {
      if (!link.ask_node_info(server)) return nullptr;
      next_ask = link.now_us() + 1'000'000;
    }
    link.pump(20);
    const auto p = link.peers().find(server);
    if (p != link.peers().end() && p->second.info_known) return &p->second;
  }
  return nullptr;
}

int print_node_info(Link& link, uint8_t fc_node, double timeout_s) {
  const PeerInfo* p = ask_until_answered(link, fc_node, timeout_s);
  if (!p) return fail(1, "no GetNodeInfo response from node " + std::to_string(fc_node) + " within " +
                             std::to_string(timeout_s) + " s (is quv-fc running?)");
  const GetNodeInfoResponse& r = p->info;
  std::printf("node %u: %s\n", fc_node, node_name(r).c_str());
  std::printf("software: %s\n", software_version(r.software_version).c_str());
  std::printf("unique_id: %s\n", unique_id_hex(r).c_str());
  std::printf("health=%s mode=%s uptime=%us vendor_status=0x%04x\n", health_name(r.status.health),
              uavcan_mode_name(r.status.mode), unsigned(r.status.uptime_sec), unsigned(r.status.vendor_specific_status_code));
  return 0;
}

// Listens for NodeStatus for listen_s; asks each node heard for its name at once, and waits up to
// `timeout_s` after the listening for the last answers.
int print_nodes(Link& link, double listen_s, double timeout_s) {
  const uint64_t listen_end = link.now_us() + uint64_t(listen_s * 1e6);
  std::map<uint8_t, uint64_t> asked;  // node -> when we last asked
  auto ask_new = [&] {
    for (const auto& [id, p] : link.peers())
      if (!p.info_known && (!asked.count(id) || link.now_us() - asked[id] >= 1'000'000)) {
        if (!link.ask_node_info(id)) return false;
        asked[id] = link.now_us();
      }
    return true;
  };
  while (link.now_us() < listen_end && !hal::stop_requested()) {
    link.pump(20);
    if (!ask_new()) return fail(1, "could not send a GetNodeInfo request");
  }
  if (link.peers().empty()) return fail(1, "no NodeStatus heard within " + std::to_string(listen_s) + " s");
  const uint64_t answers_end = link.now_us() + uint64_t(timeout_s * 1e6);
  auto all_known = [&] {
    for (const auto& [id, p] : link.peers())
      if (!p.info_known) return false;
    return true;
  };
  while (!all_known() && link.now_us() < answers_end && !hal::stop_requested()) {
    link.pump(20);
    if (!ask_new()) return fail(1, "could not send a GetNodeInfo request");
  }
  std::printf("%-4s %-8s %-15s %10s  %s\n", "node", "health", "mode", "uptime_s", "name");
  for (const auto& [id, p] : link.peers())
    std::printf("%-4u %-8s %-15s %10u  %s\n", id, health_name(p.status.health), uavcan_mode_name(p.status.mode),
                unsigned(p.status.uptime_sec), p.info_known ? node_name(p.info).c_str() : "(no GetNodeInfo answer)");
  return 0;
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
  app.add_option("--can", iface, hal::kCanPortSpecHelp)->required();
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
  if (*info) return print_node_info(link, uint8_t(fc_node), timeout_s);
  if (*nodes) return print_nodes(link, listen_s, timeout_s);
  if (!*sp && !wait_for_fc(link, timeout_s))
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
