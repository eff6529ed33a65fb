#pragma once
// Glue between the data types and the transport, for any type T with kDataTypeId, kSignature,
// kMaxPayloadLen and encode()/decode() overloads (every header in messages/ and services/). A
// service's request and response types also say which they are in kKind; a type without kKind is
// a message. Requests and responses are built with services/service_helpers.hpp.
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/transmit.hpp"
#include "quv/hal/can_frame.hpp"

namespace quv::dronecan {

namespace detail {
template <class T, class = void> struct KindOf : std::integral_constant<TransferKind, TransferKind::kMessage> {};
template <class T> struct KindOf<T, std::void_t<decltype(T::kKind)>> : std::integral_constant<TransferKind, T::kKind> {};
}  // namespace detail

/// kMessage, or for a service's request or response type its T::kKind.
template <class T> inline constexpr TransferKind kind_of = detail::KindOf<T>::value;

/// Bytes of a buffer for T's payload: kMaxPayloadLen, but at least 1 (GetNodeInfo's request is
/// empty, and C++ has no zero-length arrays).
template <class T> inline constexpr std::size_t payload_buffer_len = T::kMaxPayloadLen > 0 ? T::kMaxPayloadLen : 1;

/// What to pass to register_type() of a receiver of type Rx to receive T (for a service type:
/// requests to serve, or responses to our requests).
template <class T, class Rx = Receiver> constexpr DataTypeRegistration registration_of() {
  static_assert(T::kMaxPayloadLen <= Rx::kPayloadCapacity,
                "type too large for the receiver buffer: registration_capped(), or a receiver with a larger capacity");
  return DataTypeRegistration{T::kDataTypeId, T::kSignature, static_cast<std::uint16_t>(T::kMaxPayloadLen), kind_of<T>};
}

/// As registration_of, accepting T's transfers of at most max_payload_len bytes (the longer ones
/// are rejected as kPayloadOverflow): a param.GetSet request with a short name on a small receiver.
template <class T> constexpr DataTypeRegistration registration_capped(std::uint16_t max_payload_len) {
  const std::uint16_t len = T::kMaxPayloadLen < max_payload_len ? static_cast<std::uint16_t>(T::kMaxPayloadLen)
                                                                : max_payload_len;
  return DataTypeRegistration{T::kDataTypeId, T::kSignature, len, kind_of<T>};
}

/// Serialises msg into `payload` and describes its transfer, of T's kind (a message, or a
/// service request or response to destination_node_id); false if it does not encode. The one
/// place a transfer is filled in: make_transfer and make_service_transfer both come here.
template <class T>
bool describe_transfer(const T& msg, std::uint8_t priority, std::uint8_t source_node_id,
                       std::uint8_t destination_node_id, std::uint8_t transfer_id,
                       std::uint8_t (&payload)[payload_buffer_len<T>], TxTransfer& t) {
  std::size_t len = 0;
  if (!encode(msg, payload, sizeof payload, len)) return false;
  t.priority = priority;
  t.data_type_id = T::kDataTypeId;
  t.signature = T::kSignature;
  t.source_node_id = source_node_id;
  t.transfer_id = transfer_id;
  t.payload = payload;
  t.payload_len = len;
  t.kind = kind_of<T>;
  t.destination_node_id = destination_node_id;
  return true;
}

/// Serialises msg into `payload` and describes the message transfer; false if it does not
/// encode. The frames then come from TransferFrames, one at a time.
template <class T>
bool make_transfer(const T& msg, std::uint8_t priority, std::uint8_t source_node_id, std::uint8_t transfer_id,
                   std::uint8_t (&payload)[payload_buffer_len<T>], MessageTransfer& t) {
  static_assert(kind_of<T> == TransferKind::kMessage, "a service type: make_service_transfer (service_helpers.hpp)");
  return describe_transfer(msg, priority, source_node_id, 0, transfer_id, payload, t);
}

/// Serialises msg and splits it into frames (out must hold frame_count_for_payload(T::kMaxPayloadLen)).
template <class T>
TxResult make_frames(const T& msg, std::uint8_t priority, std::uint8_t source_node_id, std::uint8_t transfer_id,
                     hal::CanFrame* out, std::size_t out_capacity) {
  std::uint8_t payload[payload_buffer_len<T>] = {};
  MessageTransfer t;
  if (!make_transfer(msg, priority, source_node_id, transfer_id, payload, t)) return TxResult{TxError::kEncodeFailed, 0};
  return make_transfer_frames(t, out, out_capacity);
}

/// Decodes a received transfer as T; false if it is another type (or kind) or does not decode.
template <class T, std::size_t N> bool decode_transfer(const BasicRxTransfer<N>& transfer, T& msg) {
  return transfer.kind == kind_of<T> && transfer.data_type_id == T::kDataTypeId &&
         decode(transfer.payload, transfer.payload_len, msg);
}

}  // namespace quv::dronecan
