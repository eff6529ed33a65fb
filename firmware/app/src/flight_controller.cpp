#include "quv/fw/flight_controller.hpp"

#include <cmath>

#include "quv/fw/time_units.hpp"

namespace quv::fw {

const char* flight_mode_name(FlightMode m) {
  switch (m) {
    case FlightMode::Disarmed: return "disarmed";
    case FlightMode::Hold: return "hold";
    case FlightMode::TrackSetpoint: return "track-setpoint";
    case FlightMode::TrackBuiltin: return "track-builtin";
    case FlightMode::FailsafeNav: return "failsafe-nav";
    case FlightMode::FailsafeEsc: return "failsafe-esc";
    case FlightMode::FailsafeAttitude: return "failsafe-attitude";
  }
  return "?";
}

bool is_failsafe(FlightMode m) {
  return m == FlightMode::FailsafeNav || m == FlightMode::FailsafeEsc || m == FlightMode::FailsafeAttitude;
}

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::kNone: return "none";
    case Rejection::kNavFromUnknownNode: return "nav_from_unknown_node";
    case Rejection::kNavNonFinite: return "nav_non_finite";
    case Rejection::kNavAttitude: return "nav_attitude";
    case Rejection::kNavOutOfOrder: return "nav_out_of_order";
    case Rejection::kNavImplausible: return "nav_implausible";
    case Rejection::kSetpointFromUnknownNode: return "setpoint_from_unknown_node";
    case Rejection::kSetpointNonFinite: return "setpoint_non_finite";
    case Rejection::kSetpointOutsideEnvelope: return "setpoint_outside_envelope";
    case Rejection::kCommandFromUnknownNode: return "command_from_unknown_node";
    case Rejection::kCommandNotForUs: return "command_not_for_us";
    case Rejection::kCommandInvalid: return "command_invalid";
    case Rejection::kArmWithoutFreshNav: return "arm_without_fresh_nav";
    case Rejection::kArmWithoutTrajectory: return "arm_without_trajectory";
    case Rejection::kArmWithSilentEsc: return "arm_with_silent_esc";
    case Rejection::kCount: break;
  }
  return "?";
}

uint32_t FcCounters::total_rejected() const {
  uint32_t n = 0;
  for (int i = 1; i < kRejectionCount; ++i)
    if (i != static_cast<int>(Rejection::kCommandNotForUs)) n += rejected[i];
  return n;
}

namespace {
bool all_finite(const float* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}
float norm3(const float v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
bool is_armed(FlightMode m) { return m == FlightMode::Hold || m == FlightMode::TrackSetpoint || m == FlightMode::TrackBuiltin; }
}  // namespace

FlightController::FlightController(const FcConfig& cfg)
    : cfg_(cfg),
      law_(cfg.controller, cfg.gains),
      allocation_(cfg.thrusters),
      escs_(cfg.escs, cfg.thrusters),
      peers_(cfg.peer_offline_timeout_us) {}

bool FlightController::reconfigure(const FcConfig& cfg) {
  if (!configurable()) return false;
  cfg_ = cfg;
  law_.configure(cfg.controller, cfg.gains);
  allocation_ = Allocation(cfg.thrusters);
  escs_.set_limits(cfg.escs);
  peers_.set_offline_timeout(cfg.peer_offline_timeout_us);
  return true;
}

void FlightController::on_esc_status(const dronecan::EscStatus& m, uint64_t now_us) { escs_.on_status(m, now_us); }

bool FlightController::on_peer_status(uint8_t source, const dronecan::NodeStatus& m, uint64_t now_us) {
  return peers_.on_status(source, m, now_us);
}

Rejection FlightController::reject(Rejection r) {
  ++counters_.rejected[static_cast<int>(r)];
  if (r != Rejection::kNone && r != Rejection::kCommandNotForUs) ++total_rejected_;  // as FcCounters::total_rejected
  return r;
}

Rejection FlightController::reject_nav(Rejection r, uint32_t attitude_mrad) {
  // An attitude fault outranks the others: it says where the vehicle is, not that a sensor lies.
  if (nav_rejected_since_ != Rejection::kNavAttitude) nav_rejected_since_ = r;
  if (r == Rejection::kNavAttitude && attitude_mrad > nav_rejected_attitude_mrad_) nav_rejected_attitude_mrad_ = attitude_mrad;
  return reject(r);
}

bool FlightController::nav_fresh(uint64_t now_us) const {
  return have_nav_ && now_us >= nav_rx_us_ && now_us - nav_rx_us_ <= cfg_.nav_timeout_us;
}

bool FlightController::setpoint_fresh(uint64_t now_us) const {
  return have_setpoint_ && now_us >= setpoint_rx_us_ && now_us - setpoint_rx_us_ <= cfg_.setpoint_timeout_us;
}

// Why a navigation sample is refused, in the order the reasons are told (a NaN before a flipped
// vehicle before an implausible magnitude); kNone if it is not. Off the path of good samples.
Rejection FlightController::classify_bad_nav(const float v[10], uint32_t& attitude_mrad) const {
  if (!all_finite(v, 10)) return Rejection::kNavNonFinite;
  const NavState<Scalar> x{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
  if (!nav_state_valid(x, cfg_.controller.max_attitude)) {
    const float worst = std::fmax(std::fabs(x.phi), std::fabs(x.theta));
    attitude_mrad = worst < 1.0e6f ? static_cast<uint32_t>(worst * 1000.0f) : 1000000000u;
    return Rejection::kNavAttitude;
  }
  // Plausible magnitudes: a state beyond these is a sensor fault, not a vehicle.
  for (int i = 0; i < 3; ++i)
    if (std::fabs(v[i]) > kMaxNavPosition_m) return Rejection::kNavImplausible;
  for (int i = 5; i < 10; ++i)
    if (std::fabs(v[i]) > kMaxNavRate) return Rejection::kNavImplausible;
  return Rejection::kNone;
}

Rejection FlightController::on_nav(uint8_t source, const dronecan::NavigationState& m, uint64_t now_us) {
  if (source != cfg_.nodes.navigation) return reject(Rejection::kNavFromUnknownNode);
  const float v[10] = {m.xi, m.eta, m.zeta, m.phi, m.theta, m.u, m.v, m.w, m.p, m.q};
  // Every sample, one comparison a field: a NaN or an infinity fails it as a value beyond its
  // limit does, and only a sample that fails one is asked which reason it is.
  const Scalar max_attitude = cfg_.controller.max_attitude;
  bool good = (std::fabs(v[3]) < max_attitude) & (std::fabs(v[4]) < max_attitude);
  for (int i = 0; i < 3; ++i) good &= std::fabs(v[i]) <= kMaxNavPosition_m;
  for (int i = 5; i < 10; ++i) good &= std::fabs(v[i]) <= kMaxNavRate;
  if (!good) {
    uint32_t attitude_mrad = 0;
    const Rejection why = classify_bad_nav(v, attitude_mrad);
    if (why != Rejection::kNone) return reject_nav(why, attitude_mrad);
  }
  const NavState<Scalar> x{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
  // A timestamp a little older than the last is a reordered sample; one far older means the
  // navigation source restarted its clock (or the last one was stamped wrongly far ahead):
  // start again from it rather than refuse every later sample.
  if (have_nav_ && m.timestamp_usec < nav_stamp_us_) {
    if (nav_stamp_us_ - m.timestamp_usec <= kNavReorderWindow_us) return reject(Rejection::kNavOutOfOrder);
    ++counters_.nav_time_resets;
  }
  nav_ = x;
  nav_rejected_since_ = Rejection::kNone;
  nav_rejected_attitude_mrad_ = 0;
  nav_stamp_us_ = m.timestamp_usec;
  nav_rx_us_ = now_us;
  have_nav_ = true;
  ++counters_.nav_accepted;
  return Rejection::kNone;
}

bool FlightController::setpoint_in_envelope(const dronecan::TrajectorySetpoint& m) const {
  for (float p : m.position)
    if (std::fabs(p) > cfg_.envelope.max_abs_position_m) return false;
  return norm3(m.velocity) <= cfg_.envelope.max_speed_m_s && norm3(m.acceleration) <= cfg_.envelope.max_accel_m_s2;
}

Rejection FlightController::on_setpoint(uint8_t source, const dronecan::TrajectorySetpoint& m, uint64_t now_us) {
  if (!cfg_.nodes.is_commander(source)) return reject(Rejection::kSetpointFromUnknownNode);
  if (!all_finite(m.position, 3) || !all_finite(m.velocity, 3) || !all_finite(m.acceleration, 3))
    return reject(Rejection::kSetpointNonFinite);
  if (!setpoint_in_envelope(m)) return reject(Rejection::kSetpointOutsideEnvelope);
  for (int i = 0; i < 3; ++i) {
    setpoint_.pos[i] = m.position[i];
    setpoint_.vel[i] = m.velocity[i];
    setpoint_.acc[i] = m.acceleration[i];
  }
  have_setpoint_ = true;
  setpoint_rx_us_ = now_us;
  holding_setpoint_ = false;
  surfacing_ = false;  // the operator is back
  ++counters_.setpoints_accepted;
  return Rejection::kNone;
}

Rejection FlightController::on_trajectory_command(uint8_t source, const dronecan::TrajectoryCommand& m,
                                                  uint64_t now_us) {
  if (!cfg_.nodes.is_commander(source)) return reject(Rejection::kCommandFromUnknownNode);
  const bool kind_ok = m.kind <= dronecan::TrajectoryCommand::kKindDepth;
  const bool scales_ok = std::isfinite(m.amplitude_scale) && m.amplitude_scale > 0 &&
                         m.amplitude_scale <= kMaxTrajectoryScale && std::isfinite(m.frequency_scale) &&
                         m.frequency_scale > 0 && m.frequency_scale <= kMaxTrajectoryScale;
  // An offset beyond a day is a unit mistake, not a plan.
  const bool offset_ok = std::isfinite(m.start_offset_s) && std::fabs(m.start_offset_s) <= 86400.0f;
  if (!kind_ok || !scales_ok || !offset_ok) return reject(Rejection::kCommandInvalid);
  // |offset| <= 86400 s: whole seconds and the fraction's microseconds each fit 32 bits (a float
  // to 64-bit conversion is a soft-double routine on the Cortex-M4F). The start saturates at both
  // ends of node time instead of overflowing (in lockstep, node time comes from the bus).
  const float magnitude_s = std::fabs(m.start_offset_s);
  const uint32_t whole_s = static_cast<uint32_t>(magnitude_s);
  const uint32_t fraction_us = static_cast<uint32_t>((magnitude_s - static_cast<float>(whole_s)) * 1e6f);
  const uint64_t offset_us = uint64_t(whole_s) * 1000000u + fraction_us;
  uint64_t start = 0;
  if (m.start_offset_s >= 0) start = now_us > UINT64_MAX - offset_us ? UINT64_MAX : now_us + offset_us;
  else start = now_us > offset_us ? now_us - offset_us : 0;
  builtin_ = make_builtin_run(static_cast<BuiltinTrajectory>(m.kind), start, m.amplitude_scale, m.frequency_scale);
  have_builtin_ = true;
  ++counters_.commands_accepted;
  return Rejection::kNone;
}

Rejection FlightController::on_arm_command(uint8_t source, const dronecan::ArmCommand& m, uint64_t now_us) {
  if (!cfg_.nodes.is_commander(source)) return reject(Rejection::kCommandFromUnknownNode);
  if (m.target_node_id != cfg_.nodes.flight_controller) return reject(Rejection::kCommandNotForUs);
  if (m.mode > dronecan::ArmCommand::kModeTrackBuiltin) return reject(Rejection::kCommandInvalid);
  if (m.mode == dronecan::ArmCommand::kModeDisarmed) {
    disarm();
    ++counters_.commands_accepted;
    return Rejection::kNone;
  }
  if (!nav_fresh(now_us) || peers_.offline(cfg_.nodes.navigation, now_us)) return reject(Rejection::kArmWithoutFreshNav);
  if (m.mode == dronecan::ArmCommand::kModeTrackBuiltin && !have_builtin_) return reject(Rejection::kArmWithoutTrajectory);
  if (escs_.silent(now_us) || peers_.offline(cfg_.nodes.escs, now_us)) return reject(Rejection::kArmWithSilentEsc);
  arm(static_cast<FlightMode>(m.mode), now_us);
  ++counters_.commands_accepted;
  return Rejection::kNone;
}

void FlightController::disarm() {
  if (mode_ != FlightMode::Disarmed) forget_plan();
  mode_ = FlightMode::Disarmed;
}

void FlightController::arm(FlightMode mode, uint64_t now_us) {
  if (!is_armed(mode_)) {
    // From disarmed or failsafe: a fresh law (no integral or filter state from before), and the
    // ESCs judged from now on.
    law_.reset();
    escs_.restart(now_us);
    stepped_ = false;
    hold_ = hold_point(nav_.xi, nav_.eta, nav_.zeta);
  }
  if (mode == FlightMode::Hold) hold_ = hold_point(nav_.xi, nav_.eta, nav_.zeta);
  holding_setpoint_ = false;
  surfacing_ = false;
  armed_us_ = now_us;
  mode_ = mode;
}

// After a disarm or a failsafe, a new arming must not fly an old plan: setpoints and a started
// trajectory from before are dropped (arming into track-setpoint then holds position until new
// setpoints come; track-builtin needs a new trajectory command).
void FlightController::forget_plan() {
  have_setpoint_ = false;
  holding_setpoint_ = false;
  surfacing_ = false;
  have_builtin_ = false;
}

// The second stage of the setpoint loss (fc_config.hpp, SetpointLoss): from surface_after_us
// after the loss, the hold point's ζ rises at the ascent speed to below_surface_m under the
// surface, its position in the plane kept. Time-based, so it needs no state beyond the flag.
TrajectoryPoint<Scalar> FlightController::surface_if_lost_long(const TrajectoryPoint<Scalar>& hold, uint64_t lost_us,
                                                              uint64_t now_us) {
  const SetpointLoss& l = cfg_.setpoint_loss;
  if (l.surface_after_us == 0 || now_us < lost_us || now_us - lost_us <= l.surface_after_us) return hold;
  if (!surfacing_) ++counters_.surfacing_entries;
  surfacing_ = true;
  const Scalar top = l.surface_zeta_m - l.below_surface_m;
  if (hold.pos[2] >= top) return hold;  // already as high: no dive to reach it
  const uint64_t rising_us = now_us - lost_us - l.surface_after_us;
  const Scalar risen = seconds_from_us(rising_us < UINT32_MAX ? rising_us : UINT32_MAX) * l.ascent_speed_m_s;
  TrajectoryPoint<Scalar> p = hold;
  if (hold.pos[2] + risen >= top) {
    p.pos[2] = top;
  } else {
    p.pos[2] = hold.pos[2] + risen;
    p.vel[2] = l.ascent_speed_m_s;
  }
  return p;
}

TrajectoryPoint<Scalar> FlightController::reference(uint64_t now_us) {
  switch (mode_) {
    case FlightMode::TrackBuiltin: return builtin_point(builtin_, now_us);
    case FlightMode::TrackSetpoint:
      if (setpoint_fresh(now_us)) return setpoint_;
      // None since arming: the position at arming.
      if (!have_setpoint_) return surface_if_lost_long(hold_, armed_us_, now_us);
      // Setpoints stopped: hold the last one's position (no velocity, no acceleration).
      if (!holding_setpoint_) ++counters_.setpoint_hold_entries;
      holding_setpoint_ = true;
      return surface_if_lost_long(hold_point(setpoint_.pos[0], setpoint_.pos[1], setpoint_.pos[2]),
                                  setpoint_rx_us_ + cfg_.setpoint_timeout_us, now_us);
    default: return hold_;
  }
}

// The first failsafe that holds at now_us, in order of what it says about the vehicle: no
// trustworthy state (stale, implausible, flipped), its source gone, then the ESCs.
FailsafeCause FlightController::failsafe_cause(uint64_t now_us) const {
  if (!nav_fresh(now_us)) {
    const uint32_t since = have_nav_ && now_us >= nav_rx_us_ && now_us - nav_rx_us_ < UINT32_MAX
                               ? static_cast<uint32_t>(now_us - nav_rx_us_) : UINT32_MAX;
    switch (nav_rejected_since_) {
      case Rejection::kNavAttitude: return {FailsafeKind::kAttitude, cfg_.nodes.navigation, nav_rejected_attitude_mrad_};
      case Rejection::kNavNonFinite:
      case Rejection::kNavImplausible: return {FailsafeKind::kNavImplausible, cfg_.nodes.navigation, since};
      default: return {FailsafeKind::kNavStale, cfg_.nodes.navigation, since};
    }
  }
  if (peers_.offline(cfg_.nodes.navigation, now_us))
    return {FailsafeKind::kNavNodeOffline, cfg_.nodes.navigation,
            static_cast<uint32_t>(peers_.silent_for_us(cfg_.nodes.navigation, now_us))};
  if (const EscFault f = escs_.check(now_us)) {
    const FailsafeKind k = f.kind == EscFaultKind::kSilent   ? FailsafeKind::kEscSilent
                           : f.kind == EscFaultKind::kErrors ? FailsafeKind::kEscErrors
                                                             : FailsafeKind::kEscSpeed;
    return {k, f.esc, f.detail};
  }
  if (peers_.offline(cfg_.nodes.escs, now_us))
    return {FailsafeKind::kEscNodeOffline, cfg_.nodes.escs, static_cast<uint32_t>(peers_.silent_for_us(cfg_.nodes.escs, now_us))};
  return {};
}

// Every failsafe stops all four thrusters. Not fly on three after an ESC fault: the allocation
// needs all four to cancel the yaw moment, which the law does not control; the vehicle is close
// to neutral and drifts where it is.
void FlightController::enter_failsafe(const FailsafeCause& c) {
  switch (c.kind) {
    case FailsafeKind::kAttitude: mode_ = FlightMode::FailsafeAttitude; break;
    case FailsafeKind::kEscSilent:
    case FailsafeKind::kEscErrors:
    case FailsafeKind::kEscSpeed:
    case FailsafeKind::kEscNodeOffline:
      mode_ = FlightMode::FailsafeEsc;
      ++counters_.esc_failsafe_entries;
      break;
    default: mode_ = FlightMode::FailsafeNav; break;
  }
  last_failsafe_ = c;
  ++counters_.failsafe_entries;
  forget_plan();
}

StepOutput FlightController::step(uint64_t now_us) {
  if (is_armed(mode_)) {
    const FailsafeCause c = failsafe_cause(now_us);
    if (c.kind != FailsafeKind::kNone) enter_failsafe(c);
  }
  if (!is_armed(mode_)) {
    stepped_ = false;
    last_output_ = StepOutput{};
    escs_.on_command(last_output_.raw, now_us);
    return last_output_;
  }
  // A repeated time (lockstep with simulated time standing still) repeats the last command.
  if (stepped_ && now_us <= last_step_us_) return last_output_;
  const Scalar dt_s = seconds_from_us(stepped_ ? now_us - last_step_us_ : cfg_.loop_period_us);

  // Built in place, every field set (a fresh StepOutput is a memset, and a copy to keep it).
  StepOutput& out = last_output_;
#if QUV_FC_LAW_FIXED
  // Only the wrench, the demand and the flags come back into float (ScalarBridge::step_command).
  const ControlCommand<Scalar> c = law_.step_command(nav_, reference(now_us), dt_s);
#else
  const ControlOutput<Scalar> c = law_.step(nav_, reference(now_us), dt_s);
#endif
  ++counters_.control_steps;
  for (int16_t& r : out.raw) r = 0;
  out.controller_ran = true;
  out.control_flags = c.flags;
  out.alloc_flags = 0;
  out.demand = c.U_demand;
  out.achieved = {Scalar(0), Scalar(0), Scalar(0)};
  if (!c.ok()) {
    ++counters_.controller_rejected_steps;
  } else {
    const AllocationResult<Scalar> a = allocation_(c.U);  // allocate() itself in a float build
    out.alloc_flags = a.flags;
    if (QUV_FC_LAW_FIXED != 0 && ((c.flags & kCtrlSaturated) != 0 || (a.flags & kAllocScalarSaturated) != 0))
      ++counters_.arithmetic_saturated_steps;
    if (a.ok()) {
      for (int i = 0; i < 4; ++i) out.raw[i] = omega_to_raw(cfg_.thrusters, a.omega[i]);
      out.achieved = a.achieved;
      law_.report_saturation(a.limited);
      if (a.saturated()) ++counters_.allocation_saturated_steps;
    }
  }
  escs_.on_command(out.raw, now_us);
  last_step_us_ = now_us;
  stepped_ = true;
  return out;
}

}  // namespace quv::fw
