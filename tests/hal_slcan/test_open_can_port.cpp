// open_can_port(): errors for ports that cannot open, and the SLCAN handshake and traffic
// against a fake adapter (a Device-role SlcanPort in a thread) over a Unix socket and over TCP:
// frames both ways, a lossy start, an adapter that refuses the bitrate, one that never answers,
// and "noack" for adapters whose firmware does not answer.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "fake_adapter.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"

namespace quv::hal {
namespace {

using test::FakeAdapter;

SlcanOpenTiming quick(int attempts) {
  SlcanOpenTiming t;
  t.attempts = attempts;
  t.answer_timeout_ms = 150;
  t.settle_ms = 20;
  return t;
}
// For an adapter that does answer: a wait no loaded machine runs out of (150 ms did, with the
// fake adapter's thread not scheduled in time on 2 busy cores), and it costs nothing when the
// answer comes.
SlcanOpenTiming patient(int attempts) {
  SlcanOpenTiming t = quick(attempts);
  t.answer_timeout_ms = 3000;
  return t;
}

std::vector<CanFrame> receive_n(HostCanPort& port, size_t n, int timeout_ms = 5000) {
  std::vector<CanFrame> out;
  MonotonicClock clock;
  const uint64_t deadline = clock.now_us() + uint64_t(timeout_ms) * 1000;
  CanFrame f;
  while (out.size() < n && clock.now_us() < deadline) {
    if (port.receive(f)) out.push_back(f);
    else wait_readable(port.native_handle(), 20);
  }
  return out;
}

// Sends n frames, ten at a time as a program interleaves sending and receiving, and checks
// each comes back from the fake adapter with ID + 1.
void expect_echoes(HostCanPort& port, int n) {
  for (int batch = 0; batch < n; batch += 10) {
    std::vector<CanFrame> sent;
    for (int i = batch; i < n && i < batch + 10; ++i) {
      CanFrame f;
      f.extended = i % 5 != 0;
      f.id = f.extended ? 0x1000000u + uint32_t(i) * 977 : (uint32_t(i) * 13) % 0x7FF;
      f.len = static_cast<uint8_t>(i % 9);
      for (int k = 0; k < f.len; ++k) f.data[k] = static_cast<uint8_t>(i * 31 + k);
      ASSERT_TRUE(port.send(f)) << i;
      sent.push_back(f);
    }
    const std::vector<CanFrame> got = receive_n(port, sent.size());
    ASSERT_EQ(sent.size(), got.size()) << "batch " << batch;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(sent[i].id + 1, got[i].id) << i;
      EXPECT_EQ(sent[i].extended, got[i].extended) << i;
      EXPECT_EQ(sent[i].len, got[i].len) << i;
      EXPECT_EQ(0, std::memcmp(sent[i].data, got[i].data, sent[i].len)) << i;
    }
  }
}

TEST(OpenCanPort, ABadSpecIsAnErrorNotACrash) {
  auto port = open_can_port("slcan:/dev/ttyACM0@123");
  ASSERT_NE(nullptr, port);
  EXPECT_FALSE(port->ok());
  EXPECT_NE(std::string::npos, port->error().find("has no SLCAN S code")) << port->error();
  EXPECT_EQ(-1, port->native_handle());
  CanFrame f;
  EXPECT_FALSE(port->send(f));
  EXPECT_FALSE(port->receive(f));
}

TEST(OpenCanPort, AMissingSocketCanInterfaceIsAnError) {
  auto port = open_can_port("nosuchcan9");
  EXPECT_FALSE(port->ok());
  EXPECT_FALSE(port->error().empty());
}

TEST(OpenCanPort, AMissingSerialDeviceOrSocketIsAnErrorNamingIt) {
  auto tty = open_can_port("slcan:/dev/ttyNONEXISTENT9@1000000");
  EXPECT_FALSE(tty->ok());
  EXPECT_NE(std::string::npos, tty->error().find("/dev/ttyNONEXISTENT9")) << tty->error();
  auto sock = open_can_port("slcan:unix:/nonexistent-dir/a.sock");
  EXPECT_FALSE(sock->ok());
  EXPECT_NE(std::string::npos, sock->error().find("connect to unix socket")) << sock->error();
}

TEST(OpenCanPort, SlcanOverAUnixSocketCarriesFramesBothWays) {
  FakeAdapter adapter(FakeAdapter::Transport::kUnix, {0, false, 8});
  ASSERT_TRUE(adapter.listening());
  {
    auto port = open_can_port(adapter.spec(), patient(3));
    ASSERT_TRUE(port->ok()) << port->error();
    EXPECT_EQ("slcan0", port->name());
    EXPECT_GE(port->native_handle(), 0);
    EXPECT_NE(std::string::npos, port->link_counters().find(" slcan_acks=3")) << port->link_counters();
    expect_echoes(*port, 200);
    EXPECT_EQ(200u, port->stats().tx_frames);
    EXPECT_EQ(200u, port->stats().rx_frames);
    EXPECT_NE(std::string::npos, port->link_counters().find(" slcan_tx_acks=200")) << port->link_counters();
    const FakeAdapter::Seen seen = adapter.seen();
    EXPECT_TRUE(seen.was_open);
    EXPECT_EQ(8, seen.bitrate_code);
  }  // closing the port sends C
  const FakeAdapter::Seen seen = adapter.wait_finished();
  EXPECT_TRUE(seen.finished);
  EXPECT_FALSE(seen.open_at_end);
  EXPECT_EQ(200, seen.frames);
}

TEST(OpenCanPort, SlcanOverTcpCarriesFramesBothWays) {
  FakeAdapter adapter(FakeAdapter::Transport::kTcp, {0, false, -1});
  ASSERT_TRUE(adapter.listening());
  auto port = open_can_port(adapter.spec() + "@500000", patient(3));
  ASSERT_TRUE(port->ok()) << port->error();
  expect_echoes(*port, 100);
  EXPECT_EQ(6, adapter.seen().bitrate_code);
}

TEST(OpenCanPort, TheHandshakeSurvivesBytesLostBeforeTheAdapterListened) {
  FakeAdapter adapter(FakeAdapter::Transport::kUnix, {3, false, 8});
  auto port = open_can_port(adapter.spec(), quick(5));
  ASSERT_TRUE(port->ok()) << port->error();
  expect_echoes(*port, 20);
}

TEST(OpenCanPort, ABitrateTheAdapterRefusesIsAnErrorNamingTheCommand) {
  FakeAdapter adapter(FakeAdapter::Transport::kUnix, {0, false, 6});  // a 500 kbit/s bus
  auto port = open_can_port(adapter.spec(), quick(2));                  // asks for 1 Mbit/s
  EXPECT_FALSE(port->ok());
  EXPECT_NE(std::string::npos, port->error().find("refused S8")) << port->error();
  EXPECT_EQ(0u, port->error().rfind(adapter.spec(), 0)) << port->error();
  EXPECT_EQ(std::string::npos, port->error().find('\n'));
}

TEST(OpenCanPort, AnAdapterThatNeverAnswersIsAnError) {
  FakeAdapter adapter(FakeAdapter::Transport::kUnix, {0, true, -1});
  auto port = open_can_port(adapter.spec(), quick(2));
  EXPECT_FALSE(port->ok());
  EXPECT_NE(std::string::npos, port->error().find("no answer to C after 2 attempts")) << port->error();
}

TEST(OpenCanPort, NoAckSendsTheOpenSequenceOnceWithoutWaiting) {
  FakeAdapter adapter(FakeAdapter::Transport::kUnix, {0, true, -1});
  auto port = open_can_port(adapter.spec() + "@250000,noack", quick(2));
  ASSERT_TRUE(port->ok()) << port->error();
  MonotonicClock clock;
  const uint64_t deadline = clock.now_us() + 5'000'000;
  while (adapter.seen().raw.size() < 7 && clock.now_us() < deadline) usleep(2000);
  EXPECT_EQ("C\rS5\rO\r", adapter.seen().raw);
}

}  // namespace
}  // namespace quv::hal
