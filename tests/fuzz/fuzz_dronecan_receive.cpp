// The DroneCAN receive path (hal/dronecan receive.hpp): the flight controller's Receiver and the
// tools' LargeReceiver, fed the same frame sequence. The input is a list of operations: a raw
// frame (any ID, length, flags), a whole transfer of a registered type built by the project's
// transmitter from fuzz bytes (so the CRC is right) and then maybe damaged (a frame dropped,
// repeated, swapped or a bit flipped), a step of time (forwards, or back), release_stale().
//
// Asserted, for each receiver:
//  * a completed transfer is of a registered (kind, type), from node 1..127, no longer than the
//    registration allows, and a service transfer was addressed to the receiver's node;
//  * a transfer completed by one frame carries exactly that frame's bytes before the tail;
//  * an undamaged built transfer that completes carries exactly what was sent (type, kind,
//    source, transfer ID, priority, payload), and a multi-frame one with a payload bit flipped
//    or a wrong signature is never delivered (the transfer CRC);
//  * the stats count every frame once: frames, frames accepted, transfers completed and each
//    rejection reason equal what on_frame() returned.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_bytes.hpp"
#include "fuzz_check.hpp"
#include "fuzz_frames.hpp"
#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/log_message.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/dronecan/transmit.hpp"

namespace {

using namespace quv::dronecan;
using quv::fuzz::FuzzBytes;
using quv::fuzz::raw_frame;
using quv::hal::CanFrame;

constexpr std::uint8_t kLocalNode = 10;

template <class T> DataTypeRegistration reg() {
  return DataTypeRegistration{T::kDataTypeId, T::kSignature, static_cast<std::uint16_t>(T::kMaxPayloadLen), kind_of<T>};
}

// What both receivers take; the flight controller's caps the types beyond its 64-byte buffer.
const DataTypeRegistration kTypes[] = {
    reg<EscRawCommand>(),      reg<EscStatus>(),          reg<NodeStatus>(),         reg<LogMessage>(),
    reg<ArmCommand>(),         reg<NavigationState>(),    reg<CompactNavigationState>(),    reg<TrajectoryCommand>(),  reg<TrajectorySetpoint>(),
    reg<GetNodeInfoRequest>(), reg<GetNodeInfoResponse>(), reg<RestartNodeRequest>(), reg<ParamGetSetRequest>(),
    reg<ParamExecuteOpcodeRequest>(),
};
constexpr std::size_t kTypeCount = sizeof kTypes / sizeof kTypes[0];

template <std::size_t kCap> struct Checked {
  BasicReceiver<kCap> rx{kLocalNode};
  std::uint16_t max_len[kTypeCount] = {};
  std::uint32_t frames = 0, accepted = 0, completed = 0;
  std::uint32_t rejected[kRxRejectCount] = {};
  typename BasicReceiver<kCap>::Transfer out;

  Checked() {
    for (std::size_t i = 0; i < kTypeCount; ++i) {
      DataTypeRegistration r = kTypes[i];
      if (r.max_payload_len > kCap) r.max_payload_len = kCap;
      max_len[i] = r.max_payload_len;
      QUV_FUZZ_CHECK(rx.register_type(r), "registration %zu refused", i);
    }
  }

  // Feeds one frame and checks what came out; true when it completed a transfer.
  bool feed(const CanFrame& f, std::uint64_t t_us) {
    const RxResult r = rx.on_frame(f, t_us, out);
    ++frames;
    if (r.status == RxStatus::kRejected) {
      QUV_FUZZ_CHECK(r.reason < RxReject::kCount, "rejected without a reason");
      ++rejected[static_cast<std::size_t>(r.reason)];
    } else {
      ++accepted;
    }
    if (r.status == RxStatus::kTransferComplete) {
      ++completed;
      check_transfer(f);
    }
    const RxStats& s = rx.stats();
    QUV_FUZZ_CHECK(s.frames == frames && s.frames_accepted == accepted && s.transfers_completed == completed,
                   "stats: frames %u/%u accepted %u/%u completed %u/%u", s.frames, frames, s.frames_accepted, accepted,
                   s.transfers_completed, completed);
    for (std::size_t k = 0; k < kRxRejectCount; ++k)
      QUV_FUZZ_CHECK(s.rejected[k] == rejected[k], "stats: %s counted %u, returned %u", rx_reject_name(RxReject(k)),
                     s.rejected[k], rejected[k]);
    return r.status == RxStatus::kTransferComplete;
  }

  void check_transfer(const CanFrame& last) {
    std::size_t type = kTypeCount;
    for (std::size_t i = 0; i < kTypeCount; ++i)
      if (kTypes[i].kind == out.kind && kTypes[i].data_type_id == out.data_type_id) type = i;
    QUV_FUZZ_CHECK(type < kTypeCount, "a transfer of unregistered type %u kind %u", out.data_type_id,
                   unsigned(out.kind));
    QUV_FUZZ_CHECK(out.payload_len <= max_len[type], "type %u: %u bytes, registered %u", out.data_type_id,
                   out.payload_len, max_len[type]);
    QUV_FUZZ_CHECK(out.source_node_id >= 1 && out.source_node_id <= 127, "source node %u", out.source_node_id);
    const CanIdFields id = parse_can_id(last.id);
    if (out.is_service()) QUV_FUZZ_CHECK(id.destination_node_id == kLocalNode, "a service transfer to node %u", id.destination_node_id);
    const std::uint8_t tail = last.data[last.len - 1];
    if ((tail & kTailStartBit) && (tail & kTailEndBit)) {
      QUV_FUZZ_CHECK(out.payload_len == last.len - 1u && std::memcmp(out.payload, last.data, out.payload_len) == 0,
                     "a single-frame transfer's payload is not its frame's bytes (%u of %u)", out.payload_len,
                     last.len);
    }
  }
};

struct Rig {
  Checked<kMaxPayloadBytes> fc;
  Checked<kLargeMaxPayloadBytes> tool;
  std::uint64_t t_us = 0;
};

void feed_both(Rig& rig, const CanFrame& f) {
  rig.fc.feed(f, rig.t_us);
  rig.tool.feed(f, rig.t_us);
}

template <std::size_t kCap>
void expect_sent(const Checked<kCap>& c, const TxTransfer& tx) {
  QUV_FUZZ_CHECK(c.out.data_type_id == tx.data_type_id && c.out.kind == tx.kind &&
                     c.out.source_node_id == tx.source_node_id && c.out.transfer_id == tx.transfer_id &&
                     c.out.priority == tx.priority,
                 "an undamaged transfer came out as type %u kind %u from %u tid %u prio %u", c.out.data_type_id,
                 unsigned(c.out.kind), c.out.source_node_id, c.out.transfer_id, c.out.priority);
  QUV_FUZZ_CHECK(c.out.payload_len == tx.payload_len && std::memcmp(c.out.payload, tx.payload, tx.payload_len) == 0,
                 "an undamaged transfer of %zu bytes came out as %u other bytes", tx.payload_len, c.out.payload_len);
}

void built_transfer(Rig& rig, FuzzBytes& in) {
  const DataTypeRegistration& type = kTypes[in.u8() % kTypeCount];
  std::uint8_t payload[kLargeMaxPayloadBytes + 16];
  TxTransfer tx;
  tx.kind = type.kind;
  tx.data_type_id = type.data_type_id;
  tx.signature = in.u8() == 0xFFu ? in.u64() : type.signature;  // now and then a wrong signature
  tx.priority = in.u8() & 31u;
  tx.source_node_id = static_cast<std::uint8_t>(1 + in.u8() % 127);
  tx.transfer_id = in.u8() & 31u;
  tx.destination_node_id = in.u8() < 0xF0u ? kLocalNode : static_cast<std::uint8_t>(1 + in.u8() % 127);
  tx.payload_len = in.u16() % (type.max_payload_len + 9u);
  in.bytes(payload, tx.payload_len);
  tx.payload = payload;
  CanFrame frames[kLargeMaxFramesPerTransfer + 4];
  const TxResult r = make_transfer_frames(tx, frames, kLargeMaxFramesPerTransfer + 2);
  if (!r.ok()) return;
  std::size_t n = r.frame_count;
  // Damage: 0 none (most often), 1 drop, 2 repeat, 3 swap with the next, 4 flip a bit.
  const std::uint8_t damage_sel = in.u8();
  const unsigned damage = damage_sel < 0xA0u ? 0u : 1u + damage_sel % 4u;
  const std::size_t at = n ? in.u8() % n : 0;
  if (damage == 1) {
    for (std::size_t i = at; i + 1 < n; ++i) frames[i] = frames[i + 1];
    --n;
  } else if (damage == 2) {
    for (std::size_t i = n; i > at; --i) frames[i] = frames[i - 1];
    ++n;
  } else if (damage == 3 && at + 1 < n) {
    const CanFrame x = frames[at];
    frames[at] = frames[at + 1];
    frames[at + 1] = x;
  }
  bool payload_bit_flipped = false;
  if (damage == 4) {
    const std::uint8_t bit = in.u8();
    const std::size_t byte = (bit >> 3) % frames[at].len;
    frames[at].data[byte] ^= static_cast<std::uint8_t>(1u << (bit & 7u));
    payload_bit_flipped = byte + 1u < frames[at].len;  // not the tail byte
  }
  const bool wrong_seed = transfer_crc_seed(tx.signature) != transfer_crc_seed(type.signature);
  const bool undamaged = damage == 0 && !wrong_seed;
  // The transfer CRC catches every single-bit error and a wrong signature: such a multi-frame
  // transfer must never be delivered (a single frame has no CRC).
  const bool must_fail = r.frame_count > 1 && ((damage == 4 && payload_bit_flipped) || (damage == 0 && wrong_seed));
  for (std::size_t i = 0; i < n; ++i) {
    const bool last = i + 1 == n;
    const bool fc_done = rig.fc.feed(frames[i], rig.t_us) && last;
    const bool tool_done = rig.tool.feed(frames[i], rig.t_us) && last;
    if (undamaged && fc_done) expect_sent(rig.fc, tx);
    if (undamaged && tool_done) expect_sent(rig.tool, tx);
    QUV_FUZZ_CHECK(!(must_fail && (fc_done || tool_done)), "a transfer of %zu frames with %s was delivered",
                   r.frame_count, wrong_seed ? "a wrong signature" : "a flipped bit");
    rig.t_us += in.u8();  // frames of one transfer arrive close together
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzBytes in(data, size);
  Rig rig;
  for (int ops = 0; !in.empty() && ops < 2000; ++ops) {
    switch (in.u8() % 6) {
      case 0:
      case 1: feed_both(rig, raw_frame(in)); break;
      case 2:
      case 3: built_transfer(rig, in); break;
      case 4: {
        const std::uint32_t step = in.u32();
        if ((step & 0xFu) == 0) rig.t_us -= rig.t_us < (step >> 4) ? rig.t_us : (step >> 4);  // a clock going back
        else rig.t_us += step >> 4;
        break;
      }
      default:
        rig.fc.rx.release_stale(rig.t_us);
        rig.tool.rx.release_stale(rig.t_us);
    }
  }
  return 0;
}
