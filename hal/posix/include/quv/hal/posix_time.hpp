#pragma once
// POSIX host support: clocks, absolute sleeps, readiness waits and stop signals, for the host
// programs (quv-fc, quv-plant, quv-cmd). SimulatedClock is the time of a lockstep run.
#include <time.h>

#include <cstdint>

#include "quv/hal/can_port.hpp"

namespace quv::hal {

class MonotonicClock final : public Clock {
 public:
  uint64_t now_us() const override {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<uint64_t>(ts.tv_sec) * 1000000u + static_cast<uint64_t>(ts.tv_nsec) / 1000u;
  }
};

/// Wall-clock time, µs since the Unix epoch (CLOCK_REALTIME): what candump -l writes, so that
/// our bus logs line up with other tools' logs of the same bus. Not for schedules (it can jump).
class RealTimeClock final : public Clock {
 public:
  uint64_t now_us() const override {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    return static_cast<uint64_t>(ts.tv_sec) * 1000000u + static_cast<uint64_t>(ts.tv_nsec) / 1000u;
  }
};

class SimulatedClock final : public Clock {
 public:
  uint64_t now_us() const override { return now_; }
  void set(uint64_t t_us) { now_ = t_us; }

 private:
  uint64_t now_ = 0;
};

/// Sleeps until the monotonic time `deadline_us` (absolute, so the schedule does not drift).
inline void sleep_until_us(uint64_t deadline_us) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_us / 1000000u);
  ts.tv_nsec = static_cast<long>((deadline_us % 1000000u) * 1000u);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

/// Waits up to timeout_ms for the descriptor to become readable; false on timeout.
bool wait_readable(int fd, int timeout_ms);

/// SIGINT/SIGTERM set this (installed by install_stop_handlers()).
bool stop_requested();
void install_stop_handlers();

}  // namespace quv::hal
