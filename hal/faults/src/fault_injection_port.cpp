#include "quv/hal/fault_injection_port.hpp"

#include <cmath>

namespace quv::hal {

namespace {
bool probability(double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; }
// A frame that is one of several of a DroneCAN transfer: its tail byte lacks start or end.
bool part_of_multi_frame(const CanFrame& f) {
  if (f.len == 0) return false;
  const uint8_t tail = f.data[f.len - 1];
  return (tail & 0xC0u) != 0xC0u;
}
}  // namespace

bool LinkFaults::valid() const {
  return probability(loss) && probability(duplicate) && probability(reorder) && probability(corrupt);
}

FaultInjectionPort::FaultInjectionPort(CanPort& inner, const Clock& clock, const LinkFaults& faults)
    : inner_(inner), clock_(clock) {
  set_faults(faults);
}

void FaultInjectionPort::set_faults(const LinkFaults& faults) {
  faults_ = faults.valid() ? faults : LinkFaults{};
  random_ = SeededRandom(faults_.seed);
}

void FaultInjectionPort::push(const CanFrame& f, uint64_t release_us) {
  if (count_ == kPendingFrames) {
    ++counters_.overflowed;
    return;
  }
  pending_[(head_ + count_) % kPendingFrames] = {f, release_us};
  ++count_;
}

void FaultInjectionPort::enqueue(const CanFrame& in, uint64_t now_us) {
  if (random_.uniform() < faults_.loss) {
    ++counters_.lost;
    return;
  }
  CanFrame f = in;
  if (random_.uniform() < faults_.corrupt) {
    if (!part_of_multi_frame(f) || f.len < 2) {
      ++counters_.lost;  // the CAN CRC would have caught it
      return;
    }
    const uint32_t bit = static_cast<uint32_t>(random_.uniform() * 8.0 * (f.len - 1));  // not the tail byte
    f.data[bit / 8] = static_cast<uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    ++counters_.corrupted;
  }
  // In order: a frame never overtakes one sent before it, whatever its own jitter.
  uint64_t release = now_us + faults_.delay_us + static_cast<uint64_t>(random_.uniform() * faults_.jitter_us);
  if (release < last_release_us_) release = last_release_us_;
  last_release_us_ = release;
  const bool twice = random_.uniform() < faults_.duplicate;
  if (!holding_ && random_.uniform() < faults_.reorder) {  // to go after the next frame
    held_ = f;
    holding_ = true;
    ++counters_.reordered;
    return;
  }
  push(f, release);
  if (twice) {
    push(f, release);
    ++counters_.duplicated;
  }
  if (holding_) {  // the frame held back goes after this one
    push(held_, release);
    holding_ = false;
  }
}

void FaultInjectionPort::take_from_inner(uint64_t now_us) {
  CanFrame f;
  while (inner_.receive(f)) enqueue(f, now_us);
}

bool FaultInjectionPort::receive(CanFrame& frame) {
  const uint64_t now = clock_.now_us();
  take_from_inner(now);
  if (count_ == 0 || pending_[head_].release_us > now) return false;
  frame = pending_[head_].frame;
  head_ = (head_ + 1) % kPendingFrames;
  --count_;
  ++counters_.passed;
  return true;
}

}  // namespace quv::hal
