// LoopbackBus / LoopbackPort: fan-out to every other port, order, per-port queue overflow,
// refusal of invalid frames, counters.
#include <gtest/gtest.h>

#include <cstring>

#include "quv/hal/loopback_bus.hpp"

namespace quv::hal {
namespace {

CanFrame frame(uint32_t id, uint8_t len = 8, uint8_t seed = 0) {
  CanFrame f;
  f.id = id;
  f.len = len;
  for (int i = 0; i < 64; ++i) f.data[i] = static_cast<uint8_t>(seed + 7 * i + 1);
  return f;
}

void expect_same(const CanFrame& want, const CanFrame& got) {
  EXPECT_EQ(want.id, got.id);
  EXPECT_EQ(want.len, got.len);
  EXPECT_EQ(want.extended, got.extended);
  EXPECT_EQ(want.rtr, got.rtr);
  EXPECT_EQ(want.fd, got.fd);
  EXPECT_FALSE(got.error);
  EXPECT_EQ(0, std::memcmp(want.data, got.data, want.len));
}

TEST(LoopbackBus, EveryOtherPortReceivesTheSenderDoesNot) {
  LoopbackBus bus;
  LoopbackPort& a = bus.attach();
  LoopbackPort& b = bus.attach();
  LoopbackPort& c = bus.attach();
  const CanFrame sent = frame(0x1234567, 5, 3);
  ASSERT_TRUE(a.send(sent));

  EXPECT_EQ(0u, a.pending());
  EXPECT_EQ(1u, b.pending());
  EXPECT_EQ(1u, c.pending());
  CanFrame got;
  EXPECT_FALSE(a.receive(got));
  ASSERT_TRUE(b.receive(got));
  expect_same(sent, got);
  ASSERT_TRUE(c.receive(got));
  expect_same(sent, got);
  EXPECT_FALSE(b.receive(got));
  EXPECT_FALSE(c.receive(got));

  // And the other way round: a hears what c sends, c does not hear itself.
  const CanFrame back = frame(0x42, 2, 9);
  ASSERT_TRUE(c.send(back));
  EXPECT_FALSE(c.receive(got));
  ASSERT_TRUE(a.receive(got));
  expect_same(back, got);
  ASSERT_TRUE(b.receive(got));
  expect_same(back, got);

  EXPECT_EQ(1u, a.stats().tx_frames);
  EXPECT_EQ(1u, a.stats().rx_frames);
  EXPECT_EQ(0u, b.stats().tx_frames);
  EXPECT_EQ(2u, b.stats().rx_frames);
  EXPECT_EQ(1u, c.stats().tx_frames);
  EXPECT_EQ(1u, c.stats().rx_frames);
  for (const LoopbackPort* p : {&a, &b, &c}) {
    EXPECT_EQ(0u, p->stats().tx_dropped);
    EXPECT_EQ(0u, p->stats().rx_overruns);
    EXPECT_EQ(0u, p->stats().error_frames);
  }
}

TEST(LoopbackBus, AllFrameFieldsArrive) {
  LoopbackBus bus;
  LoopbackPort& a = bus.attach();
  LoopbackPort& b = bus.attach();
  CanFrame std_rtr = frame(0x7FF, 0);
  std_rtr.extended = false;
  std_rtr.rtr = true;
  CanFrame fd64 = frame(0x1FFFFFFF, 64, 11);
  fd64.fd = true;
  CanFrame empty = frame(0, 0);
  for (const CanFrame& f : {std_rtr, fd64, empty}) {
    ASSERT_TRUE(a.send(f));
    CanFrame got;
    ASSERT_TRUE(b.receive(got));
    expect_same(f, got);
  }
}

TEST(LoopbackBus, OrderIsKeptAcrossTheRingWrap) {
  LoopbackBus bus;
  LoopbackPort& a = bus.attach();
  LoopbackPort& b = bus.attach();
  uint32_t next_sent = 0, next_expected = 0;
  CanFrame got;
  // Fill to 200, take 150, add 200 (the ring's head wraps), take everything.
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(a.send(frame(next_sent++, 1, static_cast<uint8_t>(i))));
  for (int i = 0; i < 150; ++i) {
    ASSERT_TRUE(b.receive(got));
    ASSERT_EQ(next_expected++, got.id);
  }
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(a.send(frame(next_sent++, 1)));
  EXPECT_EQ(250u, b.pending());
  while (b.receive(got)) ASSERT_EQ(next_expected++, got.id);
  EXPECT_EQ(next_sent, next_expected);
  EXPECT_EQ(0u, b.stats().rx_overruns);
  EXPECT_EQ(400u, b.stats().rx_frames);
}

TEST(LoopbackBus, FullQueueDropsNewFramesAndCountsOverrunsOnTheReceiver) {
  constexpr size_t kCap = LoopbackPort::kQueueFrames;
  constexpr size_t kExtra = 10;
  LoopbackBus bus;
  LoopbackPort& a = bus.attach();
  LoopbackPort& slow = bus.attach();
  LoopbackPort& fast = bus.attach();
  CanFrame got;
  for (uint32_t i = 0; i < kCap + kExtra; ++i) {
    ASSERT_TRUE(a.send(frame(i, 8)));  // the sender is not told: a bus has no back-pressure
    ASSERT_TRUE(fast.receive(got));    // this one keeps up
    ASSERT_EQ(i, got.id);
  }
  EXPECT_EQ(kCap + kExtra, a.stats().tx_frames);
  EXPECT_EQ(0u, a.stats().tx_dropped);
  EXPECT_EQ(0u, fast.stats().rx_overruns);
  EXPECT_EQ(kCap, slow.pending());
  EXPECT_EQ(kExtra, slow.stats().rx_overruns);
  // The frames kept are the oldest ones, in order; the last kExtra were dropped.
  for (uint32_t i = 0; i < kCap; ++i) {
    ASSERT_TRUE(slow.receive(got));
    ASSERT_EQ(i, got.id);
  }
  EXPECT_FALSE(slow.receive(got));
  // Once drained the port receives again.
  ASSERT_TRUE(a.send(frame(0xABC, 1)));
  ASSERT_TRUE(slow.receive(got));
  EXPECT_EQ(0xABCu, got.id);
  EXPECT_EQ(kExtra, slow.stats().rx_overruns);
  EXPECT_EQ(kCap + 1, slow.stats().rx_frames);
}

TEST(LoopbackBus, InvalidFramesAreRefusedAndCountedAsTxDropped) {
  LoopbackBus bus;
  LoopbackPort& a = bus.attach();
  LoopbackPort& b = bus.attach();

  CanFrame classic9 = frame(1, 9);
  CanFrame fd65 = frame(2, 65);
  fd65.fd = true;
  CanFrame err = frame(3, 8);
  err.error = true;
  CanFrame classic255 = frame(4, 255);
  EXPECT_FALSE(a.send(classic9));
  EXPECT_FALSE(a.send(fd65));
  EXPECT_FALSE(a.send(err));
  EXPECT_FALSE(a.send(classic255));
  EXPECT_EQ(4u, a.stats().tx_dropped);
  EXPECT_EQ(0u, a.stats().tx_frames);
  EXPECT_EQ(0u, b.pending());

  // The limits themselves are fine.
  CanFrame classic8 = frame(5, 8);
  CanFrame fd64 = frame(6, 64);
  fd64.fd = true;
  CanFrame fd9 = frame(7, 9);  // 9 bytes is an FD frame's length, not a classic one's
  fd9.fd = true;
  EXPECT_TRUE(a.send(classic8));
  EXPECT_TRUE(a.send(fd64));
  EXPECT_TRUE(a.send(fd9));
  EXPECT_EQ(3u, a.stats().tx_frames);
  EXPECT_EQ(4u, a.stats().tx_dropped);
  EXPECT_EQ(3u, b.pending());
}

TEST(LoopbackBus, LonePortAndLateAttach) {
  LoopbackBus bus;
  LoopbackPort& a = bus.attach();
  EXPECT_TRUE(a.send(frame(1)));  // nobody listens: still sent
  EXPECT_EQ(1u, a.stats().tx_frames);
  CanFrame got;
  EXPECT_FALSE(a.receive(got));
  LoopbackPort& late = bus.attach();  // does not see what went before
  EXPECT_EQ(0u, late.pending());
  EXPECT_TRUE(a.send(frame(2)));
  ASSERT_TRUE(late.receive(got));
  EXPECT_EQ(2u, got.id);
  // Ports attached later do not move the earlier ones (the bus owns them by pointer).
  for (int i = 0; i < 100; ++i) bus.attach();
  EXPECT_TRUE(a.send(frame(3)));
  ASSERT_TRUE(late.receive(got));
  EXPECT_EQ(3u, got.id);
}

}  // namespace
}  // namespace quv::hal
