// FcNode's services over the loopback bus: GetNodeInfo (its name, version and commit, the unique
// ID the board gave it, and the NodeStatus it would send now) and RestartNode (refused while armed
// or with a wrong magic number; accepted only disarmed, and then told to the board's loop). The
// responses' CAN IDs are worked out here from the spec's layout; their payloads decoded by the
// codec. The version is checked against the project's CMake version and `git rev-parse` run here.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "fc_test_support.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/fw/unique_id.hpp"

namespace quv::fwtest {
namespace {

using namespace quv::dronecan;
using fw::FlightMode;

// A service frame's 29-bit ID (spec ch. 4.1): priority 5 bits, service type 8, request 1,
// destination 7, service 1, source 7.
constexpr uint32_t response_can_id(uint8_t prio, uint8_t service, uint8_t dst, uint8_t src) {
  return uint32_t(prio) << 24 | uint32_t(service) << 16 | uint32_t(dst) << 8 | 1u << 7 | src;
}

// Whether this source tree is a git checkout (then the build knows its commit).
bool in_git_checkout() {
  const std::string cmd = std::string("git -C '") + QUV_SOURCE_DIR + "' rev-parse --git-dir >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

// Whether `hex8` names a commit of this repository. Not "is it HEAD": a commit made after the
// build configured leaves the reported one an older commit, which is still true.
bool is_a_commit_here(const std::string& hex8) {
  const std::string cmd =
      std::string("git -C '") + QUV_SOURCE_DIR + "' cat-file -e '" + hex8 + "^{commit}' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

GetNodeInfoResponse ask_node_info(Rig& rig, uint64_t t, uint8_t prio = 20) {
  const uint8_t tid = rig.request(GetNodeInfoRequest{}, kTool, prio);
  rig.poll(t);
  rig.collect_responses();
  GetNodeInfoResponse r;
  if (rig.responses.empty()) {
    ADD_FAILURE() << "no GetNodeInfo response";
    return r;
  }
  const LargeRxTransfer& got = rig.responses.back();
  EXPECT_EQ(got.transfer_id, tid) << "the request's transfer ID";
  EXPECT_EQ(got.priority, prio) << "the request's priority";
  EXPECT_TRUE(decode_transfer(got, r));
  return r;
}

// One period later: a navigation state stamped then, and the tick.
void nav_tick_next(Rig& rig, uint64_t& t) {
  t += kPeriodUs;
  rig.nav_tick(t, nav_msg(t));
}

RestartNodeResponse ask_restart(Rig& rig, uint64_t t, uint64_t magic = RestartNode::kMagicNumber) {
  RestartNodeRequest q;
  q.magic_number = magic;
  const size_t before = rig.responses.size();
  const uint8_t tid = rig.request(q);
  rig.poll(t);
  rig.collect_responses();
  RestartNodeResponse r;
  if (rig.responses.size() != before + 1) {
    ADD_FAILURE() << "no RestartNode response";
    return r;
  }
  EXPECT_EQ(rig.responses.back().transfer_id, tid);
  EXPECT_TRUE(decode_transfer(rig.responses.back(), r));
  return r;
}

TEST(FcNodeGetNodeInfo, NameVersionAndCommit) {
  Rig rig;
  rig.tick(kPeriodUs);
  const GetNodeInfoResponse r = ask_node_info(rig, kPeriodUs, 17);
  EXPECT_EQ(std::string(r.name, r.name_len), "org.quv.fc");
  EXPECT_EQ(r.software_version.major, QUV_PROJECT_VERSION_MAJOR);
  EXPECT_EQ(r.software_version.minor, QUV_PROJECT_VERSION_MINOR);
  if (!in_git_checkout()) {
    EXPECT_EQ(r.software_version.optional_field_flags, 0);
    EXPECT_EQ(r.software_version.vcs_commit, 0u);
  } else {
    EXPECT_EQ(r.software_version.optional_field_flags, SoftwareVersion::kOptionalFieldFlagVcsCommit);
    char hex8[16];
    std::snprintf(hex8, sizeof hex8, "%08x", unsigned(r.software_version.vcs_commit));
    EXPECT_TRUE(is_a_commit_here(hex8)) << hex8 << " is no commit of this repository";
  }
  EXPECT_EQ(r.hardware_version.certificate_len, 0);
  for (uint8_t b : r.hardware_version.unique_id) EXPECT_EQ(b, 0) << "no unique ID given: all zeros";
  ASSERT_FALSE(rig.response_frames.empty());
  for (const hal::CanFrame& f : rig.response_frames)
    EXPECT_EQ(f.id, response_can_id(17, 1, kTool, kFcNode)) << "to the tool, at the request's priority";
  EXPECT_EQ(rig.fc().counters().node_info_requests, 1u);
  EXPECT_EQ(rig.fc().counters().undecodable, 0u);
  EXPECT_EQ(rig.fc().counters().unexpected_type, 0u);
  EXPECT_EQ(rig.response_rx().total_rejected(), 0u);
}

TEST(FcNodeGetNodeInfo, TheUniqueIdTheBoardGave) {
  Rig rig;
  uint8_t uid[fw::kUniqueIdLen];
  for (size_t i = 0; i < fw::kUniqueIdLen; ++i) uid[i] = uint8_t(0xF0 ^ i * 17);
  rig.fc_mut().set_unique_id(uid);
  const GetNodeInfoResponse r = ask_node_info(rig, 0);
  for (size_t i = 0; i < fw::kUniqueIdLen; ++i) EXPECT_EQ(r.hardware_version.unique_id[i], uid[i]) << i;
}

TEST(FcNodeGetNodeInfo, StatusIsTheNodeStatusOfNow) {
  Rig rig;
  uint64_t t = 0;
  for (int i = 0; i < 250; ++i) nav_tick_next(rig, t);  // 2.5 s: uptime 2
  ASSERT_FALSE(rig.status.empty());
  // The NodeStatus the FC sends at t, from a tick's own status: one forced by a mode change.
  rig.send(arm_msg(dronecan::ArmCommand::kModeArmedHold), kCommander);
  t += kPeriodUs;
  rig.nav(t, nav_msg(t));
  rig.tick(t);
  const StatusRecord sent = rig.status.back();
  ASSERT_EQ(sent.t_us, t);
  ASSERT_EQ(sent.mode_at_tick, FlightMode::Hold);
  const GetNodeInfoResponse r = ask_node_info(rig, t);
  EXPECT_EQ(r.status.uptime_sec, sent.s.uptime_sec);
  EXPECT_EQ(r.status.health, sent.s.health);
  EXPECT_EQ(r.status.mode, sent.s.mode);
  EXPECT_EQ(r.status.sub_mode, sent.s.sub_mode);
  EXPECT_EQ(r.status.vendor_specific_status_code, sent.s.vssc);
  EXPECT_EQ(r.status.vendor_specific_status_code & 7u, unsigned(FlightMode::Hold));
  EXPECT_EQ(r.status.uptime_sec, 2u);
}

TEST(FcNodeGetNodeInfo, AnsweredBeforeTheFirstTickWithUptimeZero) {
  Rig rig;
  const GetNodeInfoResponse r = ask_node_info(rig, 5'000'000);
  EXPECT_EQ(r.status.uptime_sec, 0u);
  EXPECT_EQ(r.status.vendor_specific_status_code & 7u, unsigned(FlightMode::Disarmed));
}

TEST(FcNodeGetNodeInfo, RequestsToAnotherNodeAreNotAnswered) {
  Rig rig;
  rig.request(GetNodeInfoRequest{}, kTool, 20, /*server=*/kFcNode + 1);
  rig.poll(0);
  rig.collect_responses();
  EXPECT_TRUE(rig.response_frames.empty());
  EXPECT_EQ(rig.rx().count(RxReject::kServiceNotForUs), 1u);
  EXPECT_EQ(rig.fc().counters().node_info_requests, 0u);
}

TEST(FcNodeRestart, AcceptedWhenDisarmedWithTheMagicNumber) {
  Rig rig;
  rig.tick(kPeriodUs);
  EXPECT_FALSE(rig.fc().restart_requested());
  EXPECT_TRUE(ask_restart(rig, kPeriodUs).ok);
  EXPECT_TRUE(rig.fc().restart_requested());
  ASSERT_EQ(rig.response_frames.size(), 1u);
  EXPECT_EQ(rig.response_frames[0].id, response_can_id(20, 5, kTool, kFcNode));
  EXPECT_EQ(rig.response_frames[0].len, 2);
  EXPECT_EQ(rig.response_frames[0].data[0], 0x80) << "ok: the first bit on the wire";
  EXPECT_EQ(rig.fc().counters().restart_requests, 1u);
  EXPECT_EQ(rig.fc().counters().restarts_refused, 0u);
}

TEST(FcNodeRestart, AWrongMagicNumberIsRefused) {
  Rig rig;
  EXPECT_FALSE(ask_restart(rig, 0, RestartNode::kMagicNumber ^ 1).ok);
  EXPECT_FALSE(ask_restart(rig, 0, 0).ok);
  EXPECT_FALSE(rig.fc().restart_requested());
  EXPECT_EQ(rig.fc().counters().restart_requests, 2u);
  EXPECT_EQ(rig.fc().counters().restarts_refused, 2u);
  EXPECT_EQ(rig.response_frames[0].data[0], 0x00);
}

TEST(FcNodeRestart, RefusedWhileArmedAcceptedAfterTheDisarm) {
  Rig rig;
  uint64_t t = 0;
  nav_tick_next(rig, t);
  rig.send(arm_msg(dronecan::ArmCommand::kModeArmedHold), kCommander);
  nav_tick_next(rig, t);
  ASSERT_EQ(rig.ctl().mode(), FlightMode::Hold);
  EXPECT_FALSE(ask_restart(rig, t).ok);
  EXPECT_FALSE(rig.fc().restart_requested());
  EXPECT_EQ(rig.ctl().mode(), FlightMode::Hold) << "a refused restart leaves the flight alone";
  rig.tick(t);
  rig.send(arm_msg(dronecan::ArmCommand::kModeDisarmed), kCommander);
  nav_tick_next(rig, t);
  ASSERT_EQ(rig.ctl().mode(), FlightMode::Disarmed);
  EXPECT_TRUE(ask_restart(rig, t).ok);
  EXPECT_TRUE(rig.fc().restart_requested());
  EXPECT_EQ(rig.fc().counters().restarts_refused, 1u);
}

TEST(FcNodeRestart, RefusedInAFailsafe) {
  Rig rig;
  uint64_t t = 0;
  nav_tick_next(rig, t);
  rig.send(arm_msg(dronecan::ArmCommand::kModeArmedHold), kCommander);
  nav_tick_next(rig, t);
  t += 2 * kNavTimeoutUs;  // navigation stale: failsafe, still armed until a disarm
  rig.tick(t);
  ASSERT_EQ(rig.ctl().mode(), FlightMode::FailsafeNav);
  EXPECT_FALSE(ask_restart(rig, t).ok);
  EXPECT_FALSE(rig.fc().restart_requested());
}

// The known FNV-1a 64 vectors: the node ID is the first byte hashed.
TEST(UniqueId, FirstHalfIsFnv1aOfTheNodeIdThenTheText) {
  uint8_t a[fw::kUniqueIdLen], b[fw::kUniqueIdLen];
  fw::derive_unique_id("", 0, 'a', a);
  fw::derive_unique_id("oobar", 5, 'f', b);
  const uint64_t fnv_a = 0xAF63DC4C8601EC8Cull, fnv_foobar = 0x85944171F73967E8ull;
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(a[i], uint8_t(fnv_a >> (8 * i))) << i;
    EXPECT_EQ(b[i], uint8_t(fnv_foobar >> (8 * i))) << i;
  }
}

TEST(UniqueId, StableAndDistinctPerMachineAndNode) {
  const char id1[] = "4a1c0e6f9b2d4c7e8f00112233445566", id2[] = "4a1c0e6f9b2d4c7e8f00112233445567";
  uint8_t x[fw::kUniqueIdLen], y[fw::kUniqueIdLen], z[fw::kUniqueIdLen], w[fw::kUniqueIdLen];
  fw::derive_unique_id(id1, 32, 10, x);
  fw::derive_unique_id(id1, 32, 10, y);
  fw::derive_unique_id(id1, 32, 11, z);
  fw::derive_unique_id(id2, 32, 10, w);
  EXPECT_EQ(0, std::memcmp(x, y, 16));
  EXPECT_NE(0, std::memcmp(x, z, 16));
  EXPECT_NE(0, std::memcmp(x, w, 16));
  EXPECT_NE(0, std::memcmp(x, x + 8, 8)) << "two different halves";
}

// The bytes as the UID lies in memory (a word's least significant byte at its address), as a
// debugger's dump of 0x1FFF7A10 shows them, then four zeros.
TEST(UniqueId, TheMcuUidAsItLiesInMemory) {
  const uint32_t uid[3] = {0x33221100u, 0x77665544u, 0xBBAA9988u};
  uint8_t out[fw::kUniqueIdLen];
  std::memset(out, 0xEE, sizeof out);
  fw::unique_id_from_mcu_uid(uid, out);
  const uint8_t want[fw::kUniqueIdLen] = {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77,
                                          0x88, 0x99, 0xAA, 0xBB, 0, 0, 0, 0};
  EXPECT_EQ(0, std::memcmp(out, want, sizeof want));
}

}  // namespace
}  // namespace quv::fwtest
