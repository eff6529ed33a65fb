// The acceptance filters, judged by what the model's filter hardware then accepts: exactly the
// flight controller's message types (any priority, any source), service frames to its own node,
// nothing else; FIFOs alternating; accept-all; the plan's register words.
#include <gtest/gtest.h>

#include "bxcan_rig.hpp"

namespace quv::hal::bxcan::testing {
namespace {

using model::RxOutcome;

bool accepted(Rig<>& rig, const CanFrame& f) {
  const RxOutcome r = rig.model.receive_from_bus(f);
  rig.service_interrupts();
  rig.receive_all();
  return r == RxOutcome::kStored;
}

TEST(BxCanFilters, TheWantedTypesPassFromAnySourceAtAnyPriority) {
  Rig<> rig;
  ASSERT_EQ(InitResult::kOk, rig.can.init(fc_config()));
  for (uint16_t type : kFcMessageTypes) {
    for (uint8_t priority : {0, 8, 16, 31}) {
      for (uint8_t source : {1, 42, 127}) {
        EXPECT_TRUE(accepted(rig, extended_frame(dronecan::make_message_can_id(priority, type, source))))
            << type << " prio " << int(priority) << " from " << int(source);
      }
    }
  }
  rig.expect_clean();
}

TEST(BxCanFilters, EverythingElseIsRejected) {
  Rig<> rig;
  ASSERT_EQ(InitResult::kOk, rig.can.init(fc_config()));
  // Other message types: our own ESC output, near neighbours of the wanted IDs (one bit apart).
  for (uint16_t type : {1030, 1031, 1033, 1035, 340, 342, 20649, 20655, 20653 ^ 0x8000, 341 ^ 0x100}) {
    EXPECT_FALSE(accepted(rig, extended_frame(dronecan::make_message_can_id(16, type, 42)))) << type;
  }
  // Service frames, to other nodes and to ours (no service rule configured): never a message.
  for (uint8_t dest : {uint8_t{1}, kFcNodeId, uint8_t{11}, uint8_t{127}}) {
    EXPECT_FALSE(accepted(rig, extended_frame(dronecan::make_service_can_id(16, 1, true, dest, 42))));
  }
  // A service frame whose service type and destination bits happen to spell a wanted message type.
  const uint32_t lookalike = dronecan::make_message_can_id(16, 20653, 42) | (1u << 7);
  EXPECT_FALSE(accepted(rig, extended_frame(lookalike)));
  // Standard frames, even with the bits of a wanted extended ID's base.
  for (uint32_t id : {0x000u, 0x155u, 0x50Bu, 0x7FFu}) EXPECT_FALSE(accepted(rig, standard_frame(id)));
  // A remote frame of a wanted type.
  CanFrame remote = extended_frame(dronecan::make_message_can_id(16, 1034, 42));
  remote.rtr = true;
  EXPECT_FALSE(accepted(rig, remote));
  rig.expect_clean();
}

TEST(BxCanFilters, ServiceFramesToOurNodeOnly) {
  Rig<> rig;
  BxCanConfig c = fc_config();
  c.filters.service_node_id = kFcNodeId;
  ASSERT_EQ(InitResult::kOk, rig.can.init(c));
  for (bool request : {true, false}) {
    for (uint8_t service : {1, 11, 255}) {
      EXPECT_TRUE(accepted(rig, extended_frame(dronecan::make_service_can_id(30, service, request, kFcNodeId, 5))));
      EXPECT_FALSE(accepted(rig, extended_frame(dronecan::make_service_can_id(30, service, request, 11, 5))));
      EXPECT_FALSE(accepted(rig, extended_frame(dronecan::make_service_can_id(30, service, request, 0, 5))));
    }
  }
  EXPECT_TRUE(accepted(rig, extended_frame(dronecan::make_message_can_id(8, 20653, 3)))) << "messages still pass";
  rig.expect_clean();
}

TEST(BxCanFilters, TypesAlternateBetweenTheTwoFifos) {
  Rig<> rig;
  ASSERT_EQ(InitResult::kOk, rig.can.init(fc_config()));
  unsigned per_fifo[2] = {0, 0};
  for (size_t i = 0; i < std::size(kFcMessageTypes); ++i) {
    ASSERT_TRUE(accepted(rig, extended_frame(dronecan::make_message_can_id(16, kFcMessageTypes[i], 42))));
    EXPECT_EQ(i % 2, rig.model.last_delivery().fifo) << kFcMessageTypes[i];
    ++per_fifo[rig.model.last_delivery().fifo];
  }
  EXPECT_EQ(3u, per_fifo[0]);
  EXPECT_EQ(3u, per_fifo[1]);
}

TEST(BxCanFilters, AcceptAllTakesEveryKindOfFrameIntoBothFifos) {
  Rig<> rig;
  BxCanConfig c = fc_config();
  c.filters.accept_all = true;
  ASSERT_EQ(InitResult::kOk, rig.can.init(c));
  CanFrame remote = extended_frame(0x1234567);
  remote.rtr = true;
  CanFrame std_remote = standard_frame(0x123);
  std_remote.rtr = true;
  bool fifo_used[2] = {false, false};
  for (const CanFrame& f : {extended_frame(0x1234566), extended_frame(0x1234567), remote, standard_frame(0x7FF),
                            standard_frame(0), std_remote, extended_frame(dronecan::make_service_can_id(1, 2, true, 3, 4)),
                            extended_frame(0x1FFFFFFF), extended_frame(0)}) {
    EXPECT_TRUE(accepted(rig, f)) << std::hex << f.id;
    fifo_used[rig.model.last_delivery().fifo] = true;
  }
  EXPECT_TRUE(fifo_used[0] && fifo_used[1]);
  // One CAN ID always lands in the same FIFO (frames of a transfer stay in order).
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(accepted(rig, extended_frame(0x1234567)));
    EXPECT_EQ(1u, rig.model.last_delivery().fifo);
  }
  rig.expect_clean();
}

TEST(BxCanFilters, NoRulesMeansNothingIsReceived) {
  Rig<> rig;
  BxCanConfig c;
  ASSERT_EQ(InitResult::kOk, rig.can.init(c));
  EXPECT_EQ(0u, rig.model.peek(regs::kFa1r));
  EXPECT_FALSE(accepted(rig, extended_frame(dronecan::make_message_can_id(8, 20653, 3))));
}

TEST(BxCanFilterPlan, RegisterWordsForOneMessageTypeAndTheServiceRule) {
  // Message type 20653 (0x50AD): CAN ID bits 23..8, service bit 7 clear. In the 32-bit filter
  // layout the CAN ID sits at bits 31..3, IDE at 2, RTR at 1.
  const FilterBankSetting m = message_type_filter(20653);
  EXPECT_EQ((0x50ADu << 11) | 0x4u, m.fr1);
  EXPECT_EQ((0x00FFFF80u << 3) | 0x6u, m.fr2) << "type and service bit, IDE, RTR must match";
  const FilterBankSetting s = service_filter(kFcNodeId);
  EXPECT_EQ(((0x80u | (10u << 8)) << 3) | 0x4u, s.fr1);
  EXPECT_EQ((0x7F80u << 3) | 0x6u, s.fr2);
}

TEST(BxCanFilterPlan, CountsBanksAndRefusesTooMany) {
  AcceptanceFilters f;
  f.message_type_ids = kFcMessageTypes;
  f.message_type_id_count = 6;
  f.service_node_id = kFcNodeId;
  FilterPlanResult r = plan_filters(f, 14, 14);
  ASSERT_EQ(FilterPlanError::kNone, r.error);
  ASSERT_EQ(7u, r.plan.count);
  for (unsigned i = 0; i < 7; ++i) {
    EXPECT_EQ(14 + i, r.plan.banks[i].bank);
    EXPECT_EQ(i % 2, r.plan.banks[i].fifo);
  }
  EXPECT_EQ(FilterPlanError::kTooMany, plan_filters(f, 0, 6).error);
  EXPECT_EQ(FilterPlanError::kNone, plan_filters(f, 0, 7).error);
  f.accept_all = true;
  EXPECT_EQ(FilterPlanError::kTooMany, plan_filters(f, 0, 2).error);
  EXPECT_EQ(3u, plan_filters(f, 0, 3).plan.count);
  EXPECT_EQ(FilterPlanError::kInvalid, plan_filters(f, 20, 10).error) << "beyond bank 27";
}

}  // namespace
}  // namespace quv::hal::bxcan::testing
