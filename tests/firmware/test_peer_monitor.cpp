// PeerMonitor against the DroneCAN rules it implements (uavcan.protocol.NodeStatus: offline after
// OFFLINE_TIMEOUT_MS = 3000 without a NodeStatus; a restart shows as an uptime that goes back).
#include <gtest/gtest.h>

#include "quv/fw/peer_monitor.hpp"

namespace quv::fw {
namespace {

constexpr uint64_t kS = 1000000;
constexpr uint32_t kOfflineUs = 3000000;

dronecan::NodeStatus status(uint32_t uptime, uint8_t health = dronecan::NodeStatus::kHealthOk) {
  dronecan::NodeStatus s;
  s.uptime_sec = uptime;
  s.health = health;
  return s;
}

TEST(PeerMonitor, OfflineOnlyAfterThreeSecondsOfSilence) {
  PeerMonitor m(kOfflineUs);
  EXPECT_FALSE(m.offline(20, 100 * kS)) << "never heard from: not judged";
  for (uint32_t k = 0; k <= 5; ++k) m.on_status(20, status(k), k * kS);
  EXPECT_FALSE(m.offline(20, 5 * kS + kOfflineUs)) << "exactly 3 s is still online";
  EXPECT_TRUE(m.offline(20, 5 * kS + kOfflineUs + 1));
  EXPECT_EQ(m.silent_for_us(20, 9 * kS), 4 * kS);
  m.on_status(20, status(9), 9 * kS);
  EXPECT_FALSE(m.offline(20, 9 * kS + 1)) << "back online with its next NodeStatus";
  EXPECT_FALSE(m.offline(21, 20 * kS));
}

TEST(PeerMonitor, UptimeGoingBackIsARestart) {
  PeerMonitor m(kOfflineUs);
  EXPECT_FALSE(m.on_status(20, status(100), 0));
  EXPECT_FALSE(m.on_status(20, status(100), kS)) << "the same uptime twice is no restart";
  EXPECT_FALSE(m.on_status(20, status(101), 2 * kS));
  EXPECT_TRUE(m.on_status(20, status(0), 3 * kS));
  EXPECT_FALSE(m.on_status(20, status(1), 4 * kS));
  ASSERT_NE(m.find(20), nullptr);
  EXPECT_EQ(m.find(20)->restarts, 1u);
  EXPECT_EQ(m.find(20)->uptime_sec, 1u);
}

TEST(PeerMonitor, KeepsHealthAndModeAndCountsWhatDoesNotFit) {
  PeerMonitor m(kOfflineUs);
  m.on_status(7, status(3, dronecan::NodeStatus::kHealthError), 0);
  ASSERT_EQ(m.count(), 1);
  EXPECT_EQ(m.at(0).node_id, 7);
  EXPECT_EQ(m.at(0).health, dronecan::NodeStatus::kHealthError);
  for (uint8_t id = 1; id <= PeerMonitor::kMaxPeers + 4; ++id) m.on_status(uint8_t(100 + id), status(1), 0);
  EXPECT_EQ(m.count(), PeerMonitor::kMaxPeers);
  EXPECT_EQ(m.untracked(), 5u);
  EXPECT_EQ(m.find(100 + PeerMonitor::kMaxPeers), nullptr);
  EXPECT_NE(m.find(7), nullptr) << "a node already known stays known";
}

TEST(PeerMonitor, ZeroTimeoutNeverJudgesOffline) {
  PeerMonitor m(0);
  m.on_status(20, status(0), 0);
  EXPECT_FALSE(m.offline(20, 1000 * kS));
}

}  // namespace
}  // namespace quv::fw
