// hal/posix: the clocks, absolute sleeps, readiness waits and stop signals the host programs use.
#include <gtest/gtest.h>

#include <signal.h>
#include <time.h>
#include <unistd.h>

#include "quv/hal/posix_time.hpp"

namespace quv::hal {
namespace {

TEST(PosixTime, SimulatedClockIsWhatItIsSetTo) {
  SimulatedClock c;
  EXPECT_EQ(0u, c.now_us());
  c.set(123456789);
  EXPECT_EQ(123456789u, c.now_us());
  const Clock& as_clock = c;
  EXPECT_EQ(123456789u, as_clock.now_us());
}

TEST(PosixTime, MonotonicClockAndAbsoluteSleep) {
  MonotonicClock c;
  const uint64_t t0 = c.now_us();
  uint64_t prev = t0;
  for (int i = 0; i < 1000; ++i) {
    const uint64_t t = c.now_us();
    ASSERT_GE(t, prev);
    prev = t;
  }
  const uint64_t deadline = c.now_us() + 20000;
  sleep_until_us(deadline);
  const uint64_t t1 = c.now_us();
  EXPECT_GE(t1, deadline);
  EXPECT_LT(t1, deadline + 2000000);  // wide: shared machines
  sleep_until_us(t0);                 // a deadline in the past returns at once
  EXPECT_LT(c.now_us() - t1, 1000000u);
}

TEST(PosixTime, RealTimeClockIsTheEpochTime) {
  const uint64_t before = uint64_t(time(nullptr)) * 1000000u;
  const uint64_t t = RealTimeClock().now_us();
  const uint64_t after = (uint64_t(time(nullptr)) + 1) * 1000000u;
  EXPECT_GE(t, before);
  EXPECT_LE(t, after);
}

TEST(PosixTime, WaitReadable) {
  int p[2];
  ASSERT_EQ(0, pipe(p));
  EXPECT_FALSE(wait_readable(p[0], 0));
  EXPECT_FALSE(wait_readable(p[0], 10));
  ASSERT_EQ(1, write(p[1], "x", 1));
  EXPECT_TRUE(wait_readable(p[0], 0));
  EXPECT_TRUE(wait_readable(p[0], 1000));
  close(p[0]);
  close(p[1]);
}

TEST(PosixTime, StopHandlers) {
  install_stop_handlers();
  EXPECT_FALSE(stop_requested());
  ASSERT_EQ(0, raise(SIGTERM));  // caught: the process goes on
  EXPECT_TRUE(stop_requested());
}

}  // namespace
}  // namespace quv::hal
