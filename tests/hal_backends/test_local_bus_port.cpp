// Several LocalBusPorts in one process: every frame reaches every other port exactly (flags,
// ID, data, order) and never its sender; the counters SocketCanPort keeps; a full queue, a stale
// socket file, a bad packet and a bad name, each with its defined reaction.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "local_bus_test_support.hpp"
#include "quv/hal/local_bus_wire.hpp"

namespace quv::hal {
namespace {

using testing::TempRoot;

CanFrame frame(uint32_t id, std::vector<uint8_t> data, bool extended = true) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.len = uint8_t(data.size());
  for (size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  return f;
}

void expect_same(const CanFrame& got, const CanFrame& sent) {
  EXPECT_EQ(got.id, sent.id);
  EXPECT_EQ(got.extended, sent.extended);
  EXPECT_EQ(got.rtr, sent.rtr);
  EXPECT_EQ(got.error, sent.error);
  EXPECT_EQ(got.fd, sent.fd);
  ASSERT_EQ(got.len, sent.len);
  EXPECT_EQ(0, std::memcmp(got.data, sent.data, sent.len));
}

// A bare client of a port's socket, writing packets by hand: a peer that is not a LocalBusPort.
int raw_client(const std::string& path) {
  const int s = socket(AF_UNIX, SOCK_SEQPACKET, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  EXPECT_EQ(connect(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << path;
  return s;
}

void send_raw(int s, const std::vector<uint8_t>& bytes) {
  ASSERT_EQ(send(s, bytes.data(), bytes.size(), 0), ssize_t(bytes.size()));
}

// A socket file left by a port that died: bound, then closed without unlinking.
void leave_stale_socket(const std::string& path) {
  const int s = socket(AF_UNIX, SOCK_SEQPACKET, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(listen(s, 1), 0);
  close(s);
  ASSERT_TRUE(std::filesystem::exists(path));
}

TEST(LocalBusPort, FramesCrossExactlyBothWaysAndNeverComeBack) {
  TempRoot tmp;
  LocalBusPort a("two", tmp.options()), b("two", tmp.options());
  ASSERT_TRUE(a.ok()) << a.error();
  ASSERT_TRUE(b.ok()) << b.error();
  CanFrame rtr = frame(0x123, {}, false);
  rtr.rtr = true;
  rtr.len = 0;
  CanFrame fd = frame(0x1ABCDEF0, {});
  fd.fd = true;
  fd.len = 64;
  for (int i = 0; i < 64; ++i) fd.data[i] = uint8_t(255 - i);
  const CanFrame sent[] = {frame(0x1F01550A, {1, 2, 3, 4, 5, 6, 7, 0xC0}), frame(0x7FF, {0xAA}, false), rtr, fd,
                           frame(0, {})};
  for (const CanFrame& f : sent) {
    ASSERT_TRUE(a.send(f));
    CanFrame got;
    ASSERT_TRUE(b.receive(got));
    expect_same(got, f);
    EXPECT_FALSE(a.receive(got)) << "a sender does not hear itself";
    ASSERT_TRUE(b.send(f));
    ASSERT_TRUE(a.receive(got));
    expect_same(got, f);
    EXPECT_FALSE(b.receive(got));
  }
  EXPECT_EQ(a.stats().tx_frames, 5u);
  EXPECT_EQ(a.stats().rx_frames, 5u);
  EXPECT_EQ(b.stats().tx_frames, 5u);
  EXPECT_EQ(b.stats().rx_frames, 5u);
  EXPECT_EQ(a.stats().tx_dropped + a.stats().rx_overruns + a.stats().error_frames, 0u);
}

TEST(LocalBusPort, IdsAreMaskedAsSocketCanMasksThem) {
  TempRoot tmp;
  LocalBusPort a("mask", tmp.options()), b("mask", tmp.options());
  ASSERT_TRUE(a.send(frame(0xFFFFFFFF, {1})));
  ASSERT_TRUE(a.send(frame(0xFFFF, {2}, false)));
  CanFrame got;
  ASSERT_TRUE(b.receive(got));
  EXPECT_EQ(got.id, 0x1FFFFFFFu);
  ASSERT_TRUE(b.receive(got));
  EXPECT_EQ(got.id, 0x7FFu);
}

TEST(LocalBusPort, EveryOtherPortGetsEveryFrameInTheOrderSent) {
  TempRoot tmp;
  std::vector<std::unique_ptr<LocalBusPort>> ports;
  for (int i = 0; i < 4; ++i) ports.push_back(std::make_unique<LocalBusPort>("four", tmp.options()));
  for (auto& p : ports) ASSERT_TRUE(p->ok()) << p->error();
  for (uint32_t k = 0; k < 300; ++k) ASSERT_TRUE(ports[k % 4]->send(frame(k, {uint8_t(k), uint8_t(k >> 8)})));
  for (int r = 0; r < 4; ++r) {
    std::vector<uint32_t> from[4];  // by sender, told by k % 4
    CanFrame got;
    while (ports[r]->receive(got)) from[got.id % 4].push_back(got.id);
    for (int s = 0; s < 4; ++s) {
      if (s == r) {
        EXPECT_TRUE(from[s].empty());
        continue;
      }
      ASSERT_EQ(from[s].size(), 75u) << "receiver " << r << " sender " << s;
      for (size_t i = 0; i < from[s].size(); ++i) EXPECT_EQ(from[s][i], uint32_t(s + 4 * i));
    }
    EXPECT_EQ(ports[r]->stats().rx_frames, 225u);
    EXPECT_EQ(ports[r]->stats().tx_frames, 75u);
  }
}

TEST(LocalBusPort, APortThatJoinsGetsTheNextFrameSent) {
  TempRoot tmp;
  LocalBusPort a("join", tmp.options());
  ASSERT_TRUE(a.send(frame(1, {1})));  // nobody there: sent, to no one
  EXPECT_EQ(a.stats().tx_frames, 1u);
  LocalBusPort b("join", tmp.options());
  ASSERT_TRUE(a.send(frame(2, {2})));
  CanFrame got;
  ASSERT_TRUE(b.receive(got));
  EXPECT_EQ(got.id, 2u);
  EXPECT_FALSE(b.receive(got));
  EXPECT_EQ(b.stats().rx_overruns, 0u) << "what was sent before it joined is not a loss";
}

TEST(LocalBusPort, WhatTheControllerWouldRefuseIsDroppedAndCounted) {
  TempRoot tmp;
  LocalBusPort a("bad", tmp.options()), b("bad", tmp.options());
  CanFrame err = frame(0x4, {0, 1});
  err.error = true;
  CanFrame nine = frame(1, {});
  nine.len = 9;
  CanFrame fd65 = frame(1, {});
  fd65.fd = true;
  fd65.len = 65;
  for (const CanFrame& f : {err, nine, fd65}) EXPECT_FALSE(a.send(f));
  EXPECT_EQ(a.stats().tx_dropped, 3u);
  EXPECT_EQ(a.stats().tx_frames, 0u);
  CanFrame got;
  EXPECT_FALSE(b.receive(got));
}

TEST(LocalBusPort, ErrorFramesAndGapsAreCountedAsSocketCanCountsThem) {
  TempRoot tmp;
  LocalBusPort b("raw", tmp.options());
  ASSERT_TRUE(b.ok()) << b.error();
  const int s = raw_client(b.socket_path());
  // seq 0: an error frame, class CAN_ERR_CRTL (0x4), data[1] CAN_ERR_CRTL_RX_OVERFLOW (0x01).
  send_raw(s, {'Q', 'L', 1, 0x05, 0, 0, 0, 0, 0x04, 0, 0, 0, 8, 0, 0x01, 0, 0, 0, 0, 0, 0});
  // seq 1: an error frame of another class (bus-off, 0x40): counted, not an overrun.
  send_raw(s, {'Q', 'L', 1, 0x05, 1, 0, 0, 0, 0x40, 0, 0, 0, 8, 0, 0, 0, 0, 0, 0, 0, 0});
  send_raw(s, {'Q', 'L', 9, 0x01, 2, 0, 0, 0, 0x0A, 0, 0, 0, 0});  // a version we do not know
  send_raw(s, std::vector<uint8_t>(200, 0x51));                     // larger than any packet
  // seq 5: a data frame after 3 numbers lost (2, 3, 4: the bad packet's number is not counted).
  send_raw(s, {'Q', 'L', 1, 0x01, 5, 0, 0, 0, 0x0A, 0x55, 0x01, 0x1F, 1, 0x42});
  CanFrame got;
  ASSERT_TRUE(b.receive(got));
  EXPECT_EQ(got.id, 0x1F01550Au);
  EXPECT_EQ(got.data[0], 0x42);
  EXPECT_FALSE(b.receive(got));
  EXPECT_EQ(b.stats().error_frames, 2u);
  EXPECT_EQ(b.stats().rx_overruns, 1u + 3u);
  EXPECT_EQ(b.stats().rx_frames, 1u);
  EXPECT_EQ(b.counters().bad_packets, 2u);
  close(s);
}

TEST(LocalBusPort, AFullQueueLosesTheFrameForThatReceiverOnlyAndBothCountIt) {
  TempRoot tmp;
  LocalBusOptions small = tmp.options();
  small.send_buffer_bytes = 4096;  // the kernel's floor (it doubles it): some tens of packets
  LocalBusPort a("full", small), slow("full", tmp.options()), fast("full", tmp.options());
  const uint32_t n = 5000;
  uint32_t fast_got = 0;
  CanFrame got;
  for (uint32_t k = 0; k < n; ++k) {
    ASSERT_TRUE(a.send(frame(k, {uint8_t(k)}))) << "the sender never blocks nor fails";
    while (fast.receive(got)) ++fast_got;
  }
  EXPECT_EQ(fast_got, n);
  EXPECT_EQ(fast.stats().rx_overruns, 0u);
  EXPECT_GT(a.counters().peer_full, 0u);
  EXPECT_LT(a.counters().peer_full, uint64_t(n));
  std::vector<uint32_t> ids;
  while (slow.receive(got)) ids.push_back(got.id);
  ASSERT_FALSE(ids.empty());
  for (size_t i = 0; i < ids.size(); ++i) ASSERT_EQ(ids[i], i) << "what fitted is the start, in order";
  // The receiver learns of the loss from the next frame it gets.
  ASSERT_TRUE(a.send(frame(n, {0})));
  ASSERT_TRUE(slow.receive(got));
  EXPECT_EQ(got.id, n);
  EXPECT_EQ(slow.stats().rx_overruns, a.counters().peer_full);
  EXPECT_EQ(slow.stats().rx_frames + slow.stats().rx_overruns, uint64_t(n) + 1);
  EXPECT_EQ(a.stats().tx_frames, uint64_t(n) + 1);
  EXPECT_EQ(a.stats().tx_dropped, 0u);
}

TEST(LocalBusPort, StaleSocketFilesAreRemovedAtOpenAndWhenTheyAppear) {
  TempRoot tmp;
  const std::string dir = tmp.root() + "/stale";
  std::filesystem::create_directories(dir);
  chmod(tmp.root().c_str(), 0700);
  leave_stale_socket(dir + "/1-0-00000000.sock");
  LocalBusPort a("stale", tmp.options());
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_EQ(a.counters().stale_removed, 1u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/1-0-00000000.sock"));
  leave_stale_socket(dir + "/2-0-00000000.sock");
  EXPECT_TRUE(a.send(frame(1, {1})));
  EXPECT_EQ(a.counters().stale_removed, 2u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/2-0-00000000.sock"));
  EXPECT_EQ(a.peer_count(), 0u);
  // Files that are not a port's (no .sock, or hidden: a port still starting) are left alone.
  std::ofstream(dir + "/notes.txt") << "x";
  EXPECT_TRUE(a.send(frame(2, {2})));
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.txt"));
  std::filesystem::remove(dir + "/notes.txt");
}

TEST(LocalBusPort, LeavingRemovesItsSocketAndTheLastOneTheFolder) {
  TempRoot tmp;
  auto a = std::make_unique<LocalBusPort>("leave", tmp.options());
  auto b = std::make_unique<LocalBusPort>("leave", tmp.options());
  EXPECT_EQ(a->peer_count(), 1u);
  const std::string b_path = b->socket_path();
  b.reset();
  EXPECT_FALSE(std::filesystem::exists(b_path));
  EXPECT_EQ(a->peer_count(), 0u);
  EXPECT_TRUE(a->send(frame(1, {1})));
  EXPECT_EQ(a->counters().peers_gone, 0u) << "a port that left cleanly is not a loss";
  const std::string dir = a->bus_dir();
  a.reset();
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_TRUE(std::filesystem::exists(tmp.root())) << "the folder of all buses stays";
}

TEST(LocalBusPort, BadNamesAndFoldersGiveOneLineAndAClosedPort) {
  TempRoot tmp;
  for (const std::string& name : {std::string(), std::string("a/b"), std::string(".."), std::string("../../etc"),
                                  std::string(120, 'x')}) {
    LocalBusPort p(name, tmp.options());
    EXPECT_FALSE(p.ok()) << name;
    EXPECT_NE(p.error(), "");
    EXPECT_EQ(p.error().find('\n'), std::string::npos);
    EXPECT_EQ(p.native_handle(), -1);
    CanFrame f = frame(1, {1});
    EXPECT_FALSE(p.send(f));
    EXPECT_FALSE(p.receive(f));
    EXPECT_EQ(p.stats().tx_dropped, 1u);
  }
  ASSERT_EQ(mkdir(tmp.root().c_str(), 0755), 0);
  chmod(tmp.root().c_str(), 0755);
  LocalBusPort p("ok", tmp.options());
  EXPECT_FALSE(p.ok());
  EXPECT_NE(p.error().find("open to other users"), std::string::npos) << p.error();
}

}  // namespace
}  // namespace quv::hal
