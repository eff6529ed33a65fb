#pragma once
// The simulated vehicle as a bus node: it acts as the four ESCs (takes the flight controller's
// uavcan.equipment.esc.RawCommand, answers with one uavcan.equipment.esc.Status per ESC) and as
// the navigation sensor (publishes quv.NavigationState). Target-independent of the clock: the
// host program decides when to call what (real time, or lockstep).
#include <cstdint>

#include "quv/hal/dronecan_node.hpp"
#include "quv/hal/seeded_random.hpp"
#include "quv/sim/actuated_plant.hpp"
#include "quv/sim/nav_sensor.hpp"

namespace quv::sim {

/// Which message carries the navigation state: quv.NavigationState (8 frames, float32) or
/// quv.CompactNavigationState (4 frames, scaled integers; a state outside its range goes out as
/// the full message, counted in PlantNodeCounters::nav_full_fallbacks).
enum class NavMessage { kFull, kCompact };

struct PlantNodeConfig {
  uint8_t node_id = 20;
  uint8_t flight_controller = 10;  // the only node whose ESC commands and status count
  NavMessage nav_message = NavMessage::kFull;
};

/// Flight mode the flight controller reports in its NodeStatus (bits 0-2 of the vendor code).
inline constexpr uint8_t kFcModeDisarmed = 0;
inline constexpr uint8_t kFcModeFailsafe = 4;

struct PlantNodeCounters {
  uint32_t esc_commands = 0;          // accepted RawCommands
  uint32_t esc_commands_rejected = 0; // from another node, or fewer than 4 elements
  uint32_t fc_status = 0;             // NodeStatus messages of the flight controller
  uint32_t undecodable = 0;
  uint32_t nav_full_fallbacks = 0;    // compact asked, but the state was outside its range
};

/// What one ESC puts in its uavcan.equipment.esc.Status.
enum class EscReport : uint8_t {
  kTruthful,      // its speed, and as errors the command timeouts it has seen
  kSilent,        // no Status at all (an ESC gone from the bus)
  kErrorsRising,  // its error_count rises by errors_per_report each report
};

class PlantNode {
 public:
  PlantNode(hal::CanPort& port, const PlantNodeConfig& cfg, ActuatedPlant& vehicle);

  /// Takes every pending frame. Returns the number of ESC commands applied.
  int poll(uint64_t now_us);

  void publish_nav(uint64_t stamp_us);
  void publish_esc_status();
  void publish_node_status(uint64_t now_us);

  // Fault injection (tests/faults). Motor faults are the plant's: ActuatedPlant::set_motor_fault.
  void set_nav_noise(const NavNoise& noise);
  void set_esc_report(int esc, EscReport report, uint32_t errors_per_report = 0);

  /// What the flight controller last said it was doing; -1 before its first NodeStatus.
  int fc_mode() const { return fc_mode_; }
  const PlantNodeCounters& counters() const { return counters_; }
  const hal::DronecanNode& node() const { return node_; }

 private:
  PlantNodeConfig cfg_;
  hal::DronecanNode node_;
  ActuatedPlant& vehicle_;
  PlantNodeCounters counters_{};
  int fc_mode_ = -1;
  NavNoise noise_{};
  hal::SeededRandom random_{1};
  EscReport report_[4] = {};
  uint32_t errors_per_report_[4] = {};
  uint32_t injected_errors_[4] = {};
  uint64_t boot_us_ = 0;
  bool booted_ = false;
};

}  // namespace quv::sim
