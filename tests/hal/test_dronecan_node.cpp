// DronecanNode and ToolDronecanNode on the in-process loopback bus: a server answering a client's
// requests (RestartNode in one frame, GetNodeInfo's multi-frame response into the tool's large
// receiver), the CAN IDs and tail bytes on the wire worked out by hand from the spec's layout
// (facts §1.3, §1.4), the client's transfer-ID counter per (service, server), and the refusals.
#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>
#include <vector>

#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/hal/dronecan_node.hpp"
#include "quv/hal/loopback_bus.hpp"
#include "quv/hal/transfer_id_table.hpp"

namespace quv::hal {
namespace {

using namespace quv::dronecan;

constexpr uint8_t kServer = 10, kTool = 100, kOtherServer = 11;
constexpr uint8_t kPrio = 24;

// A service frame's 29-bit ID (spec ch. 4.1): priority 5 bits, service type 8, request 1,
// destination 7, service 1, source 7.
constexpr uint32_t service_can_id(uint8_t prio, uint8_t service, bool request, uint8_t dst, uint8_t src) {
  return uint32_t(prio) << 24 | uint32_t(service) << 16 | uint32_t(request) << 15 | uint32_t(dst) << 8 | 1u << 7 | src;
}

std::vector<CanFrame> drain(LoopbackPort& p) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (p.receive(f)) out.push_back(f);
  return out;
}

struct Bus {
  LoopbackBus bus;
  LoopbackPort& server_port = bus.attach();
  LoopbackPort& tool_port = bus.attach();
  LoopbackPort& spy = bus.attach();
  DronecanNode server{server_port, kServer};
  ToolDronecanNode tool{tool_port, kTool};
};

TEST(TransferIdTable, CountsEachKeyFromZeroModulo32) {
  TransferIdTable<3> t;
  uint8_t id = 99;
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(t.take(7, id));
    EXPECT_EQ(id, i % 32);
  }
  ASSERT_TRUE(t.take(service_request_key(1, 7), id));
  EXPECT_EQ(id, 0) << "another key starts at 0";
  ASSERT_TRUE(t.take(8, id));
  EXPECT_EQ(t.size(), 3u);
  id = 99;
  EXPECT_FALSE(t.take(9, id)) << "full";
  EXPECT_EQ(id, 99);
  ASSERT_TRUE(t.take(7, id));
  EXPECT_EQ(id, 40 % 32) << "known keys still count when full";
}

TEST(TransferIdTable, NewKeysStartWhereToldOldKeysCountOn) {
  TransferIdTable<4> t;
  uint8_t id = 0;
  ASSERT_TRUE(t.take(1, id));
  EXPECT_EQ(id, 0);
  t.start_new_keys_at(37);  // mod 32: 5
  ASSERT_TRUE(t.take(1, id));
  EXPECT_EQ(id, 1) << "a key already counting goes on";
  ASSERT_TRUE(t.take(2, id));
  EXPECT_EQ(id, 5);
  ASSERT_TRUE(t.take(2, id));
  EXPECT_EQ(id, 6);
}

// A node told to start its transfer IDs at 9 sends its first message with transfer ID 9 (the
// tail byte's low 5 bits; a single frame: SOT and EOT set, toggle 0).
TEST(DronecanNode, TransferIdsStartWhereTold) {
  Bus b;
  b.tool.start_transfer_ids_at(9);
  ASSERT_TRUE(b.tool.publish(NodeStatus{}, kPrio));
  hal::CanFrame f;
  ASSERT_TRUE(b.spy.receive(f));
  EXPECT_EQ(f.data[f.len - 1], 0xC0 | 9);
  ASSERT_TRUE(b.tool.publish(NodeStatus{}, kPrio));
  ASSERT_TRUE(b.spy.receive(f));
  EXPECT_EQ(f.data[f.len - 1], 0xC0 | 10);
}

TEST(TransferIdTable, RequestKeysSeparateServiceAndServer) {
  EXPECT_EQ(service_request_key(1, 10), 0x010A);
  EXPECT_EQ(service_request_key(5, 127), 0x057F);
  EXPECT_NE(service_request_key(1, 10), service_request_key(10, 1));
  static_assert(std::is_empty_v<TransferIdTable<0>>, "a node without request counters pays nothing for them");
}

TEST(DronecanNode, ServicesAreOffUntilServed) {
  Bus b;
  EXPECT_EQ(b.server.service_node_id(), 0);
  EXPECT_TRUE(b.server.subscribe<NodeStatus>());
  EXPECT_EQ(b.server.service_node_id(), 0) << "messages alone leave services off";
  ASSERT_TRUE(b.tool.request(RestartNodeRequest{}, kServer, kPrio));
  DronecanNode::Transfer t;
  EXPECT_FALSE(b.server.next_transfer(1000, t));
  EXPECT_EQ(b.server.rx_stats().count(RxReject::kServiceFrame), 1u);
  EXPECT_TRUE(b.server.serve<RestartNodeRequest>());
  EXPECT_EQ(b.server.service_node_id(), kServer);
  EXPECT_FALSE(b.server.serve<RestartNodeRequest>()) << "registered twice";
}

TEST(DronecanNode, NodeIdZeroCannotServe) {
  LoopbackBus bus;
  DronecanNode anonymous(bus.attach(), 0);
  EXPECT_FALSE(anonymous.serve<RestartNodeRequest>());
  EXPECT_FALSE(anonymous.accept_responses<RestartNodeResponse>());
  EXPECT_EQ(anonymous.service_node_id(), 0);
}

TEST(DronecanNode, RespondsToTheRequestsSourceWithItsTransferIdAndPriority) {
  Bus b;
  ASSERT_TRUE(b.server.serve<RestartNodeRequest>());
  ASSERT_TRUE(b.tool.accept_responses<RestartNodeResponse>());
  uint8_t tid = 99;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(b.tool.request(RestartNodeRequest{}, kServer, kPrio, &tid));
  EXPECT_EQ(tid, 2) << "the third request to this server";
  std::vector<CanFrame> wire = drain(b.spy);
  ASSERT_EQ(wire.size(), 3u);
  EXPECT_EQ(wire[2].id, service_can_id(kPrio, 5, true, kServer, kTool));
  EXPECT_EQ(wire[2].len, 6) << "40-bit magic number and the tail byte";
  EXPECT_EQ(wire[2].data[5], 0xC0 | 2) << "single frame, TID 2";

  DronecanNode::Transfer req;
  std::vector<uint8_t> tids;
  while (b.server.next_transfer(2000, req)) {
    EXPECT_EQ(req.kind, TransferKind::kServiceRequest);
    EXPECT_EQ(req.source_node_id, kTool);
    EXPECT_EQ(req.priority, kPrio);
    RestartNodeRequest q;
    ASSERT_TRUE(decode_transfer(req, q));
    EXPECT_TRUE(q.has_magic_number());
    RestartNodeResponse resp;
    resp.ok = req.transfer_id == 1;
    ASSERT_TRUE(b.server.respond(resp, req));
    tids.push_back(req.transfer_id);
  }
  EXPECT_EQ(tids, (std::vector<uint8_t>{0, 1, 2}));
  wire = drain(b.spy);
  ASSERT_EQ(wire.size(), 3u);
  for (uint8_t i = 0; i < 3; ++i) {
    EXPECT_EQ(wire[i].id, service_can_id(kPrio, 5, false, kTool, kServer)) << "to the client, response bit clear";
    ASSERT_EQ(wire[i].len, 2);
    EXPECT_EQ(wire[i].data[0], i == 1 ? 0x80 : 0x00) << "bool ok: the first bit on the wire, bit 7 of byte 0";
    EXPECT_EQ(wire[i].data[1], 0xC0 | i);
  }

  ToolDronecanNode::Transfer resp;
  int n = 0;
  while (b.tool.next_transfer(3000, resp)) {
    EXPECT_EQ(resp.kind, TransferKind::kServiceResponse);
    EXPECT_EQ(resp.source_node_id, kServer);
    EXPECT_EQ(resp.transfer_id, n);
    RestartNodeResponse r;
    ASSERT_TRUE(decode_transfer(resp, r));
    EXPECT_EQ(r.ok, n == 1);
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(b.server.tx_failures(), 0u);
  EXPECT_EQ(b.tool.tx_failures(), 0u);
}

TEST(DronecanNode, GetNodeInfoResponseReachesTheToolInManyFrames) {
  Bus b;
  ASSERT_TRUE(b.server.serve<GetNodeInfoRequest>());
  ASSERT_TRUE(b.tool.accept_responses<GetNodeInfoResponse>());
  ASSERT_TRUE(b.tool.request(GetNodeInfoRequest{}, kServer, kPrio));
  const std::vector<CanFrame> request_wire = drain(b.spy);
  ASSERT_EQ(request_wire.size(), 1u);
  EXPECT_EQ(request_wire[0].len, 1) << "an empty request: the tail byte only";
  DronecanNode::Transfer req;
  ASSERT_TRUE(b.server.next_transfer(1000, req));

  GetNodeInfoResponse info;
  info.status.uptime_sec = 1234;
  info.software_version.major = 3;
  info.software_version.vcs_commit = 0xDEADBEEF;
  for (uint8_t i = 0; i < 16; ++i) info.hardware_version.unique_id[i] = uint8_t(0xA0 + i);
  const char name[] = "org.quv.test.a.long.enough.name";
  info.name_len = sizeof name - 1;
  std::memcpy(info.name, name, info.name_len);
  ASSERT_TRUE(b.server.respond(info, req));
  // 7 (status) + 15 (software) + 19 (hardware, no certificate) + the name; +2 CRC; 7 a frame.
  const size_t payload = 7 + 15 + 19 + info.name_len;
  EXPECT_EQ(drain(b.spy).size(), (payload + 2 + 6) / 7);

  ToolDronecanNode::Transfer resp;
  ASSERT_TRUE(b.tool.next_transfer(2000, resp));
  EXPECT_EQ(resp.payload_len, payload);
  GetNodeInfoResponse got;
  ASSERT_TRUE(decode_transfer(resp, got));
  EXPECT_EQ(got.status.uptime_sec, 1234u);
  EXPECT_EQ(got.software_version.vcs_commit, 0xDEADBEEFu);
  EXPECT_EQ(0, std::memcmp(got.hardware_version.unique_id, info.hardware_version.unique_id, 16));
  EXPECT_EQ(std::string(got.name, got.name_len), name);
}

TEST(DronecanNode, ResponseToAnotherServicesRequestIsRefused) {
  Bus b;
  ASSERT_TRUE(b.server.serve<GetNodeInfoRequest>());
  ASSERT_TRUE(b.tool.request(GetNodeInfoRequest{}, kServer, kPrio));
  DronecanNode::Transfer req;
  ASSERT_TRUE(b.server.next_transfer(1000, req));
  drain(b.spy);
  EXPECT_FALSE(b.server.respond(RestartNodeResponse{}, req));
  EXPECT_EQ(b.server.tx_failures(), 1u);
  EXPECT_TRUE(drain(b.spy).empty());
}

TEST(DronecanNode, RequestsForAnotherNodeAreNotDelivered) {
  Bus b;
  ASSERT_TRUE(b.server.serve<RestartNodeRequest>());
  ASSERT_TRUE(b.tool.request(RestartNodeRequest{}, kOtherServer, kPrio));
  DronecanNode::Transfer req;
  EXPECT_FALSE(b.server.next_transfer(1000, req));
  EXPECT_EQ(b.server.rx_stats().count(RxReject::kServiceNotForUs), 1u);
}

TEST(ToolDronecanNode, TransferIdsCountPerServiceAndServer) {
  Bus b;
  uint8_t tid = 99;
  ASSERT_TRUE(b.tool.request(GetNodeInfoRequest{}, kServer, kPrio, &tid));
  ASSERT_TRUE(b.tool.request(GetNodeInfoRequest{}, kServer, kPrio, &tid));
  EXPECT_EQ(tid, 1);
  ASSERT_TRUE(b.tool.request(GetNodeInfoRequest{}, kOtherServer, kPrio, &tid));
  EXPECT_EQ(tid, 0) << "another server";
  ASSERT_TRUE(b.tool.request(RestartNodeRequest{}, kServer, kPrio, &tid));
  EXPECT_EQ(tid, 0) << "another service";
  ASSERT_TRUE(b.tool.publish(NodeStatus{}, kPrio));
  const std::vector<CanFrame> wire = drain(b.spy);
  ASSERT_EQ(wire.size(), 5u);
  const uint8_t want_tid[5] = {0, 1, 0, 0, 0};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(wire[i].data[wire[i].len - 1] & 31, want_tid[i]) << i;
  EXPECT_EQ(wire[3].id, service_can_id(kPrio, 5, true, kServer, kTool));
}

TEST(ToolDronecanNode, MoreServersThanCountersIsAFailure) {
  LoopbackBus bus;
  ToolDronecanNode tool(bus.attach(), kTool);
  bus.attach();  // somebody to hear it
  for (uint8_t dst = 1; dst <= 127; ++dst) ASSERT_TRUE(tool.request(GetNodeInfoRequest{}, dst, kPrio)) << int(dst);
  ASSERT_TRUE(tool.request(RestartNodeRequest{}, 1, kPrio)) << "the 128th pair";
  EXPECT_FALSE(tool.request(RestartNodeRequest{}, 2, kPrio));
  EXPECT_EQ(tool.tx_failures(), 1u);
  EXPECT_TRUE(tool.request(GetNodeInfoRequest{}, 5, kPrio)) << "a known pair still works";
}

}  // namespace
}  // namespace quv::hal
