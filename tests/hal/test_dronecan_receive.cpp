// The reception state machine (facts §1.8): every rejection reason, the 2 s transfer-ID timeout,
// TID wrap, interleaved transfers, and the golden multi-frame transfers received back.
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "dronecan_test_util.hpp"
#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/transmit.hpp"

namespace quv::dronecan {
namespace {

using test::to_can_frame;

constexpr std::uint64_t kT0 = 10'000'000;  // 10 s, so "stale" can be tested without wrapping

std::vector<hal::CanFrame> frames_of(const MessageTransfer& t) {
  std::vector<hal::CanFrame> out(kMaxFramesPerTransfer);
  const TxResult r = make_message_frames(t, out.data(), out.size());
  EXPECT_TRUE(r.ok());
  out.resize(r.frame_count);
  return out;
}

EscStatus sample_status(std::uint8_t index) {
  EscStatus s;
  s.error_count = 1000u + index;
  s.voltage = 15.5f;
  s.current = -1.25f;
  s.temperature = 310.0f;
  s.rpm = -1234 * (index + 1);
  s.power_rating_pct = 50;
  s.esc_index = index;
  return s;
}

std::vector<hal::CanFrame> status_frames(std::uint8_t src, std::uint8_t tid, std::uint8_t index = 0) {
  hal::CanFrame out[3];
  const TxResult r = make_frames(sample_status(index), kPriorityMedium, src, tid, out, 3);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.frame_count, 3u);
  return {out, out + 3};
}

hal::CanFrame node_status_frame(std::uint8_t src, std::uint8_t tid, std::uint32_t uptime = 1) {
  NodeStatus s;
  s.uptime_sec = uptime;
  hal::CanFrame out[1];
  EXPECT_TRUE(make_frames(s, kPriorityLowest, src, tid, out, 1).ok());
  return out[0];
}

class DroneCanReceive : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(rx.register_type(registration_of<EscStatus>()));
    ASSERT_TRUE(rx.register_type(registration_of<NodeStatus>()));
  }
  RxResult feed(const hal::CanFrame& f, std::uint64_t t) { return rx.on_frame(f, t, out); }
  void expect_rejected(const hal::CanFrame& f, std::uint64_t t, RxReject why) {
    const std::uint32_t before = rx.stats().count(why);
    const RxResult r = feed(f, t);
    EXPECT_EQ(r.status, RxStatus::kRejected);
    EXPECT_EQ(r.reason, why) << rx_reject_name(r.reason) << " instead of " << rx_reject_name(why);
    EXPECT_EQ(rx.stats().count(why), before + 1);
  }
  // Feeds all frames; true if the last completed the transfer and all before it were accepted.
  bool feed_all(const std::vector<hal::CanFrame>& frames, std::uint64_t t, std::uint64_t dt = 100) {
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const RxResult r = feed(frames[i], t + i * dt);
      const RxStatus want = i + 1 == frames.size() ? RxStatus::kTransferComplete : RxStatus::kAccepted;
      if (r.status != want) {
        ADD_FAILURE() << "frame " << i << ": " << (r.status == RxStatus::kRejected ? rx_reject_name(r.reason) : "wrong status");
        return false;
      }
    }
    return true;
  }
  Receiver rx;
  RxTransfer out;
};

TEST_F(DroneCanReceive, EscStatusAcrossThreeGoldenFrames) {
  ASSERT_EQ(feed(to_can_frame(golden::kEscStatusFrames[0]), kT0).status, RxStatus::kAccepted);
  ASSERT_EQ(feed(to_can_frame(golden::kEscStatusFrames[1]), kT0 + 100).status, RxStatus::kAccepted);
  ASSERT_EQ(feed(to_can_frame(golden::kEscStatusFrames[2]), kT0 + 200).status, RxStatus::kTransferComplete);
  EXPECT_EQ(out.data_type_id, EscStatus::kDataTypeId);
  EXPECT_EQ(out.source_node_id, golden::kEscStatusSource);
  EXPECT_EQ(out.priority, golden::kEscStatusPriority);
  EXPECT_EQ(out.transfer_id, golden::kEscStatusTransferId);
  EXPECT_EQ(out.timestamp_us, kT0);  // the first frame's
  ASSERT_EQ(out.payload_len, sizeof golden::kEscStatusPayload);
  EXPECT_EQ(std::memcmp(out.payload, golden::kEscStatusPayload, out.payload_len), 0);
  EscStatus s;
  ASSERT_TRUE(decode_transfer(out, s));
  EXPECT_EQ(s.voltage, golden::kEscStatusVoltage);
  EXPECT_EQ(s.current, golden::kEscStatusCurrent);
  EXPECT_EQ(s.temperature, golden::kEscStatusTemperature);
  EXPECT_EQ(s.rpm, golden::kEscStatusRpm);
  EXPECT_EQ(s.power_rating_pct, golden::kEscStatusPowerPct);
  EXPECT_EQ(s.esc_index, golden::kEscStatusIndex);
  NodeStatus wrong;
  EXPECT_FALSE(decode_transfer(out, wrong));
  EXPECT_EQ(rx.stats().transfers_completed, 1u);
  EXPECT_EQ(rx.stats().frames_accepted, 3u);
  EXPECT_EQ(rx.stats().total_rejected(), 0u);
}

TEST_F(DroneCanReceive, GoldenRpmCommandAndSpecTrace) {
  ASSERT_TRUE(rx.register_type({golden::kRpmDataTypeId, golden::kRpmSignature, 46}));
  ASSERT_TRUE(rx.register_type({golden::kAllocationDataTypeId, golden::kAllocationSignature, 18}));
  ASSERT_TRUE(feed_all({to_can_frame(golden::kRpmFrames[0]), to_can_frame(golden::kRpmFrames[1])}, kT0));
  ASSERT_EQ(out.payload_len, sizeof golden::kRpmPayload);
  EXPECT_EQ(std::memcmp(out.payload, golden::kRpmPayload, out.payload_len), 0);
  EXPECT_EQ(out.transfer_id, golden::kRpmTransferId);
  ASSERT_TRUE(feed_all({to_can_frame(golden::kAllocationFrames[0]), to_can_frame(golden::kAllocationFrames[1]),
                        to_can_frame(golden::kAllocationFrames[2])},
                       kT0));
  ASSERT_EQ(out.payload_len, sizeof golden::kAllocationPayload);
  EXPECT_EQ(std::memcmp(out.payload, golden::kAllocationPayload, out.payload_len), 0);
  EXPECT_EQ(out.transfer_id, golden::kAllocationTransferId);
  EXPECT_EQ(out.priority, golden::kAllocationPriority);
}

TEST_F(DroneCanReceive, GoldenSingleFrames) {
  for (const auto& row : golden::kNodeStatusRows) {
    ASSERT_EQ(feed(to_can_frame(row.frame), kT0 + 3'000'000ull * (&row - golden::kNodeStatusRows)).status,
              RxStatus::kTransferComplete);
    NodeStatus s;
    ASSERT_TRUE(decode_transfer(out, s));
    EXPECT_EQ(s.uptime_sec, row.uptime_sec);
    EXPECT_EQ(s.health, row.health);
    EXPECT_EQ(s.mode, row.mode);
    EXPECT_EQ(s.vendor_specific_status_code, row.vendor_specific_status_code);
  }
}

// ---- every rejection reason ------------------------------------------------------------------

TEST_F(DroneCanReceive, FrameLevelRejections) {
  hal::CanFrame f = node_status_frame(5, 0);
  hal::CanFrame e = f;
  e.error = true;
  expect_rejected(e, kT0, RxReject::kErrorFrame);
  hal::CanFrame r = f;
  r.rtr = true;
  expect_rejected(r, kT0, RxReject::kRemoteFrame);
  hal::CanFrame s = f;
  s.extended = false;
  expect_rejected(s, kT0, RxReject::kNotExtended);
  hal::CanFrame fd = f;
  fd.fd = true;
  expect_rejected(fd, kT0, RxReject::kCanFdFrame);
  hal::CanFrame empty = f;
  empty.len = 0;
  expect_rejected(empty, kT0, RxReject::kBadLength);
  hal::CanFrame nine = f;
  nine.len = 9;
  expect_rejected(nine, kT0, RxReject::kBadLength);
  // None of them touched the state: the real frame still goes through.
  EXPECT_EQ(feed(f, kT0).status, RxStatus::kTransferComplete);
  EXPECT_EQ(rx.slots_in_use(), 1u);
}

TEST_F(DroneCanReceive, ServiceAnonymousAndUnknown) {
  hal::CanFrame f = node_status_frame(5, 0);
  f.id = make_service_can_id(30, 1, true, 7, 5);
  expect_rejected(f, kT0, RxReject::kServiceFrame);
  f.id = make_service_can_id(30, 1, false, 5, 7);
  expect_rejected(f, kT0, RxReject::kServiceFrame);
  f.id = make_anonymous_can_id(30, 0x1234, 1);
  expect_rejected(f, kT0, RxReject::kAnonymousFrame);
  f.id = make_message_can_id(16, 1030, 5);  // RawCommand: not registered here
  expect_rejected(f, kT0, RxReject::kUnknownDataType);
  EXPECT_EQ(rx.slots_in_use(), 0u);
}

TEST_F(DroneCanReceive, MissedStart) {
  const auto frames = status_frames(20, 3);
  expect_rejected(frames[1], kT0, RxReject::kMissedStart);  // no slot yet
  expect_rejected(frames[2], kT0, RxReject::kMissedStart);
  ASSERT_TRUE(feed_all(status_frames(20, 4), kT0 + 1000));
  // With a slot, but no transfer open: a middle frame of the next transfer.
  expect_rejected(status_frames(20, 5)[1], kT0 + 2000, RxReject::kMissedStart);
}

TEST_F(DroneCanReceive, WrongToggle) {
  const auto frames = status_frames(20, 3);
  ASSERT_EQ(feed(frames[0], kT0).status, RxStatus::kAccepted);
  expect_rejected(frames[2], kT0 + 1, RxReject::kWrongToggle);  // toggle 0 where 1 is due
  ASSERT_EQ(feed(frames[1], kT0 + 2).status, RxStatus::kAccepted);
  expect_rejected(frames[1], kT0 + 3, RxReject::kWrongToggle);  // the same frame twice
  ASSERT_EQ(feed(frames[2], kT0 + 4).status, RxStatus::kTransferComplete);
  // A first frame with the toggle set.
  auto next = status_frames(20, 4);
  next[0].data[7] |= 0x20;
  expect_rejected(next[0], kT0 + 5, RxReject::kWrongToggle);
}

TEST_F(DroneCanReceive, WrongTransferId) {
  const auto a = status_frames(20, 3);
  const auto b = status_frames(20, 4);
  ASSERT_EQ(feed(a[0], kT0).status, RxStatus::kAccepted);
  expect_rejected(b[1], kT0 + 1, RxReject::kWrongTransferId);  // right toggle, other TID
  ASSERT_EQ(feed(a[1], kT0 + 2).status, RxStatus::kAccepted);
  ASSERT_EQ(feed(a[2], kT0 + 3).status, RxStatus::kTransferComplete);
  // A repeat of the transfer just completed (e.g. a frame received twice): dropped, not delivered again.
  expect_rejected(a[0], kT0 + 4, RxReject::kWrongTransferId);
  const hal::CanFrame ns = node_status_frame(9, 17);
  ASSERT_EQ(feed(ns, kT0).status, RxStatus::kTransferComplete);
  expect_rejected(ns, kT0 + 10, RxReject::kWrongTransferId);
  // While a transfer is open, the previous transfer's first frame.
  const auto c = status_frames(20, 5);
  ASSERT_EQ(feed(c[0], kT0 + 20).status, RxStatus::kAccepted);
  expect_rejected(b[0], kT0 + 21, RxReject::kWrongTransferId);  // TID 4: the previous one
  ASSERT_TRUE(feed_all({c[1], c[2]}, kT0 + 22));
}

TEST_F(DroneCanReceive, ShortFirstFrame) {
  auto frames = status_frames(20, 3);
  hal::CanFrame shortf = frames[0];
  shortf.len = 3;  // CRC + tail, no payload
  shortf.data[2] = frames[0].data[7];
  expect_rejected(shortf, kT0, RxReject::kShortFirstFrame);
  expect_rejected(frames[1], kT0 + 1, RxReject::kMissedStart);
  ASSERT_TRUE(feed_all(status_frames(20, 4), kT0 + 2));
}

TEST_F(DroneCanReceive, PayloadOverflow) {
  Receiver small;
  ASSERT_TRUE(small.register_type({EscStatus::kDataTypeId, EscStatus::kSignature, 10}));
  ASSERT_TRUE(small.register_type({NodeStatus::kDataTypeId, NodeStatus::kSignature, 4}));
  const auto frames = status_frames(20, 3);
  RxTransfer t;
  ASSERT_EQ(small.on_frame(frames[0], kT0, t).status, RxStatus::kAccepted);  // 5 bytes
  RxResult r = small.on_frame(frames[1], kT0 + 1, t);                        // 12 > 10
  EXPECT_EQ(r.reason, RxReject::kPayloadOverflow);
  r = small.on_frame(frames[2], kT0 + 2, t);  // the rest of the dropped transfer
  EXPECT_EQ(r.reason, RxReject::kMissedStart);
  r = small.on_frame(node_status_frame(3, 0), kT0, t);  // 7 bytes in one frame > 4
  EXPECT_EQ(r.reason, RxReject::kPayloadOverflow);
  EXPECT_EQ(small.stats().count(RxReject::kPayloadOverflow), 2u);
  // Longer than kMaxPayloadBytes cannot even be registered.
  EXPECT_FALSE(small.register_type({42, 0, kMaxPayloadBytes + 1}));
  EXPECT_FALSE(small.register_type({EscStatus::kDataTypeId, EscStatus::kSignature, 14}));  // twice
  // A 65-byte transfer to a type registered with the full 64.
  ASSERT_TRUE(small.register_type({42, 0x1234, kMaxPayloadBytes}));
  std::uint8_t big[65] = {};
  MessageTransfer m;
  m.data_type_id = 42;
  m.signature = 0x1234;
  m.source_node_id = 8;
  m.payload = big;
  m.payload_len = sizeof big;
  const auto bf = frames_of(m);
  for (std::size_t i = 0; i + 1 < bf.size(); ++i) ASSERT_EQ(small.on_frame(bf[i], kT0, t).status, RxStatus::kAccepted);
  EXPECT_EQ(small.on_frame(bf.back(), kT0, t).reason, RxReject::kPayloadOverflow);
  m.payload_len = kMaxPayloadBytes;  // exactly 64 fits
  m.transfer_id = 1;
  const auto ok = frames_of(m);
  for (std::size_t i = 0; i + 1 < ok.size(); ++i) ASSERT_EQ(small.on_frame(ok[i], kT0, t).status, RxStatus::kAccepted);
  EXPECT_EQ(small.on_frame(ok.back(), kT0, t).status, RxStatus::kTransferComplete);
  EXPECT_EQ(t.payload_len, kMaxPayloadBytes);
}

TEST_F(DroneCanReceive, BadCrc) {
  auto frames = status_frames(20, 3);
  frames[1].data[3] ^= 0x01;
  ASSERT_EQ(feed(frames[0], kT0).status, RxStatus::kAccepted);
  ASSERT_EQ(feed(frames[1], kT0 + 1).status, RxStatus::kAccepted);
  expect_rejected(frames[2], kT0 + 2, RxReject::kBadCrc);
  // Registered with the wrong signature: every multi-frame transfer fails the CRC.
  Receiver wrong;
  ASSERT_TRUE(wrong.register_type({EscStatus::kDataTypeId, EscStatus::kSignature ^ 1, 14}));
  RxTransfer t;
  const auto good = status_frames(21, 0);
  wrong.on_frame(good[0], kT0, t);
  wrong.on_frame(good[1], kT0, t);
  EXPECT_EQ(wrong.on_frame(good[2], kT0, t).reason, RxReject::kBadCrc);
  // And the next good transfer is received.
  ASSERT_TRUE(feed_all(status_frames(20, 4), kT0 + 10));
}

TEST_F(DroneCanReceive, NoFreeSlot) {
  // Fill every slot with a NodeStatus source, then one more.
  for (std::uint8_t n = 0; n < kRxSlotCount; ++n)
    ASSERT_EQ(feed(node_status_frame(static_cast<std::uint8_t>(n + 1), 0), kT0).status, RxStatus::kTransferComplete);
  EXPECT_EQ(rx.slots_in_use(), kRxSlotCount);
  const hal::CanFrame extra = node_status_frame(100, 0);
  expect_rejected(extra, kT0 + 1'000'000, RxReject::kNoFreeSlot);
  // Once a slot is stale (its last transfer started more than 2 s ago) it is taken over.
  ASSERT_EQ(feed(node_status_frame(1, 1), kT0 + 1'500'000).status, RxStatus::kTransferComplete);  // keep node 1 fresh
  ASSERT_EQ(feed(extra, kT0 + 2'000'001).status, RxStatus::kTransferComplete);
  EXPECT_EQ(out.source_node_id, 100);
  // release_stale() frees what is idle.
  rx.release_stale(kT0 + 3'000'000);
  EXPECT_EQ(rx.slots_in_use(), 2u);  // node 1 (1.5 s) and node 100 (2.000001 s)
  rx.release_stale(kT0 + 10'000'000);
  EXPECT_EQ(rx.slots_in_use(), 0u);
}

TEST_F(DroneCanReceive, EveryReasonHasANameAndACounter) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kRxRejectCount; ++i) {
    const std::string n = rx_reject_name(static_cast<RxReject>(i));
    EXPECT_NE(n, "unknown");
    EXPECT_TRUE(names.insert(n).second) << n;
  }
  EXPECT_STREQ(rx_reject_name(RxReject::kCount), "unknown");
}

// ---- timeout, wrap, restart ------------------------------------------------------------------

TEST_F(DroneCanReceive, TransferIdTimeoutIsTwoSeconds) {
  const hal::CanFrame ns = node_status_frame(9, 4);
  ASSERT_EQ(feed(ns, kT0).status, RxStatus::kTransferComplete);
  expect_rejected(ns, kT0 + kTransferTimeoutUs, RxReject::kWrongTransferId);  // exactly 2 s: still a repeat
  EXPECT_EQ(feed(ns, kT0 + kTransferTimeoutUs + 1).status, RxStatus::kTransferComplete);  // after: a new sender life
  // A multi-frame transfer whose frames are more than 2 s apart is dropped.
  const auto frames = status_frames(20, 3);
  ASSERT_EQ(feed(frames[0], kT0).status, RxStatus::kAccepted);
  ASSERT_EQ(feed(frames[1], kT0 + 1'999'999).status, RxStatus::kAccepted);
  const std::uint32_t abandoned = rx.stats().transfers_abandoned;
  expect_rejected(frames[2], kT0 + 2'000'001, RxReject::kMissedStart);
  EXPECT_EQ(rx.stats().transfers_abandoned, abandoned + 1);
  // A clock that goes backwards also restarts the slot.
  ASSERT_TRUE(feed_all(status_frames(20, 9), kT0 + 3'000'000));
  EXPECT_TRUE(feed_all(status_frames(20, 9), kT0 + 1'000));
}

TEST_F(DroneCanReceive, TransferIdWrapsAt32) {
  std::uint8_t tid = 27;
  for (int i = 0; i < 70; ++i) {
    ASSERT_TRUE(feed_all(status_frames(20, tid), kT0 + i * 10'000)) << "transfer " << i;
    EXPECT_EQ(out.transfer_id, tid);
    ASSERT_EQ(feed(node_status_frame(20, tid, static_cast<std::uint32_t>(i)), kT0 + i * 10'000).status,
              RxStatus::kTransferComplete);
    tid = static_cast<std::uint8_t>((tid + 1) & 31);
  }
  EXPECT_EQ(rx.stats().transfers_completed, 140u);
  EXPECT_EQ(rx.stats().total_rejected(), 0u);
  // Skipping transfer IDs (lost transfers) does not block reception.
  ASSERT_TRUE(feed_all(status_frames(20, static_cast<std::uint8_t>((tid + 5) & 31)), kT0 + 1'000'000));
}

TEST_F(DroneCanReceive, NewStartAbandonsTheOpenTransfer) {
  const auto a = status_frames(20, 3);
  ASSERT_EQ(feed(a[0], kT0).status, RxStatus::kAccepted);
  ASSERT_TRUE(feed_all(status_frames(20, 4), kT0 + 10));
  EXPECT_EQ(rx.stats().transfers_abandoned, 1u);
  expect_rejected(a[1], kT0 + 20, RxReject::kMissedStart);
  // The same TID restarted (the sender started over).
  ASSERT_EQ(feed(a[0], kT0 + 30).status, RxStatus::kAccepted);
  ASSERT_TRUE(feed_all(a, kT0 + 40));
  EXPECT_EQ(rx.stats().transfers_abandoned, 2u);
}

TEST_F(DroneCanReceive, InterleavedTransfersFromTwoSources) {
  const auto a = status_frames(20, 3, 0);
  const auto b = status_frames(21, 30, 1);
  std::vector<RxTransfer> got;
  for (int i = 0; i < 3; ++i)
    for (const auto* frames : {&a, &b}) {
      const RxResult r = feed((*frames)[i], kT0 + static_cast<std::uint64_t>(i));
      ASSERT_NE(r.status, RxStatus::kRejected) << rx_reject_name(r.reason);
      if (r.status == RxStatus::kTransferComplete) got.push_back(out);
    }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].source_node_id, 20);
  EXPECT_EQ(got[1].source_node_id, 21);
  for (const RxTransfer& t : got) {
    EscStatus s;
    ASSERT_TRUE(decode_transfer(t, s));
    const EscStatus want = sample_status(t.source_node_id == 20 ? 0 : 1);
    EXPECT_EQ(s.error_count, want.error_count);
    EXPECT_EQ(s.rpm, want.rpm);
    EXPECT_EQ(s.esc_index, want.esc_index);
  }
  // A NodeStatus in between does not disturb an open ESC Status of the same node.
  const auto c = status_frames(20, 4, 2);
  ASSERT_EQ(feed(c[0], kT0 + 10).status, RxStatus::kAccepted);
  ASSERT_EQ(feed(node_status_frame(20, 0), kT0 + 11).status, RxStatus::kTransferComplete);
  ASSERT_EQ(feed(c[1], kT0 + 12).status, RxStatus::kAccepted);
  ASSERT_EQ(feed(c[2], kT0 + 13).status, RxStatus::kTransferComplete);
  EXPECT_EQ(rx.slots_in_use(), 3u);
}

TEST_F(DroneCanReceive, RegistrationTableIsBounded) {
  Receiver r;
  for (std::size_t i = 0; i < kMaxRegisteredTypes; ++i)
    ASSERT_TRUE(r.register_type({static_cast<std::uint16_t>(100 + i), i, 8}));
  EXPECT_FALSE(r.register_type({999, 0, 8}));
  EXPECT_EQ(r.registered_types(), kMaxRegisteredTypes);
}

TEST_F(DroneCanReceive, StatsReset) {
  expect_rejected(status_frames(20, 0)[1], kT0, RxReject::kMissedStart);
  EXPECT_EQ(rx.stats().frames, 1u);
  rx.reset_stats();
  EXPECT_EQ(rx.stats().frames, 0u);
  EXPECT_EQ(rx.stats().total_rejected(), 0u);
}

}  // namespace
}  // namespace quv::dronecan
