#pragma once
// Transfer-ID counters looked up by a 16-bit key, in a fixed table: one counter per message type a
// node publishes (key: the data type ID), or per (service, server) a client sends requests to
// (key: service_request_key). A transfer ID is per (type, destination) on the bus (spec ch. 4.1),
// so each key counts on its own, from 0 or from the start set for new keys.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/transmit.hpp"

namespace quv::hal {

/// The key of a client's requests of service `service_id` (<= 255) to node `server` (<= 127).
constexpr std::uint16_t service_request_key(std::uint8_t service_id, std::uint8_t server) {
  return static_cast<std::uint16_t>(service_id << 8 | server);
}

template <std::size_t kCapacity> class TransferIdTable {
  static_assert(kCapacity > 0, "TransferIdTable<0> is the empty specialisation below");

 public:
  static constexpr std::size_t capacity() { return kCapacity; }

  /// Keys seen from now on count from `first` (mod 32). A short-lived program (quv-cmd) sets it
  /// from the clock: a receiver takes a transfer ID it saw from the same sender within 2 s for a
  /// repeat, so a second run that started at 0 again would lose its first transfers.
  void start_new_keys_at(std::uint8_t first) { first_ = static_cast<std::uint8_t>(first & 31u); }

  /// The next transfer ID of `key` (its first take is 0, or the start set). False, and no ID,
  /// when the table is full of other keys.
  bool take(std::uint16_t key, std::uint8_t& transfer_id) {
    for (std::size_t i = 0; i < count_; ++i)
      if (slots_[i].key == key) return (transfer_id = slots_[i].counter.take()), true;
    if (count_ == kCapacity) return false;
    slots_[count_] = {key, dronecan::TransferIdCounter{first_}};
    transfer_id = slots_[count_++].counter.take();
    return true;
  }
  std::size_t size() const { return count_; }

 private:
  struct Slot {
    std::uint16_t key;
    dronecan::TransferIdCounter counter;
  };
  Slot slots_[kCapacity] = {};
  std::size_t count_ = 0;
  std::uint8_t first_ = 0;
};

/// No counters (a node that sends no requests): an empty class, so that as a base it costs no RAM.
template <> class TransferIdTable<0> {
 public:
  static constexpr std::size_t capacity() { return 0; }
  void start_new_keys_at(std::uint8_t) {}
  bool take(std::uint16_t, std::uint8_t&) { return false; }
  std::size_t size() const { return 0; }
};

}  // namespace quv::hal
