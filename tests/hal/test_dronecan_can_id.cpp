// CAN ID composition/parsing and the tail byte (facts §1.3, §1.4).
#include <gtest/gtest.h>

#include "dronecan_golden_vectors.hpp"
#include "quv/dronecan/can_id.hpp"

namespace quv::dronecan {
namespace {

TEST(DroneCanCanId, WorkedMessageIds) {
  EXPECT_EQ(make_message_can_id(0, 1030, 1), golden::kIdRawCommandPrio0Node1);
  EXPECT_EQ(make_message_can_id(7, 1030, 10), golden::kIdRawCommandPrio7Node10);
  EXPECT_EQ(make_message_can_id(31, 341, 1), golden::kIdNodeStatusPrio31Node1);
  static_assert(make_message_can_id(0, 1030, 1) == 0x00040601u);
  for (const auto& f : {golden::kRpmFrames[0], golden::kEscStatusFrames[0], golden::kAllocationFrames[0]}) {
    const CanIdFields p = parse_can_id(f.can_id);
    EXPECT_EQ(p.kind, TransferKind::kMessage);
    EXPECT_EQ(make_message_can_id(p.priority, p.data_type_id, p.source_node_id), f.can_id);
  }
  const CanIdFields s = parse_can_id(golden::kEscStatusFrames[0].can_id);
  EXPECT_EQ(s.priority, golden::kEscStatusPriority);
  EXPECT_EQ(s.data_type_id, 1034);
  EXPECT_EQ(s.source_node_id, golden::kEscStatusSource);
  const CanIdFields a = parse_can_id(golden::kAllocationFrames[0].can_id);
  EXPECT_EQ(a.priority, golden::kAllocationPriority);
  EXPECT_EQ(a.data_type_id, golden::kAllocationDataTypeId);
  EXPECT_EQ(a.source_node_id, golden::kAllocationSource);
}

TEST(DroneCanCanId, MessageRoundTripOverAllFields) {
  for (unsigned prio = 0; prio < 32; prio += 5)
    for (unsigned dtid : {0u, 1u, 341u, 1030u, 20650u, 65535u})
      for (unsigned src = 1; src < 128; src += 7) {
        const std::uint32_t id = make_message_can_id(static_cast<std::uint8_t>(prio), static_cast<std::uint16_t>(dtid),
                                                     static_cast<std::uint8_t>(src));
        EXPECT_EQ(id & ~0x1FFFFFFFu, 0u);
        const CanIdFields p = parse_can_id(id);
        EXPECT_EQ(p.kind, TransferKind::kMessage);
        EXPECT_EQ(p.priority, prio);
        EXPECT_EQ(p.data_type_id, dtid);
        EXPECT_EQ(p.source_node_id, src);
      }
}

TEST(DroneCanCanId, ServiceFramesAreDetected) {
  // GetNodeInfo (1) request from 10 to 1, prio 30.
  const std::uint32_t req = make_service_can_id(30, 1, true, 1, 10);
  EXPECT_EQ(req, (30u << 24) | (1u << 16) | (1u << 15) | (1u << 8) | (1u << 7) | 10u);
  CanIdFields p = parse_can_id(req);
  EXPECT_EQ(p.kind, TransferKind::kServiceRequest);
  EXPECT_EQ(p.priority, 30);
  EXPECT_EQ(p.data_type_id, 1);
  EXPECT_EQ(p.destination_node_id, 1);
  EXPECT_EQ(p.source_node_id, 10);
  p = parse_can_id(make_service_can_id(4, 255, false, 127, 5));
  EXPECT_EQ(p.kind, TransferKind::kServiceResponse);
  EXPECT_EQ(p.data_type_id, 255);
  EXPECT_EQ(p.destination_node_id, 127);
  EXPECT_EQ(p.source_node_id, 5);
}

TEST(DroneCanCanId, AnonymousFrames) {
  const std::uint32_t id = make_anonymous_can_id(30, 0x2ABC, 1);
  EXPECT_EQ(id, (30u << 24) | (0x2ABCu << 10) | (1u << 8));
  const CanIdFields p = parse_can_id(id);
  EXPECT_EQ(p.kind, TransferKind::kAnonymousMessage);
  EXPECT_EQ(p.discriminator, 0x2ABC);
  EXPECT_EQ(p.data_type_id, 1);
  EXPECT_EQ(p.source_node_id, 0);
}

TEST(DroneCanCanId, TailBytes) {
  EXPECT_EQ(make_tail_byte(true, true, false, 5), 0xC5);  // single frame
  EXPECT_EQ(make_tail_byte(true, false, false, 2), 0x82);
  EXPECT_EQ(make_tail_byte(false, true, true, 2), 0x62);
  EXPECT_EQ(make_tail_byte(false, false, true, 7), 0x27);
  for (unsigned b = 0; b < 256; ++b) {
    const TailByte t = parse_tail_byte(static_cast<std::uint8_t>(b));
    EXPECT_EQ(make_tail_byte(t.start_of_transfer, t.end_of_transfer, t.toggle, t.transfer_id), b);
  }
  const TailByte t = parse_tail_byte(golden::kEscStatusFrames[2].data[2]);  // 0x47
  EXPECT_FALSE(t.start_of_transfer);
  EXPECT_TRUE(t.end_of_transfer);
  EXPECT_FALSE(t.toggle);
  EXPECT_EQ(t.transfer_id, golden::kEscStatusTransferId);
}

TEST(DroneCanCanId, TransferIdDistance) {
  EXPECT_EQ(transfer_id_forward_distance(0, 0), 0);
  EXPECT_EQ(transfer_id_forward_distance(30, 1), 3);
  EXPECT_EQ(transfer_id_forward_distance(1, 30), 29);
  EXPECT_EQ(transfer_id_forward_distance(31, 0), 1);
}

}  // namespace
}  // namespace quv::dronecan
