// Every message decoder (hal/dronecan/messages/), decode -> encode -> decode (round_trip.hpp).
// The first byte picks the type, the rest is its payload.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/log_message.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"
#include "round_trip.hpp"

namespace quv::fuzz {

using namespace quv::dronecan;

template <> void same_message(const EscRawCommand& a, const EscRawCommand& b, Differ& d) {
  d.eq("count within kMaxCommands", a.count <= EscRawCommand::kMaxCommands, true);
  d.eq("count", a.count, b.count);
  d.array("cmd", a.cmd, b.cmd, a.count <= EscRawCommand::kMaxCommands ? a.count : EscRawCommand::kMaxCommands);
}
template <> void same_message(const EscStatus& a, const EscStatus& b, Differ& d) {
  d.eq("error_count", a.error_count, b.error_count);
  d.eq("voltage", a.voltage, b.voltage);
  d.eq("current", a.current, b.current);
  d.eq("temperature", a.temperature, b.temperature);
  d.eq("rpm", a.rpm, b.rpm);
  d.eq("power_rating_pct", a.power_rating_pct, b.power_rating_pct);
  d.eq("esc_index", a.esc_index, b.esc_index);
}
template <> void same_message(const NodeStatus& a, const NodeStatus& b, Differ& d) {
  d.eq("uptime_sec", a.uptime_sec, b.uptime_sec);
  d.eq("health", a.health, b.health);
  d.eq("mode", a.mode, b.mode);
  d.eq("sub_mode", a.sub_mode, b.sub_mode);
  d.eq("vendor_specific_status_code", a.vendor_specific_status_code, b.vendor_specific_status_code);
}
template <> void same_message(const LogMessage& a, const LogMessage& b, Differ& d) {
  d.eq("level", a.level, b.level);
  d.eq("source_len within kMaxSourceLen", a.source_len <= LogMessage::kMaxSourceLen, true);
  d.eq("text_len within kMaxTextLen", a.text_len <= LogMessage::kMaxTextLen, true);
  d.eq("source_len", a.source_len, b.source_len);
  d.array("source", a.source, b.source, a.source_len <= LogMessage::kMaxSourceLen ? a.source_len : 0);
  d.eq("text_len", a.text_len, b.text_len);
  d.array("text", a.text, b.text, a.text_len <= LogMessage::kMaxTextLen ? a.text_len : 0);
}
template <> void same_message(const ArmCommand& a, const ArmCommand& b, Differ& d) {
  d.eq("target_node_id", a.target_node_id, b.target_node_id);
  d.eq("mode", a.mode, b.mode);
}
template <> void same_message(const NavigationState& a, const NavigationState& b, Differ& d) {
  d.eq("timestamp_usec", a.timestamp_usec, b.timestamp_usec);
  const float fa[10] = {a.xi, a.eta, a.zeta, a.phi, a.theta, a.u, a.v, a.w, a.p, a.q};
  const float fb[10] = {b.xi, b.eta, b.zeta, b.phi, b.theta, b.u, b.v, b.w, b.p, b.q};
  d.array("state", fa, fb, 10);
}
template <> void same_message(const CompactNavigationState& a, const CompactNavigationState& b, Differ& d) {
  d.eq("timestamp_usec", a.timestamp_usec, b.timestamp_usec);
  const std::int32_t pa[3] = {a.xi_mm, a.eta_mm, a.zeta_mm}, pb[3] = {b.xi_mm, b.eta_mm, b.zeta_mm};
  d.array("position", pa, pb, 3);
  const std::int16_t sa[7] = {a.phi_100urad, a.theta_100urad, a.u_mm_s, a.v_mm_s, a.w_mm_s, a.p_mrad_s, a.q_mrad_s};
  const std::int16_t sb[7] = {b.phi_100urad, b.theta_100urad, b.u_mm_s, b.v_mm_s, b.w_mm_s, b.p_mrad_s, b.q_mrad_s};
  d.array("attitude, velocities, rates", sa, sb, 7);
}
template <> void same_message(const TrajectoryCommand& a, const TrajectoryCommand& b, Differ& d) {
  d.eq("kind", a.kind, b.kind);
  d.eq("start_offset_s", a.start_offset_s, b.start_offset_s);
  d.eq("amplitude_scale", a.amplitude_scale, b.amplitude_scale);
  d.eq("frequency_scale", a.frequency_scale, b.frequency_scale);
}
template <> void same_message(const TrajectorySetpoint& a, const TrajectorySetpoint& b, Differ& d) {
  d.eq("timestamp_usec", a.timestamp_usec, b.timestamp_usec);
  d.array("position", a.position, b.position, 3);
  d.array("velocity", a.velocity, b.velocity, 3);
  d.array("acceleration", a.acceleration, b.acceleration, 3);
}

}  // namespace quv::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace quv::fuzz;
  if (size < 1) return 0;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 9) {
    case 0: round_trip<EscRawCommand>(p, n, "EscRawCommand"); break;
    case 1: round_trip<EscStatus>(p, n, "EscStatus"); break;
    case 2: round_trip<NodeStatus>(p, n, "NodeStatus"); break;
    case 3: round_trip<LogMessage>(p, n, "LogMessage"); break;
    case 4: round_trip<ArmCommand>(p, n, "ArmCommand"); break;
    case 5: round_trip<NavigationState>(p, n, "NavigationState"); break;
    case 6: round_trip<TrajectoryCommand>(p, n, "TrajectoryCommand"); break;
    case 8: round_trip<CompactNavigationState>(p, n, "CompactNavigationState"); break;
    default: round_trip<TrajectorySetpoint>(p, n, "TrajectorySetpoint"); break;
  }
  return 0;
}
