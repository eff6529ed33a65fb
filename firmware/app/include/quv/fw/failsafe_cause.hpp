#pragma once
// Why the flight controller entered a failsafe, in a form the node can put in a LogMessage:
// NodeStatus has room for the mode only, and an operator needs to know which ESC or node, and
// what it did.
#include <cstddef>
#include <cstdint>

namespace quv::fw {

enum class FailsafeKind : uint8_t {
  kNone,
  kNavStale,        // no navigation state accepted for nav_timeout_us; detail: µs since the last
  kNavImplausible,  // the same, with the samples in between rejected as implausible or non-finite
  kAttitude,        // the same, with them rejected for |φ| or |θ| beyond the limit; detail: mrad
  kNavNodeOffline,  // the navigation node's NodeStatus silent for 3 s; detail: µs
  kEscSilent,       // index: ESC 0..3; detail: µs since its last esc.Status
  kEscErrors,       // detail: new errors within the window
  kEscSpeed,        // detail: |reported − commanded| in rpm
  kEscNodeOffline,  // the ESC node's NodeStatus silent for 3 s; detail: µs
};

struct FailsafeCause {
  FailsafeKind kind = FailsafeKind::kNone;
  uint8_t index = 0;    // the ESC (0..3) or the node ID the cause is about
  uint32_t detail = 0;  // see FailsafeKind
};

/// The LogMessage text, e.g. "failsafe: ESC 2 (M3) silent for 510 ms"; error_window_us and
/// speed_fault_us complete the ESC texts. Cut at capacity − 1; returns the length written.
size_t describe_failsafe(const FailsafeCause& c, uint32_t error_window_us, uint32_t speed_fault_us, char* out,
                         size_t capacity);

}  // namespace quv::fw
