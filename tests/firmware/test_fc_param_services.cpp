// FcNode's parameter services over the loopback bus, as a DroneCAN GUI tool uses them:
// uavcan.protocol.param.GetSet (read by name, list by index, set while disarmed only, the value
// that stands in every answer) and param.ExecuteOpcode (save and erase through the board's store,
// disarmed only). A parameter set changes what the flight controller does: a new navigation node
// is the one whose states are used.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "fc_test_support.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/fw/fc_params.hpp"

namespace quv::fwtest {
namespace {

using namespace quv::dronecan;
using fw::FlightMode;

ParamGetSetRequest named(const std::string& name) {
  ParamGetSetRequest q;
  q.name_len = uint8_t(name.size());
  std::memcpy(q.name, name.data(), name.size());
  return q;
}
ParamGetSetRequest set_real(const std::string& name, float x) {
  ParamGetSetRequest q = named(name);
  q.value.tag = ParamValue::Tag::kReal;
  q.value.real_value = x;
  return q;
}
ParamGetSetRequest set_integer(const std::string& name, int64_t x) {
  ParamGetSetRequest q = named(name);
  q.value.tag = ParamValue::Tag::kInteger;
  q.value.integer_value = x;
  return q;
}
std::string name_of(const ParamGetSetResponse& r) { return std::string(r.name, r.name_len); }

// Sends the request, polls, and decodes the one response; false (with a failure) if none came.
bool ask(Rig& rig, const ParamGetSetRequest& q, uint64_t t, ParamGetSetResponse& r) {
  const size_t before = rig.responses.size();
  const uint8_t tid = rig.request(q);
  rig.poll(t);
  rig.collect_responses();
  if (rig.responses.size() != before + 1) return false;
  EXPECT_EQ(rig.responses.back().transfer_id, tid);
  return decode_transfer(rig.responses.back(), r);
}
ParamGetSetResponse ask(Rig& rig, const ParamGetSetRequest& q, uint64_t t = 0) {
  ParamGetSetResponse r;
  EXPECT_TRUE(ask(rig, q, t, r)) << "no GetSet response";
  return r;
}

ParamExecuteOpcodeResponse ask_opcode(Rig& rig, uint8_t opcode, uint64_t t = 0) {
  ParamExecuteOpcodeRequest q;
  q.opcode = opcode;
  const size_t before = rig.responses.size();
  rig.request(q);
  rig.poll(t);
  rig.collect_responses();
  ParamExecuteOpcodeResponse r;
  if (rig.responses.size() != before + 1) {
    ADD_FAILURE() << "no ExecuteOpcode response";
    return r;
  }
  EXPECT_TRUE(decode_transfer(rig.responses.back(), r));
  return r;
}

void arm_hold(Rig& rig, uint64_t& t) {
  t += kPeriodUs;
  rig.nav_tick(t, nav_msg(t));
  rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  t += kPeriodUs;
  rig.nav_tick(t, nav_msg(t));
  ASSERT_EQ(rig.ctl().mode(), FlightMode::Hold);
}

TEST(FcNodeParams, ReadByNameWithDefaultAndBounds) {
  Rig rig;
  const ParamGetSetResponse r = ask(rig, named("controller.nitsmc.p.beta"));
  EXPECT_EQ(name_of(r), "controller.nitsmc.p.beta");
  ASSERT_EQ(r.value.tag, ParamValue::Tag::kReal);
  EXPECT_EQ(r.value.real_value, 30.0f);
  ASSERT_EQ(r.default_value.tag, ParamValue::Tag::kReal);
  EXPECT_EQ(r.default_value.real_value, 30.0f);
  ASSERT_EQ(r.min_value.tag, ParamNumericValue::Tag::kReal);
  EXPECT_EQ(r.min_value.real_value, 0.01f);
  EXPECT_EQ(r.max_value.real_value, 1000.0f);
  const ParamGetSetResponse n = ask(rig, named("fc.nodes.navigation"));
  ASSERT_EQ(n.value.tag, ParamValue::Tag::kInteger);
  EXPECT_EQ(n.value.integer_value, 20);
  EXPECT_EQ(n.max_value.integer_value, 127);
  EXPECT_EQ(rig.fc().counters().param_requests, 2u);
  EXPECT_EQ(rig.fc().counters().param_sets, 0u);
}

TEST(FcNodeParams, ListedByIndexInTheTablesOrderThenAnEmptyName) {
  Rig rig;
  for (size_t i = 0; i <= fw::fc_param_count(); ++i) {
    ParamGetSetRequest q;
    q.index = uint16_t(i);
    const ParamGetSetResponse r = ask(rig, q);
    if (i == fw::fc_param_count()) {
      EXPECT_EQ(r.name_len, 0) << "past the last: no such parameter";
      EXPECT_EQ(r.value.tag, ParamValue::Tag::kEmpty);
    } else {
      EXPECT_EQ(name_of(r), fw::fc_param_at(i)->name);
    }
  }
}

TEST(FcNodeParams, AnUnknownNameIsAnsweredEmptyAndSetsNothing) {
  Rig rig;
  const ParamGetSetResponse r = ask(rig, set_real("controller.outer.k9", 1.0f));
  EXPECT_EQ(r.name_len, 0);
  EXPECT_EQ(r.value.tag, ParamValue::Tag::kEmpty);
  // A name given wins over the index (the spec: the index is ignored if the name is nonempty).
  ParamGetSetRequest q = named("no.such");
  q.index = 0;
  EXPECT_EQ(ask(rig, q).name_len, 0);
}

TEST(FcNodeParams, SetWhileDisarmedIsTakenAndAnswered) {
  Rig rig;
  const ParamGetSetResponse r = ask(rig, set_real("controller.outer.k2", 1.5f));
  EXPECT_EQ(name_of(r), "controller.outer.k2");
  EXPECT_EQ(r.value.real_value, 1.5f);
  EXPECT_EQ(r.default_value.real_value, 3.0f) << "the default stays the build's";
  EXPECT_EQ(rig.fc().config().controller.outer.k2, 1.5f);
  EXPECT_EQ(rig.ctl().config().controller.outer.k2, 1.5f) << "the flight controller's copy too";
  EXPECT_EQ(ask(rig, named("controller.outer.k2")).value.real_value, 1.5f) << "read back";
  EXPECT_EQ(rig.fc().counters().param_sets, 1u);
  EXPECT_EQ(rig.fc().counters().param_sets_refused, 0u);
}

TEST(FcNodeParams, ABadValueIsAnsweredWithTheValueThatStands) {
  Rig rig;
  EXPECT_EQ(ask(rig, set_real("controller.outer.k2", 1000.0f)).value.real_value, 3.0f) << "out of range";
  EXPECT_EQ(ask(rig, set_real("controller.outer.k2", kNaN)).value.real_value, 3.0f);
  EXPECT_EQ(ask(rig, set_real("fc.nav_timeout_us", 5.0f)).value.integer_value, 100000) << "a real for an integer";
  EXPECT_EQ(rig.fc().config().controller.outer.k2, 3.0f);
  EXPECT_EQ(rig.fc().counters().param_sets, 3u);
  EXPECT_EQ(rig.fc().counters().param_sets_refused, 3u);
}

TEST(FcNodeParams, SetRefusedWhileArmedTakenAfterTheDisarm) {
  Rig rig;
  uint64_t t = 0;
  arm_hold(rig, t);
  EXPECT_EQ(ask(rig, set_real("controller.nitsmc.p.beta", 40.0f), t).value.real_value, 30.0f);
  EXPECT_EQ(rig.ctl().config().gains.ch[1].beta, 30.0f);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::Hold) << "a refused set leaves the flight alone";
  EXPECT_EQ(rig.fc().counters().param_sets_refused, 1u);
  rig.send(arm_msg(ArmCommand::kModeDisarmed), kCommander);
  t += kPeriodUs;
  rig.nav_tick(t, nav_msg(t));
  ASSERT_EQ(rig.ctl().mode(), FlightMode::Disarmed);
  EXPECT_EQ(ask(rig, set_real("controller.nitsmc.p.beta", 40.0f), t).value.real_value, 40.0f);
  EXPECT_EQ(rig.ctl().config().gains.ch[1].beta, 40.0f);
}

TEST(FcNodeParams, ANewNavigationNodeIsTheOneWhoseStatesAreUsed) {
  Rig rig;
  ASSERT_EQ(ask(rig, set_integer("fc.nodes.navigation", 21)).value.integer_value, 21);
  const uint32_t from_old_before = rig.ctl().counters().count(fw::Rejection::kNavFromUnknownNode);
  rig.send(nav_msg(kPeriodUs), kNavNode);  // 20, the default's
  rig.poll(kPeriodUs);
  EXPECT_EQ(rig.ctl().counters().count(fw::Rejection::kNavFromUnknownNode), from_old_before + 1);
  const uint32_t accepted = rig.ctl().counters().nav_accepted;
  rig.send(nav_msg(2 * kPeriodUs), 21);
  rig.poll(2 * kPeriodUs);
  EXPECT_EQ(rig.ctl().counters().nav_accepted, accepted + 1);
  EXPECT_TRUE(rig.ctl().nav_fresh(2 * kPeriodUs));
}

TEST(FcNodeParams, ARequestTooLongForTheReceiverGetsNoAnswer) {
  Rig rig;
  // 66 bytes of name: 2 + 4 + 66 = 72 bytes, beyond the 64 the flight controller buffers.
  ParamGetSetResponse r;
  EXPECT_FALSE(ask(rig, set_real(std::string(66, 'x'), 1.0f), 0, r));
  EXPECT_EQ(rig.fc().counters().param_requests, 0u);
  EXPECT_EQ(ask(rig, named("controller.outer.k1")).value.real_value, 4.0f) << "and the next one is answered";
}

class RecordingStore : public fw::ParamStore {
 public:
  bool save(const fw::FcConfig& cfg) override {
    saved.push_back(cfg);
    return save_ok;
  }
  bool erase() override {
    ++erases;
    return true;
  }
  std::vector<fw::FcConfig> saved;
  int erases = 0;
  bool save_ok = true;
};

TEST(FcNodeParams, SaveAndEraseGoToTheBoardsStore) {
  Rig rig;
  RecordingStore store;
  rig.fc_mut().set_param_store(&store);
  ask(rig, set_real("controller.outer.k3", 2.5f));
  EXPECT_TRUE(ask_opcode(rig, ParamExecuteOpcode::kOpcodeSave).ok);
  ASSERT_EQ(store.saved.size(), 1u);
  EXPECT_EQ(store.saved[0].controller.outer.k3, 2.5f) << "what is saved is what runs";
  EXPECT_TRUE(ask_opcode(rig, ParamExecuteOpcode::kOpcodeErase).ok);
  EXPECT_EQ(store.erases, 1);
  EXPECT_EQ(rig.fc().config().controller.outer.k3, 2.5f) << "erase leaves the running values";
  store.save_ok = false;
  EXPECT_FALSE(ask_opcode(rig, ParamExecuteOpcode::kOpcodeSave).ok) << "the store's failure is told";
  EXPECT_FALSE(ask_opcode(rig, 7).ok) << "an unknown opcode";
  EXPECT_EQ(rig.fc().counters().opcode_requests, 4u);
  EXPECT_EQ(rig.fc().counters().opcodes_refused, 2u);
}

TEST(FcNodeParams, SaveRefusedWhileArmedAndWithoutAStore) {
  Rig rig;
  EXPECT_FALSE(ask_opcode(rig, ParamExecuteOpcode::kOpcodeSave).ok) << "no store: nothing kept";
  RecordingStore store;
  rig.fc_mut().set_param_store(&store);
  uint64_t t = 0;
  arm_hold(rig, t);
  EXPECT_FALSE(ask_opcode(rig, ParamExecuteOpcode::kOpcodeSave, t).ok);
  EXPECT_FALSE(ask_opcode(rig, ParamExecuteOpcode::kOpcodeErase, t).ok);
  EXPECT_TRUE(store.saved.empty());
  EXPECT_EQ(store.erases, 0);
}

}  // namespace
}  // namespace quv::fwtest
