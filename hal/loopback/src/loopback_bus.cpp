#include "quv/hal/loopback_bus.hpp"

#include <memory>

namespace quv::hal {

LoopbackPort& LoopbackBus::attach() {
  ports_.push_back(std::unique_ptr<LoopbackPort>(new LoopbackPort(*this)));
  return *ports_.back();
}

void LoopbackBus::broadcast(const LoopbackPort& from, const CanFrame& frame) {
  for (auto& p : ports_)
    if (p.get() != &from) p->deliver(frame);
}

bool LoopbackPort::send(const CanFrame& frame) {
  const bool valid_len = frame.len <= (frame.fd ? 64 : 8);
  if (!valid_len || frame.error) {
    ++stats_.tx_dropped;
    return false;
  }
  ++stats_.tx_frames;
  bus_->broadcast(*this, frame);
  return true;
}

void LoopbackPort::deliver(const CanFrame& frame) {
  if (count_ == kQueueFrames) {
    ++stats_.rx_overruns;
    return;
  }
  queue_[(head_ + count_) % kQueueFrames] = frame;
  ++count_;
}

bool LoopbackPort::receive(CanFrame& frame) {
  if (count_ == 0) return false;
  frame = queue_[head_];
  head_ = (head_ + 1) % kQueueFrames;
  --count_;
  ++stats_.rx_frames;
  return true;
}

}  // namespace quv::hal
