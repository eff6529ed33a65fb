// The failsafe texts an operator reads in the LogMessage, one per kind, written out by hand, and
// their cut at the buffer's end (LogMessage holds 90 characters).
#include <gtest/gtest.h>

#include <string>

#include "quv/fw/failsafe_cause.hpp"

namespace quv::fw {
namespace {

std::string text_of(FailsafeCause c, size_t capacity = 120) {
  char buf[120];
  const size_t n = describe_failsafe(c, 1000000, 500000, buf, capacity);
  EXPECT_EQ(n, std::string(buf).size());
  return buf;
}

TEST(DescribeFailsafe, EveryKind) {
  using K = FailsafeKind;
  EXPECT_EQ(text_of({K::kNone, 0, 0}), "failsafe: none");
  EXPECT_EQ(text_of({K::kNavStale, 20, 110000}), "failsafe: no navigation state for 110 ms");
  EXPECT_EQ(text_of({K::kNavImplausible, 20, 250999}),
            "failsafe: no valid navigation state for 250 ms (implausible or non-finite)");
  EXPECT_EQ(text_of({K::kAttitude, 20, 1550}),
            "failsafe: attitude beyond the model's validity (|phi| or |theta| 1550 mrad)");
  EXPECT_EQ(text_of({K::kNavNodeOffline, 20, 3010000}),
            "failsafe: navigation node 20 offline (no NodeStatus for 3010 ms)");
  EXPECT_EQ(text_of({K::kEscSilent, 3, 600000}), "failsafe: ESC 3 (M4) silent for 600 ms");
  EXPECT_EQ(text_of({K::kEscErrors, 0, 12}), "failsafe: ESC 0 (M1) errors: 12 new within 1000 ms");
  EXPECT_EQ(text_of({K::kEscSpeed, 1, 1500}), "failsafe: ESC 1 (M2) speed: 1500 rpm from its command for over 500 ms");
  EXPECT_EQ(text_of({K::kEscNodeOffline, 21, 4000000}), "failsafe: ESC node 21 offline (no NodeStatus for 4000 ms)");
}

TEST(DescribeFailsafe, CutAtTheBuffer) {
  EXPECT_EQ(text_of({FailsafeKind::kEscSilent, 2, 510000}, 16), "failsafe: ESC 2");
  EXPECT_EQ(text_of({FailsafeKind::kEscSilent, 2, 510000}, 1), "");
}

}  // namespace
}  // namespace quv::fw
