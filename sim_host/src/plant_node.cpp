#include "quv/sim/plant_node.hpp"

#include <cmath>
#include <limits>

#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"

namespace quv::sim {

using namespace quv::dronecan;

namespace {
constexpr uint8_t kPrioNav = 8;
constexpr uint8_t kPrioEscStatus = 16;
constexpr uint8_t kPrioNodeStatus = 31;
constexpr float kBusVoltage_V = 20.0f;  // the T200 operating point of t200_thrusters()
}  // namespace

PlantNode::PlantNode(hal::CanPort& port, const PlantNodeConfig& cfg, ActuatedPlant& vehicle)
    : cfg_(cfg), node_(port, cfg.node_id), vehicle_(vehicle) {
  node_.subscribe<EscRawCommand>();
  node_.subscribe<NodeStatus>();
}

int PlantNode::poll(uint64_t now_us) {
  int applied = 0;
  RxTransfer t;
  while (node_.next_transfer(now_us, t)) {
    if (t.data_type_id == EscRawCommand::kDataTypeId) {
      EscRawCommand m;
      if (!decode_transfer(t, m)) {
        ++counters_.undecodable;
      } else if (t.source_node_id != cfg_.flight_controller || m.count < 4) {
        ++counters_.esc_commands_rejected;
      } else {
        vehicle_.command_raw(m.cmd);
        ++counters_.esc_commands;
        ++applied;
      }
    } else if (t.data_type_id == NodeStatus::kDataTypeId && t.source_node_id == cfg_.flight_controller) {
      NodeStatus s;
      if (decode_transfer(t, s)) {
        fc_mode_ = s.vendor_specific_status_code & 0x7;
        ++counters_.fc_status;
      } else {
        ++counters_.undecodable;
      }
    }
  }
  return applied;
}

void PlantNode::set_nav_noise(const NavNoise& noise) {
  noise_ = noise;
  random_ = hal::SeededRandom(noise.seed);
}

void PlantNode::set_esc_report(int esc, EscReport report, uint32_t errors_per_report) {
  if (esc < 0 || esc >= 4) return;
  report_[esc] = report;
  errors_per_report_[esc] = errors_per_report;
}


void PlantNode::publish_nav(uint64_t stamp_us) {
  const NavState<double> x = any_nav_noise(noise_) ? add_nav_noise(vehicle_.nav(), noise_, random_) : vehicle_.nav();
  NavigationState m;
  m.timestamp_usec = stamp_us;
  m.xi = float(x.xi);
  m.eta = float(x.eta);
  m.zeta = float(x.zeta);
  m.phi = float(x.phi);
  m.theta = float(x.theta);
  m.u = float(x.u);
  m.v = float(x.v);
  m.w = float(x.w);
  m.p = float(x.p);
  m.q = float(x.q);
  if (cfg_.nav_message == NavMessage::kCompact) {
    CompactNavigationState c;
    if (compact_from(m, c)) {
      node_.publish(c, kPrioNav);
      return;
    }
    ++counters_.nav_full_fallbacks;  // never a clamped state: the full one says what it is
  }
  node_.publish(m, kPrioNav);
}

void PlantNode::publish_esc_status() {
  const Thrusters& th = vehicle_.thrusters();
  for (int i = 0; i < Thrusters::kCount; ++i) {
    if (report_[i] == EscReport::kSilent) continue;
    if (report_[i] == EscReport::kErrorsRising) injected_errors_[i] += errors_per_report_[i];
    EscStatus s;
    // A real ESC counts its own faults; this one's are the command timeouts it has seen (the
    // four share one command stream), plus what fault injection adds.
    s.error_count = th.command_timeouts() + injected_errors_[i];
    s.voltage = kBusVoltage_V;
    s.current = std::numeric_limits<float>::quiet_NaN();      // not modelled: "unknown fields NAN"
    s.temperature = std::numeric_limits<float>::quiet_NaN();  // not modelled
    s.rpm = static_cast<int32_t>(std::lround(th.speed(i) * 60.0 / (2.0 * M_PI)));
    s.power_rating_pct = static_cast<uint8_t>(std::lround(100.0 * std::fabs(th.raw_command(i)) / th.params().raw_max));
    s.esc_index = static_cast<uint8_t>(i);
    node_.publish(s, kPrioEscStatus);
  }
}

void PlantNode::publish_node_status(uint64_t now_us) {
  if (!booted_) {
    boot_us_ = now_us;
    booted_ = true;
  }
  NodeStatus s;
  s.uptime_sec = static_cast<uint32_t>((now_us - boot_us_) / 1000000);
  s.health = NodeStatus::kHealthOk;
  s.mode = NodeStatus::kModeOperational;
  node_.publish(s, kPrioNodeStatus);
}

}  // namespace quv::sim
