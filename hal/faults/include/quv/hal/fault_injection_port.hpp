#pragma once
// A CanPort decorator that makes the link into one node unreliable, deterministically (seeded):
// frames lost, duplicated, swapped with the next, corrupted, delayed with jitter. It acts on what
// the node receives; what it sends passes through. Put one in front of each node whose inputs a
// test wants to spoil (the flight controller: navigation and commands; the plant: ESC commands).
//
// What each fault models on a real CAN bus:
//   loss       a frame that never arrives (bus-off, a receive FIFO overrun in the controller);
//   duplicate  a frame received twice (a retransmission after an acknowledgement error);
//   reorder    two frames swapped (a sender that queues one transfer's frames in several mailboxes);
//   corrupt    one payload bit flipped in a frame of a multi-frame transfer, which only the
//              DroneCAN transfer CRC can catch; a corrupted single frame would fail the CAN CRC,
//              so it is lost instead;
//   delay      every frame arrives delay_us + U(0, jitter_us) late, in the order it was sent (one
//              transmitter's frames keep their order on CAN).
#include <cstddef>
#include <cstdint>

#include "quv/hal/can_port.hpp"
#include "quv/hal/seeded_random.hpp"

namespace quv::hal {

struct LinkFaults {
  double loss = 0.0;       // each a probability per frame, in [0, 1]
  double duplicate = 0.0;
  double reorder = 0.0;
  double corrupt = 0.0;
  uint32_t delay_us = 0;
  uint32_t jitter_us = 0;
  uint64_t seed = 1;
  /// Every probability finite and within [0, 1].
  bool valid() const;
};

struct LinkFaultCounters {
  uint64_t passed = 0;      // frames handed to the node (duplicates counted each time)
  uint64_t lost = 0;        // of them dropped, corrupted single frames included
  uint64_t duplicated = 0;
  uint64_t reordered = 0;
  uint64_t corrupted = 0;   // frames that arrived with a flipped bit
  uint64_t overflowed = 0;  // dropped because more than kPendingFrames were in flight
};

class FaultInjectionPort final : public CanPort {
 public:
  static constexpr size_t kPendingFrames = 1024;

  /// `clock` gives the time that delays are measured in (the simulation's, in lockstep tests).
  /// Invalid faults (valid() false) are replaced by none: the port passes everything.
  FaultInjectionPort(CanPort& inner, const Clock& clock, const LinkFaults& faults);

  bool send(const CanFrame& frame) override { return inner_.send(frame); }
  bool receive(CanFrame& frame) override;
  CanPortStats stats() const override { return inner_.stats(); }

  /// New faults from now on (a fault that starts mid-run); frames in flight keep their times.
  void set_faults(const LinkFaults& faults);
  const LinkFaultCounters& counters() const { return counters_; }

 private:
  struct Pending {
    CanFrame frame;
    uint64_t release_us;
  };
  void take_from_inner(uint64_t now_us);
  void enqueue(const CanFrame& f, uint64_t now_us);
  void push(const CanFrame& f, uint64_t release_us);

  CanPort& inner_;
  const Clock& clock_;
  LinkFaults faults_;
  SeededRandom random_;
  Pending pending_[kPendingFrames];
  size_t head_ = 0, count_ = 0;
  uint64_t last_release_us_ = 0;
  bool holding_ = false;  // a frame held back to go after the next one (reorder)
  CanFrame held_{};
  LinkFaultCounters counters_{};
};

}  // namespace quv::hal
