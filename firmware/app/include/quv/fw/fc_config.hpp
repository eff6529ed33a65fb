#pragma once
// The flight controller's configuration: one place per build, defaults for the paper's vehicle.
#include <cstdint>
#include <type_traits>

#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/thruster_params.hpp"

namespace quv::fw {

/// The app's scalar: single precision, as on the Cortex-M4F it is written for.
using Scalar = float;

// The arithmetic the law and the allocation run in: float, or Q15.16 (LawFixed, docs/fixed_point.md)
// for MCUs without an FPU, chosen by the build (QUV_FC_LAW_FIXED=1: the "-fixed" images). The app
// around them stays in float either way: messages, failsafes and checks are not the hot path.
#ifndef QUV_FC_LAW_FIXED
#define QUV_FC_LAW_FIXED 0
#endif
using LawArithmetic = std::conditional_t<QUV_FC_LAW_FIXED != 0, LawFixed, Scalar>;

/// Node IDs on the bus (DroneCAN node IDs 1..127).
struct BusNodes {
  uint8_t flight_controller = 10;
  uint8_t navigation = 20;  // the only node whose NavigationState is used (the plant node on the host)
  uint8_t escs = 20;        // the node whose ESC Status is used (the plant node acts as the four ESCs)
  uint8_t commanders[4] = {100, 0, 0, 0};  // nodes allowed to send setpoints and commands (0 = unused)
  bool is_commander(uint8_t node) const {
    for (uint8_t c : commanders)
      if (c != 0 && c == node) return true;
    return false;
  }
};

/// What a setpoint may ask for; beyond it the setpoint is rejected and counted.
struct SetpointEnvelope {
  Scalar max_abs_position_m = 1000.0f;  // each axis
  Scalar max_speed_m_s = 2.75f;         // |velocity|: the law's max_travel_speed
  Scalar max_accel_m_s2 = 2.0f;         // |acceleration|
};

/// Setpoints lost in track-setpoint: after setpoint_timeout_us the last one's position is held;
/// after surface_after_us more (or that long after arming with none at all) the vehicle rises to
/// just below the surface and holds there. Surface, not stop: a vehicle close to neutral that
/// stops stays at depth, where nobody finds it; at the surface it can be seen and recovered, and
/// held there it stays under control until the operator is back (a new setpoint takes over).
struct SetpointLoss {
  uint32_t surface_after_us = 30000000;  // zero: hold for ever
  Scalar surface_zeta_m = 0.0f;          // ζ (up) of the water surface in the navigation frame
  Scalar below_surface_m = 0.5f;         // where to hold: this far below it
  Scalar ascent_speed_m_s = 0.25f;
};

/// When an ESC is lost or failing (esc_monitor.hpp): any of these while armed stops the thrusters.
/// A zero time turns its check off.
struct EscLimits {
  uint32_t status_timeout_us = 500000;  // silent this long after having reported (5 of its 10 Hz reports)
  uint32_t max_new_errors = 10;         // error_count rising by more than this ...
  uint32_t error_window_us = 1000000;   // ... within this
  Scalar speed_tolerance = 0.25f;       // |reported − commanded speed| above this fraction of omega_max ...
  uint32_t speed_fault_us = 500000;     // ... for longer than this (the motor lag settles in 0.2 s)
};

struct FcConfig {
  BusNodes nodes;
  uint32_t loop_period_us = 10000;        // the control period (100 Hz): the timer's, exact in µs
  uint32_t nav_timeout_us = 100000;       // nav older than this is stale: thrusters stop (failsafe)
  uint32_t setpoint_timeout_us = 500000;  // no setpoint for this long: hold the last one
  SetpointLoss setpoint_loss;             // ... and then surface
  EscLimits escs;
  uint32_t peer_offline_timeout_us = 3000000;  // DroneCAN's OFFLINE_TIMEOUT_MS; zero: not judged
  SetpointEnvelope envelope;
  ControllerConfig<Scalar> controller;
  NitsmcGains<Scalar> gains;
  ThrusterParams<Scalar> thrusters;
};

/// The paper's vehicle and gains, four T200-class thrusters.
FcConfig default_fc_config();
/// The same defaults, read in place (constant data: in flash on the MCU).
const FcConfig& fc_config_defaults();

}  // namespace quv::fw
