#pragma once
// The bus as the app sees it: non-blocking send and receive of single frames, and counters.
// Backends: SocketCAN (hal/socketcan), in-process loopback (hal/loopback), bxCAN later.
#include <cstdint>

#include "quv/hal/can_frame.hpp"

namespace quv::hal {

struct CanPortStats {
  uint64_t tx_frames = 0;
  uint64_t rx_frames = 0;
  uint64_t tx_dropped = 0;    // the backend could not take the frame (queue full, bus-off, ...)
  uint64_t rx_overruns = 0;   // frames lost before we read them, where the backend can tell
  uint64_t error_frames = 0;  // error frames seen (SocketCAN CAN_ERR_FLAG)
};

class CanPort {
 public:
  virtual ~CanPort() = default;
  /// Queues one frame; false (and tx_dropped counted) if it could not.
  virtual bool send(const CanFrame& frame) = 0;
  /// Takes one received frame if there is one; never blocks.
  virtual bool receive(CanFrame& frame) = 0;
  virtual CanPortStats stats() const = 0;
};

/// Monotonic time on the node, in microseconds.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual uint64_t now_us() const = 0;
};

}  // namespace quv::hal
