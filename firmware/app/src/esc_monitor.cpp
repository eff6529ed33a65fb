#include "quv/fw/esc_monitor.hpp"

#include <cmath>

#include "quv/control/allocation.hpp"
#include "quv/fw/time_units.hpp"

namespace quv::fw {

const char* esc_fault_name(EscFaultKind k) {
  switch (k) {
    case EscFaultKind::kNone: return "none";
    case EscFaultKind::kSilent: return "silent";
    case EscFaultKind::kErrors: return "errors";
    case EscFaultKind::kSpeed: return "speed";
  }
  return "?";
}

namespace {
constexpr Scalar kRadPerSecPerRpm = Scalar(2.0 * 3.14159265358979323846 / 60.0);
Scalar magnitude(Scalar x) { return x < Scalar(0) ? -x : x; }
uint64_t saturating_add(uint64_t a, uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; }
}  // namespace

// Between two reports only time passes, so check() can fire no earlier than the first of the
// silent and speed deadlines; an error fault depends on the reports alone. Kept so that the
// control step (which checks every period) costs a comparison while all is well.
void EscMonitor::update_quiet_until() {
  uint64_t q = UINT64_MAX;
  for (const Esc& e : esc_) {
    if (e.seen && limits_.status_timeout_us != 0) {
      const uint64_t d = saturating_add(e.last_us, limits_.status_timeout_us);
      if (d < q) q = d;
    }
    if (limits_.error_window_us != 0 && e.window_open && e.errors - e.window_errors > limits_.max_new_errors) q = 0;
    if (limits_.speed_fault_us != 0 && e.deviating) {
      const uint64_t d = saturating_add(e.deviating_since_us, limits_.speed_fault_us);
      if (d < q) q = d;
    }
  }
  quiet_until_us_ = q;
}

EscMonitor::EscMonitor(const EscLimits& limits, const ThrusterParams<Scalar>& thrusters)
    : limits_(limits), thrusters_(thrusters) {}

Scalar EscMonitor::lag_decay(uint64_t dt_us) const {
  if (!(thrusters_.tau_m > Scalar(0))) return Scalar(0);  // an ideal motor: at its command at once
  if (dt_us != decay_dt_us_) {
    decay_dt_us_ = dt_us;
    decay_ = std::exp(-seconds_from_us(dt_us) / thrusters_.tau_m);
  }
  return decay_;
}

Scalar EscMonitor::expected_steps(int i, uint64_t now_us) const {
  const Scalar d = lag_decay(now_us > command_us_ ? now_us - command_us_ : 0);
  const Scalar target = static_cast<Scalar>(target_[i]);
  return target + (start_[i] - target) * d;
}

Scalar EscMonitor::expected_speed(int i, uint64_t now_us) const {
  if (!commanded_) return Scalar(0);
  const Scalar steps = expected_steps(i, now_us);
  const Scalar limit = static_cast<Scalar>(thrusters_.raw_max);  // as an ESC clamps its input
  const Scalar clamped = steps > limit ? limit : (steps < -limit ? -limit : steps);
  return clamped * thrusters_.raw_step();
}

void EscMonitor::on_command(const int16_t (&raw)[kEscs], uint64_t now_us) {
  // One decay for the four (the same interval), then each motor's speed at now_us, which the
  // new command starts from.
  const Scalar d = commanded_ ? lag_decay(now_us > command_us_ ? now_us - command_us_ : 0) : Scalar(0);
  for (int i = 0; i < kEscs; ++i) {
    const Scalar target = static_cast<Scalar>(target_[i]);
    start_[i] = target + (start_[i] - target) * d;
    target_[i] = raw[i];
  }
  command_us_ = now_us;
  commanded_ = true;
}

void EscMonitor::on_status(const dronecan::EscStatus& m, uint64_t now_us) {
  Esc& e = esc_[m.esc_index];
  e.seen = true;
  e.last_us = now_us;
  // Errors: counted within windows of error_window_us. A count that goes down is an ESC that
  // restarted: its count starts again from there.
  if (!e.window_open || m.error_count < e.window_errors || now_us < e.window_start_us ||
      now_us - e.window_start_us > limits_.error_window_us) {
    e.window_errors = m.error_count < e.errors || !e.window_open ? m.error_count : e.errors;
    e.window_start_us = now_us;
    e.window_open = true;
  }
  e.errors = m.error_count;
  // Speed against what the motor should be turning: both signed, in rad/s.
  const Scalar reported = static_cast<Scalar>(m.rpm) * kRadPerSecPerRpm;
  const Scalar deviation = magnitude(reported - expected_speed(m.esc_index, now_us));
  if (deviation > limits_.speed_tolerance * thrusters_.omega_max) {
    if (!e.deviating) e.deviating_since_us = now_us;
    e.deviating = true;
    e.deviation_rpm = static_cast<uint32_t>(deviation / kRadPerSecPerRpm);
  } else {
    e.deviating = false;
  }
  update_quiet_until();
}

EscFault EscMonitor::silent(uint64_t now_us) const {
  if (limits_.status_timeout_us == 0) return {};
  for (uint8_t i = 0; i < kEscs; ++i) {
    const Esc& e = esc_[i];
    if (e.seen && now_us > e.last_us && now_us - e.last_us > limits_.status_timeout_us)
      return {EscFaultKind::kSilent, i, static_cast<uint32_t>(now_us - e.last_us)};
  }
  return {};
}

EscFault EscMonitor::scan(uint64_t now_us) const {
  if (const EscFault f = silent(now_us)) return f;
  for (uint8_t i = 0; i < kEscs; ++i) {
    const Esc& e = esc_[i];
    if (limits_.error_window_us != 0 && e.window_open && e.errors - e.window_errors > limits_.max_new_errors)
      return {EscFaultKind::kErrors, i, e.errors - e.window_errors};
    if (limits_.speed_fault_us != 0 && e.deviating && now_us > e.deviating_since_us &&
        now_us - e.deviating_since_us > limits_.speed_fault_us)
      return {EscFaultKind::kSpeed, i, e.deviation_rpm};
  }
  return {};
}

void EscMonitor::restart(uint64_t now_us) {
  for (Esc& e : esc_) {
    e.window_errors = e.errors;
    e.window_start_us = now_us;
    e.window_open = e.seen;
    e.deviating = false;
  }
  update_quiet_until();
}

uint8_t EscMonitor::seen_mask() const {
  uint8_t m = 0;
  for (int i = 0; i < kEscs; ++i)
    if (esc_[i].seen) m = static_cast<uint8_t>(m | (1u << i));
  return m;
}

}  // namespace quv::fw
