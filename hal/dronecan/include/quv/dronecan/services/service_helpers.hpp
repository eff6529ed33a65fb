#pragma once
// Service transfers from the request and response types (services/*.hpp). A client sends a
// request to a server node; the server answers to the request's source node, with the request's
// transfer ID and priority (spec ch. 4.1; libcanard canardRequestOrRespond), which is what
// make_response_transfer copies from the received request:
//
//   Receiver rx(kMyNode);                                        // services to kMyNode only
//   rx.register_type(registration_of<RestartNodeRequest>());     // serve RestartNode
//   ... rx.on_frame(frame, now, t) == kTransferComplete ...
//   RestartNodeRequest req;
//   if (decode_transfer(t, req)) {
//     RestartNodeResponse resp;
//     resp.ok = req.has_magic_number();
//     std::uint8_t payload[payload_buffer_len<RestartNodeResponse>];
//     TxTransfer tx;
//     if (make_response_transfer(resp, t, kMyNode, payload, tx)) { TransferFrames f(tx); ... }
//   }
//
// The request's transfer ID is the client's to keep: one counter per (service, server node).
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/transmit.hpp"
#include "quv/hal/can_frame.hpp"

namespace quv::dronecan {

/// Serialises a request or a response into `payload` and describes its transfer from
/// source_node_id to destination_node_id; false if it does not encode.
template <class T>
bool make_service_transfer(const T& msg, std::uint8_t priority, std::uint8_t source_node_id,
                           std::uint8_t destination_node_id, std::uint8_t transfer_id,
                           std::uint8_t (&payload)[payload_buffer_len<T>], TxTransfer& t) {
  static_assert(is_service(kind_of<T>), "a message type: make_transfer (message_helpers.hpp)");
  return describe_transfer(msg, priority, source_node_id, destination_node_id, transfer_id, payload, t);
}

/// The response to `request`, a received request of the same service: from local_node_id to the
/// request's source, with its transfer ID and priority. False if `request` is not a request of
/// T's service, or the response does not encode.
template <class T, std::size_t N>
bool make_response_transfer(const T& response, const BasicRxTransfer<N>& request, std::uint8_t local_node_id,
                            std::uint8_t (&payload)[payload_buffer_len<T>], TxTransfer& t) {
  static_assert(kind_of<T> == TransferKind::kServiceResponse, "T must be a service's response type");
  if (request.kind != TransferKind::kServiceRequest || request.data_type_id != T::kDataTypeId) return false;
  return make_service_transfer(response, request.priority, local_node_id, request.source_node_id, request.transfer_id,
                               payload, t);
}

/// Serialises a request or response and splits it into frames (out must hold
/// frame_count_for_payload(T::kMaxPayloadLen): 54 for GetNodeInfo's response; on the MCU send
/// such a transfer through TransferFrames, one frame at a time).
template <class T>
TxResult make_service_frames(const T& msg, std::uint8_t priority, std::uint8_t source_node_id,
                             std::uint8_t destination_node_id, std::uint8_t transfer_id, hal::CanFrame* out,
                             std::size_t out_capacity) {
  std::uint8_t payload[payload_buffer_len<T>] = {};
  TxTransfer t;
  if (!make_service_transfer(msg, priority, source_node_id, destination_node_id, transfer_id, payload, t))
    return TxResult{TxError::kEncodeFailed, 0};
  return make_transfer_frames(t, out, out_capacity);
}

/// The frames of the response to `request` (see make_response_transfer); kEncodeFailed also when
/// `request` is not a request of T's service.
template <class T, std::size_t N>
TxResult make_response_frames(const T& response, const BasicRxTransfer<N>& request, std::uint8_t local_node_id,
                              hal::CanFrame* out, std::size_t out_capacity) {
  std::uint8_t payload[payload_buffer_len<T>] = {};
  TxTransfer t;
  if (!make_response_transfer(response, request, local_node_id, payload, t)) return TxResult{TxError::kEncodeFailed, 0};
  return make_transfer_frames(t, out, out_capacity);
}

}  // namespace quv::dronecan
