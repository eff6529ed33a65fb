#pragma once
// An in-process CAN bus for tests: every frame one port sends reaches every other port attached
// to the bus, in order, like a real bus without arbitration delays or errors. Fixed capacity per
// port; a full receive queue drops the frame and counts an overrun on the receiving port.
#include <array>
#include <memory>
#include <cstddef>
#include <vector>

#include "quv/hal/can_port.hpp"

namespace quv::hal {

class LoopbackBus;

class LoopbackPort final : public CanPort {
 public:
  static constexpr size_t kQueueFrames = 256;
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  CanPortStats stats() const override { return stats_; }
  size_t pending() const { return count_; }

 private:
  friend class LoopbackBus;
  explicit LoopbackPort(LoopbackBus& bus) : bus_(&bus) {}
  void deliver(const CanFrame& frame);

  LoopbackBus* bus_;
  std::array<CanFrame, kQueueFrames> queue_{};
  size_t head_ = 0, count_ = 0;
  CanPortStats stats_{};
};

class LoopbackBus {
 public:
  /// A new port on this bus; the bus owns it and it lives as long as the bus.
  LoopbackPort& attach();
  LoopbackBus() = default;
  LoopbackBus(const LoopbackBus&) = delete;
  LoopbackBus& operator=(const LoopbackBus&) = delete;

 private:
  friend class LoopbackPort;
  void broadcast(const LoopbackPort& from, const CanFrame& frame);
  std::vector<std::unique_ptr<LoopbackPort>> ports_;
};

}  // namespace quv::hal
