// Splitting a transfer into classic CAN frames; see transmit.hpp.
#include "quv/dronecan/transmit.hpp"

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

namespace {

TxError check_sender(const TxTransfer& t) {
  if (t.priority > kPriorityLowest) return TxError::kBadPriority;
  if (t.source_node_id == 0 || t.source_node_id > kMaxNodeId) return TxError::kBadSourceNode;
  if (t.transfer_id > kTransferIdMask) return TxError::kBadTransferId;
  if (t.payload == nullptr && t.payload_len > 0) return TxError::kNullPayload;
  return TxError::kNone;
}

// The CAN ID of a transfer other than a message, which must be a service request or response with
// an 8-bit service type ID, to a node. Out of line: the message path only tests the kind.
[[gnu::noinline]] TxError service_can_id(const TxTransfer& t, std::uint32_t& can_id) {
  if (!is_service(t.kind)) return TxError::kUnsupportedKind;
  if (t.data_type_id > kMaxServiceTypeId) return TxError::kBadServiceTypeId;
  if (t.destination_node_id == 0 || t.destination_node_id > kMaxNodeId) return TxError::kBadDestinationNode;
  can_id = make_service_can_id(t.priority, static_cast<std::uint8_t>(t.data_type_id),
                               t.kind == TransferKind::kServiceRequest, t.destination_node_id, t.source_node_id);
  return TxError::kNone;
}

}  // namespace

TransferFrames::TransferFrames(const TxTransfer& t) : t_(t), error_(check_sender(t)) {
  if (error_ != TxError::kNone) return;
  if (t.kind == TransferKind::kMessage) {
    can_id_ = make_message_can_id(t.priority, t.data_type_id, t.source_node_id);
  } else {
    error_ = service_can_id(t, can_id_);
    if (error_ != TxError::kNone) return;
  }
  count_ = frame_count_for_payload(t.payload_len);
  if (count_ > 1) crc_ = transfer_crc(t.signature, t.payload, t.payload_len);
}

bool TransferFrames::next(hal::CanFrame& f) {
  if (error_ != TxError::kNone || index_ == count_) return false;
  // The header and the eight classic data bytes are written; the FD bytes beyond are left alone
  // (a whole-frame reset is a 76-byte memset per frame).
  f.id = can_id_;
  f.extended = true;
  f.rtr = f.error = f.fd = false;
  std::uint8_t len = 0;
  if (count_ == 1) {
    // Through locals: written through f.data, t_'s members would be read again for every byte.
    const std::uint8_t* const payload = t_.payload;
    const std::uint8_t n = static_cast<std::uint8_t>(t_.payload_len);
    for (; len < n; ++len) f.data[len] = payload[len];
  } else {
    // The stream is [crc_lo, crc_hi, payload...]; byte k of it is crc byte k for k < 2.
    const std::size_t stream_len = t_.payload_len + kTransferCrcBytes;
    for (; len < kPayloadBytesPerFrame && stream_pos_ < stream_len; ++len, ++stream_pos_)
      f.data[len] = stream_pos_ == 0   ? static_cast<std::uint8_t>(crc_ & 0xFFu)
                    : stream_pos_ == 1 ? static_cast<std::uint8_t>(crc_ >> 8)
                                       : t_.payload[stream_pos_ - kTransferCrcBytes];
  }
  // The toggle bit alternates 0, 1, 0, ... from the first frame.
  f.data[len] = make_tail_byte(index_ == 0, index_ + 1 == count_, (index_ & 1u) != 0, t_.transfer_id);
  f.len = static_cast<std::uint8_t>(len + 1);
  for (std::uint8_t i = f.len; i < kClassicFrameDataBytes; ++i) f.data[i] = 0;
  ++index_;
  return true;
}

TxResult make_transfer_frames(const TxTransfer& t, hal::CanFrame* out, std::size_t out_capacity) {
  TransferFrames frames(t);
  TxResult r;
  r.error = frames.error();
  if (r.ok() && (out == nullptr || out_capacity < frames.count())) r.error = TxError::kOutputTooSmall;
  if (!r.ok()) return r;
  while (frames.next(out[r.frame_count])) ++r.frame_count;
  return r;
}

}  // namespace quv::dronecan
