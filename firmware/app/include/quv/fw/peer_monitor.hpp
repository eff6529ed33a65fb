#pragma once
// The other nodes on the bus, as their uavcan.protocol.NodeStatus tells: DroneCAN calls a node
// offline when its NodeStatus has been silent for OFFLINE_TIMEOUT_MS (3 s), and restarted when
// its uptime goes back. The flight controller judges the nodes the flight depends on by it (the
// navigation and the ESC node); the table is also what a "nodes" listing shows.
#include <cstdint>

#include "quv/dronecan/messages/node_status.hpp"

namespace quv::fw {

struct PeerInfo {
  uint8_t node_id = 0;
  uint8_t health = 0, mode = 0;  // as last reported
  uint32_t uptime_sec = 0;
  uint32_t restarts = 0;         // times its uptime went back
  uint64_t last_us = 0;          // when its last NodeStatus arrived
};

class PeerMonitor {
 public:
  static constexpr int kMaxPeers = 16;  // a vehicle bus: FC, navigation, 4 ESCs, tools, spares

  explicit PeerMonitor(uint32_t offline_timeout_us) : timeout_us_(offline_timeout_us) {}

  /// A NodeStatus from node `node_id` (1..127) at now_us. Returns true when it shows a restart.
  /// A node beyond the table's size is counted in untracked(), not stored.
  bool on_status(uint8_t node_id, const dronecan::NodeStatus& m, uint64_t now_us);

  /// The node has reported and then been silent for longer than the timeout (never, if the
  /// timeout is zero). A node never heard from is not offline: it may not send NodeStatus.
  bool offline(uint8_t node_id, uint64_t now_us) const {
    return timeout_us_ != 0 && count_ != 0 && silent_for_us(node_id, now_us) > timeout_us_;
  }
  /// How long since its last NodeStatus (0 if never heard from).
  uint64_t silent_for_us(uint8_t node_id, uint64_t now_us) const;

  const PeerInfo* find(uint8_t node_id) const;
  int count() const { return count_; }
  const PeerInfo& at(int i) const { return peers_[i]; }
  uint32_t untracked() const { return untracked_; }
  uint32_t timeout_us() const { return timeout_us_; }
  /// A new timeout (a parameter set while disarmed); the nodes heard so far are kept.
  void set_offline_timeout(uint32_t offline_timeout_us) { timeout_us_ = offline_timeout_us; }

 private:
  PeerInfo* slot(uint8_t node_id);
  uint32_t timeout_us_;
  PeerInfo peers_[kMaxPeers];
  int count_ = 0;
  uint32_t untracked_ = 0;
};

}  // namespace quv::fw
