#pragma once
// The reception state machine of BasicReceiver; the rules, in order, are listed in receive.hpp.
//
// Only for the translation units that instantiate a capacity: receive.cpp (Receiver) and
// receive_large.cpp (LargeReceiver). Everyone else includes receive.hpp, whose extern template
// declarations keep these definitions out of the callers (the flight controller's frame loop is
// compiled against one out-of-line on_frame, as before the receiver became a template).
#include <cstring>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/receive.hpp"

namespace quv::dronecan {

template <std::size_t N> bool BasicReceiver<N>::set_local_node_id(std::uint8_t node_id) {
  local_node_id_ = node_id <= kMaxNodeId ? node_id : 0;
  return node_id <= kMaxNodeId;
}

template <std::size_t N> bool BasicReceiver<N>::register_type(const DataTypeRegistration& type) {
  if (type_count_ >= kMaxRegisteredTypes || type.max_payload_len > kPayloadCapacity ||
      type.kind == TransferKind::kAnonymousMessage || (is_service(type.kind) && type.data_type_id > kMaxServiceTypeId))
    return false;
  const std::uint32_t key = data_type_key(type.kind, type.data_type_id);
  if (find_type(key) != type_count_) return false;
  Type& t = types_[type_count_++];
  t.key = key;
  t.data_type_id = type.data_type_id;
  t.max_payload_len = type.max_payload_len;
  t.crc_seed = transfer_crc_seed(type.signature);
  t.kind = type.kind;
  return true;
}

template <std::size_t N> std::size_t BasicReceiver<N>::slots_in_use() const {
  std::size_t n = 0;
  for (const Slot& s : slots_) n += s.used() ? 1 : 0;
  return n;
}

template <std::size_t N> RxResult BasicReceiver<N>::reject(RxReject reason) {
  ++stats_.rejected[static_cast<std::size_t>(reason)];
  return RxResult{RxStatus::kRejected, reason};
}

// Why a service frame is not taken before its type is looked up, or kCount if it is addressed to
// this node. Out of line and cold (receive.hpp): a message frame only tests the service bit.
template <std::size_t N> RxReject BasicReceiver<N>::service_rejection(std::uint32_t can_id) const {
  if (local_node_id_ == 0) return RxReject::kServiceFrame;
  if (((can_id >> 8) & 0x7Fu) != local_node_id_) return RxReject::kServiceNotForUs;
  if ((can_id & 0x7Fu) == 0) return RxReject::kAnonymousFrame;  // services have no anonymous form
  return RxReject::kCount;
}

template <std::size_t N> bool BasicReceiver<N>::timed_out(const Slot& s, std::uint64_t now_us) {
  return now_us < s.timestamp_us || now_us - s.timestamp_us > kTransferTimeoutUs;
}

template <std::size_t N> typename BasicReceiver<N>::Slot* BasicReceiver<N>::find_slot(std::uint32_t descriptor_key) {
  // An unused slot's key is 0, which no frame's descriptor is.
  if (slots_[last_slot_].key == descriptor_key) return &slots_[last_slot_];
  for (std::size_t i = 0; i < kRxSlotCount; ++i) {
    if (slots_[i].key == descriptor_key) {
      last_slot_ = i;
      return &slots_[i];
    }
  }
  return nullptr;
}

template <std::size_t N> std::size_t BasicReceiver<N>::find_type(std::uint32_t type_key) const {
  for (std::size_t i = 0; i < type_count_; ++i)
    if (types_[i].key == type_key) return i;
  return type_count_;
}

template <std::size_t N> typename BasicReceiver<N>::Slot* BasicReceiver<N>::allocate_slot(std::uint64_t now_us) {
  // A slot is free if unused, or if it never got a transfer going (a rejected first frame).
  for (Slot& s : slots_)
    if (!s.used() || !s.initialised) return &s;
  // No free slot: take the one whose last transfer started longest ago, if it is stale.
  Slot* oldest = nullptr;
  for (Slot& s : slots_)
    if (timed_out(s, now_us) && (oldest == nullptr || s.timestamp_us < oldest->timestamp_us)) oldest = &s;
  if (oldest != nullptr && oldest->in_progress) ++stats_.transfers_abandoned;
  return oldest;
}

template <std::size_t N> void BasicReceiver<N>::release_stale(std::uint64_t now_us) {
  for (Slot& s : slots_) {
    if (s.used() && timed_out(s, now_us)) {
      if (s.in_progress) ++stats_.transfers_abandoned;
      s = Slot{};
    }
  }
}

// The tail byte a following frame of the slot's open transfer must carry, start and end bits aside.
template <std::size_t N> std::uint8_t BasicReceiver<N>::following_tail(const Slot& s) {
  return static_cast<std::uint8_t>((s.next_toggle ? kTailToggleBit : 0u) | s.transfer_id);
}

// Seven of the eight frames of every navigation state are the next frame of the transfer open in
// the last slot used: the same CAN ID, a classic data frame, not a start, the toggle and transfer ID
// the slot expects, in time. For such a frame the general path's lookups end at this slot and its
// checks 1.-9. pass, so it goes straight to 10.-11. (A service transfer's frames share one CAN ID
// too, its destination checked on the first.)
template <std::size_t N> bool BasicReceiver<N>::is_next_of_last_open(const hal::CanFrame& frame, std::uint64_t now_us) const {
  const Slot& s = slots_[last_slot_];
  if (!s.in_progress || frame.len < 2 || frame.len > kClassicFrameDataBytes ||
      (frame.id & hal::CanFrame::kExtendedIdMask) != s.can_id || !frame.extended || (frame.rtr | frame.error | frame.fd))
    return false;
  const std::uint8_t tail = frame.data[frame.len - 1];
  return (tail & ~kTailEndBit) == following_tail(s) && !timed_out(s, now_us);
}

// 10.-11.: a following frame whose toggle and transfer ID are the open transfer's.
// Inlined into both callers (always_inline in receive.hpp): a call per frame is a tenth of the
// short path.
template <std::size_t N>
inline RxResult BasicReceiver<N>::append_following(Slot& s, const hal::CanFrame& frame, bool end_of_transfer,
                                                   Transfer& out) {
  const std::uint8_t n_data = static_cast<std::uint8_t>(frame.len - 1);
  const auto finish = [&s]() {
    s.in_progress = false;
    s.transfer_id = static_cast<std::uint8_t>((s.transfer_id + 1u) & kTransferIdMask);
  };
  const Type& type = types_[s.type_index];
  if (s.len + n_data > type.max_payload_len) {
    finish();
    return reject(RxReject::kPayloadOverflow);
  }
  std::memcpy(s.buf + s.len, frame.data, kClassicFrameDataBytes);  // see Slot::buf
  s.len = static_cast<std::uint16_t>(s.len + n_data);
  // A full frame's seven bytes unrolled (all but the last frame of a transfer are full).
  s.crc_running = n_data == kPayloadBytesPerFrame ? crc16_add(s.crc_running, frame.data, kPayloadBytesPerFrame)
                                                  : crc16_add(s.crc_running, frame.data, n_data);
  if (!end_of_transfer) {
    s.next_toggle = !s.next_toggle;
    ++stats_.frames_accepted;
    return RxResult{RxStatus::kAccepted, RxReject::kCount};
  }
  const std::uint8_t transfer_id = s.transfer_id;
  finish();
  if (s.crc_running != s.crc_expected) return reject(RxReject::kBadCrc);
  out.timestamp_us = s.timestamp_us;
  out.data_type_id = type.data_type_id;
  out.source_node_id = s.source_node_id;
  out.priority = s.priority;
  out.transfer_id = transfer_id;
  out.kind = type.kind;
  out.payload_len = s.len;
  // Whole 8-byte blocks (inlined word moves): at most kPayloadCapacity, a multiple of 8.
  for (std::uint16_t i = 0; i < s.len; i += kClassicFrameDataBytes)
    std::memcpy(out.payload + i, s.buf + i, kClassicFrameDataBytes);
  ++stats_.frames_accepted;
  ++stats_.transfers_completed;
  return RxResult{RxStatus::kTransferComplete, RxReject::kCount};
}

template <std::size_t N>
RxResult BasicReceiver<N>::on_frame(const hal::CanFrame& frame, std::uint64_t now_us, Transfer& out) {
  ++stats_.frames;
  if (is_next_of_last_open(frame, now_us))
    return append_following(slots_[last_slot_], frame, (frame.data[frame.len - 1] & kTailEndBit) != 0, out);
  // 1. What the frame is.
  if (frame.error) return reject(RxReject::kErrorFrame);
  if (frame.rtr) return reject(RxReject::kRemoteFrame);
  if (!frame.extended) return reject(RxReject::kNotExtended);
  if (frame.fd) return reject(RxReject::kCanFdFrame);
  if (frame.len < 1 || frame.len > kClassicFrameDataBytes) return reject(RxReject::kBadLength);

  // 2.-3. What it carries: its descriptor, and the key of the type it must be registered as.
  const std::uint32_t can_id = frame.id & hal::CanFrame::kExtendedIdMask;
  std::uint32_t type_key;
  if ((can_id & kCanIdServiceBit) != 0) {
    const RxReject why = service_rejection(can_id);
    if (why != RxReject::kCount) return reject(why);
    type_key = can_id & kServiceTypeKeyMask;
  } else {
    if ((can_id & 0x7Fu) == 0) return reject(RxReject::kAnonymousFrame);
    type_key = can_id & kMessageTypeKeyMask;
  }

  const TailByte tail = parse_tail_byte(frame.data[frame.len - 1]);
  const std::uint8_t n_data = static_cast<std::uint8_t>(frame.len - 1);
  const std::uint8_t priority = static_cast<std::uint8_t>((can_id >> 24) & 0x1Fu);

  // 3.-4. A slot exists only for a registered type, so the slot is looked up first (the frames of
  // a transfer mostly find the last one used) and the type table only for a new descriptor.
  Slot* slot = find_slot(transfer_descriptor_key(can_id));
  if (slot == nullptr) {
    const std::size_t type_index = find_type(type_key);
    if (type_index == type_count_) return reject(RxReject::kUnknownDataType);
    if (!tail.start_of_transfer) return reject(RxReject::kMissedStart);
    slot = allocate_slot(now_us);
    if (slot == nullptr) return reject(RxReject::kNoFreeSlot);
    *slot = Slot{};
    slot->key = transfer_descriptor_key(can_id);
    slot->source_node_id = static_cast<std::uint8_t>(can_id & 0x7Fu);
    slot->type_index = static_cast<std::uint8_t>(type_index);
    last_slot_ = static_cast<std::size_t>(slot - slots_);
  }
  Slot& s = *slot;
  const Type& type = types_[s.type_index];

  // 5. Restart.
  const std::uint8_t previous_tid = static_cast<std::uint8_t>((s.transfer_id - 1u) & kTransferIdMask);
  const bool restart = !s.initialised || timed_out(s, now_us) ||
                       (tail.start_of_transfer && tail.transfer_id != previous_tid);
  if (restart) {
    if (s.in_progress) ++stats_.transfers_abandoned;
    s.initialised = false;
    s.in_progress = false;
    if (!tail.start_of_transfer) return reject(RxReject::kMissedStart);
    s.transfer_id = tail.transfer_id;
  }

  if (!s.in_progress) {
    // 6. Only a start frame with the expected TID opens a transfer.
    if (!tail.start_of_transfer) return reject(RxReject::kMissedStart);
    if (tail.transfer_id != s.transfer_id) return reject(RxReject::kWrongTransferId);

    if (tail.end_of_transfer) {
      // 7. Single-frame transfer: no CRC.
      s.initialised = true;
      s.timestamp_us = now_us;
      s.transfer_id = static_cast<std::uint8_t>((tail.transfer_id + 1u) & kTransferIdMask);
      if (n_data > type.max_payload_len) return reject(RxReject::kPayloadOverflow);
      out.timestamp_us = now_us;
      out.data_type_id = type.data_type_id;
      out.source_node_id = s.source_node_id;
      out.priority = priority;
      out.transfer_id = tail.transfer_id;
      out.kind = type.kind;
      out.payload_len = n_data;
      std::memcpy(out.payload, frame.data, n_data);
      ++stats_.frames_accepted;
      ++stats_.transfers_completed;
      return RxResult{RxStatus::kTransferComplete, RxReject::kCount};
    }

    // 8. First frame of a multi-frame transfer.
    if (tail.toggle) return reject(RxReject::kWrongToggle);
    if (frame.len < 4) return reject(RxReject::kShortFirstFrame);
    const std::uint8_t n_payload = static_cast<std::uint8_t>(n_data - kTransferCrcBytes);
    s.initialised = true;
    s.timestamp_us = now_us;
    if (n_payload > type.max_payload_len) {
      s.transfer_id = static_cast<std::uint8_t>((tail.transfer_id + 1u) & kTransferIdMask);
      return reject(RxReject::kPayloadOverflow);
    }
    s.in_progress = true;
    s.next_toggle = true;
    s.priority = priority;
    s.can_id = can_id;
    s.crc_expected = static_cast<std::uint16_t>(frame.data[0] | (frame.data[1] << 8));
    s.crc_running = crc16_add(type.crc_seed, frame.data + kTransferCrcBytes, n_payload);
    std::memcpy(s.buf, frame.data + kTransferCrcBytes, kClassicFrameDataBytes);  // see Slot::buf
    s.len = n_payload;
    ++stats_.frames_accepted;
    return RxResult{RxStatus::kAccepted, RxReject::kCount};
  }

  // 9. A following frame of the open transfer.
  if (tail.start_of_transfer) return reject(RxReject::kWrongTransferId);  // the previous TID again
  if (tail.toggle != s.next_toggle) return reject(RxReject::kWrongToggle);
  if (tail.transfer_id != s.transfer_id) return reject(RxReject::kWrongTransferId);
  return append_following(s, frame, tail.end_of_transfer, out);
}

}  // namespace quv::dronecan
