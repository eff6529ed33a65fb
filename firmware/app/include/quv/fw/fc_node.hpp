#pragma once
// The flight controller on the bus: decodes what arrives, hands it to FlightController, and puts
// its ESC commands and its status on the bus. Target-independent: the host process and the MCU
// image each give it a CanPort and call poll() and tick().
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/fw/boot_report.hpp"
#include "quv/fw/flight_controller.hpp"
#include "quv/fw/nav_stamp_extender.hpp"
#include "quv/fw/param_store.hpp"
#include "quv/fw/unique_id.hpp"
#include "quv/hal/dronecan_node.hpp"

namespace quv::fw {

/// Priorities (0 highest): ESC commands first, status last (facts §1.9, ArduPilot practice).
inline constexpr uint8_t kPrioEscCommand = 4;
inline constexpr uint8_t kPrioNodeStatus = 31;
inline constexpr uint8_t kPrioLogMessage = 30;
// Service responses go out at the priority of their request (the client's choice).

/// NodeStatus.vendor_specific_status_code of the flight controller:
///   bits 0-2 FlightMode, bit 3 nav fresh, bit 4 setpoint fresh, bit 5 holding the last setpoint,
///   bit 6 allocation saturated in the last step, bit 7 the law rejected the last step,
///   bits 8-15 count of rejected inputs (wraps at 256).
uint16_t fc_status_code(const FlightController& fc, const StepOutput& last, uint64_t now_us);

struct FcNodeCounters {
  uint32_t esc_status_received = 0;
  uint32_t esc_status_rejected = 0;  // from a node other than the ESCs', or an index beyond 3
  uint32_t peer_status_received = 0; // NodeStatus of the other nodes
  uint32_t peer_restarts = 0;        // of them, showing a restart (uptime gone back)
  uint32_t undecodable = 0;          // a complete transfer whose payload did not decode
  uint32_t unexpected_type = 0;      // subscribed but not handled (none today)
  uint32_t node_info_requests = 0;   // uavcan.protocol.GetNodeInfo requests answered
  uint32_t restart_requests = 0;     // uavcan.protocol.RestartNode requests, answered ok or not
  uint32_t restarts_refused = 0;     // of them, refused: armed, or a wrong magic number
  uint32_t param_requests = 0;       // uavcan.protocol.param.GetSet requests answered
  uint32_t param_sets = 0;           // of them, with a value to set ...
  uint32_t param_sets_refused = 0;   // ... not taken: armed, or the value's type or range
  uint32_t opcode_requests = 0;      // uavcan.protocol.param.ExecuteOpcode requests answered
  uint32_t opcodes_refused = 0;      // of them, answered not ok: armed, no store, unknown, store failed
  uint32_t loop_overruns = 0;        // control periods the board's loop started late (report_overrun)
  uint32_t overrun_streaks = 0;      // of them, kOverrunStreak or more in a row
};

class FcNode {
 public:
  FcNode(hal::CanPort& port, const FcConfig& cfg);

  /// Takes every pending frame; returns the number of navigation states accepted (the lockstep
  /// host loop steps once per new one).
  int poll(uint64_t now_us);
  /// One control period: step the controller, send the ESC command, and the NodeStatus when due
  /// (1 Hz of node time or of ticks, at once on a mode change, and within 10 steps of a rejected
  /// input).
  StepOutput tick(uint64_t now_us);
  /// The program is stopping (exit, SIGINT, SIGTERM, an error): disarm and run one period at once,
  /// so the ESCs get a zero RawCommand now (not at their timeout) and the NodeStatus says disarmed.
  StepOutput shutdown(uint64_t now_us);
  /// Between the periods of a loop whose node time can stand still (lockstep, where node time is
  /// the plant's), on a clock that runs (the host's monotonic clock): a NodeStatus whenever a
  /// second of that clock has passed without one. DroneCAN tools call a node offline after 3 s
  /// of their own time, and a plant that waits, or is paused, stops node time.
  void keep_alive(uint64_t wall_us);

  /// Why the board started (before the first tick). An abnormal start (a fault or watchdog reset,
  /// a degraded clock) is told in a LogMessage at the first tick and keeps NodeStatus health at
  /// WARNING or worse (boot_report.hpp).
  void set_boot_report(const BootReport& report) { boot_ = report; }
  /// The period just run took longer than a period (the board's loop lost the next start).
  /// kOverrunStreak of them in a row: health WARNING until a period is on time again, and a
  /// LogMessage once per streak. Not a failsafe: the step still runs, with its measured dt, and a
  /// loop that stops altogether is caught by the watchdog and the ESCs' command timeout.
  void report_overrun() {
    ++counters_.loop_overruns;
    ++overrun_streak_;
    overran_ = true;
  }
  static constexpr uint32_t kOverrunStreak = 10;

  /// The board's 16-byte unique ID, reported in GetNodeInfo (all zeros until set: "unknown").
  void set_unique_id(const uint8_t (&id)[kUniqueIdLen]) {
    for (size_t i = 0; i < kUniqueIdLen; ++i) unique_id_[i] = id[i];
  }
  /// Where ExecuteOpcode saves and erases the parameters; without one (null, the default) both
  /// are answered not ok. Not owned.
  void set_param_store(ParamStore* store) { param_store_ = store; }
  /// The configuration now: the build's, with the parameters set over the bus since the start.
  const FcConfig& config() const { return cfg_; }

  /// A RestartNode request was accepted (disarmed, right magic number) and answered ok: the
  /// board's loop should stop (shutdown()) and restart the program or the MCU. Stays set.
  bool restart_requested() const { return restart_requested_; }

  const FlightController& controller() const { return fc_; }
  const hal::DronecanNode& node() const { return node_; }
  const FcNodeCounters& counters() const { return counters_; }
  /// Latest ESC feedback per propeller (rpm from uavcan.equipment.esc.Status).
  int32_t esc_rpm(int i) const { return esc_rpm_[i]; }
  uint64_t last_nav_stamp_us() const { return last_nav_stamp_us_; }

 private:
  dronecan::NodeStatus node_status(uint64_t now_us, const StepOutput& last) const;
  void send_node_status(uint64_t now_us, const StepOutput& last);
  // rx_nav_ (from either navigation message) to the flight controller; true if it took it.
  bool take_nav(uint8_t source, uint64_t now_us);
  // Out of line and cold (fc_node_services.cpp): the message path of poll() is one switch, and a
  // GetNodeInfo response and its payload (some 400 bytes of stack more on the MCU) live only in
  // their own frame.
  [[gnu::noinline, gnu::cold]] bool answer_node_info(const dronecan::RxTransfer& request, uint64_t now_us);
  [[gnu::noinline, gnu::cold]] bool answer_restart(const dronecan::RxTransfer& request);
  // fc_node_params.cpp
  [[gnu::noinline, gnu::cold]] bool answer_param(const dronecan::RxTransfer& request);
  [[gnu::noinline, gnu::cold]] bool answer_param_opcode(const dronecan::RxTransfer& request);
  void send_boot_log();
  void send_failsafe_log();
  void send_surfacing_log();
  void send_overrun_log();
  void send_log(uint8_t level, const char* text, size_t len);

  FcConfig cfg_;
  hal::DronecanNode node_;
  FlightController fc_;
  FcNodeCounters counters_{};
  BootReport boot_{};
  int32_t esc_rpm_[4] = {0, 0, 0, 0};
  // Reused every period: a fresh message is a memset each (20 commands; 48 bytes of state).
  dronecan::EscRawCommand esc_command_{};
  dronecan::NavigationState rx_nav_{};
  NavStampExtender nav_stamps_;  // the compact message's 24-bit stamps
  uint64_t boot_us_ = 0, last_status_us_ = 0;
  bool booted_ = false;
  bool status_sent_ = false;
  static constexpr uint32_t kStatusMinTicks = 10;
  uint32_t ticks_since_status_ = 0;
  uint32_t ticks_per_second_;  // ticks in one second of the configured loop period
  uint32_t rejected_at_status_ = 0;
  FlightMode last_mode_ = FlightMode::Disarmed;
  uint64_t last_nav_stamp_us_ = 0;
  uint64_t last_tick_us_ = 0;
  uint32_t surfacing_told_ = 0;  // surfacing_entries already told in a LogMessage
  uint32_t overrun_streak_ = 0;
  bool overran_ = false;  // the period before this one overran
  uint32_t statuses_sent_ = 0;
  uint32_t statuses_at_alive_ = 0;  // statuses_sent_ when keep_alive last looked ...
  uint64_t alive_wall_us_ = 0;      // ... and the time it did, on its clock
  bool alive_started_ = false;
  bool restart_requested_ = false;
  ParamStore* param_store_ = nullptr;
  uint8_t unique_id_[kUniqueIdLen] = {};
};

/// One round of the lockstep schedule, where the plant's time is the node's (host-in-the-loop,
/// processor-in-the-loop): what arrived is taken at the current node time; if a navigation state
/// was accepted among it, node time becomes its timestamp and one control period runs there.
/// Returns true when it stepped. quv-fc --lockstep and the QEMU image both run this.
bool step_on_navigation(FcNode& node, uint64_t& now_us);

}  // namespace quv::fw
