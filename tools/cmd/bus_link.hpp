#pragma once
// quv-cmd's place on the bus: a DroneCAN tool node that keeps its NodeStatus going on the wall
// clock, remembers every node it hears, and asks services of them (a request sent again every
// second until its response comes: a lost frame costs a second, not the answer).
#include <cstdint>
#include <map>
#include <set>
#include <tuple>

#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/hal/dronecan_node.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"

namespace quv::cmd {

inline constexpr uint8_t kPrioCommand = 6;
inline constexpr uint8_t kPrioSetpoint = 10;
inline constexpr uint8_t kPrioNodeStatus = 31;
inline constexpr uint8_t kPrioService = 30;  // a tool's question, below every control message

/// The flight controller's NodeStatus, as quv-fc fills it (fc_node.hpp, fc_status_code).
struct FcStatus {
  bool seen = false;
  dronecan::NodeStatus msg;
  int mode() const { return msg.vendor_specific_status_code & 0x7; }
  int rejected() const { return msg.vendor_specific_status_code >> 8; }
};

/// One request in flight: the server, the service and the transfer ID its response carries.
struct RequestKey {
  uint8_t server = 0;
  uint16_t service = 0;
  uint8_t transfer_id = 0;
  bool operator<(const RequestKey& o) const {
    return std::tie(server, service, transfer_id) < std::tie(o.server, o.service, o.transfer_id);
  }
};

class Link {
 public:
  using Transfer = hal::ToolDronecanNode::Transfer;

  Link(hal::HostCanPort& can, uint8_t node_id, uint8_t fc_node);

  template <class T> bool send(const T& msg, uint8_t prio) { return node_.publish(msg, prio); }

  /// Sends a request; its response is kept for answer(). False if the port refused it.
  template <class Request> bool ask(const Request& q, uint8_t server, RequestKey& key) {
    key = {server, Request::kDataTypeId, 0};
    if (!node_.request(q, server, kPrioService, &key.transfer_id)) return false;
    awaited_.insert(key);
    return true;
  }
  /// The response to `key`'s request, if it came (then forgotten).
  bool answer(const RequestKey& key, Transfer& out);

  /// Asks `server` and waits up to timeout_s for the response, asking again every second.
  /// False on a timeout, a refused frame or a response that does not decode.
  template <class Response, class Request>
  bool call(const Request& q, uint8_t server, double timeout_s, Response& out) {
    const uint64_t deadline = now_us() + uint64_t(timeout_s * 1e6);
    uint64_t next_ask = 0;
    std::set<RequestKey> mine;  // an answer to an earlier try is as good as one to the last
    Transfer t;
    while (now_us() < deadline && !hal::stop_requested()) {
      if (now_us() >= next_ask) {
        RequestKey k;
        if (!ask(q, server, k)) return false;
        mine.insert(k);
        next_ask = now_us() + 1'000'000;
      }
      pump(20);
      for (const RequestKey& k : mine)
        if (answer(k, t)) return dronecan::decode_transfer(t, out);
    }
    return false;
  }

  /// Reads what arrived within wait_ms; returns the latest flight-controller status. Every call
  /// keeps this node's NodeStatus going.
  const FcStatus& pump(int wait_ms);
  /// Sleeps until the wall clock reads t_us, still reading the bus and beating.
  void wait_until(uint64_t t_us);
  /// Waits for the flight controller's first NodeStatus (commands sent before it is on the bus
  /// would be lost). False after timeout_s.
  bool wait_for_fc(double timeout_s);

  /// The latest NodeStatus of every node heard, by node ID.
  const std::map<uint8_t, dronecan::NodeStatus>& nodes() const { return nodes_; }
  const FcStatus& fc_status() const { return status_; }
  uint8_t fc_node() const { return fc_node_; }
  uint64_t now_us() const { return clock_.now_us(); }

 private:
  void heartbeat();
  void take(const Transfer& t);

  hal::HostCanPort& can_;
  hal::ToolDronecanNode node_;
  uint8_t fc_node_;
  hal::MonotonicClock clock_;
  FcStatus status_;
  std::map<uint8_t, dronecan::NodeStatus> nodes_;
  std::set<RequestKey> awaited_;
  std::map<RequestKey, Transfer> answers_;
  const uint64_t start_us_ = clock_.now_us();
  uint64_t last_beat_us_ = 0;
  uint64_t beats_ = 0;
};

/// The name of the FlightMode in a NodeStatus's low three bits, as quv-fc names it ("?" for 7).
const char* fc_mode_name(int mode);

}  // namespace quv::cmd
