// Splitting a message transfer into classic CAN frames; see transmit.hpp.
#include "quv/dronecan/transmit.hpp"

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"

namespace quv::dronecan {

TxResult make_message_frames(const MessageTransfer& t, hal::CanFrame* out, std::size_t out_capacity) {
  TxResult r;
  if (t.priority > kPriorityLowest) r.error = TxError::kBadPriority;
  else if (t.source_node_id == 0 || t.source_node_id > kMaxNodeId) r.error = TxError::kBadSourceNode;
  else if (t.transfer_id > kTransferIdMask) r.error = TxError::kBadTransferId;
  else if (t.payload == nullptr && t.payload_len > 0) r.error = TxError::kNullPayload;
  const std::size_t frames = frame_count_for_payload(t.payload_len);
  if (r.ok() && (out == nullptr || out_capacity < frames)) r.error = TxError::kOutputTooSmall;
  if (!r.ok()) return r;

  const std::uint32_t id = make_message_can_id(t.priority, t.data_type_id, t.source_node_id);
  auto start_frame = [&](hal::CanFrame& f) {
    f = hal::CanFrame{};
    f.id = id;
    f.extended = true;
  };

  if (frames == 1) {
    hal::CanFrame& f = out[0];
    start_frame(f);
    for (std::size_t i = 0; i < t.payload_len; ++i) f.data[i] = t.payload[i];
    f.data[t.payload_len] = make_tail_byte(true, true, false, t.transfer_id);
    f.len = static_cast<std::uint8_t>(t.payload_len + 1);
    r.frame_count = 1;
    return r;
  }

  // The stream is [crc_lo, crc_hi, payload...]; byte k of it is crc byte k for k < 2.
  const std::uint16_t crc = transfer_crc(t.signature, t.payload, t.payload_len);
  const std::size_t stream_len = t.payload_len + kTransferCrcBytes;
  std::size_t k = 0;
  bool toggle = false;
  for (std::size_t n = 0; n < frames; ++n) {
    hal::CanFrame& f = out[n];
    start_frame(f);
    std::uint8_t len = 0;
    while (len < kPayloadBytesPerFrame && k < stream_len) {
      f.data[len++] = k == 0 ? static_cast<std::uint8_t>(crc & 0xFFu)
                      : k == 1 ? static_cast<std::uint8_t>(crc >> 8)
                               : t.payload[k - kTransferCrcBytes];
      ++k;
    }
    f.data[len] = make_tail_byte(n == 0, n + 1 == frames, toggle, t.transfer_id);
    f.len = static_cast<std::uint8_t>(len + 1);
    toggle = !toggle;
  }
  r.frame_count = frames;
  return r;
}

}  // namespace quv::dronecan
