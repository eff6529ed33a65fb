// Service transfers end to end: the CAN IDs, frames and CRC the transmitter makes for requests and
// responses, checked against values worked out here; a receiver with a node ID taking them back
// frame by frame (single- and multi-frame, the large receiver for GetNodeInfo's 376-byte
// response); what it rejects (frames for another node, no node ID, unknown services); a server
// answering a client; and message reception beside it as before.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "dronecan_test_util.hpp"
#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/crc.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/dronecan/services/service_helpers.hpp"
#include "quv/dronecan/transmit.hpp"

namespace quv::dronecan {
namespace {

using test::to_can_frame;

constexpr std::uint8_t kClient = 10, kServer = 20, kOther = 21;
constexpr std::uint64_t kT0 = 10'000'000;

// The transfer CRC the long way: CRC-16-CCITT-FALSE bit by bit over the signature's eight bytes,
// least significant first, then the payload (facts §1.5).
std::uint16_t crc_by_hand(std::uint64_t signature, const std::vector<std::uint8_t>& payload) {
  std::uint16_t crc = 0xFFFF;
  auto add = [&crc](std::uint8_t b) {
    crc = static_cast<std::uint16_t>(crc ^ (b << 8));
    for (int i = 0; i < 8; ++i) crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
  };
  for (int i = 0; i < 8; ++i) add(static_cast<std::uint8_t>(signature >> (8 * i)));
  for (std::uint8_t b : payload) add(b);
  return crc;
}

template <class T> std::vector<std::uint8_t> payload_of(const T& msg) {
  std::vector<std::uint8_t> p(payload_buffer_len<T>);
  std::size_t len = 0;
  EXPECT_TRUE(encode(msg, p.data(), T::kMaxPayloadLen, len));
  p.resize(len);
  return p;
}

template <class T>
std::vector<hal::CanFrame> service_frames(const T& msg, std::uint8_t prio, std::uint8_t src, std::uint8_t dst,
                                          std::uint8_t tid) {
  std::vector<hal::CanFrame> out(frame_count_for_payload(T::kMaxPayloadLen));
  const TxResult r = make_service_frames(msg, prio, src, dst, tid, out.data(), out.size());
  EXPECT_TRUE(r.ok());
  out.resize(r.frame_count);
  return out;
}

// Feeds all frames; true if the last completed the transfer and all before it were accepted.
template <class Rx>
bool feed_all(Rx& rx, const std::vector<hal::CanFrame>& frames, typename Rx::Transfer& out, std::uint64_t t = kT0) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const RxResult r = rx.on_frame(frames[i], t + i * 10, out);
    const RxStatus want = i + 1 == frames.size() ? RxStatus::kTransferComplete : RxStatus::kAccepted;
    if (r.status != want) {
      ADD_FAILURE() << "frame " << i << " of " << frames.size() << ": "
                    << (r.status == RxStatus::kRejected ? rx_reject_name(r.reason) : "wrong status");
      return false;
    }
  }
  return true;
}

ParamGetSetRequest get_set_request(const std::string& name) {
  ParamGetSetRequest q;
  q.index = 3;
  q.value.tag = ParamValue::Tag::kReal;
  q.value.real_value = 0.5f;
  std::memcpy(q.name, name.data(), name.size());
  q.name_len = static_cast<std::uint8_t>(name.size());
  return q;
}

// ---- keys and kinds --------------------------------------------------------------------------------

TEST(DroneCanServiceKeys, RegistrationAndFrameKeysAgree) {
  EXPECT_FALSE(is_service(TransferKind::kMessage));
  EXPECT_FALSE(is_service(TransferKind::kAnonymousMessage));
  EXPECT_TRUE(is_service(TransferKind::kServiceRequest));
  EXPECT_TRUE(is_service(TransferKind::kServiceResponse));
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const std::uint32_t id = rng() & 0x1FFFFFFFu;
    const CanIdFields f = parse_can_id(id);
    if (f.kind == TransferKind::kAnonymousMessage) continue;
    ASSERT_EQ(frame_data_type_key(id), data_type_key(f.kind, f.data_type_id)) << std::hex << id;
    ASSERT_EQ(transfer_descriptor_key(id), id & 0x00FFFFFFu);
    ASSERT_NE(transfer_descriptor_key(id), 0u);
  }
  // The same numbers as a message, a request and a response: three types, three descriptors.
  const std::uint32_t m = make_message_can_id(16, 11, 5), q = make_service_can_id(16, 11, true, 6, 5),
                      s = make_service_can_id(16, 11, false, 6, 5);
  EXPECT_NE(frame_data_type_key(m), frame_data_type_key(q));
  EXPECT_NE(frame_data_type_key(q), frame_data_type_key(s));
  EXPECT_NE(transfer_descriptor_key(q), transfer_descriptor_key(s));
  // The priority is not part of either; the destination is part of the descriptor only.
  EXPECT_EQ(transfer_descriptor_key(q), transfer_descriptor_key(make_service_can_id(30, 11, true, 6, 5)));
  EXPECT_NE(transfer_descriptor_key(q), transfer_descriptor_key(make_service_can_id(16, 11, true, 7, 5)));
  EXPECT_EQ(frame_data_type_key(q), frame_data_type_key(make_service_can_id(16, 11, true, 7, 9)));
  static_assert(kind_of<RestartNodeRequest> == TransferKind::kServiceRequest);
  static_assert(kind_of<RestartNodeResponse> == TransferKind::kServiceResponse);
  static_assert(kind_of<EscStatus> == TransferKind::kMessage);
  static_assert(payload_buffer_len<GetNodeInfoRequest> == 1 && payload_buffer_len<EscStatus> == 14);
}

// ---- transmit ------------------------------------------------------------------------------------

TEST(DroneCanServiceTransmit, RestartNodeRequestIsOneFrame) {
  const auto f = service_frames(RestartNodeRequest{}, 20, kClient, kServer, 3);
  ASSERT_EQ(f.size(), 1u);
  // prio 20, service 5, request, to 20, service bit, from 10.
  EXPECT_EQ(f[0].id, (20u << 24) | (5u << 16) | (1u << 15) | (20u << 8) | (1u << 7) | 10u);
  EXPECT_TRUE(f[0].extended);
  const std::uint8_t want[6] = {0x1E, 0x1B, 0x55, 0xCE, 0xAC, 0xC3};  // the magic number, tail SOT|EOT|tid 3
  ASSERT_EQ(f[0].len, 6);
  EXPECT_EQ(std::memcmp(f[0].data, want, 6), 0) << test::hex(f[0].data, f[0].len);
  // GetNodeInfo's request: nothing but the tail byte.
  const auto g = service_frames(GetNodeInfoRequest{}, 30, kClient, kServer, 31);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].len, 1);
  EXPECT_EQ(g[0].data[0], 0xDF);
  EXPECT_EQ(parse_can_id(g[0].id).data_type_id, GetNodeInfo::kServiceTypeId);
}

TEST(DroneCanServiceTransmit, GetSetRequestWithALongNameIsMultiFrame) {
  const ParamGetSetRequest q = get_set_request("uavcan.pubp-uavcan.protocol.NodeStatus.with.a.long.suffix.x");
  const std::vector<std::uint8_t> payload = payload_of(q);
  ASSERT_EQ(payload.size(), 2u + 4u + q.name_len);
  const auto f = service_frames(q, 24, kClient, kServer, 9);
  ASSERT_EQ(f.size(), (payload.size() + 2 + 6) / 7);
  // The frames' data: the CRC low byte first, then the payload, seven bytes and a tail per frame.
  const std::uint16_t crc = crc_by_hand(ParamGetSet::kSignature, payload);
  std::vector<std::uint8_t> stream = {static_cast<std::uint8_t>(crc & 0xFF), static_cast<std::uint8_t>(crc >> 8)};
  stream.insert(stream.end(), payload.begin(), payload.end());
  std::size_t pos = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].id, make_service_can_id(24, 11, true, kServer, kClient));
    const std::size_t n = std::min<std::size_t>(7, stream.size() - pos);
    ASSERT_EQ(f[i].len, n + 1);
    EXPECT_EQ(std::memcmp(f[i].data, stream.data() + pos, n), 0) << "frame " << i;
    pos += n;
    const std::uint8_t tail = f[i].data[n];
    EXPECT_EQ((tail & 0x80) != 0, i == 0);
    EXPECT_EQ((tail & 0x40) != 0, i + 1 == f.size());
    EXPECT_EQ((tail & 0x20) != 0, i % 2 == 1);
    EXPECT_EQ(tail & 0x1F, 9);
  }
  EXPECT_EQ(pos, stream.size());
}

TEST(DroneCanServiceTransmit, ResponseAndRefusals) {
  TxTransfer t;
  const std::uint8_t one[1] = {0x80};
  t.kind = TransferKind::kServiceResponse;
  t.data_type_id = RestartNode::kServiceTypeId;
  t.source_node_id = kServer;
  t.destination_node_id = kClient;
  t.transfer_id = 7;
  t.priority = 5;
  t.payload = one;
  t.payload_len = 1;
  hal::CanFrame f[2];
  TxResult r = make_transfer_frames(t, f, 2);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.frame_count, 1u);
  EXPECT_EQ(f[0].id, (5u << 24) | (5u << 16) | (10u << 8) | (1u << 7) | 20u);  // request bit clear
  EXPECT_EQ(f[0].data[1], 0xC7);
  // Refusals, each leaving the output alone.
  const auto refused = [&](TxTransfer bad, TxError why) {
    hal::CanFrame g[2];
    g[0].id = 0x123;
    const TxResult rr = make_transfer_frames(bad, g, 2);
    EXPECT_EQ(rr.error, why);
    EXPECT_EQ(rr.frame_count, 0u);
    EXPECT_EQ(g[0].id, 0x123u);
    EXPECT_EQ(TransferFrames(bad).count(), 0u);
  };
  TxTransfer bad = t;
  bad.data_type_id = 256;
  refused(bad, TxError::kBadServiceTypeId);
  bad = t;
  bad.destination_node_id = 0;
  refused(bad, TxError::kBadDestinationNode);
  bad.destination_node_id = 128;
  refused(bad, TxError::kBadDestinationNode);
  bad = t;
  bad.kind = TransferKind::kAnonymousMessage;
  refused(bad, TxError::kUnsupportedKind);
  bad = t;
  bad.source_node_id = 0;  // the sender's checks come first, as for a message
  refused(bad, TxError::kBadSourceNode);
  // A message ignores the destination; make_message_frames is make_transfer_frames.
  TxTransfer m = t;
  m.kind = TransferKind::kMessage;
  m.data_type_id = 1030;
  ASSERT_TRUE(make_message_frames(m, f, 2).ok());
  EXPECT_EQ(f[0].id, make_message_can_id(5, 1030, kServer));
  EXPECT_EQ(MessageTransfer{}.kind, TransferKind::kMessage);
  EXPECT_EQ(TxTransfer{}.priority, kPriorityMedium);
}

// ---- receive -------------------------------------------------------------------------------------

class DroneCanServiceReceive : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(server.register_type(registration_of<RestartNodeRequest>()));
    ASSERT_TRUE(server.register_type(registration_of<GetNodeInfoRequest>()));
    ASSERT_TRUE(server.register_type(registration_capped<ParamGetSetRequest>(kMaxPayloadBytes)));
    ASSERT_TRUE(server.register_type(registration_of<EscStatus>()));
    ASSERT_TRUE(server.register_type(registration_of<NavigationState>()));
  }
  void expect_rejected(const hal::CanFrame& f, RxReject why) {
    const std::uint32_t before = server.stats().count(why);
    const RxResult r = server.on_frame(f, kT0, out);
    EXPECT_EQ(r.status, RxStatus::kRejected);
    EXPECT_EQ(r.reason, why) << rx_reject_name(r.reason) << " instead of " << rx_reject_name(why);
    EXPECT_EQ(server.stats().count(why), before + 1);
  }
  Receiver server{kServer};
  RxTransfer out;
};

TEST_F(DroneCanServiceReceive, SingleFrameRequest) {
  EXPECT_EQ(server.local_node_id(), kServer);
  const auto f = service_frames(RestartNodeRequest{}, 20, kClient, kServer, 3);
  ASSERT_TRUE(feed_all(server, f, out));
  EXPECT_TRUE(out.is_service());
  EXPECT_EQ(out.kind, TransferKind::kServiceRequest);
  EXPECT_EQ(out.data_type_id, RestartNode::kServiceTypeId);
  EXPECT_EQ(out.source_node_id, kClient);
  EXPECT_EQ(out.transfer_id, 3);
  EXPECT_EQ(out.priority, 20);
  EXPECT_EQ(out.timestamp_us, kT0);
  RestartNodeRequest q;
  q.magic_number = 0;
  ASSERT_TRUE(decode_transfer(out, q));
  EXPECT_TRUE(q.has_magic_number());
  RestartNodeResponse wrong_direction;
  EXPECT_FALSE(decode_transfer(out, wrong_direction));
  // GetNodeInfo's request is a single frame of only the tail byte.
  ASSERT_TRUE(feed_all(server, service_frames(GetNodeInfoRequest{}, 30, kClient, kServer, 0), out));
  EXPECT_EQ(out.payload_len, 0);
  GetNodeInfoRequest g;
  EXPECT_TRUE(decode_transfer(out, g));
  EXPECT_EQ(server.stats().total_rejected(), 0u);
}

TEST_F(DroneCanServiceReceive, MultiFrameRequestOnTheSmallReceiver) {
  const ParamGetSetRequest q = get_set_request(std::string(52, 'p'));  // 58 bytes: fits 64
  const auto f = service_frames(q, 24, kClient, kServer, 30);
  ASSERT_EQ(f.size(), 9u);
  ASSERT_TRUE(feed_all(server, f, out));
  ParamGetSetRequest back;
  ASSERT_TRUE(decode_transfer(out, back));
  EXPECT_EQ(back.index, 3);
  EXPECT_EQ(back.value.real_value, 0.5f);
  EXPECT_EQ(std::string(back.name, back.name_len), std::string(52, 'p'));
  EXPECT_EQ(out.transfer_id, 30);
  // A longer name than the capped registration takes: dropped as an overflow, nothing delivered.
  const auto big = service_frames(get_set_request(std::string(92, 'p')), 24, kClient, kServer, 31);
  RxResult r;
  for (const hal::CanFrame& fr : big) {
    r = server.on_frame(fr, kT0 + 1000, out);
    if (r.status == RxStatus::kRejected) break;
  }
  EXPECT_EQ(r.reason, RxReject::kPayloadOverflow);
}

TEST_F(DroneCanServiceReceive, WhatIsRejected) {
  hal::CanFrame f = service_frames(RestartNodeRequest{}, 20, kClient, kServer, 3)[0];
  // Another node's request, and a response between two other nodes: not ours, not an error.
  f.id = make_service_can_id(20, 5, true, kOther, kClient);
  expect_rejected(f, RxReject::kServiceNotForUs);
  f.id = make_service_can_id(20, 5, false, kClient, kOther);
  expect_rejected(f, RxReject::kServiceNotForUs);
  EXPECT_EQ(server.stats().count(RxReject::kServiceNotForUs), 2u);
  EXPECT_EQ(server.stats().total_rejected(), 0u);
  // To us, but a service we do not serve, or the response direction we did not register.
  f.id = make_service_can_id(20, 10, true, kServer, kClient);
  expect_rejected(f, RxReject::kUnknownDataType);
  f.id = make_service_can_id(20, 5, false, kServer, kClient);
  expect_rejected(f, RxReject::kUnknownDataType);
  // Services have no anonymous form.
  f.id = make_service_can_id(20, 5, true, kServer, 0);
  expect_rejected(f, RxReject::kAnonymousFrame);
  EXPECT_EQ(server.stats().total_rejected(), 3u);  // the two not for us are not counted there
  EXPECT_EQ(server.slots_in_use(), 0u);
}

TEST_F(DroneCanServiceReceive, NoNodeIdRejectsEveryServiceFrameAsBefore) {
  Receiver none;  // the default: node ID 0
  ASSERT_TRUE(none.register_type(registration_of<RestartNodeRequest>()));
  EXPECT_EQ(none.local_node_id(), 0);
  RxTransfer t;
  hal::CanFrame f = service_frames(RestartNodeRequest{}, 20, kClient, kServer, 3)[0];
  for (std::uint8_t dst : {std::uint8_t{0}, kServer, std::uint8_t{127}}) {
    f.id = make_service_can_id(20, 5, true, dst, kClient);
    EXPECT_EQ(none.on_frame(f, kT0, t).reason, RxReject::kServiceFrame);
  }
  EXPECT_EQ(none.stats().count(RxReject::kServiceFrame), 3u);
  // Turning services on and off again; an ID beyond 127 turns them off.
  f.id = make_service_can_id(20, 5, true, kServer, kClient);
  EXPECT_TRUE(none.set_local_node_id(kServer));
  EXPECT_EQ(none.on_frame(f, kT0, t).status, RxStatus::kTransferComplete);
  EXPECT_FALSE(none.set_local_node_id(128));
  EXPECT_EQ(none.local_node_id(), 0);
  EXPECT_EQ(none.on_frame(f, kT0 + 10, t).reason, RxReject::kServiceFrame);
  EXPECT_TRUE(Receiver(kServer).local_node_id() == kServer);
  EXPECT_EQ(Receiver(200).local_node_id(), 0);
}

TEST_F(DroneCanServiceReceive, RegistrationRules) {
  Receiver r(kServer);
  // One ID, three types: a message, a service's requests, its responses.
  EXPECT_TRUE(r.register_type({11, 0x1111, 8, TransferKind::kMessage}));
  EXPECT_TRUE(r.register_type({11, ParamGetSet::kSignature, 64, TransferKind::kServiceRequest}));
  EXPECT_TRUE(r.register_type({11, ParamGetSet::kSignature, 64, TransferKind::kServiceResponse}));
  EXPECT_FALSE(r.register_type({11, ParamGetSet::kSignature, 64, TransferKind::kServiceRequest}));  // twice
  EXPECT_FALSE(r.register_type({256, 0, 8, TransferKind::kServiceRequest}));   // 8-bit service IDs
  EXPECT_TRUE(r.register_type({256, 0, 8, TransferKind::kMessage}));           // a message may be 256
  EXPECT_FALSE(r.register_type({1, 0, 8, TransferKind::kAnonymousMessage}));   // not received
  EXPECT_FALSE(r.register_type({12, 0, kMaxPayloadBytes + 1, TransferKind::kServiceRequest}));
  EXPECT_EQ(r.registered_types(), 4u);
  // The capacities: 64 for Receiver, 400 for LargeReceiver.
  static_assert(Receiver::kPayloadCapacity == 64 && LargeReceiver::kPayloadCapacity == 400);
  LargeReceiver large;
  EXPECT_TRUE(large.register_type({1, 0, 400, TransferKind::kServiceResponse}));
  EXPECT_FALSE(large.register_type({2, 0, 401, TransferKind::kServiceResponse}));
  EXPECT_FALSE(r.register_type({GetNodeInfo::kServiceTypeId, GetNodeInfo::kSignature,
                                static_cast<std::uint16_t>(GetNodeInfoResponse::kMaxPayloadLen),
                                TransferKind::kServiceResponse}));
  // registration_capped keeps the type and lowers only the length; registration_of says it all.
  constexpr DataTypeRegistration capped = registration_capped<ParamGetSetRequest>(64);
  static_assert(capped.max_payload_len == 64 && capped.kind == TransferKind::kServiceRequest && capped.data_type_id == 11);
  static_assert(registration_capped<RestartNodeRequest>(64).max_payload_len == 5);
  constexpr DataTypeRegistration full = registration_of<GetNodeInfoResponse, LargeReceiver>();
  static_assert(full.max_payload_len == 376 && full.signature == GetNodeInfo::kSignature);
}

// A message type and a service with the same ID, from the same node, in flight at once.
TEST_F(DroneCanServiceReceive, InterleavedWithMessagesFromTheSameNode) {
  Receiver r(kServer);
  ASSERT_TRUE(r.register_type({11, 0x0123456789ABCDEFull, 64, TransferKind::kMessage}));
  ASSERT_TRUE(r.register_type(registration_capped<ParamGetSetRequest>(64)));
  ASSERT_TRUE(r.register_type(registration_of<NavigationState>()));
  std::vector<std::uint8_t> msg_payload(40);
  for (std::size_t i = 0; i < msg_payload.size(); ++i) msg_payload[i] = static_cast<std::uint8_t>(i * 7);
  TxTransfer m;
  m.data_type_id = 11;
  m.signature = 0x0123456789ABCDEFull;
  m.source_node_id = kClient;
  m.transfer_id = 4;
  m.payload = msg_payload.data();
  m.payload_len = msg_payload.size();
  std::vector<hal::CanFrame> mf(kMaxFramesPerTransfer);
  mf.resize(make_transfer_frames(m, mf.data(), mf.size()).frame_count);
  std::vector<hal::CanFrame> sf = service_frames(get_set_request(std::string(40, 'q')), 24, kClient, kServer, 4);
  NavigationState nav;
  nav.timestamp_usec = 77;
  nav.zeta = -3.0f;
  std::vector<hal::CanFrame> nf(kMaxFramesPerTransfer);
  nf.resize(make_frames(nav, kPriorityHigh, kClient, 4, nf.data(), nf.size()).frame_count);
  ASSERT_EQ(mf.size(), 6u);
  ASSERT_EQ(sf.size(), 7u);
  ASSERT_EQ(nf.size(), 8u);
  std::vector<RxTransfer> got;
  RxTransfer t;
  for (std::size_t i = 0; i < 8; ++i)
    for (const auto* frames : {&mf, &sf, &nf}) {
      if (i >= frames->size()) continue;
      const RxResult res = r.on_frame((*frames)[i], kT0 + i, t);
      ASSERT_NE(res.status, RxStatus::kRejected) << rx_reject_name(res.reason);
      if (res.status == RxStatus::kTransferComplete) got.push_back(t);
    }
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].kind, TransferKind::kMessage);
  EXPECT_EQ(got[0].data_type_id, 11);
  EXPECT_EQ(std::vector<std::uint8_t>(got[0].payload, got[0].payload + got[0].payload_len), msg_payload);
  EXPECT_EQ(got[1].kind, TransferKind::kServiceRequest);
  ParamGetSetRequest q;
  ASSERT_TRUE(decode_transfer(got[1], q));
  EXPECT_EQ(std::string(q.name, q.name_len), std::string(40, 'q'));
  NavigationState back;
  ASSERT_TRUE(decode_transfer(got[2], back));
  EXPECT_EQ(back.zeta, -3.0f);
  EXPECT_EQ(r.slots_in_use(), 3u);
}

// The golden ESC Status frames come back the same to a receiver with services on.
TEST_F(DroneCanServiceReceive, MessagesAreReceivedAsBefore) {
  ASSERT_TRUE(feed_all(server,
                       {to_can_frame(golden::kEscStatusFrames[0]), to_can_frame(golden::kEscStatusFrames[1]),
                        to_can_frame(golden::kEscStatusFrames[2])},
                       out));
  EXPECT_EQ(out.kind, TransferKind::kMessage);
  EXPECT_FALSE(out.is_service());
  EXPECT_EQ(out.data_type_id, EscStatus::kDataTypeId);
  EXPECT_EQ(out.source_node_id, golden::kEscStatusSource);
  EXPECT_EQ(out.transfer_id, golden::kEscStatusTransferId);
  ASSERT_EQ(out.payload_len, sizeof golden::kEscStatusPayload);
  EXPECT_EQ(std::memcmp(out.payload, golden::kEscStatusPayload, out.payload_len), 0);
  EscStatus s;
  EXPECT_TRUE(decode_transfer(out, s));
  EXPECT_EQ(server.stats().transfers_completed, 1u);
  EXPECT_EQ(server.stats().frames_accepted, 3u);
}

// ---- a server answering a client -----------------------------------------------------------------

TEST(DroneCanServiceExchange, RestartNodeRequestAndResponse) {
  Receiver server(kServer), client(kClient);
  ASSERT_TRUE(server.register_type(registration_of<RestartNodeRequest>()));
  ASSERT_TRUE(client.register_type(registration_of<RestartNodeResponse>()));
  RxTransfer request, response;
  ASSERT_TRUE(feed_all(server, service_frames(RestartNodeRequest{}, 12, kClient, kServer, 17), request));
  RestartNodeRequest q;
  ASSERT_TRUE(decode_transfer(request, q));
  RestartNodeResponse a;
  a.ok = q.has_magic_number();
  std::uint8_t payload[payload_buffer_len<RestartNodeResponse>];
  TxTransfer tx;
  ASSERT_TRUE(make_response_transfer(a, request, kServer, payload, tx));
  EXPECT_EQ(tx.kind, TransferKind::kServiceResponse);
  EXPECT_EQ(tx.destination_node_id, kClient);  // the request's source
  EXPECT_EQ(tx.transfer_id, 17);               // its transfer ID
  EXPECT_EQ(tx.priority, 12);                  // and priority
  EXPECT_EQ(tx.source_node_id, kServer);
  hal::CanFrame f[1];
  ASSERT_EQ(make_transfer_frames(tx, f, 1).frame_count, 1u);
  ASSERT_TRUE(feed_all(client, {f[0]}, response));
  EXPECT_EQ(response.kind, TransferKind::kServiceResponse);
  EXPECT_EQ(response.source_node_id, kServer);
  EXPECT_EQ(response.transfer_id, 17);
  RestartNodeResponse back;
  ASSERT_TRUE(decode_transfer(response, back));
  EXPECT_TRUE(back.ok);
  // The server's own response is not for the server.
  RxTransfer t;
  EXPECT_EQ(server.on_frame(f[0], kT0, t).reason, RxReject::kServiceNotForUs);
  // A response only answers a request of its own service.
  RxTransfer other = request;
  other.data_type_id = ParamExecuteOpcode::kServiceTypeId;
  EXPECT_FALSE(make_response_transfer(a, other, kServer, payload, tx));
  other = request;
  other.kind = TransferKind::kServiceResponse;
  EXPECT_FALSE(make_response_transfer(a, other, kServer, payload, tx));
  hal::CanFrame g[1];
  EXPECT_EQ(make_response_frames(a, other, kServer, g, 1).error, TxError::kEncodeFailed);
  EXPECT_TRUE(make_response_frames(a, request, kServer, g, 1).ok());
  EXPECT_EQ(g[0].id, f[0].id);
}

// The flight controller's side of GetNodeInfo (Receiver: the empty request in, the 376-byte
// response out) and the tool's (LargeReceiver: the response in, 54 frames).
TEST(DroneCanServiceExchange, GetNodeInfoToALargeReceiver) {
  Receiver fc(kServer);
  LargeReceiver tool(kClient);
  ASSERT_TRUE(fc.register_type(registration_of<GetNodeInfoRequest>()));
  ASSERT_TRUE(tool.register_type(registration_of<GetNodeInfoResponse, LargeReceiver>()));
  RxTransfer request;
  ASSERT_TRUE(feed_all(fc, service_frames(GetNodeInfoRequest{}, 30, kClient, kServer, 5), request));
  GetNodeInfoResponse info;
  info.status.uptime_sec = 1234;
  info.software_version.major = 1;
  info.software_version.vcs_commit = 0xC0FFEE;
  info.hardware_version.certificate_len = 255;
  for (int i = 0; i < 255; ++i) info.hardware_version.certificate_of_authenticity[i] = static_cast<std::uint8_t>(i);
  info.name_len = 80;
  for (int i = 0; i < 80; ++i) info.name[i] = static_cast<char>('a' + i % 26);
  // Sent as the MCU does it: one frame at a time from TransferFrames.
  std::uint8_t payload[GetNodeInfoResponse::kMaxPayloadLen];
  TxTransfer tx;
  ASSERT_TRUE(make_response_transfer(info, request, kServer, payload, tx));
  EXPECT_EQ(tx.payload_len, 376u);
  TransferFrames frames(tx);
  ASSERT_EQ(frames.count(), 54u);
  LargeRxTransfer t;
  hal::CanFrame f;
  std::size_t n = 0;
  RxResult r;
  while (frames.next(f)) {
    r = tool.on_frame(f, kT0 + n, t);
    ++n;
    ASSERT_EQ(r.status, n == 54 ? RxStatus::kTransferComplete : RxStatus::kAccepted) << "frame " << n;
  }
  EXPECT_EQ(t.payload_len, 376);
  EXPECT_EQ(t.transfer_id, 5);
  GetNodeInfoResponse back;
  ASSERT_TRUE(decode_transfer(t, back));
  EXPECT_EQ(back.status.uptime_sec, 1234u);
  EXPECT_EQ(back.software_version.vcs_commit, 0xC0FFEEu);
  EXPECT_EQ(back.hardware_version.certificate_of_authenticity[254], 254);
  EXPECT_EQ(std::string(back.name, back.name_len), std::string(info.name, 80));
  // The flight controller's receiver has no room for it.
  EXPECT_FALSE(fc.register_type({GetNodeInfo::kServiceTypeId, GetNodeInfo::kSignature, 376, TransferKind::kServiceResponse}));
}

}  // namespace
}  // namespace quv::dronecan
