#pragma once
// Classic CAN frames -> transfers: the reception state machine of spec ch. 4.1 ("Transfer
// reception") as summarised in facts §1.8 and done by libcanard canardHandleRxFrame.
//
// One slot per transfer descriptor (data type, kind, source, destination), kRxSlotCount slots,
// each with a buffer of the receiver's payload capacity. Only types the application registered
// (kind and ID -> signature, max payload) are buffered: messages, and service requests and
// responses addressed to the receiver's own node ID. Every frame that is not used is rejected
// with a reason and counted.
//
// Per frame, in order:
//   1. error frame, RTR, 11-bit ID, CAN FD, length 0 or > 8      -> kErrorFrame ... kBadLength
//   2. service frame while the receiver has no node ID (0)        -> kServiceFrame;
//      service frame addressed to another node                    -> kServiceNotForUs;
//      anonymous message (or a service frame from node 0)         -> kAnonymousFrame
//   3. (kind, data type ID) not registered                        -> kUnknownDataType
//   4. no slot for the descriptor: a start-of-transfer frame takes a free slot (or one idle for
//      longer than the timeout), else                             -> kMissedStart / kNoFreeSlot
//   5. the slot restarts (drops what it holds) when it is new, when the transfer-ID timeout
//      (2 s since the start of the slot's last transfer) has passed, or when a start frame
//      comes with a TID other than the previous transfer's; a restart on a frame that is not a
//      start frame                                                -> kMissedStart
//   6. with no transfer open: a non-start frame                   -> kMissedStart;
//      a start frame repeating the previous TID (a duplicate)     -> kWrongTransferId
//   7. single frame (SOT and EOT): delivered, if it fits the registered max payload
//   8. first frame of a multi-frame transfer: toggle must be 0    -> kWrongToggle;
//      at least 4 bytes (CRC + 1 payload byte + tail)             -> kShortFirstFrame
//   9. following frames: toggle must alternate                    -> kWrongToggle;
//      TID must be the open transfer's                            -> kWrongTransferId
//  10. more payload than registered                               -> kPayloadOverflow (transfer dropped)
//  11. on EOT the transfer CRC must match                         -> kBadCrc (transfer dropped)
// A transfer dropped half-way by a restart is counted in RxStats::transfers_abandoned.
// Timestamps are the caller's monotonic microseconds; a timestamp older than the slot's counts as
// a timeout (restart).
//
// Services cost a message frame one branch on the service bit of its CAN ID (2.); the checks of a
// service frame are out of line. A slot and a type are found by one 32-bit key each
// (can_id.hpp, transfer_descriptor_key and data_type_key).
//
// The payload capacity is the template parameter of BasicReceiver: Receiver (kMaxPayloadBytes,
// the flight controller's) and LargeReceiver (kLargeMaxPayloadBytes, for tools that receive
// GetNodeInfo responses) are compiled into the library; config.hpp says why there are two.
#include <cstddef>
#include <cstdint>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/config.hpp"
#include "quv/hal/can_frame.hpp"

namespace quv::dronecan {

enum class RxReject : std::uint8_t {
  kErrorFrame,
  kRemoteFrame,
  kNotExtended,
  kCanFdFrame,
  kBadLength,
  kServiceFrame,     // a service frame, and the receiver has no node ID (0): services are off
  kServiceNotForUs,  // a service frame addressed to another node: normal traffic, not an error
  kAnonymousFrame,   // anonymous messages (dynamic node ID allocation) are not supported
  kUnknownDataType,  // not registered
  kNoFreeSlot,
  kMissedStart,
  kWrongToggle,
  kWrongTransferId,
  kShortFirstFrame,
  kPayloadOverflow,
  kBadCrc,
  kCount,
};
inline constexpr std::size_t kRxRejectCount = static_cast<std::size_t>(RxReject::kCount);

/// A short stable name for displays and logs, e.g. "bad_crc".
const char* rx_reject_name(RxReject reason);

struct DataTypeRegistration {
  std::uint16_t data_type_id = 0;  // message type ID; for a service the service type ID (<= 255)
  std::uint64_t signature = 0;
  std::uint16_t max_payload_len = 0;  // bytes, <= the receiver's payload capacity
  /// kMessage; kServiceRequest for a service this node serves; kServiceResponse for the answers
  /// to requests this node sends. The two directions of a service are two registrations.
  TransferKind kind = TransferKind::kMessage;
};

template <std::size_t kCapacity> struct BasicRxTransfer {
  std::uint64_t timestamp_us = 0;  // of the transfer's first frame
  std::uint16_t data_type_id = 0;  // message type ID, or the service type ID
  std::uint8_t source_node_id = 0;
  std::uint8_t priority = 0;
  std::uint8_t transfer_id = 0;
  TransferKind kind = TransferKind::kMessage;  // a request's response goes to source_node_id with
                                               // its transfer_id and priority (service_helpers.hpp)
  std::uint16_t payload_len = 0;
  std::uint8_t payload[kCapacity];  // the first payload_len bytes (not zeroed: one per poll)

  bool is_service() const { return dronecan::is_service(kind); }
};
using RxTransfer = BasicRxTransfer<kMaxPayloadBytes>;
using LargeRxTransfer = BasicRxTransfer<kLargeMaxPayloadBytes>;

enum class RxStatus : std::uint8_t {
  kAccepted,          // the frame was taken into an open multi-frame transfer
  kTransferComplete,  // `out` holds a complete transfer
  kRejected,          // see RxResult::reason
};

struct RxResult {
  RxStatus status = RxStatus::kRejected;
  RxReject reason = RxReject::kCount;  // meaningful only when status == kRejected
};

struct RxStats {
  std::uint32_t frames = 0;           // every frame passed to on_frame()
  std::uint32_t frames_accepted = 0;  // frames that went into a transfer (including completing ones)
  std::uint32_t transfers_completed = 0;
  std::uint32_t transfers_abandoned = 0;  // open transfers dropped by a restart (timeout, new start)
  std::uint32_t rejected[kRxRejectCount] = {};
  std::uint32_t count(RxReject reason) const { return rejected[static_cast<std::size_t>(reason)]; }
  /// Every rejection but kServiceNotForUs, which is other nodes talking to each other.
  std::uint32_t total_rejected() const;
};

template <std::size_t kCapacity> class BasicReceiver {
  static_assert(kCapacity % kClassicFrameDataBytes == 0, "the payload is copied in whole 8-byte blocks");
  static_assert(kCapacity <= 0xFFFFu, "payload lengths are 16-bit");

 public:
  static constexpr std::size_t kPayloadCapacity = kCapacity;
  using Transfer = BasicRxTransfer<kCapacity>;

  /// No node ID: every service frame is rejected (kServiceFrame).
  BasicReceiver() = default;
  /// Receives service transfers addressed to `local_node_id` (see set_local_node_id).
  explicit BasicReceiver(std::uint8_t local_node_id) { set_local_node_id(local_node_id); }

  /// The node ID service frames must be addressed to; 0 turns services off. False (and services
  /// off) if > 127. A service transfer already open may still complete; new ones need the new ID.
  bool set_local_node_id(std::uint8_t node_id);
  std::uint8_t local_node_id() const { return local_node_id_; }

  /// Adds a message type or one direction of a service type to receive. False if the table is
  /// full, the (kind, ID) is already registered, max_payload_len > kPayloadCapacity, the kind is
  /// kAnonymousMessage, or a service ID is > 255.
  bool register_type(const DataTypeRegistration& type);

  /// Feeds one received frame. On kTransferComplete, `out` holds the transfer; otherwise `out` is
  /// untouched.
  RxResult on_frame(const hal::CanFrame& frame, std::uint64_t timestamp_us, Transfer& out);

  /// Frees the slots whose last transfer started more than the timeout before now_us.
  void release_stale(std::uint64_t now_us);

  const RxStats& stats() const { return stats_; }
  void reset_stats() { stats_ = RxStats{}; }
  std::size_t slots_in_use() const;
  std::size_t registered_types() const { return type_count_; }

 private:
  // What the receiver keeps of a registration: the signature only as its CRC seed.
  struct Type {
    std::uint32_t key = 0;  // data_type_key(kind, data_type_id)
    std::uint16_t data_type_id = 0;
    std::uint16_t max_payload_len = 0;
    std::uint16_t crc_seed = 0;  // transfer_crc_seed(signature), once
    TransferKind kind = TransferKind::kMessage;
  };
  struct Slot {
    bool initialised = false;  // a transfer has been started since the last restart
    bool in_progress = false;  // a multi-frame transfer is open
    bool next_toggle = false;
    std::uint8_t source_node_id = 0;
    std::uint8_t type_index = 0;
    std::uint8_t transfer_id = 0;  // the open transfer's TID, or the previous one + 1 when idle
    std::uint8_t priority = 0;
    std::uint16_t crc_expected = 0;
    std::uint16_t crc_running = 0;
    std::uint16_t len = 0;
    std::uint32_t key = 0;           // transfer_descriptor_key of its frames; 0 = slot unused
    std::uint32_t can_id = 0;        // of the open transfer's frames (its first frame's)
    std::uint64_t timestamp_us = 0;  // first frame of the last started transfer
    // A frame's data is appended as one fixed 8-byte copy (two word moves, where a copy of
    // n_data bytes is a library call); the slack past the payload takes the bytes beyond it.
    std::uint8_t buf[kCapacity + kClassicFrameDataBytes] = {};

    bool used() const { return key != 0; }
  };

  RxResult reject(RxReject reason);
  [[gnu::cold, gnu::noinline]] RxReject service_rejection(std::uint32_t can_id) const;
  static std::uint8_t following_tail(const Slot& s);
  bool is_next_of_last_open(const hal::CanFrame& frame, std::uint64_t now_us) const;
  [[gnu::always_inline]] inline RxResult append_following(Slot& s, const hal::CanFrame& frame, bool end_of_transfer,
                                                          Transfer& out);
  Slot* find_slot(std::uint32_t descriptor_key);
  std::size_t find_type(std::uint32_t type_key) const;
  Slot* allocate_slot(std::uint64_t now_us);
  static bool timed_out(const Slot& s, std::uint64_t now_us);

  Type types_[kMaxRegisteredTypes] = {};
  std::size_t type_count_ = 0;
  Slot slots_[kRxSlotCount] = {};
  // The slot of the last frame: the frames of a multi-frame transfer come one after another, so
  // most lookups end here instead of scanning every slot.
  std::size_t last_slot_ = 0;
  RxStats stats_;
  std::uint8_t local_node_id_ = 0;
};

/// The flight controller's receiver (kMaxPayloadBytes) and the tools' (kLargeMaxPayloadBytes).
/// Both are compiled into the library (receive.cpp, receive_large.cpp); another capacity needs an
/// explicit instantiation of its own beside receiver_impl.hpp.
using Receiver = BasicReceiver<kMaxPayloadBytes>;
using LargeReceiver = BasicReceiver<kLargeMaxPayloadBytes>;
extern template class BasicReceiver<kMaxPayloadBytes>;
extern template class BasicReceiver<kLargeMaxPayloadBytes>;

}  // namespace quv::dronecan
