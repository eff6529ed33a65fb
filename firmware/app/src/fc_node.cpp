#include "quv/fw/fc_node.hpp"

#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/log_message.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/fw/text_line.hpp"

namespace quv::fw {

using namespace quv::dronecan;

uint16_t fc_status_code(const FlightController& fc, const StepOutput& last, uint64_t now_us) {
  uint16_t code = static_cast<uint16_t>(fc.mode()) & 0x7u;
  if (fc.nav_fresh(now_us)) code |= 1u << 3;
  if (fc.setpoint_fresh(now_us)) code |= 1u << 4;
  if (fc.holding_last_setpoint()) code |= 1u << 5;
  // Saturated: the allocation cut the demand, or (a fixed-point build) the arithmetic saturated.
  if ((last.alloc_flags & (kAllocThrustReduced | kAllocMomentsScaled | kAllocScalarSaturated)) != 0 ||
      (last.controller_ran && (last.control_flags & kCtrlSaturated) != 0))
    code |= 1u << 6;
  if (last.controller_ran && (last.control_flags & kCtrlRejected)) code |= 1u << 7;
  code |= static_cast<uint16_t>((fc.total_rejected() & 0xFFu) << 8);
  return code;
}

FcNode::FcNode(hal::CanPort& port, const FcConfig& cfg)
    : cfg_(cfg),
      node_(port, cfg.nodes.flight_controller),
      fc_(cfg),
      ticks_per_second_(cfg.loop_period_us == 0 || cfg.loop_period_us > 1000000 ? 1u : 1000000u / cfg.loop_period_us) {
  node_.subscribe<NavigationState>();
  node_.subscribe<CompactNavigationState>();
  node_.subscribe<TrajectorySetpoint>();
  node_.subscribe<TrajectoryCommand>();
  node_.subscribe<ArmCommand>();
  node_.subscribe<EscStatus>();
  node_.subscribe<NodeStatus>();  // the other nodes' heartbeats: counted, so they are not "unknown"
  node_.serve<GetNodeInfoRequest>();
  node_.serve<RestartNodeRequest>();
  node_.serve_capped<ParamGetSetRequest>(kMaxPayloadBytes);  // fc_params.hpp: every name fits
  node_.serve<ParamExecuteOpcodeRequest>();
}

int FcNode::poll(uint64_t now_us) {
  int navs = 0;
  RxTransfer t;
  while (node_.next_transfer(now_us, t)) {
    const uint8_t src = t.source_node_id;
    bool decoded = false;
    switch (t.data_type_id) {
      case NavigationState::kDataTypeId:
        if ((decoded = decode_transfer(t, rx_nav_)) && take_nav(src, now_us)) ++navs;
        break;
      case CompactNavigationState::kDataTypeId: {
        CompactNavigationState c;
        if ((decoded = decode_transfer(t, c))) {
          // Only the navigation node's stamps extend its clock; another's is refused by on_nav.
          const uint64_t stamp =
              src == cfg_.nodes.navigation ? nav_stamps_.extend(c.timestamp_usec, now_us) : c.timestamp_usec;
          rx_nav_ = expand(c, stamp);
          if (take_nav(src, now_us)) ++navs;
        }
        break;
      }
      case TrajectorySetpoint::kDataTypeId: {
        TrajectorySetpoint m;
        if ((decoded = decode_transfer(t, m))) fc_.on_setpoint(src, m, now_us);
        break;
      }
      case TrajectoryCommand::kDataTypeId: {
        TrajectoryCommand m;
        if ((decoded = decode_transfer(t, m))) fc_.on_trajectory_command(src, m, now_us);
        break;
      }
      case ArmCommand::kDataTypeId: {
        ArmCommand m;
        if ((decoded = decode_transfer(t, m))) fc_.on_arm_command(src, m, now_us);
        break;
      }
      case EscStatus::kDataTypeId: {
        EscStatus m;
        if ((decoded = decode_transfer(t, m))) {
          if (src != cfg_.nodes.escs || m.esc_index > 3) {
            ++counters_.esc_status_rejected;
          } else {
            esc_rpm_[m.esc_index] = m.rpm;
            ++counters_.esc_status_received;
            fc_.on_esc_status(m, now_us);
          }
        }
        break;
      }
      case NodeStatus::kDataTypeId: {
        NodeStatus m;
        if ((decoded = decode_transfer(t, m))) {
          ++counters_.peer_status_received;
          if (fc_.on_peer_status(src, m, now_us)) ++counters_.peer_restarts;
        }
        break;
      }
      // Services: the only requests registered, so their IDs (1, 5, 10, 11) cannot be a message's here.
      case GetNodeInfoRequest::kDataTypeId:
        decoded = answer_node_info(t, now_us);
        break;
      case RestartNodeRequest::kDataTypeId:
        decoded = answer_restart(t);
        break;
      case ParamGetSetRequest::kDataTypeId:
        decoded = answer_param(t);
        break;
      case ParamExecuteOpcodeRequest::kDataTypeId:
        decoded = answer_param_opcode(t);
        break;
      default:
        decoded = true;
        ++counters_.unexpected_type;
    }
    if (!decoded) ++counters_.undecodable;
  }
  return navs;
}

StepOutput FcNode::tick(uint64_t now_us) {
  if (!booted_) {
    boot_us_ = now_us;
    booted_ = true;
    if (boot_.abnormal()) send_boot_log();
  }
  if (!overran_) overrun_streak_ = 0;  // the period before was on time
  overran_ = false;
  if (overrun_streak_ == kOverrunStreak) {
    ++counters_.overrun_streaks;
    send_overrun_log();
  }
  const StepOutput out = fc_.step(now_us);
  last_tick_us_ = now_us;
  // Every period, armed or not: zero while disarmed, so the ESCs see a live, stopped command.
  esc_command_.count = 4;
  for (int i = 0; i < 4; ++i) esc_command_.cmd[i] = out.raw[i];
  node_.publish(esc_command_, kPrioEscCommand);

  // NodeStatus at 1 Hz; at once on a mode change; and when inputs were rejected, after at least
  // kStatusMinTicks steps. "1 Hz" is one second of node time or one second's worth of ticks,
  // whichever comes first: in lockstep before the start, time stands still, and a node that joins
  // the bus then must still hear us.
  const bool mode_changed = fc_.mode() != last_mode_;
  if (mode_changed && is_failsafe(fc_.mode())) send_failsafe_log();
  if (fc_.counters().surfacing_entries != surfacing_told_) {
    surfacing_told_ = fc_.counters().surfacing_entries;
    send_surfacing_log();
  }
  const bool new_rejections = fc_.total_rejected() != rejected_at_status_;
  ++ticks_since_status_;
  if (mode_changed || !status_sent_ || now_us - last_status_us_ >= 1000000 ||
      ticks_since_status_ >= ticks_per_second_ || (new_rejections && ticks_since_status_ >= kStatusMinTicks))
    send_node_status(now_us, out);
  last_mode_ = fc_.mode();
  return out;
}

StepOutput FcNode::shutdown(uint64_t now_us) {
  fc_.disarm();
  return tick(now_us);
}

void FcNode::keep_alive(uint64_t wall_us) {
  if (!alive_started_ || statuses_sent_ != statuses_at_alive_ || wall_us < alive_wall_us_) {
    // A status sent since the last look (by tick or by us) restarts the second.
    alive_started_ = true;
    statuses_at_alive_ = statuses_sent_;
    alive_wall_us_ = wall_us;
    if (status_sent_) return;  // else: a node that has not ticked yet is on the bus; say so now
  } else if (wall_us - alive_wall_us_ < 1000000) {
    return;
  } else {
    // On the second's grid, so that the rate is 1 Hz however coarsely the loop looks; after a
    // long pause (a stopped process), from now.
    alive_wall_us_ = wall_us - alive_wall_us_ < 2000000 ? alive_wall_us_ + 1000000 : wall_us;
  }
  send_node_status(last_tick_us_, fc_.last_output());
  statuses_at_alive_ = statuses_sent_;
}

// Which ESC or node and why, for the operator: NodeStatus only has room for the mode.
void FcNode::send_failsafe_log() {
  char text[LogMessage::kMaxTextLen + 1];
  const size_t len = describe_failsafe(fc_.last_failsafe(), cfg_.escs.error_window_us, cfg_.escs.speed_fault_us, text,
                                       sizeof text);
  send_log(LogMessage::kError, text, len);
}

void FcNode::send_surfacing_log() {
  const SetpointLoss& l = cfg_.setpoint_loss;
  char text[LogMessage::kMaxTextLen + 1];
  TextLine line(text, sizeof text);
  line.text("setpoints lost for ").dec(l.surface_after_us / 1000000u).text(" s: surfacing at ");
  line.dec(static_cast<uint32_t>(l.ascent_speed_m_s * 1000.0f + 0.5f)).text(" mm/s to ");
  line.dec(static_cast<uint32_t>(l.below_surface_m * 1000.0f + 0.5f)).text(" mm below the surface");
  send_log(LogMessage::kWarning, text, line.length());
}

void FcNode::send_overrun_log() {
  char text[LogMessage::kMaxTextLen + 1];
  TextLine line(text, sizeof text);
  line.text("loop overruns: ").dec(kOverrunStreak).text(" periods in a row took longer than ");
  line.dec(cfg_.loop_period_us).text(" us");
  send_log(LogMessage::kWarning, text, line.length());
}

void FcNode::send_log(uint8_t level, const char* text, size_t len) {
  LogMessage m;
  m.level = level;
  const char source[] = "quv-fc";
  m.source_len = sizeof source - 1;
  for (uint8_t i = 0; i < m.source_len; ++i) m.source[i] = source[i];
  m.text_len = static_cast<uint8_t>(len < LogMessage::kMaxTextLen ? len : LogMessage::kMaxTextLen);
  for (uint8_t i = 0; i < m.text_len; ++i) m.text[i] = text[i];
  node_.publish(m, kPrioLogMessage);
}

void FcNode::send_boot_log() {
  char text[LogMessage::kMaxTextLen + 1];
  const size_t len = describe(boot_, text, sizeof text);
  send_log(boot_.cause == ResetCause::kFault ? LogMessage::kError : LogMessage::kWarning, text, len);
}

bool FcNode::take_nav(uint8_t source, uint64_t now_us) {
  if (fc_.on_nav(source, rx_nav_, now_us) != Rejection::kNone) return false;
  last_nav_stamp_us_ = rx_nav_.timestamp_usec;
  return true;
}

bool step_on_navigation(FcNode& node, uint64_t& now_us) {
  if (node.poll(now_us) == 0) return false;
  now_us = node.last_nav_stamp_us();
  node.tick(now_us);
  return true;
}

NodeStatus FcNode::node_status(uint64_t now_us, const StepOutput& last) const {
  NodeStatus s;
  // Before the first tick (a GetNodeInfo then) there is no boot time yet: uptime 0.
  s.uptime_sec = booted_ ? static_cast<uint32_t>((now_us - boot_us_) / 1000000) : 0;
  const bool failsafe = is_failsafe(fc_.mode());
  const bool warning = fc_.holding_last_setpoint() || fc_.surfacing() || overrun_streak_ >= kOverrunStreak ||
                       (last.controller_ran && (last.control_flags & kCtrlRejected)) ||
                       boot_.abnormal();
  s.health = failsafe ? NodeStatus::kHealthError : (warning ? NodeStatus::kHealthWarning : NodeStatus::kHealthOk);
  s.mode = NodeStatus::kModeOperational;
  s.vendor_specific_status_code = fc_status_code(fc_, last, now_us);
  return s;
}

void FcNode::send_node_status(uint64_t now_us, const StepOutput& last) {
  node_.publish(node_status(now_us, last), kPrioNodeStatus);
  last_status_us_ = now_us;
  status_sent_ = true;
  ++statuses_sent_;
  ticks_since_status_ = 0;
  rejected_at_status_ = fc_.total_rejected();
}

}  // namespace quv::fw
