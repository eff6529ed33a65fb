#include "quv/fw/peer_monitor.hpp"

namespace quv::fw {

PeerInfo* PeerMonitor::slot(uint8_t node_id) {
  for (int i = 0; i < count_; ++i)
    if (peers_[i].node_id == node_id) return &peers_[i];
  return nullptr;
}

const PeerInfo* PeerMonitor::find(uint8_t node_id) const { return const_cast<PeerMonitor*>(this)->slot(node_id); }

bool PeerMonitor::on_status(uint8_t node_id, const dronecan::NodeStatus& m, uint64_t now_us) {
  PeerInfo* p = slot(node_id);
  bool restarted = false;
  if (p == nullptr) {
    if (count_ == kMaxPeers) {
      ++untracked_;
      return false;
    }
    p = &peers_[count_++];
    p->node_id = node_id;
  } else if (m.uptime_sec < p->uptime_sec) {
    ++p->restarts;
    restarted = true;
  }
  p->health = m.health;
  p->mode = m.mode;
  p->uptime_sec = m.uptime_sec;
  p->last_us = now_us;
  return restarted;
}

uint64_t PeerMonitor::silent_for_us(uint8_t node_id, uint64_t now_us) const {
  const PeerInfo* p = find(node_id);
  return p == nullptr || now_us < p->last_us ? 0 : now_us - p->last_us;
}

}  // namespace quv::fw
