#include "quv/fw/nav_stamp_extender.hpp"

namespace quv::fw {

uint64_t NavStampExtender::extend(uint32_t low_bits, uint64_t now_us) {
  const uint64_t mask = kWrap_us - 1;
  const uint64_t low = low_bits & mask;
  uint64_t full;
  if (!have_) {
    full = low;
  } else {
    const uint64_t ahead = (low - last_) & mask;  // how far past the last stamp, modulo the wrap
    const bool recent = now_us >= last_rx_us_ && now_us - last_rx_us_ <= kNearestWithin_us;
    if (!recent || ahead < kWrap_us / 2)
      full = last_ + ahead;
    else  // nearest is behind the last one: a reordered sample
      full = last_ >= kWrap_us - ahead ? last_ - (kWrap_us - ahead) : 0;  // before the first: the oldest
  }
  if (!have_ || full > last_) {
    last_ = full;
    last_rx_us_ = now_us;
  }
  have_ = true;
  return full;
}

}  // namespace quv::fw
