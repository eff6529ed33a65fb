#pragma once
// A DroneCAN node on one CanPort: publishes messages with a transfer-ID counter per data type,
// serves services (answers requests addressed to its node ID), sends requests with a transfer-ID
// counter per (service, server), and turns received frames into complete transfers of the types
// it registered. The bus glue every program shares (flight controller, plant node, command tool);
// no heap, no I/O beyond the port.
//
// Two flavours, by what they must receive:
//   DronecanNode      the 64-byte Receiver and no request counters: the flight controller's RAM;
//                     serves services whose requests fit 64 bytes (its responses may be longer:
//                     they are sent a frame at a time).
//   ToolDronecanNode  the 400-byte LargeReceiver and kToolRequestTargets request counters: a host
//                     tool that asks nodes for their GetNodeInfo (a response of up to 376 bytes).
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/services/service_helpers.hpp"
#include "quv/dronecan/transmit.hpp"
#include "quv/hal/can_port.hpp"
#include "quv/hal/transfer_id_table.hpp"

namespace quv::hal {

/// (service, server) pairs a tool can send requests to: every node ID of a bus, for one service.
inline constexpr std::size_t kToolRequestTargets = 128;

// The request counters are a private base so that, with none (TransferIdTable<0>, an empty class),
// they take no byte of the node.
template <class ReceiverT, std::size_t kRequestTargets>
class BasicDronecanNode : private TransferIdTable<kRequestTargets> {
  using RequestTids = TransferIdTable<kRequestTargets>;

 public:
  static constexpr std::size_t kMaxPublishedTypes = 16;
  using Receiver = ReceiverT;
  using Transfer = typename ReceiverT::Transfer;

  BasicDronecanNode(CanPort& port, uint8_t node_id) : port_(port), node_id_(node_id) {}

  uint8_t node_id() const { return node_id_; }

  /// Messages and requests of types not sent yet start at transfer ID `first` (mod 32) instead
  /// of 0 (TransferIdTable::start_new_keys_at: for programs that run briefly and often).
  void start_transfer_ids_at(uint8_t first) {
    message_tids_.start_new_keys_at(first);
    RequestTids::start_new_keys_at(first);
  }

  /// Receive messages of type T from now on. False if the receiver's table is full.
  template <class T> bool subscribe() {
    static_assert(dronecan::kind_of<T> == dronecan::TransferKind::kMessage, "a service type: serve<Request>() or "
                                                                            "accept_responses<Response>()");
    return receiver_.register_type(dronecan::registration_of<T, ReceiverT>());
  }

  /// Receive requests of type Request addressed to this node from now on (answer each with
  /// respond()). The first service turns on the receiver's services, at this node's ID. False if
  /// the node ID is not a valid one (0 or > 127) or the receiver's table is full.
  template <class Request> bool serve() {
    static_assert(dronecan::kind_of<Request> == dronecan::TransferKind::kServiceRequest, "a service's request type");
    return register_service(dronecan::registration_of<Request, ReceiverT>());
  }

  /// As serve(), taking only the requests of at most max_payload_len bytes (the longer ones are
  /// dropped as an overflow by the receiver): a param.GetSet request, up to 223 bytes, on a node
  /// whose receiver holds 64 (its parameter names are short).
  template <class Request> bool serve_capped(std::uint16_t max_payload_len) {
    static_assert(dronecan::kind_of<Request> == dronecan::TransferKind::kServiceRequest, "a service's request type");
    return register_service(dronecan::registration_capped<Request>(max_payload_len));
  }

  /// Receive the responses of type Response addressed to this node (to our request()s).
  template <class Response> bool accept_responses() {
    static_assert(dronecan::kind_of<Response> == dronecan::TransferKind::kServiceResponse, "a service's response type");
    return register_service(dronecan::registration_of<Response, ReceiverT>());
  }

  /// Sends msg as one transfer (all its frames at once). False if it could not be encoded or a
  /// frame was refused by the port; counted in tx_failures(). The frames are made one at a time
  /// into one CanFrame: a stack of a payload and one frame, whatever the transfer's length.
  template <class T> bool publish(const T& msg, uint8_t priority) {
    std::uint8_t payload[dronecan::payload_buffer_len<T>];
    dronecan::MessageTransfer t;
    if (!dronecan::make_transfer(msg, priority, node_id_, next_message_transfer_id(T::kDataTypeId), payload, t)) {
      ++tx_failures_;
      return false;
    }
    return send_all(t);
  }

  /// Answers `request` (a received request of Response's service) with `response`: to the
  /// request's source, with its transfer ID and priority. False (counted in tx_failures()) if
  /// `request` is not a request of that service, the response does not encode, or the port
  /// refused a frame.
  template <class Response> bool respond(const Response& response, const Transfer& request) {
    std::uint8_t payload[dronecan::payload_buffer_len<Response>];
    dronecan::TxTransfer t;
    if (!dronecan::make_response_transfer(response, request, node_id_, payload, t)) {
      ++tx_failures_;
      return false;
    }
    return send_all(t);
  }

  /// Sends `req` to node `server`, with the next transfer ID of (its service, server); that ID in
  /// *transfer_id if given, to match the response by. False (counted in tx_failures()) if it does
  /// not encode, the counters are full (more servers than kRequestTargets), or the port refused a
  /// frame. A node with no request counters cannot send requests.
  template <class Request>
  bool request(const Request& req, uint8_t server, uint8_t priority, uint8_t* transfer_id = nullptr) {
    static_assert(kRequestTargets > 0, "this node has no request counters: use ToolDronecanNode");
    static_assert(dronecan::kind_of<Request> == dronecan::TransferKind::kServiceRequest, "a service's request type");
    std::uint8_t payload[dronecan::payload_buffer_len<Request>];
    dronecan::TxTransfer t;
    uint8_t tid = 0;
    if (!dronecan::make_service_transfer(req, priority, node_id_, server, 0, payload, t) ||
        !RequestTids::take(service_request_key(static_cast<uint8_t>(Request::kDataTypeId), server), tid)) {
      ++tx_failures_;
      return false;
    }
    t.transfer_id = tid;
    if (transfer_id) *transfer_id = tid;
    return send_all(t);
  }

  /// Reads frames from the port until one completes a transfer (true, into `out`) or the port
  /// has nothing more (false). Frames that do not complete a transfer are accounted for in
  /// rx_stats() (accepted into a partial transfer, or rejected with a reason).
  bool next_transfer(uint64_t now_us, Transfer& out);

  const dronecan::RxStats& rx_stats() const { return receiver_.stats(); }
  CanPortStats port_stats() const { return port_.stats(); }
  uint32_t tx_failures() const { return tx_failures_; }
  /// The node ID service frames are received for (0 until a service is registered).
  uint8_t service_node_id() const { return receiver_.local_node_id(); }

 private:
  uint8_t next_message_transfer_id(uint16_t data_type_id) {
    uint8_t tid = 0;  // more types than slots: a programming error; TID 0
    message_tids_.take(data_type_id, tid);
    return tid;
  }
  bool register_service(const dronecan::DataTypeRegistration& type);
  bool send_all(const dronecan::TxTransfer& t);
  // Reused by every publish and every receive: a fresh frame is a 76-byte memset or copy each.
  CanFrame tx_frame_{}, rx_frame_{};

  CanPort& port_;
  uint8_t node_id_;
  ReceiverT receiver_;
  TransferIdTable<kMaxPublishedTypes> message_tids_;
  uint32_t tx_failures_ = 0;
};

using DronecanNode = BasicDronecanNode<dronecan::Receiver, 0>;
using ToolDronecanNode = BasicDronecanNode<dronecan::LargeReceiver, kToolRequestTargets>;

// Compiled once each in the library (dronecan_node.cpp, dronecan_node_tool.cpp).
extern template class BasicDronecanNode<dronecan::Receiver, 0>;
extern template class BasicDronecanNode<dronecan::LargeReceiver, kToolRequestTargets>;

}  // namespace quv::hal
