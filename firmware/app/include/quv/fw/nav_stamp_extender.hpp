#pragma once
// quv.CompactNavigationState carries only the low 24 bits of the navigation sensor's microsecond
// clock (it wraps every 16.78 s). The flight controller orders samples by the full stamp and, in
// lockstep, keeps time by it, so each compact stamp is extended to 64 bits from the samples
// before: to the nearest value with those low bits, which is exact while samples come less than
// 8.39 s apart (they come every few milliseconds).
#include <cstdint>

namespace quv::fw {

class NavStampExtender {
 public:
  static constexpr uint32_t kLowBits = 24;
  static constexpr uint64_t kWrap_us = uint64_t{1} << kLowBits;
  /// Samples within this of the last one, by the flight controller's own clock, are extended to
  /// the nearest full stamp: a reordered one lands just before the last, where the flight
  /// controller's reorder check sees it. After a longer gap the low bits cannot tell how many
  /// wraps passed, so the stamp only moves forward. A quarter of the wrap leaves a wide margin
  /// for the two clocks' rates.
  static constexpr uint64_t kNearestWithin_us = kWrap_us / 4;

  /// The full stamp of a sample with these low bits, received at `now_us` on our clock.
  uint64_t extend(uint32_t low_bits, uint64_t now_us);

 private:
  bool have_ = false;
  uint64_t last_ = 0;     // the newest full stamp made so far
  uint64_t last_rx_us_ = 0;  // when it came, on our clock
};

}  // namespace quv::fw
