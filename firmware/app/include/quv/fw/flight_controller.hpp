#pragma once
// The flight controller's logic, without the bus: modes and arming, input validation, failsafes,
// and one control step (law -> allocation -> ESC commands). The bus node (bus_node.hpp) feeds it
// decoded messages and sends what it returns. Every input is checked; every rejection has a
// reason and a counter, visible in the node's status.
#include <cstdint>
#include <type_traits>

#include "quv/control/allocation.hpp"
#include "quv/control/allocation_bridge.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"
#include "quv/fw/esc_monitor.hpp"
#include "quv/fw/failsafe_cause.hpp"
#include "quv/fw/fc_config.hpp"
#include "quv/fw/peer_monitor.hpp"
#include "quv/fw/reference_source.hpp"

namespace quv::fw {

enum class FlightMode : uint8_t {
  Disarmed = 0,       // thrusters stopped
  Hold = 1,           // hold the position at arming
  TrackSetpoint = 2,  // track quv.TrajectorySetpoint (hold the last one when they stop)
  TrackBuiltin = 3,   // track the started built-in trajectory
  FailsafeNav = 4,    // armed, but the navigation state went stale: thrusters stopped until re-armed
  FailsafeEsc = 5,    // armed, but an ESC went silent, counts errors or misses its speed: stopped until re-armed
  FailsafeAttitude = 6,  // armed, but the vehicle's attitude left the model's validity (|φ|, |θ|): stopped
};
const char* flight_mode_name(FlightMode m);
/// One of the failsafe modes (thrusters stopped until a disarm and a new arm).
bool is_failsafe(FlightMode m);

/// Why an input was not used. Each has a counter in FcCounters.
enum class Rejection : uint8_t {
  kNone,
  kNavFromUnknownNode,
  kNavNonFinite,
  kNavAttitude,            // |φ| or |θ| beyond the controller's limit
  kNavOutOfOrder,          // timestamp up to 1 s older than the last accepted one
  kNavImplausible,         // |position| > 100 km or a velocity/rate beyond 100 (m/s, rad/s)
  kSetpointFromUnknownNode,
  kSetpointNonFinite,
  kSetpointOutsideEnvelope,
  kCommandFromUnknownNode,
  kCommandNotForUs,        // ArmCommand for another node: not an error, counted apart
  kCommandInvalid,         // unknown mode or trajectory kind, bad scale
  kArmWithoutFreshNav,
  kArmWithoutTrajectory,
  kArmWithSilentEsc,       // an ESC, or the ESC node, that has reported is silent now
  kCount,
};
inline constexpr int kRejectionCount = static_cast<int>(Rejection::kCount);
const char* rejection_name(Rejection r);

struct FcCounters {
  uint32_t nav_accepted = 0;
  uint32_t setpoints_accepted = 0;
  uint32_t commands_accepted = 0;
  uint32_t rejected[kRejectionCount] = {};
  uint32_t control_steps = 0;
  uint32_t controller_rejected_steps = 0;  // the law refused a step (flagged): zero output
  uint32_t allocation_saturated_steps = 0;
  // Steps a saturation of the fixed-point law or allocation fed (kCtrlSaturated,
  // kAllocScalarSaturated); always 0 in a float build.
  uint32_t arithmetic_saturated_steps = 0;
  uint32_t failsafe_entries = 0;      // of any kind
  uint32_t esc_failsafe_entries = 0;  // of them, for an ESC or the ESC node
  uint32_t nav_time_resets = 0;  // the navigation clock went back by more than 1 s: taken as a restart
  uint32_t setpoint_hold_entries = 0;
  uint32_t surfacing_entries = 0;  // setpoints lost for setpoint_loss.surface_after_us: rising
  uint32_t count(Rejection r) const { return rejected[static_cast<int>(r)]; }
  uint32_t total_rejected() const;
};

/// What one control step produces.
struct StepOutput {
  int16_t raw[4] = {0, 0, 0, 0};  // ESC RawCommand per propeller M1..M4
  bool controller_ran = false;
  unsigned control_flags = 0;  // ControlFlag bits of the law (0 when it did not run)
  unsigned alloc_flags = 0;    // AllocFlag bits
  Wrench<Scalar> demand{}, achieved{};
};

class FlightController {
 public:
  /// The law: in float the law itself; in fixed point behind the bridge (the conversions, the position shift).
  using Law = std::conditional_t<std::is_same<LawArithmetic, Scalar>::value, TrackingController<Scalar, NitsmcInnerLoop<Scalar>>,
                                 ScalarBridge<LawArithmetic, NitsmcInnerLoop>>;
  /// The allocation in the law's arithmetic (allocation_bridge.hpp): allocate() in a float build.
  using Allocation = AllocationIn<LawArithmetic, Scalar>;

  explicit FlightController(const FcConfig& cfg);

  // Inputs. `now_us` is the node's clock when the message was received; `source` its sender.
  Rejection on_nav(uint8_t source, const dronecan::NavigationState& msg, uint64_t now_us);
  Rejection on_setpoint(uint8_t source, const dronecan::TrajectorySetpoint& msg, uint64_t now_us);
  Rejection on_trajectory_command(uint8_t source, const dronecan::TrajectoryCommand& msg, uint64_t now_us);
  Rejection on_arm_command(uint8_t source, const dronecan::ArmCommand& msg, uint64_t now_us);
  /// A report of ESC msg.esc_index, already checked to come from the ESC node with an index < 4.
  void on_esc_status(const dronecan::EscStatus& msg, uint64_t now_us);
  /// Another node's NodeStatus. Returns true when it shows that node restarted.
  bool on_peer_status(uint8_t source, const dronecan::NodeStatus& msg, uint64_t now_us);

  /// The flight controller's own disarm (its program stopping), as a disarm command would.
  void disarm();

  /// A new configuration (its parameters set over the bus), taken only while disarmed: returns
  /// false and changes nothing otherwise. A gain changed in flight would reshape the sliding
  /// surface under an integral accumulated with the old one (a step in U), a node ID or a timeout
  /// would change what the failsafes judge mid-flight; tuning between flights needs a disarm and
  /// an arm anyway, and arming starts the law afresh. What was heard so far (navigation, the ESCs'
  /// and the peers' reports, counters) is kept.
  [[gnu::cold]] bool reconfigure(const FcConfig& cfg);
  /// Whether reconfigure() would take a configuration now (disarmed), and the parameter store may
  /// be written: the one rule for both.
  bool configurable() const { return mode_ == FlightMode::Disarmed; }

  /// One loop period at node time now_us: failsafe checks, then the law (when armed).
  StepOutput step(uint64_t now_us);

  FlightMode mode() const { return mode_; }
  /// What the last step() returned (all zero before the first).
  const StepOutput& last_output() const { return last_output_; }
  bool nav_fresh(uint64_t now_us) const;
  bool setpoint_fresh(uint64_t now_us) const;
  bool holding_last_setpoint() const { return mode_ == FlightMode::TrackSetpoint && holding_setpoint_; }
  /// In track-setpoint with setpoints lost for long: rising to, or holding just below, the surface.
  bool surfacing() const { return mode_ == FlightMode::TrackSetpoint && surfacing_; }
  const FcCounters& counters() const { return counters_; }
  /// counters().total_rejected(), kept as the rejections come: the node asks every period.
  uint32_t total_rejected() const { return total_rejected_; }
  const EscMonitor& escs() const { return escs_; }
  const PeerMonitor& peers() const { return peers_; }
  /// What put it in a failsafe the last time (kind kNone before that).
  const FailsafeCause& last_failsafe() const { return last_failsafe_; }
  const FcConfig& config() const { return cfg_; }

 private:
  static constexpr Scalar kMaxNavPosition_m = 1.0e5f;
  static constexpr Scalar kMaxNavRate = 100.0f;
  static constexpr uint64_t kNavReorderWindow_us = 1000000;
  static constexpr Scalar kMaxTrajectoryScale = 100.0f;
  void forget_plan();
  FailsafeCause failsafe_cause(uint64_t now_us) const;
  void enter_failsafe(const FailsafeCause& c);
  Rejection reject_nav(Rejection r, uint32_t attitude_mrad = 0);
  uint32_t total_rejected_ = 0;
  [[gnu::noinline, gnu::cold]] Rejection classify_bad_nav(const float v[10], uint32_t& attitude_mrad) const;
  Rejection reject(Rejection r);
  bool setpoint_in_envelope(const dronecan::TrajectorySetpoint& msg) const;
  void arm(FlightMode mode, uint64_t now_us);
  TrajectoryPoint<Scalar> reference(uint64_t now_us);
  TrajectoryPoint<Scalar> surface_if_lost_long(const TrajectoryPoint<Scalar>& hold, uint64_t lost_us, uint64_t now_us);

  FcConfig cfg_;
  Law law_;
  Allocation allocation_;
  FlightMode mode_ = FlightMode::Disarmed;
  FcCounters counters_{};
  EscMonitor escs_;
  PeerMonitor peers_;
  FailsafeCause last_failsafe_{};

  bool have_nav_ = false;
  uint64_t nav_rx_us_ = 0, nav_stamp_us_ = 0;
  NavState<Scalar> nav_{};
  // What was wrong with the states rejected since the last accepted one: it names the failsafe
  // when navigation goes stale (a vehicle that flipped, rather than a lost sensor).
  Rejection nav_rejected_since_ = Rejection::kNone;
  uint32_t nav_rejected_attitude_mrad_ = 0;

  bool have_setpoint_ = false;
  uint64_t setpoint_rx_us_ = 0;
  TrajectoryPoint<Scalar> setpoint_{};
  bool holding_setpoint_ = false;
  bool surfacing_ = false;
  uint64_t armed_us_ = 0;

  bool have_builtin_ = false;
  BuiltinRun builtin_{};
  TrajectoryPoint<Scalar> hold_{};

  bool stepped_ = false;
  uint64_t last_step_us_ = 0;
  StepOutput last_output_{};
};

}  // namespace quv::fw
