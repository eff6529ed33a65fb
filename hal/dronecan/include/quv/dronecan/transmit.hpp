#pragma once
// A transfer -> classic CAN frames (spec ch. 4.1; facts §1.4, §1.5; libcanard enqueueTxFrames):
//   * payload <= 7 bytes: one frame, payload + tail 0xC0 | tid, no CRC;
//   * longer: the transfer CRC (seeded from the signature) is prepended low byte first, the
//     CRC + payload is cut into 7-byte chunks, each followed by a tail; SOT on the first frame,
//     EOT on the last, the toggle bit 0, 1, 0, ... Frame count = ceil((len + 2) / 7).
// The rules are the same for a message and for a service request or response; only the CAN ID
// differs (can_id.hpp): a service's carries the 8-bit service type ID, the request bit and the
// destination node, and its CRC is seeded with the service's signature (one for both directions).
// Frames come out in transmission order; push them all at once (facts §1.8, "Transmit timing").
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/config.hpp"
#include "quv/hal/can_frame.hpp"

namespace quv::dronecan {

/// One transfer to send; by default a message, as the message-only descriptor it grew from
/// (MessageTransfer). The kind and the destination sit in what was padding after the transfer ID,
/// so the struct keeps its size.
struct TxTransfer {
  // Not "= default", on purpose: as an aggregate of nine members, eight of them zero, GCC (-O3,
  // Cortex-M4) clears a TxTransfer with a call to memset, 52 more instructions on every transfer
  // sent; a user-provided constructor keeps the few stores of the seven-member MessageTransfer.
  TxTransfer() {}

  std::uint8_t priority = kPriorityMedium;
  std::uint16_t data_type_id = 0;  // message type ID; for a service the service type ID (<= 255)
  std::uint64_t signature = 0;     // only used for multi-frame transfers (the CRC seed)
  std::uint8_t source_node_id = 0;
  std::uint8_t transfer_id = 0;                // a response carries its request's
  TransferKind kind = TransferKind::kMessage;  // kMessage, kServiceRequest or kServiceResponse
  std::uint8_t destination_node_id = 0;        // services only: the server (request) or client (response)
  const std::uint8_t* payload = nullptr;
  std::size_t payload_len = 0;
};

/// The name the message-only API used; a TxTransfer whose kind is left at kMessage.
using MessageTransfer = TxTransfer;

enum class TxError : std::uint8_t {
  kNone,
  kBadPriority,      // > 31
  kBadSourceNode,    // 0 (anonymous transfers are not sent by this codec) or > 127
  kBadTransferId,    // > 31
  kNullPayload,      // payload == nullptr with payload_len > 0
  kOutputTooSmall,   // out_capacity < frame_count_for_payload(payload_len)
  kEncodeFailed,     // (message helpers) the message could not be serialised
  kBadServiceTypeId,    // a service transfer with data_type_id > 255
  kBadDestinationNode,  // a service transfer to node 0 or > 127
  kUnsupportedKind,     // kAnonymousMessage: anonymous transfers are not sent by this codec
};

struct TxResult {
  TxError error = TxError::kNone;
  std::size_t frame_count = 0;  // frames written to out (0 on error)
  bool ok() const { return error == TxError::kNone; }
};

/// Frames a transfer of `payload_len` bytes takes on classic CAN.
constexpr std::size_t frame_count_for_payload(std::size_t payload_len) {
  return payload_len <= kPayloadBytesPerFrame
             ? 1
             : (payload_len + kTransferCrcBytes + kPayloadBytesPerFrame - 1) / kPayloadBytesPerFrame;
}

/// The frames of one transfer, one at a time, so a sender needs room for one frame, not for the
/// whole transfer. The CAN ID and the transfer CRC are computed once, at construction.
class TransferFrames {
 public:
  explicit TransferFrames(const TxTransfer& t);
  /// kNone if the transfer can be sent (kOutputTooSmall is never reported here).
  TxError error() const { return error_; }
  std::size_t count() const { return error_ == TxError::kNone ? count_ : 0; }
  /// Writes the next frame in transmission order; false when all have been written (or on error).
  bool next(hal::CanFrame& f);

 private:
  TxTransfer t_;
  TxError error_ = TxError::kNone;
  std::uint32_t can_id_ = 0;
  std::uint16_t crc_ = 0;
  std::size_t count_ = 0, index_ = 0, stream_pos_ = 0;
};

/// Writes the frames of `t` (a message or a service transfer) to out[0 .. frame_count). Nothing is
/// written on error.
TxResult make_transfer_frames(const TxTransfer& t, hal::CanFrame* out, std::size_t out_capacity);

/// The message-era name of make_transfer_frames, kept for its callers.
inline TxResult make_message_frames(const MessageTransfer& t, hal::CanFrame* out, std::size_t out_capacity) {
  return make_transfer_frames(t, out, out_capacity);
}

/// Transfer-ID counter of one transfer descriptor (one per data type we publish, since the source
/// is always this node; one per service and server for requests; a response takes its request's):
/// take() returns the ID to use and advances it mod 32.
class TransferIdCounter {
 public:
  constexpr TransferIdCounter() = default;
  constexpr explicit TransferIdCounter(std::uint8_t first) : next_(first & 31u) {}
  constexpr std::uint8_t take() {
    const std::uint8_t id = next_;
    next_ = static_cast<std::uint8_t>((next_ + 1u) & 31u);
    return id;
  }
  constexpr std::uint8_t peek() const { return next_; }

 private:
  std::uint8_t next_ = 0;
};

}  // namespace quv::dronecan
