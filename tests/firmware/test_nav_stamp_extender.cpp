// NavStampExtender: the compact navigation message's 24-bit stamps back to full ones, across
// wraps, for reordered samples, and after gaps where the low bits cannot tell the wraps apart.
#include <gtest/gtest.h>

#include "quv/fw/nav_stamp_extender.hpp"

namespace {

using quv::fw::NavStampExtender;
constexpr uint64_t kWrap = uint64_t{1} << 24;  // 16,777,216 us
constexpr uint32_t low24(uint64_t t) { return static_cast<uint32_t>(t & (kWrap - 1)); }

TEST(NavStampExtender, FirstSampleIsItsLowBits) {
  NavStampExtender x;
  EXPECT_EQ(x.extend(123456, 5), 123456u);
}

// 100 Hz samples over 200 s (twelve wraps), the sender's clock starting anywhere: every stamp
// comes back whole, on a receiver clock that runs apart from the sender's.
TEST(NavStampExtender, SteadySamplesAcrossManyWraps) {
  for (uint64_t start : {uint64_t{0}, kWrap - 5000, 3 * kWrap + 77, uint64_t{1} << 40}) {
    NavStampExtender x;
    const uint64_t first = x.extend(low24(start), 0);
    const uint64_t base = start - low24(start);  // the wraps before the first sample are not known
    EXPECT_EQ(first, start - base);
    for (uint64_t k = 1; k <= 20000; ++k) {
      const uint64_t t = start + k * 10000;
      ASSERT_EQ(x.extend(low24(t), 1000000 + k * 10003), t - base) << "start " << start << " k " << k;
    }
  }
}

// Across one wrap by hand: 16,777,000 then 500 us past the wrap is 716 us later.
TEST(NavStampExtender, OneWrapByHand) {
  NavStampExtender x;
  EXPECT_EQ(x.extend(16777000, 0), 16777000u);
  EXPECT_EQ(x.extend(500, 10000), kWrap + 500);
}

// A sample older than the last lands before it (where the flight controller's reorder check
// sees it) and does not move the reference: the next one still extends from the newest.
TEST(NavStampExtender, ReorderedSampleLandsBehindTheLast) {
  NavStampExtender x;
  x.extend(16777000, 0);
  ASSERT_EQ(x.extend(500, 10000), kWrap + 500);
  EXPECT_EQ(x.extend(low24(kWrap - 300), 10001), kWrap - 300) << "800 us before the last, across the wrap";
  EXPECT_EQ(x.extend(low24(kWrap + 10500), 20000), kWrap + 10500);
  // Older than the very first sample: the oldest stamp there is, never a wrap ahead.
  NavStampExtender y;
  y.extend(1000, 0);
  EXPECT_EQ(y.extend(low24(kWrap - 2000), 10), 0u);
}

// Half a wrap or more ahead, within a quarter wrap of our clock, is read as behind (a jump of
// 8 s in the navigation clock cannot happen in 4 s); after a quarter wrap of our own time without
// a sample, whatever the low bits say is ahead.
TEST(NavStampExtender, AfterALongGapTimeOnlyMovesForward) {
  NavStampExtender x;
  x.extend(1000000, 0);
  const uint64_t looks_behind = 1000000 + kWrap / 2 + 100;
  EXPECT_LT(x.extend(low24(looks_behind), NavStampExtender::kNearestWithin_us), 1000000u);
  NavStampExtender y;
  y.extend(1000000, 0);
  EXPECT_EQ(y.extend(low24(looks_behind), NavStampExtender::kNearestWithin_us + 1), looks_behind);
  // A sample 300 us "behind" after the gap is taken as almost a whole wrap ahead: a restarted or
  // long-silent navigation clock must not be refused as out of order forever.
  NavStampExtender z;
  z.extend(1000000, 0);
  EXPECT_EQ(z.extend(1000000 - 300, 60000000), 1000000 + kWrap - 300);
  // Our clock going backwards is no evidence of a short gap either.
  NavStampExtender w;
  w.extend(1000000, 5000000);
  EXPECT_EQ(w.extend(1000000 - 300, 4000000), 1000000 + kWrap - 300);
}

}  // namespace
