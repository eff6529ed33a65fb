// FaultInjectionPort against what each fault must do to a stream of numbered frames: the counts
// within binomial bounds, the order kept where it must be, a corrupted frame different in one
// payload bit only, no frame early, and the same seed the same run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "quv/hal/fault_injection_port.hpp"
#include "quv/hal/loopback_bus.hpp"
#include "quv/hal/posix_time.hpp"

namespace quv::hal {
namespace {

// Frame k: a multi-frame transfer's middle frame (tail 0x00 | toggle) or a single frame (tail
// 0xC0), the number k in its first 4 bytes.
CanFrame numbered(uint32_t k, bool single) {
  CanFrame f;
  f.id = 0x08123414;
  f.len = 8;
  for (int i = 0; i < 4; ++i) f.data[i] = uint8_t(k >> (8 * i));
  f.data[4] = 0xA5;
  f.data[7] = single ? 0xC0 : 0x20;
  return f;
}
uint32_t number_of(const CanFrame& f) {
  return uint32_t(f.data[0]) | uint32_t(f.data[1]) << 8 | uint32_t(f.data[2]) << 16 | uint32_t(f.data[3]) << 24;
}

struct Link {
  LoopbackBus bus;
  LoopbackPort& tx = bus.attach();
  LoopbackPort& rx = bus.attach();
  SimulatedClock clock;
  FaultInjectionPort port;
  explicit Link(const LinkFaults& f) : port(rx, clock, f) {}
  // Sends n frames, 100 at a time, taking what has arrived after each batch.
  std::vector<CanFrame> run(uint32_t n, bool single = false, uint64_t step_us = 1000) {
    std::vector<CanFrame> out;
    CanFrame f;
    for (uint32_t k = 0; k < n; ++k) {
      EXPECT_TRUE(tx.send(numbered(k, single)));
      if (k % 100 == 99 || k + 1 == n) {
        while (port.receive(f)) out.push_back(f);
        clock.set(clock.now_us() + step_us);
      }
    }
    for (int i = 0; i < 100; ++i, clock.set(clock.now_us() + step_us))
      while (port.receive(f)) out.push_back(f);
    return out;
  }
};

// Within 5 standard deviations of n p.
void expect_binomial(uint64_t count, double n, double p, const char* what) {
  const double sd = std::sqrt(n * p * (1 - p));
  EXPECT_NEAR(double(count), n * p, 5 * sd) << what;
}

TEST(FaultInjectionPort, NoFaultsPassesEverythingInOrder) {
  Link l({});
  const std::vector<CanFrame> out = l.run(1000);
  ASSERT_EQ(out.size(), 1000u);
  for (uint32_t k = 0; k < 1000; ++k) EXPECT_EQ(number_of(out[k]), k);
  EXPECT_EQ(l.port.counters().passed, 1000u);
}

TEST(FaultInjectionPort, LossDropsAtItsRateAndKeepsTheOrder) {
  LinkFaults f;
  f.loss = 0.3;
  Link l(f);
  const std::vector<CanFrame> out = l.run(10000);
  expect_binomial(l.port.counters().lost, 10000, 0.3, "lost");
  EXPECT_EQ(out.size() + l.port.counters().lost, 10000u);
  for (size_t i = 1; i < out.size(); ++i) EXPECT_LT(number_of(out[i - 1]), number_of(out[i]));
}

TEST(FaultInjectionPort, DuplicatesComeRightAfterTheOriginal) {
  LinkFaults f;
  f.duplicate = 0.1;
  Link l(f);
  const std::vector<CanFrame> out = l.run(10000);
  expect_binomial(l.port.counters().duplicated, 10000, 0.1, "duplicated");
  EXPECT_EQ(out.size(), 10000u + l.port.counters().duplicated);
  uint64_t twins = 0;
  for (size_t i = 1; i < out.size(); ++i) {
    EXPECT_LE(number_of(out[i - 1]), number_of(out[i]));
    twins += number_of(out[i - 1]) == number_of(out[i]) ? 1 : 0;
  }
  EXPECT_EQ(twins, l.port.counters().duplicated);
}

TEST(FaultInjectionPort, ReorderSwapsNeighboursOnly) {
  LinkFaults f;
  f.reorder = 0.05;
  Link l(f);
  const std::vector<CanFrame> out = l.run(10000);
  EXPECT_GT(l.port.counters().reordered, 0u);
  std::vector<bool> seen(10000, false);
  uint64_t swapped = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const uint32_t k = number_of(out[i]);
    ASSERT_LT(k, 10000u);
    EXPECT_FALSE(seen[k]) << "delivered twice: " << k;
    seen[k] = true;
    EXPECT_LE(std::abs(int64_t(k) - int64_t(i)), 1) << "moved more than one place";
    swapped += k == i + 1 ? 1 : 0;
  }
  EXPECT_EQ(swapped, l.port.counters().reordered);
  // Every frame but possibly the very last held one arrives.
  EXPECT_GE(out.size(), 9999u);
}

TEST(FaultInjectionPort, CorruptionFlipsOnePayloadBitOfMultiFrameTransfersOnly) {
  LinkFaults f;
  f.corrupt = 0.2;
  Link multi(f);
  const std::vector<CanFrame> out = multi.run(5000, /*single=*/false);
  ASSERT_EQ(out.size(), 5000u);
  uint64_t flipped = 0;
  for (size_t i = 0; i < out.size(); ++i) {
    const CanFrame want = numbered(uint32_t(i), false);
    int bits = 0;
    for (int b = 0; b < 8; ++b) bits += __builtin_popcount(unsigned(out[i].data[b] ^ want.data[b]));
    EXPECT_LE(bits, 1);
    EXPECT_EQ(out[i].data[7], want.data[7]) << "the tail byte is never touched";
    flipped += bits;
  }
  EXPECT_EQ(flipped, multi.port.counters().corrupted);
  expect_binomial(flipped, 5000, 0.2, "corrupted");
  // A single-frame transfer has no transfer CRC: the CAN CRC would have caught the flip.
  Link single(f);
  const std::vector<CanFrame> out1 = single.run(5000, /*single=*/true);
  EXPECT_EQ(single.port.counters().corrupted, 0u);
  expect_binomial(single.port.counters().lost, 5000, 0.2, "lost as corrupted single frames");
  for (size_t i = 0; i < out1.size(); ++i) EXPECT_EQ(out1[i].data[4], 0xA5);
}

TEST(FaultInjectionPort, DelayAndJitterNeverEarlyNeverLateAndInOrder) {
  LinkFaults f;
  f.delay_us = 2000;
  f.jitter_us = 3000;
  LoopbackBus bus;
  LoopbackPort& tx = bus.attach();
  LoopbackPort& rx = bus.attach();
  SimulatedClock clock;
  FaultInjectionPort port(rx, clock, f);
  std::vector<uint64_t> sent_at(2000);
  uint32_t next = 0;
  CanFrame g;
  int64_t last = -1;
  for (uint64_t t = 0; t < 210000; t += 100) {  // one frame every 100 µs, polled every 100 µs
    clock.set(t);
    if (t % 100 == 0 && next < 2000) {
      sent_at[next] = t;
      tx.send(numbered(next++, false));
    }
    while (port.receive(g)) {
      const uint32_t k = number_of(g);
      EXPECT_EQ(int64_t(k), last + 1) << "in order";
      last = k;
      EXPECT_GE(t, sent_at[k] + 2000) << k;
      // In order, so a frame can wait behind a late one: at most delay + jitter after the
      // latest release before it, which is itself within delay + jitter of its sending.
      EXPECT_LE(t, sent_at[k] + 2000 + 3000 + 3000) << k;
    }
  }
  EXPECT_EQ(port.counters().passed, 2000u);
}

TEST(FaultInjectionPort, TheSameSeedTheSameRun) {
  LinkFaults f;
  f.loss = 0.1, f.duplicate = 0.05, f.reorder = 0.05, f.corrupt = 0.05, f.seed = 42;
  Link a(f), b(f);
  f.seed = 43;
  Link c(f);
  const std::vector<CanFrame> oa = a.run(3000), ob = b.run(3000), oc = c.run(3000);
  ASSERT_EQ(oa.size(), ob.size());
  for (size_t i = 0; i < oa.size(); ++i) EXPECT_EQ(0, std::memcmp(oa[i].data, ob[i].data, 8));
  bool differs = oa.size() != oc.size();
  for (size_t i = 0; !differs && i < oa.size(); ++i) differs = std::memcmp(oa[i].data, oc[i].data, 8) != 0;
  EXPECT_TRUE(differs);
}

TEST(FaultInjectionPort, InvalidFaultsMeanNone) {
  LinkFaults f;
  f.loss = 1.5;
  EXPECT_FALSE(f.valid());
  f.loss = std::nan("");
  EXPECT_FALSE(f.valid());
  f.loss = -0.1;
  EXPECT_FALSE(f.valid());
  f.loss = 1.0;
  EXPECT_TRUE(f.valid());
  LinkFaults bad;
  bad.duplicate = 2.0;
  Link l(bad);
  EXPECT_EQ(l.run(500).size(), 500u);
}

}  // namespace
}  // namespace quv::hal

namespace quv::hal {
namespace {

TEST(SeededRandom, IsSplitmix64AndItsDistributionsHoldTheirMoments) {
  SeededRandom r0(0);
  EXPECT_EQ(r0.next(), 0xE220A8397B1DCDAFull) << "splitmix64's first output for seed 0";
  SeededRandom r(7);
  double sum = 0, sum_n = 0, sum_n2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const double z = r.normal();
    ASSERT_TRUE(std::isfinite(z));
    sum_n += z, sum_n2 += z * z;
  }
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sum_n / n, 0.0, 5 / std::sqrt(double(n)));
  EXPECT_NEAR(sum_n2 / n, 1.0, 5 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace quv::hal
