#pragma once
// Whether the four ESCs can be trusted, judged from their uavcan.equipment.esc.Status reports
// against the commands the flight controller sent (PX4's ESC checks, ArduSub's thruster failsafe):
//   * silent:  an ESC that has reported since boot sends nothing for status_timeout_us;
//   * errors:  its error_count rises by more than max_new_errors within error_window_us;
//   * speed:   its reported speed stays further than speed_tolerance * omega_max from the speed it
//              should have for longer than speed_fault_us (a stuck, blocked or lost propeller).
//              The speed it should have is its commands through the motor's first-order lag
//              (thrusters.tau_m): against the last command alone, a law that chatters (NITSMC on
//              noisy navigation) keeps every motor "far from its command" and trips a healthy set.
// An ESC that has never reported is not judged silent: it is "not seen", shown apart, since a
// bus without ESC Status (an ESC that does not send it) would otherwise never arm.
#include <cstdint>

#include "quv/control/thruster_params.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/fw/fc_config.hpp"

namespace quv::fw {

enum class EscFaultKind : uint8_t { kNone, kSilent, kErrors, kSpeed };
const char* esc_fault_name(EscFaultKind k);

struct EscFault {
  EscFaultKind kind = EscFaultKind::kNone;
  uint8_t esc = 0;      // index 0..3 (M1..M4) of the first faulty ESC
  uint32_t detail = 0;  // silent: µs since its last report; errors: new errors in the window;
                        // speed: |reported − commanded| in rpm
  explicit operator bool() const { return kind != EscFaultKind::kNone; }
};

class EscMonitor {
 public:
  static constexpr int kEscs = 4;

  EscMonitor(const EscLimits& limits, const ThrusterParams<Scalar>& thrusters);

  /// The RawCommand sent at now_us (every period, zeros too): each motor's expected speed heads
  /// for it from here on the motor's lag.
  void on_command(const int16_t (&raw)[kEscs], uint64_t now_us);
  /// A report of ESC m.esc_index (the caller has checked its sender and that the index is < 4),
  /// compared with the speed that ESC should have at now_us.
  void on_status(const dronecan::EscStatus& m, uint64_t now_us);
  /// What motor i should be turning at now_us, rad/s (0 before the first command).
  Scalar expected_speed(int i, uint64_t now_us) const;

  /// The first fault at now_us, or none. Speed and error faults count from the last restart().
  /// Inline to its first comparison: the control step asks every period.
  EscFault check(uint64_t now_us) const { return now_us <= quiet_until_us_ ? EscFault{} : scan(now_us); }
  /// Only the silent check: what arming must not ignore.
  EscFault silent(uint64_t now_us) const;
  /// At arming: speed deviations and error counts start afresh (a disarmed ESC is commanded zero
  /// and may still be spinning down).
  void restart(uint64_t now_us);

  /// New limits (a parameter set while disarmed): what the ESCs reported so far is kept, so an ESC
  /// that has reported is still one that must keep reporting.
  void set_limits(const EscLimits& limits) {
    limits_ = limits;
    update_quiet_until();
  }

  /// Bit i set: ESC i has reported since boot.
  uint8_t seen_mask() const;

 private:
  struct Esc {
    bool seen = false;
    uint64_t last_us = 0;
    uint32_t errors = 0;               // the last reported count
    uint32_t window_errors = 0;        // the count at the window's start
    uint64_t window_start_us = 0;
    bool window_open = false;
    bool deviating = false;            // the last report was beyond the speed tolerance
    uint64_t deviating_since_us = 0;
    uint32_t deviation_rpm = 0;
  };
  EscFault scan(uint64_t now_us) const;
  Scalar lag_decay(uint64_t dt_us) const;
  void update_quiet_until();
  EscLimits limits_;
  ThrusterParams<Scalar> thrusters_;
  Esc esc_[kEscs];
  uint64_t quiet_until_us_ = UINT64_MAX;  // check() finds nothing up to this time
  // The motors' expected speeds, in RawCommand steps (scaled to rad/s only when a report is
  // judged, 40 times a second, not in every period): target_ from command_us_ on, from start_.
  int16_t target_[kEscs] = {};
  Scalar start_[kEscs] = {};
  Scalar expected_steps(int i, uint64_t now_us) const;
  uint64_t command_us_ = 0;
  bool commanded_ = false;
  // e^(-dt/tau) of the last interval: the control period is fixed, so one exp for the flight.
  mutable uint64_t decay_dt_us_ = UINT64_MAX;
  mutable Scalar decay_ = Scalar(0);
};

}  // namespace quv::fw
