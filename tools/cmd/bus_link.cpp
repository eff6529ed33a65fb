#include "bus_link.hpp"

#include <algorithm>

#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/fw/flight_controller.hpp"

namespace quv::cmd {

using namespace quv::dronecan;

const char* fc_mode_name(int m) { return fw::flight_mode_name(static_cast<fw::FlightMode>(m)); }

Link::Link(hal::HostCanPort& can, uint8_t node_id, uint8_t fc_node) : can_(can), node_(can, node_id), fc_node_(fc_node) {
  // Transfer IDs from the clock, one step per 65.5 ms: 32 steps span the 2 s in which the
  // flight controller takes a repeated ID from us for a duplicate, so a run right after the
  // last one does not start where that one did.
  node_.start_transfer_ids_at(static_cast<uint8_t>((clock_.now_us() >> 16) & 31u));
  node_.subscribe<NodeStatus>();
  node_.accept_responses<GetNodeInfoResponse>();
  node_.accept_responses<ParamGetSetResponse>();
  node_.accept_responses<ParamExecuteOpcodeResponse>();
  node_.accept_responses<RestartNodeResponse>();
}

bool Link::answer(const RequestKey& key, Transfer& out) {
  const auto a = answers_.find(key);
  if (a == answers_.end()) return false;
  out = a->second;
  answers_.erase(a);
  return true;
}

const FcStatus& Link::pump(int wait_ms) {
  heartbeat();
  hal::wait_readable(can_.native_handle(), wait_ms);
  heartbeat();
  Transfer t;
  while (node_.next_transfer(clock_.now_us(), t)) take(t);
  return status_;
}

void Link::wait_until(uint64_t t_us) {
  for (uint64_t now = now_us(); now < t_us && !hal::stop_requested(); now = now_us())
    pump(int(std::min<uint64_t>((t_us - now) / 1000 + 1, 50)));
}

bool Link::wait_for_fc(double timeout_s) {
  const uint64_t deadline = now_us() + uint64_t(timeout_s * 1e6);
  while (now_us() < deadline && !hal::stop_requested())
    if (pump(20).seen) return true;
  return false;
}

// A DroneCAN node sends NodeStatus at least once a second (tools call it offline after 3 s):
// from the start, while this tool runs, on the wall clock.
void Link::heartbeat() {
  const uint64_t now = now_us();
  if (beats_ > 0 && now - last_beat_us_ < 1'000'000) return;
  NodeStatus s;
  s.uptime_sec = static_cast<uint32_t>((now - start_us_) / 1'000'000);
  s.health = NodeStatus::kHealthOk;
  s.mode = NodeStatus::kModeOperational;
  node_.publish(s, kPrioNodeStatus);
  last_beat_us_ = now;
  ++beats_;
}

void Link::take(const Transfer& t) {
  const uint8_t src = t.source_node_id;
  if (src == node_.node_id()) return;  // our own frames, on an adapter that echoes them
  if (t.kind == TransferKind::kServiceResponse) {
    const RequestKey key{src, t.data_type_id, t.transfer_id};
    if (awaited_.erase(key)) answers_[key] = t;  // else not ours, or a duplicate
    return;
  }
  NodeStatus s;
  if (!decode_transfer(t, s)) return;
  nodes_[src] = s;
  if (src == fc_node_) {
    status_.msg = s;
    status_.seen = true;
  }
}

}  // namespace quv::cmd
