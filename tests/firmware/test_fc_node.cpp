// FcNode on the in-process loopback bus, fed hand-made frames: what it puts on the bus (decoded
// here from the facts file, not by the codec alone), how it counts bad frames, and that nothing
// that is rejected changes what it commands. Where state must be untouched, FcNode is compared
// bit for bit with a FlightController twin that got only the good messages.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <vector>

#include "fc_test_support.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"

namespace quv::fwtest {
namespace {

using dronecan::ArmCommand;
using dronecan::EscStatus;
using dronecan::NavigationState;
using dronecan::NodeStatus;
using dronecan::RxReject;
using dronecan::RxStats;
using dronecan::TrajectoryCommand;
using dronecan::TrajectorySetpoint;
using fw::FlightController;
using fw::FlightMode;
using fw::Rejection;

constexpr uint8_t kModeBits = 0x7;
constexpr uint16_t kBitNavFresh = 1u << 3, kBitSetpointFresh = 1u << 4, kBitHolding = 1u << 5,
                   kBitSaturated = 1u << 6, kBitLawRejected = 1u << 7;

// FcNode and a FlightController twin that gets the same good messages at the same times.
struct Pair {
  Rig rig;
  FlightController twin{fw::default_fc_config()};

  void nav(uint64_t t, const NavigationState& m) {
    rig.nav(t, m);
    EXPECT_EQ(twin.on_nav(kNavNode, m, t), Rejection::kNone);
  }
  void arm(uint64_t t, uint8_t mode) {
    rig.send(arm_msg(mode), kCommander);
    rig.poll(t);
    EXPECT_EQ(twin.on_arm_command(kCommander, arm_msg(mode), t), Rejection::kNone);
  }
  void setpoint(uint64_t t, const TrajectorySetpoint& s) {
    rig.send(s, kCommander);
    rig.poll(t);
    EXPECT_EQ(twin.on_setpoint(kCommander, s, t), Rejection::kNone);
  }
  // The same command, bit for bit; with `counters`, also the same counters (when the bad input
  // was dropped before the app, so that the app must not have counted it either).
  ::testing::AssertionResult tick_same(uint64_t t, bool counters = true) {
    const fw::StepOutput a = rig.tick(t), b = twin.step(t);
    ::testing::AssertionResult r = same_bits(a, b);
    if (!r) return r << " at t=" << t;
    if (counters && !same_counters(rig.ctl().counters(), twin.counters()))
      return ::testing::AssertionFailure() << "counters differ at t=" << t;
    if (rig.ctl().mode() != twin.mode()) return ::testing::AssertionFailure() << "modes differ";
    return ::testing::AssertionSuccess();
  }
};

// ---------------------------------------------------------------------------------------------
// 1. Boot

TEST(FcNodeBoot, DisarmedAndAZeroRawCommandOnTheBusEveryTick) {
  Rig rig;
  for (int k = 0; k < 300; ++k) {
    const uint64_t t = k * kPeriodUs;
    if (k >= 150) rig.nav(t, moving_nav(t, 1.0f));  // fresh navigation alone does not arm it
    rig.tick(t);
  }
  ASSERT_EQ(rig.raw.size(), 300u);
  for (const RawRecord& r : rig.raw) EXPECT_TRUE(all_zero(r.raw)) << "t=" << r.t_us;
  ASSERT_FALSE(rig.status.empty());
  for (const StatusRecord& s : rig.status) {
    EXPECT_EQ(s.s.vssc & kModeBits, 0) << "disarmed";
    EXPECT_EQ(s.s.health, NodeStatus::kHealthOk);
    EXPECT_EQ(s.s.mode, NodeStatus::kModeOperational);
  }
  EXPECT_EQ(rig.ctl().mode(), FlightMode::Disarmed);
}

// ---------------------------------------------------------------------------------------------
// 2. Arming over the bus; the mode is read back from the NodeStatus the FC sends.

TEST(FcNodeArming, RefusalsAndAcceptanceSeenOnTheBus) {
  Rig rig;
  uint64_t t = 0;
  auto step = [&](auto&& send) {
    t += kPeriodUs;
    send();
    rig.poll(t);
    return rig.tick(t);
  };
  // No navigation yet.
  step([&] { rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander); });
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kArmWithoutFreshNav), 1u);
  // Stale navigation (one sample, then 200 ms).
  step([&] { rig.send(nav_msg(t), kNavNode); });
  t += 2 * kNavTimeoutUs;
  step([&] { rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander); });
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kArmWithoutFreshNav), 2u);
  // Fresh from now on; refusals for the sender, the target, the mode, the missing trajectory.
  step([&] { rig.send(nav_msg(t), kNavNode); });
  step([&] { rig.send(arm_msg(ArmCommand::kModeArmedHold), kStranger); rig.send(nav_msg(t), kNavNode); });
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kCommandFromUnknownNode), 1u);
  step([&] { rig.send(arm_msg(ArmCommand::kModeArmedHold, 11), kCommander); rig.send(nav_msg(t), kNavNode); });
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kCommandNotForUs), 1u);
  step([&] { rig.send(arm_msg(9), kCommander); rig.send(nav_msg(t), kNavNode); });
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kCommandInvalid), 1u);
  step([&] { rig.send(arm_msg(ArmCommand::kModeTrackBuiltin), kCommander); rig.send(nav_msg(t), kNavNode); });
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kArmWithoutTrajectory), 1u);
  for (const RawRecord& r : rig.raw) EXPECT_TRUE(all_zero(r.raw));
  for (const StatusRecord& s : rig.status) EXPECT_EQ(s.s.vssc & kModeBits, 0) << "still disarmed at " << s.t_us;
  // Accepted: the status goes out in the same tick, with the new mode.
  const size_t before = rig.status.size();
  step([&] { rig.send(nav_msg(t), kNavNode); rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander); });
  ASSERT_EQ(rig.status.size(), before + 1);
  EXPECT_EQ(rig.status.back().t_us, t);
  EXPECT_EQ(rig.status.back().s.vssc & kModeBits, 1) << "hold";
  // Builtin with a trajectory.
  step([&] {
    rig.send(nav_msg(t), kNavNode);
    rig.send(traj_msg(), kCommander);
    rig.send(arm_msg(ArmCommand::kModeTrackBuiltin), kCommander);
  });
  EXPECT_EQ(rig.status.back().t_us, t);
  EXPECT_EQ(rig.status.back().s.vssc & kModeBits, 3) << "track-builtin";
  // Disarm with stale navigation still works.
  t += 5 * kNavTimeoutUs;
  step([&] { rig.send(arm_msg(ArmCommand::kModeDisarmed), kCommander); });
  EXPECT_EQ(rig.status.back().t_us, t);
  EXPECT_EQ(rig.status.back().s.vssc & kModeBits, 0);
  EXPECT_TRUE(all_zero(rig.raw.back().raw));
  EXPECT_EQ(rig.ctl().counters().commands_accepted, 4u);  // hold, trajectory, builtin, disarm
}

// ---------------------------------------------------------------------------------------------
// 3. Navigation state over the bus

TEST(FcNodeNav, BadSamplesOverTheBusAreCountedAndLeaveNoTrace) {
  Pair p;
  p.nav(0, nav_msg(0));
  p.arm(0, ArmCommand::kModeArmedHold);
  ASSERT_TRUE(p.tick_same(0));
  uint32_t non_finite = 0, attitude = 0, unknown = 0, old = 0;
  for (int k = 1; k < 80; ++k) {
    const uint64_t t = k * kPeriodUs;
    p.nav(t, moving_nav(t, 0.05f * k));
    NavigationState bad = moving_nav(t + 3000, 4.0f);
    uint8_t src = kNavNode;
    switch (k % 4) {
      case 0: *nav_field(bad, (k / 4) % 10) = (k / 4) % 2 ? kNaN : -kInf; ++non_finite; break;
      case 1: bad.theta = k % 8 == 1 ? 1.5f : -1.7f; ++attitude; break;
      case 2: src = kStranger; ++unknown; break;
      default: bad.timestamp_usec = t - 1; ++old;
    }
    p.rig.send(bad, src);
    p.rig.poll(t);
    ASSERT_TRUE(p.tick_same(t, false)) << k;
    ASSERT_FALSE(all_zero(p.rig.raw.back().raw)) << "a live command, so a used sample would show";
  }
  const fw::FcCounters& c = p.rig.ctl().counters();
  EXPECT_EQ(c.count(Rejection::kNavNonFinite), non_finite);
  EXPECT_EQ(c.count(Rejection::kNavAttitude), attitude);
  EXPECT_EQ(c.count(Rejection::kNavFromUnknownNode), unknown);
  EXPECT_EQ(c.count(Rejection::kNavOutOfOrder), old);
  EXPECT_EQ(c.nav_accepted, 80u);
  EXPECT_EQ(p.rig.fc().last_nav_stamp_us(), 79 * kPeriodUs);
}

// The compact navigation message flies the same as the full one with the same values: the
// FcNode gets CompactNavigationState, its twin the state expand() makes of it with the full stamp,
// and the commands agree bit for bit, across a wrap of the 24-bit stamp (the clock starts 0.5 s
// before it). A compact sample from another node, and one older than the last, are refused as the
// full message's would be.
TEST(FcNodeNav, CompactNavigationFliesLikeTheFullStateAcrossTheStampWrap) {
  Pair p;
  const uint64_t t0 = (uint64_t{1} << 24) - 500000;
  const auto compact_at = [](uint64_t t, float k) {
    dronecan::CompactNavigationState c;
    EXPECT_TRUE(dronecan::compact_from(moving_nav(t, k), c));
    return c;
  };
  const auto both = [&](uint64_t t, float k) {
    const dronecan::CompactNavigationState c = compact_at(t, k);
    p.rig.send(c, kNavNode);
    p.rig.poll(t);
    EXPECT_EQ(p.twin.on_nav(kNavNode, dronecan::expand(c, t), t), Rejection::kNone) << t;
  };
  both(t0, 0.0f);
  p.arm(t0, ArmCommand::kModeArmedHold);
  ASSERT_TRUE(p.tick_same(t0));
  for (int k = 1; k < 120; ++k) {  // 1.2 s: the wrap comes at k = 50
    const uint64_t t = t0 + k * kPeriodUs;
    both(t, 0.05f * k);
    if (k % 3 == 0) p.rig.send(compact_at(t, 3.0f), kStranger);
    if (k % 3 == 1) p.rig.send(compact_at(t - 2 * kPeriodUs, 3.0f), kNavNode);  // older than the last
    p.rig.poll(t);
    ASSERT_TRUE(p.tick_same(t, false)) << k;
    ASSERT_EQ(p.rig.fc().last_nav_stamp_us(), t) << "the full stamp, wrap or not";
  }
  const fw::FcCounters& c = p.rig.ctl().counters();
  EXPECT_EQ(c.nav_accepted, 120u);
  EXPECT_EQ(c.count(Rejection::kNavFromUnknownNode), 39u);
  EXPECT_EQ(c.count(Rejection::kNavOutOfOrder), 40u);
  EXPECT_FALSE(all_zero(p.rig.raw.back().raw));
}

// ---------------------------------------------------------------------------------------------
// 4. Stale navigation while armed

TEST(FcNodeFailsafe, StaleNavigationGivesFailsafeOnTheBusUntilRearmed) {
  Rig rig;
  rig.nav(0, nav_msg(0));
  rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  rig.poll(0);
  const uint64_t last_nav = 1000000, first_stale = last_nav + kNavTimeoutUs + kPeriodUs;
  for (uint64_t t = 0; t <= 3000000; t += kPeriodUs) {
    if (t <= last_nav || t >= 2000000) rig.nav(t, moving_nav(t, 1.0f));  // a gap, then nav comes back
    rig.tick(t);
  }
  bool live_before = false;
  for (const RawRecord& r : rig.raw) {
    if (r.t_us < first_stale) live_before |= !all_zero(r.raw);
    else EXPECT_TRUE(all_zero(r.raw)) << "thrusters must stay stopped, t=" << r.t_us;
  }
  EXPECT_TRUE(live_before);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::FailsafeNav);
  EXPECT_EQ(rig.ctl().counters().failsafe_entries, 1u);
  ASSERT_EQ(rig.logs.size(), 1u) << "the reason, once";
  EXPECT_EQ(rig.logs[0].t_us, first_stale);
  EXPECT_EQ(rig.logs[0].level, dronecan::LogMessage::kError);
  EXPECT_EQ(rig.logs[0].text, "failsafe: no navigation state for 110 ms");
  // The status of the failsafe goes out in the tick it happens, and every one after says so.
  bool seen = false;
  for (const StatusRecord& s : rig.status) {
    if (s.t_us < first_stale) {
      EXPECT_EQ(s.s.vssc & kModeBits, 1) << s.t_us;
      EXPECT_NE(s.s.health, NodeStatus::kHealthError);
      continue;
    }
    if (!seen) {
      EXPECT_EQ(s.t_us, first_stale) << "at once on the mode change";
    }
    seen = true;
    EXPECT_EQ(s.s.vssc & kModeBits, 4) << s.t_us;
    EXPECT_EQ(s.s.health, NodeStatus::kHealthError);
    EXPECT_EQ((s.s.vssc & kBitNavFresh) != 0, s.t_us >= 2000000) << "nav fresh bit at " << s.t_us;
  }
  EXPECT_TRUE(seen);
  // Re-armed.
  rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  rig.nav(3010000, moving_nav(3010000, 1.0f));
  rig.tick(3010000);
  EXPECT_EQ(rig.status.back().t_us, 3010000u);
  EXPECT_EQ(rig.status.back().s.vssc & kModeBits, 1);
  EXPECT_NE(rig.status.back().s.health, NodeStatus::kHealthError);
}

// The program stopping mid-flight: a zero RawCommand at once (not only the ESCs' timeout), a
// NodeStatus that says disarmed, and it stays disarmed with nothing of the old plan.
TEST(FcNodeShutdown, StoppingMidFlightSendsAZeroCommandAtOnce) {
  Rig rig;
  rig.nav(0, nav_msg(0));
  rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  rig.poll(0);
  uint64_t t = 0;
  for (; t <= 500000; t += kPeriodUs) rig.nav_tick(t, moving_nav(t, 1.0f));
  ASSERT_FALSE(all_zero(rig.raw.back().raw)) << "holding against the motion needs thrust";
  const size_t statuses = rig.status.size();
  rig.nav(t, moving_nav(t, 1.0f));
  const fw::StepOutput out = rig.shutdown(t);
  EXPECT_TRUE(all_zero(out.raw));
  ASSERT_EQ(rig.raw.back().t_us, t);
  EXPECT_TRUE(all_zero(rig.raw.back().raw));
  ASSERT_GT(rig.status.size(), statuses) << "the mode change is told at once";
  EXPECT_EQ(rig.status.back().s.vssc & kModeBits, 0);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::Disarmed);
  rig.nav(t + kPeriodUs, moving_nav(t + kPeriodUs, 1.0f));
  EXPECT_TRUE(all_zero(rig.tick(t + kPeriodUs).raw)) << "and stays disarmed";
}

// ---------------------------------------------------------------------------------------------
// 4b. The ESC failsafe: reports from the ESC node (docs/bus.md) judged against what was sent

constexpr uint32_t kEscStatusTimeoutUs = 500000;  // README failsafe table: silent for 500 ms
constexpr uint32_t kEscSpeedFaultUs = 500000;     // speed off by > 25 % of omega_max for 500 ms
constexpr double kOmegaMaxRpm = 3900.0;           // thruster_params.hpp: ±8191 steps = ±3900 rpm

// Hold armed at t = 0 with the four ESCs reporting at 10 Hz what they were last sent (an ESC that
// keeps up); `report` may change or drop a report (false: that ESC sends nothing).
struct EscFlight {
  Rig rig;
  uint32_t errors[4] = {0, 0, 0, 0};
  template <class Report> void fly(uint64_t from, uint64_t to, Report&& report) {
    for (uint64_t t = from; t <= to; t += kPeriodUs) {
      if (t % 100000 == 0) {
        for (uint8_t i = 0; i < 4; ++i) {
          EscStatus s;
          const int16_t sent = rig.raw.empty() ? 0 : rig.raw.back().raw[i];
          s.rpm = static_cast<int32_t>(std::lround(sent * kOmegaMaxRpm / 8191.0));
          s.esc_index = i;
          s.error_count = errors[i];
          if (report(t, s)) rig.send(s, kNavNode);
        }
      }
      rig.nav(t, moving_nav(t, 1.0f));
      rig.tick(t);
    }
  }
  void arm(uint64_t t) {
    rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
    rig.nav(t, moving_nav(t, 1.0f));
  }
  const StatusRecord* first_status_in(FlightMode m) const {
    for (const StatusRecord& s : rig.status)
      if (s.mode_at_tick == m) return &s;
    return nullptr;
  }
  uint64_t last_live_command_us() const {
    uint64_t last = 0;
    for (const RawRecord& r : rig.raw)
      if (!all_zero(r.raw)) last = r.t_us;
    return last;
  }
};

auto every_report = [](uint64_t, EscStatus&) { return true; };

TEST(FcNodeEscFailsafe, EscsThatKeepUpFlyOn) {
  EscFlight f;
  f.fly(0, 0, every_report);
  f.arm(0);
  f.fly(kPeriodUs, 5000000, every_report);
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::Hold);
  EXPECT_EQ(f.rig.ctl().counters().esc_failsafe_entries, 0u);
  EXPECT_EQ(f.rig.ctl().escs().seen_mask(), 0xF);
  EXPECT_GT(f.last_live_command_us(), 4900000u) << "holding against the motion needs thrust";
  EXPECT_TRUE(f.rig.logs.empty());
}

TEST(FcNodeEscFailsafe, AnEscGoneSilentStopsAllFourWithTheReasonOnTheBus) {
  EscFlight f;
  f.fly(0, 0, every_report);
  f.arm(0);
  // ESC 2's last report is at 1.0 s: it is silent for more than 500 ms from the tick after 1.5 s.
  auto esc2_stops = [](uint64_t t, EscStatus& s) { return s.esc_index != 2 || t <= 1000000; };
  f.fly(kPeriodUs, 3000000, esc2_stops);
  const uint64_t first_fault = 1000000 + kEscStatusTimeoutUs + kPeriodUs;
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::FailsafeEsc);
  EXPECT_EQ(f.rig.ctl().counters().esc_failsafe_entries, 1u);
  EXPECT_EQ(f.rig.ctl().counters().failsafe_entries, 1u);
  EXPECT_EQ(f.last_live_command_us(), first_fault - kPeriodUs) << "the last live command is the tick before";
  for (const RawRecord& r : f.rig.raw) {
    if (r.t_us >= first_fault) {
      EXPECT_TRUE(all_zero(r.raw)) << "t=" << r.t_us;
    }
  }
  // NodeStatus: mode 5 and ERROR in the tick it happened, and in every one after.
  const StatusRecord* s = f.first_status_in(FlightMode::FailsafeEsc);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->t_us, first_fault);
  for (const StatusRecord& r : f.rig.status) {
    if (r.t_us < first_fault) continue;
    EXPECT_EQ(r.s.vssc & kModeBits, 5) << r.t_us;
    EXPECT_EQ(r.s.health, NodeStatus::kHealthError) << r.t_us;
  }
  // And a LogMessage that names the ESC and the reason, once.
  ASSERT_EQ(f.rig.logs.size(), 1u);
  EXPECT_EQ(f.rig.logs[0].t_us, first_fault);
  EXPECT_EQ(f.rig.logs[0].level, dronecan::LogMessage::kError);
  EXPECT_EQ(f.rig.logs[0].text, "failsafe: ESC 2 (M3) silent for 510 ms");
  // Re-arming is refused while ESC 2 stays silent ...
  f.arm(3010000);
  f.fly(3010000, 3100000, esc2_stops);
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::FailsafeEsc);
  EXPECT_EQ(f.rig.ctl().counters().rejected[static_cast<int>(Rejection::kArmWithSilentEsc)], 1u);
  // ... and taken once it reports again; the thrusters run again.
  f.fly(3110000, 3200000, every_report);
  f.arm(3210000);
  f.fly(3210000, 4000000, every_report);
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::Hold);
  EXPECT_GT(f.last_live_command_us(), 3900000u);
  EXPECT_EQ(f.rig.ctl().counters().esc_failsafe_entries, 1u);
}

TEST(FcNodeEscFailsafe, AnEscThatNeverReportedIsNotSilent) {
  // A bus whose ESCs send no Status (not every ESC does) must still fly.
  EscFlight f;
  auto no_esc3 = [](uint64_t, EscStatus& s) { return s.esc_index != 3; };
  f.fly(0, 0, no_esc3);
  f.arm(0);
  f.fly(kPeriodUs, 2000000, no_esc3);
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::Hold);
  EXPECT_EQ(f.rig.ctl().escs().seen_mask(), 0x7);
}

TEST(FcNodeEscFailsafe, AnEscFarFromItsCommandForHalfASecond) {
  EscFlight f;
  f.fly(0, 0, every_report);
  f.arm(0);
  // From 1.0 s ESC 1 reports 1,500 rpm more than it was sent (stuck, or its propeller lost):
  // beyond the 975 rpm tolerance (25 % of 3,900).
  auto esc1_off = [](uint64_t t, EscStatus& s) {
    if (s.esc_index == 1 && t >= 1000000) s.rpm += 1500;
    return true;
  };
  f.fly(kPeriodUs, 2000000, esc1_off);
  const uint64_t first_fault = 1000000 + kEscSpeedFaultUs + kPeriodUs;
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::FailsafeEsc);
  EXPECT_EQ(f.last_live_command_us(), first_fault - kPeriodUs);
  ASSERT_EQ(f.rig.logs.size(), 1u);
  EXPECT_EQ(f.rig.logs[0].t_us, first_fault);
  EXPECT_EQ(f.rig.logs[0].text.rfind("failsafe: ESC 1 (M2) speed: 1", 0), 0u) << f.rig.logs[0].text;
  EXPECT_NE(f.rig.logs[0].text.find(" rpm from its command for over 500 ms"), std::string::npos) << f.rig.logs[0].text;
}

TEST(FcNodeEscFailsafe, SpeedWithinToleranceIsNoFault) {
  EscFlight f;
  f.fly(0, 0, every_report);
  f.arm(0);
  auto esc1_lags = [](uint64_t, EscStatus& s) {
    if (s.esc_index == 1) s.rpm += 900;  // within 975 rpm
    return true;
  };
  f.fly(kPeriodUs, 3000000, esc1_lags);
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::Hold);
}

TEST(FcNodeEscFailsafe, RisingErrorCountStopsTheThrusters) {
  EscFlight f;
  f.fly(0, 0, every_report);
  f.arm(0);
  // ESC 0 counts 3 errors per report from 1.0 s: 30 a second, more than 10 within 1 s.
  auto esc0_errors = [&f](uint64_t t, EscStatus& s) {
    if (s.esc_index == 0 && t >= 1000000) s.error_count = f.errors[0] += 3;
    return true;
  };
  f.fly(kPeriodUs, 3000000, esc0_errors);
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::FailsafeEsc);
  const uint64_t last = f.last_live_command_us();
  EXPECT_GE(last, 1000000u);
  EXPECT_LT(last, 2000000u) << "within the first second of errors";
  ASSERT_EQ(f.rig.logs.size(), 1u);
  EXPECT_EQ(f.rig.logs[0].text.rfind("failsafe: ESC 0 (M1) errors: ", 0), 0u) << f.rig.logs[0].text;
  EXPECT_NE(f.rig.logs[0].text.find(" new within 1000 ms"), std::string::npos) << f.rig.logs[0].text;
}

TEST(FcNodeEscFailsafe, AFewErrorsASecondAreNoFault) {
  EscFlight f;
  f.fly(0, 0, every_report);
  f.arm(0);
  auto esc0_errors = [&f](uint64_t t, EscStatus& s) {
    if (s.esc_index == 0 && t % 200000 == 0) s.error_count = ++f.errors[0];  // 5 a second
    return true;
  };
  f.fly(kPeriodUs, 4000000, esc0_errors);
  EXPECT_EQ(f.rig.ctl().mode(), FlightMode::Hold);
  EXPECT_GE(f.errors[0], 19u);
}

// ---------------------------------------------------------------------------------------------
// 4c. Peers: the nodes the flight depends on, by their NodeStatus (offline after 3 s of silence)

constexpr uint64_t kOfflineUs = 3000000;  // DroneCAN's OFFLINE_TIMEOUT_MS

NodeStatus peer_status(uint32_t uptime) {
  NodeStatus s;
  s.uptime_sec = uptime;
  return s;
}

// Armed hold from t = 0 with navigation from node 20 every period and NodeStatus from `beating`
// nodes every second up to `last_beat_us`.
void fly_with_beats(Rig& rig, const std::vector<uint8_t>& beating, uint64_t last_beat_us, uint64_t to_us) {
  rig.nav(0, moving_nav(0, 1.0f));
  rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  rig.poll(0);
  for (uint64_t t = 0; t <= to_us; t += kPeriodUs) {
    if (t % 1000000 == 0 && t <= last_beat_us)
      for (uint8_t id : beating) rig.send(peer_status(uint32_t(t / 1000000)), id);
    rig.nav_tick(t, moving_nav(t, 1.0f));
  }
}

TEST(FcNodePeers, TheNavigationNodeGoingOfflineStopsTheThrusters) {
  Rig rig;
  fly_with_beats(rig, {kNavNode}, 2000000, 6000000);
  // Its last NodeStatus at 2 s; silent for more than 3 s from the tick after 5 s. Its navigation
  // states kept coming: a node that stopped its heartbeat is hung or restarting, not trusted.
  const uint64_t first = 2000000 + kOfflineUs + kPeriodUs;
  EXPECT_EQ(rig.ctl().mode(), FlightMode::FailsafeNav);
  EXPECT_EQ(rig.ctl().last_failsafe().kind, fw::FailsafeKind::kNavNodeOffline);
  for (const RawRecord& r : rig.raw) {
    EXPECT_EQ(all_zero(r.raw), r.t_us >= first) << "t=" << r.t_us;
  }
  ASSERT_EQ(rig.logs.size(), 1u);
  EXPECT_EQ(rig.logs[0].t_us, first);
  EXPECT_EQ(rig.logs[0].text, "failsafe: navigation node 20 offline (no NodeStatus for 3010 ms)");
  // Arming is refused until it is back.
  rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  rig.nav_tick(6010000, moving_nav(6010000, 1.0f));
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kArmWithoutFreshNav), 1u);
  rig.send(peer_status(6), kNavNode);
  rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  rig.nav_tick(6020000, moving_nav(6020000, 1.0f));
  EXPECT_EQ(rig.ctl().mode(), FlightMode::Hold);
}

TEST(FcNodePeers, TheEscNodeGoingOfflineStopsTheThrusters) {
  // ESCs on their own node (21) that send no esc.Status: their NodeStatus is all there is.
  fw::FcConfig cfg = fw::default_fc_config();
  cfg.nodes.escs = 21;
  Rig rig(cfg);
  fly_with_beats(rig, {kNavNode, 21}, 1000000, 5000000);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::FailsafeNav) << "node 20 stopped beating too: it is checked first";
  // Only the ESC node stops.
  Rig rig2(cfg);
  rig2.nav(0, moving_nav(0, 1.0f));
  rig2.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
  rig2.poll(0);
  for (uint64_t t = 0; t <= 5000000; t += kPeriodUs) {
    if (t % 1000000 == 0) {
      rig2.send(peer_status(uint32_t(t / 1000000)), kNavNode);
      if (t <= 1000000) rig2.send(peer_status(uint32_t(t / 1000000)), 21);
    }
    rig2.nav_tick(t, moving_nav(t, 1.0f));
  }
  EXPECT_EQ(rig2.ctl().mode(), FlightMode::FailsafeEsc);
  EXPECT_EQ(rig2.ctl().counters().esc_failsafe_entries, 1u);
  ASSERT_EQ(rig2.logs.size(), 1u);
  EXPECT_EQ(rig2.logs[0].t_us, 1000000 + kOfflineUs + kPeriodUs);
  EXPECT_EQ(rig2.logs[0].text, "failsafe: ESC node 21 offline (no NodeStatus for 3010 ms)");
}

TEST(FcNodePeers, OtherNodesAndNodesNeverHeardFromDoNotMatter) {
  Rig rig;
  // A commander that beats and goes (quv-cmd exits after arming), a stranger that stops, and the
  // navigation node that never sent a NodeStatus: the flight goes on.
  fly_with_beats(rig, {kCommander, kStranger}, 1000000, 6000000);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::Hold);
  EXPECT_TRUE(rig.logs.empty());
  EXPECT_EQ(rig.ctl().peers().count(), 2);
}

TEST(FcNodePeers, ARestartShowsAsAnUptimeGoingBack) {
  Rig rig;
  rig.send(peer_status(500), kNavNode);
  rig.poll(0);
  rig.send(peer_status(501), kNavNode);
  rig.poll(1000000);
  rig.send(peer_status(0), kNavNode);
  rig.poll(2000000);
  EXPECT_EQ(rig.fc().counters().peer_restarts, 1u);
  EXPECT_EQ(rig.fc().counters().peer_status_received, 3u);
  ASSERT_NE(rig.ctl().peers().find(kNavNode), nullptr);
  EXPECT_EQ(rig.ctl().peers().find(kNavNode)->restarts, 1u);
}

// ---------------------------------------------------------------------------------------------
// 5. Setpoints over the bus

TEST(FcNodeSetpoint, BadSetpointsCountedAndHoldShownInNodeStatus) {
  Pair p;
  p.nav(0, nav_msg(0));
  p.arm(0, ArmCommand::kModeTrackSetpoint);
  p.setpoint(0, setpoint_msg(1, 2, -3, 0.4f, 0.2f, -0.1f));
  ASSERT_TRUE(p.tick_same(0));
  const TrajectorySetpoint bad[] = {setpoint_msg(kNaN, 0, 0), setpoint_msg(0, 0, 0, 0, kInf, 0),
                                    setpoint_msg(0, 0, 0, 0, 0, 0, 0, 0, -kInf), setpoint_msg(0, 1001, 0),
                                    setpoint_msg(0, 0, 0, 2, 2, 0), setpoint_msg(0, 0, 0, 0, 0, 0, 0, 1.9f, 0.9f)};
  // Setpoints come for 0.3 s, good and bad; then only bad ones: after 500 ms of no good one it
  // holds the last good one's position.
  const uint64_t last_good = 300000;
  uint32_t non_finite = 0, outside = 0, stranger = 0;
  for (uint64_t t = kPeriodUs; t <= 2000000; t += kPeriodUs) {
    p.nav(t, moving_nav(t, 0.2f));
    if (t <= last_good) p.setpoint(t, setpoint_msg(1, 2, -3, 0.4f, 0.2f, -0.1f));
    const size_t k = t / kPeriodUs;
    p.rig.send(bad[k % std::size(bad)], kCommander);
    ++(k % std::size(bad) < 3 ? non_finite : outside);
    if (k % 7 == 0) {
      p.rig.send(setpoint_msg(5, 5, 5), kStranger);
      ++stranger;
    }
    p.rig.poll(t);
    ASSERT_TRUE(p.tick_same(t, false));
    EXPECT_EQ(p.rig.ctl().holding_last_setpoint(), t > last_good + kSetpointTimeoutUs) << t;
  }
  const fw::FcCounters& c = p.rig.ctl().counters();
  EXPECT_EQ(c.setpoint_hold_entries, 1u);
  EXPECT_EQ(c.setpoints_accepted, 31u);
  EXPECT_EQ(c.count(Rejection::kSetpointNonFinite), non_finite);
  EXPECT_EQ(c.count(Rejection::kSetpointOutsideEnvelope), outside);
  EXPECT_EQ(c.count(Rejection::kSetpointFromUnknownNode), stranger);
  // NodeStatus: bit 4 while fresh, bit 5 and WARNING while holding.
  bool saw_holding = false;
  for (const StatusRecord& s : p.rig.status) {
    const bool holding = s.t_us > last_good + kSetpointTimeoutUs;
    EXPECT_EQ((s.s.vssc & kBitHolding) != 0, holding) << s.t_us;
    EXPECT_EQ((s.s.vssc & kBitSetpointFresh) != 0, s.t_us <= last_good + kSetpointTimeoutUs) << s.t_us;
    if (holding) {
      EXPECT_EQ(s.s.health, NodeStatus::kHealthWarning) << s.t_us;
    }
    saw_holding |= holding;
  }
  EXPECT_TRUE(saw_holding);
  // A new setpoint: tracked again, the status says so at the next NodeStatus.
  const uint64_t t = 2010000;
  p.nav(t, moving_nav(t, 0.2f));
  p.setpoint(t, setpoint_msg(0, 0, -1));
  ASSERT_TRUE(p.tick_same(t, false));
  EXPECT_FALSE(p.rig.ctl().holding_last_setpoint());
  const size_t n = p.rig.status.size();
  for (uint64_t u = t + kPeriodUs; p.rig.status.size() == n && u < t + 2000000; u += kPeriodUs) {
    p.nav(u, moving_nav(u, 0.2f));
    p.setpoint(u, setpoint_msg(0, 0, -1));
    ASSERT_TRUE(p.tick_same(u, false));
  }
  ASSERT_GT(p.rig.status.size(), n);
  EXPECT_EQ(p.rig.status.back().s.vssc & kBitHolding, 0);
  EXPECT_NE(p.rig.status.back().s.vssc & kBitSetpointFresh, 0);
}

// Once disarmed, NodeStatus no longer says "holding the last setpoint", and its health is OK
// again. (Up to b9cbd9a both stayed: bit 5 and WARNING while disarmed; fixed in f2f56e3.)
// The second stage of the setpoint loss: 30 s into the hold, a LogMessage says the vehicle
// surfaces; a new setpoint takes over again.
TEST(FcNodeSetpoint, LostForLongTheVehicleSurfacesAndSaysSo) {
  Rig rig;
  rig.nav(0, nav_msg(0, 0, 0, -10));
  rig.send(arm_msg(ArmCommand::kModeTrackSetpoint), kCommander);
  rig.poll(0);
  uint64_t t = 0;
  for (; t <= 1000000; t += kPeriodUs) {
    rig.send(setpoint_msg(0, 0, -10), kCommander);
    rig.nav_tick(t, nav_msg(t, 0, 0, -10));
  }
  // The last setpoint at 1.0 s; held from 1.5 s; surfacing from the first tick after 31.5 s.
  const uint64_t first = 1000000 + kSetpointTimeoutUs + 30000000 + kPeriodUs;
  for (; t <= 33000000; t += kPeriodUs) {
    rig.nav_tick(t, nav_msg(t, 0, 0, -10));
    EXPECT_EQ(rig.ctl().surfacing(), t >= first) << "t=" << t;
  }
  ASSERT_EQ(rig.logs.size(), 1u);
  EXPECT_EQ(rig.logs[0].t_us, first);
  EXPECT_EQ(rig.logs[0].level, dronecan::LogMessage::kWarning);
  EXPECT_EQ(rig.logs[0].text, "setpoints lost for 30 s: surfacing at 250 mm/s to 500 mm below the surface");
  EXPECT_EQ(rig.status.back().s.health, NodeStatus::kHealthWarning);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::TrackSetpoint) << "no failsafe: still flying, under control";
  // The operator is back.
  rig.send(setpoint_msg(0, 0, -9), kCommander);
  rig.nav_tick(t, nav_msg(t, 0, 0, -10));
  EXPECT_FALSE(rig.ctl().surfacing());
  EXPECT_FALSE(rig.ctl().holding_last_setpoint());
  EXPECT_EQ(rig.ctl().counters().surfacing_entries, 1u);
}

TEST(FcNodeSetpoint, DisarmClearsTheHoldingBitAndTheWarning) {
  Rig rig;
  rig.nav(0, nav_msg(0));
  rig.send(arm_msg(ArmCommand::kModeTrackSetpoint), kCommander);
  rig.send(setpoint_msg(1, 1, -1), kCommander);
  rig.poll(0);
  uint64_t t = 0;
  for (; t <= 800000; t += kPeriodUs) rig.nav_tick(t, nav_msg(t));
  ASSERT_TRUE(rig.ctl().holding_last_setpoint());
  rig.send(arm_msg(ArmCommand::kModeDisarmed), kCommander);
  rig.nav_tick(t, nav_msg(t));
  ASSERT_EQ(rig.status.back().t_us, t) << "status at once on the mode change";
  EXPECT_EQ(rig.status.back().s.vssc & kModeBits, 0);
  EXPECT_EQ(rig.status.back().s.vssc & kBitHolding, 0) << "disarmed, but the status says holding the last setpoint";
  EXPECT_EQ(rig.status.back().s.health, NodeStatus::kHealthOk) << "disarmed and nothing wrong, but not OK";
}

// ---------------------------------------------------------------------------------------------
// 6. TrajectoryCommand over the bus

TEST(FcNodeTrajectory, InvalidCommandsOverTheBusRejected) {
  Rig rig;
  rig.nav(0, nav_msg(0));
  const TrajectoryCommand bad[] = {traj_msg(3),          traj_msg(200),        traj_msg(0, 0, kNaN),
                                   traj_msg(0, 0, -1.0f), traj_msg(0, 0, 1, 0), traj_msg(0, 0, 1, kInf),
                                   traj_msg(0, kNaN),     traj_msg(0, -kInf),   traj_msg(0, 1e8f)};
  for (const TrajectoryCommand& c : bad) rig.send(c, kCommander);
  rig.send(arm_msg(ArmCommand::kModeTrackBuiltin), kCommander);
  rig.poll(0);
  rig.tick(0);
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kCommandInvalid), std::size(bad));
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kArmWithoutTrajectory), 1u);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::Disarmed);
  EXPECT_EQ(rig.fc().counters().undecodable, 0u);
}

// ---------------------------------------------------------------------------------------------
// 7. Malformed frames

struct RxSnapshot {
  RxStats rx;
  fw::FcCounters fc;
  fw::FcNodeCounters node;
  FlightMode mode;
  uint64_t last_nav_stamp;
};

class FcNodeMalformed : public ::testing::Test {
 protected:
  void SetUp() override {
    p.nav(0, nav_msg(0));
    p.arm(0, ArmCommand::kModeArmedHold);
    for (int k = 0; k <= 5; ++k) {
      t = k * kPeriodUs;
      if (k > 0) p.nav(t, moving_nav(t, 0.1f * k));
      ASSERT_TRUE(p.tick_same(t));
    }
    t += kPeriodUs;
  }
  RxSnapshot snap() const {
    return {p.rig.rx(), p.rig.ctl().counters(), p.rig.fc().counters(), p.rig.ctl().mode(), p.rig.fc().last_nav_stamp_us()};
  }
  // Only `reason` moved in the receiver's rejections (by n); the app is untouched.
  void expect_only(const RxSnapshot& before, RxReject reason, uint32_t n, uint32_t frames) {
    const RxSnapshot after = snap();
    for (size_t i = 0; i < dronecan::kRxRejectCount; ++i) {
      const uint32_t want = before.rx.rejected[i] + (i == size_t(reason) ? n : 0);
      EXPECT_EQ(after.rx.rejected[i], want) << dronecan::rx_reject_name(RxReject(i));
    }
    EXPECT_EQ(after.rx.frames, before.rx.frames + frames);
    EXPECT_EQ(after.rx.transfers_completed, before.rx.transfers_completed);
    EXPECT_TRUE(same_counters(after.fc, before.fc));
    EXPECT_EQ(std::memcmp(&after.node, &before.node, sizeof after.node), 0);
    EXPECT_EQ(after.mode, before.mode);
    EXPECT_EQ(after.last_nav_stamp, before.last_nav_stamp);
  }
  // After the bad input: the FC goes on exactly as its twin, which never saw it.
  void expect_unaffected() {
    for (int k = 0; k < 5; ++k, t += kPeriodUs) {
      p.nav(t, moving_nav(t, 0.7f + 0.1f * k));
      ASSERT_TRUE(p.tick_same(t));
    }
    EXPECT_FALSE(all_zero(p.rig.raw.back().raw));
  }
  hal::CanFrame frame(uint32_t id, std::vector<uint8_t> data) const {
    hal::CanFrame f;
    f.id = id;
    f.len = uint8_t(data.size());
    for (size_t i = 0; i < data.size() && i < 64; ++i) f.data[i] = data[i];
    return f;
  }
  uint32_t nav_id() const { return dronecan::make_message_can_id(8, NavigationState::kDataTypeId, kNavNode); }
  uint32_t arm_id() const { return dronecan::make_message_can_id(6, ArmCommand::kDataTypeId, kCommander); }
  // A nav sample that would change the command if it were taken.
  NavigationState tempting_nav() const { return moving_nav(t + 1, -3.0f); }

  Pair p;
  uint64_t t = 0;
};

TEST_F(FcNodeMalformed, ZeroLengthFrame) {
  const RxSnapshot b = snap();
  EXPECT_TRUE(p.rig.send_frame(frame(arm_id(), {})));
  p.rig.poll(t);
  expect_only(b, RxReject::kBadLength, 1, 1);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, LongerThanEightBytesOnClassicCan) {
  // The loopback bus refuses it (as a controller would); the driver could still hand one up.
  hal::CanFrame f = frame(arm_id(), std::vector<uint8_t>(12, 0xC0));
  EXPECT_FALSE(p.rig.send_frame(f));
  const RxSnapshot b = snap();
  p.rig.inject(f);
  p.rig.poll(t);
  expect_only(b, RxReject::kBadLength, 1, 1);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, BadCrcInAMultiFrameNavigationState) {
  for (int variant = 0; variant < 2; ++variant) {
    std::vector<hal::CanFrame> fs = p.rig.frames(tempting_nav(), kNavNode, 8);
    ASSERT_EQ(fs.size(), 8u);
    if (variant == 0) fs[3].data[2] ^= 0x10;  // a payload bit
    else fs[0].data[0] ^= 0x01;               // the CRC itself
    const RxSnapshot b = snap();
    p.rig.send_all(fs);
    p.rig.poll(t);
    expect_only(b, RxReject::kBadCrc, 1, 8);
    EXPECT_EQ(p.rig.rx().frames_accepted, b.rx.frames_accepted + 7);
    expect_unaffected();
  }
}

TEST_F(FcNodeMalformed, ToggleError) {
  // The first two frames of a transfer, the second with the toggle of the first.
  std::vector<hal::CanFrame> fs = p.rig.frames(tempting_nav(), kNavNode, 8);
  fs[1].data[7] ^= 0x20;
  const RxSnapshot b = snap();
  p.rig.send_all({fs[0], fs[1]});
  p.rig.poll(t);
  expect_only(b, RxReject::kWrongToggle, 1, 2);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, DuplicatedFrameIsDroppedByItsToggle) {
  // A frame repeated inside a transfer (a retransmission): the copy is dropped for its toggle and
  // the transfer still arrives, once.
  const NavigationState m = moving_nav(t, 0.9f);
  std::vector<hal::CanFrame> fs = p.rig.frames(m, kNavNode, 8);
  fs.insert(fs.begin() + 3, fs[2]);
  const RxSnapshot b = snap();
  p.rig.send_all(fs);
  p.rig.poll(t);
  ASSERT_EQ(p.twin.on_nav(kNavNode, m, t), Rejection::kNone);
  EXPECT_EQ(p.rig.rx().count(RxReject::kWrongToggle), b.rx.count(RxReject::kWrongToggle) + 1);
  EXPECT_EQ(p.rig.rx().total_rejected(), b.rx.total_rejected() + 1);
  EXPECT_EQ(p.rig.rx().transfers_completed, b.rx.transfers_completed + 1);
  EXPECT_EQ(p.rig.ctl().counters().nav_accepted, b.fc.nav_accepted + 1);
  ASSERT_TRUE(p.tick_same(t));
  t += kPeriodUs;
  expect_unaffected();
}

TEST_F(FcNodeMalformed, RepeatedTransferId) {
  // A second transfer with the TID of the previous one is a duplicate: its first frame is
  // dropped for the TID, the following ones as a missed start.
  const uint8_t tid = p.rig.take_tid(NavigationState::kDataTypeId, kNavNode);
  const NavigationState first = moving_nav(t, 0.9f);
  p.rig.send_all(Rig::frames_with_tid(first, kNavNode, tid, 8));
  p.rig.poll(t);
  ASSERT_EQ(p.twin.on_nav(kNavNode, first, t), Rejection::kNone);
  ASSERT_EQ(p.rig.ctl().counters().nav_accepted, p.twin.counters().nav_accepted);
  RxSnapshot b = snap();
  p.rig.send_all(Rig::frames_with_tid(tempting_nav(), kNavNode, tid, 8));
  p.rig.poll(t);
  RxSnapshot a = snap();
  EXPECT_EQ(a.rx.count(RxReject::kWrongTransferId), b.rx.count(RxReject::kWrongTransferId) + 1);
  EXPECT_EQ(a.rx.count(RxReject::kMissedStart), b.rx.count(RxReject::kMissedStart) + 7);
  EXPECT_EQ(a.rx.total_rejected(), b.rx.total_rejected() + 8);
  EXPECT_EQ(a.rx.transfers_completed, b.rx.transfers_completed);
  EXPECT_TRUE(same_counters(a.fc, b.fc));
  // The same for a single-frame ArmCommand: a repeated disarm is not taken twice.
  const uint8_t atid = p.rig.take_tid(ArmCommand::kDataTypeId, kCommander);
  p.rig.send_all(Rig::frames_with_tid(arm_msg(ArmCommand::kModeArmedHold), kCommander, atid, 6));
  p.rig.poll(t);
  ASSERT_EQ(p.twin.on_arm_command(kCommander, arm_msg(ArmCommand::kModeArmedHold), t), Rejection::kNone);
  b = snap();
  p.rig.send_all(Rig::frames_with_tid(arm_msg(ArmCommand::kModeDisarmed), kCommander, atid, 6));
  p.rig.poll(t);
  expect_only(b, RxReject::kWrongTransferId, 1, 1);
  ASSERT_TRUE(p.tick_same(t));
  t += kPeriodUs;
  expect_unaffected();
}

TEST_F(FcNodeMalformed, UnknownDataType) {
  const RxSnapshot b = snap();
  // RPMCommand (1031), RawCommand from someone else (the FC sends it, does not take it), and a
  // vendor type next to ours that the FC does not use (20655).
  p.rig.send_frame(frame(dronecan::make_message_can_id(0, 1031, kCommander), {0, 0, 0, 0, 0, 0, 0, 0xC0}));
  p.rig.send_frame(frame(dronecan::make_message_can_id(4, 1030, kStranger), {0xFF, 0x7F, 0xFD, 0xFF, 0xF7, 0xFF, 0xDF, 0xC5}));
  p.rig.send_frame(frame(dronecan::make_message_can_id(16, 20655, kNavNode), {1, 2, 0xC1}));
  p.rig.poll(t);
  expect_only(b, RxReject::kUnknownDataType, 3, 3);
  EXPECT_EQ(p.rig.fc().counters().unexpected_type, 0u);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, ElevenBitFrame) {
  hal::CanFrame f = frame(0x123, {0x01, 0x00, 0xC0});
  f.extended = false;
  hal::CanFrame g = frame(arm_id() & 0x7FF, {0x14, 0x00, 0xC3});
  g.extended = false;
  const RxSnapshot b = snap();
  p.rig.send_frame(f);
  p.rig.send_frame(g);
  p.rig.poll(t);
  expect_only(b, RxReject::kNotExtended, 2, 2);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, RemoteFrame) {
  // An RTR with the ID of a disarm from the commander.
  hal::CanFrame f = frame(arm_id(), {0x14, 0x00, 0xC7});
  f.rtr = true;
  const RxSnapshot b = snap();
  p.rig.send_frame(f);
  p.rig.poll(t);
  expect_only(b, RxReject::kRemoteFrame, 1, 1);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, ErrorFrame) {
  hal::CanFrame f = frame(0x20000004u, {0, 0, 0, 0, 0, 0, 0, 0});  // what SocketCAN reports on bus errors
  f.error = true;
  EXPECT_FALSE(p.rig.send_frame(f)) << "error frames are reported by a controller, never sent";
  const RxSnapshot b = snap();
  p.rig.inject(f);
  hal::CanFrame g = frame(arm_id(), {0x14, 0x00, 0xC9});  // an error flag on a disarm-looking frame
  g.error = true;
  p.rig.inject(g);
  p.rig.poll(t);
  expect_only(b, RxReject::kErrorFrame, 2, 2);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, ServiceFramesItDoesNotServe) {
  // The FC serves GetNodeInfo, RestartNode and the param services only (test_fc_services,
  // test_fc_param_services): a GetTransportStats request (service 4) to it, and a service response
  // with ArmCommand's low bits, are unknown types.
  const RxSnapshot b = snap();
  p.rig.send_frame(frame(dronecan::make_service_can_id(30, 4, true, kFcNode, kCommander), {0xC0}));
  p.rig.send_frame(frame(dronecan::make_service_can_id(6, 0xAC, false, kFcNode, kCommander), {0x14, 0x00, 0xC1}));
  p.rig.poll(t);
  expect_only(b, RxReject::kUnknownDataType, 2, 2);
  // A GetNodeInfo request to another node: not ours (and not counted as an error).
  const RxSnapshot c = snap();
  p.rig.send_frame(frame(dronecan::make_service_can_id(30, 1, true, kFcNode + 1, kCommander), {0xC0}));
  p.rig.poll(t);
  expect_only(c, RxReject::kServiceNotForUs, 1, 1);
  EXPECT_EQ(p.rig.rx().total_rejected(), c.rx.total_rejected());
  p.rig.collect_responses();
  EXPECT_TRUE(p.rig.response_frames.empty()) << "none of them answered";
  expect_unaffected();
}

TEST_F(FcNodeMalformed, AnonymousAndCanFdFrames) {
  const RxSnapshot b = snap();
  p.rig.send_frame(frame(dronecan::make_anonymous_can_id(30, 0x1234, 1), {0x00, 0xC0}));
  p.rig.poll(t);
  expect_only(b, RxReject::kAnonymousFrame, 1, 1);
  const RxSnapshot c = snap();
  hal::CanFrame fd = frame(arm_id(), std::vector<uint8_t>(12, 0));
  fd.data[11] = 0xC2;
  fd.fd = true;
  EXPECT_TRUE(p.rig.send_frame(fd));
  p.rig.poll(t);
  expect_only(c, RxReject::kCanFdFrame, 1, 1);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, MissedStart) {
  std::vector<hal::CanFrame> fs = p.rig.frames(tempting_nav(), kNavNode, 8);
  const RxSnapshot b = snap();
  p.rig.send_all({fs[4], fs[5], fs[6], fs[7]});
  p.rig.poll(t);
  expect_only(b, RxReject::kMissedStart, 4, 4);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, PayloadTooLongOrTooShortForItsType) {
  // ArmCommand is 2 bytes: 5 bytes overflow in the receiver; 1 byte completes a transfer that
  // does not decode (FcNode counts it as undecodable). Both from the commander, both "disarm".
  const RxSnapshot b = snap();
  p.rig.send_frame(frame(arm_id(), {0x14, 0x00, 0, 0, 0, uint8_t(0xC0 | p.rig.take_tid(ArmCommand::kDataTypeId, kCommander))}));
  p.rig.poll(t);
  expect_only(b, RxReject::kPayloadOverflow, 1, 1);
  const RxSnapshot c = snap();
  p.rig.send_frame(frame(arm_id(), {0x14, uint8_t(0xC0 | p.rig.take_tid(ArmCommand::kDataTypeId, kCommander))}));
  // A NavigationState in one frame (7 bytes instead of 48).
  p.rig.send_frame(frame(nav_id(), {1, 2, 3, 4, 5, 6, 7, uint8_t(0xC0 | p.rig.take_tid(NavigationState::kDataTypeId, kNavNode))}));
  p.rig.poll(t);
  const RxSnapshot d = snap();
  EXPECT_EQ(d.rx.transfers_completed, c.rx.transfers_completed + 2);
  EXPECT_EQ(d.rx.total_rejected(), c.rx.total_rejected());
  EXPECT_EQ(d.node.undecodable, c.node.undecodable + 2);
  EXPECT_TRUE(same_counters(d.fc, c.fc));
  EXPECT_EQ(d.mode, FlightMode::Hold);
  expect_unaffected();
}

TEST_F(FcNodeMalformed, EscStatusFromAnotherNodeOrBeyondIndexThree) {
  EscStatus s;
  s.rpm = 1234;
  s.esc_index = 4;
  p.rig.send(s, kNavNode);
  s.esc_index = 1;
  p.rig.send(s, kStranger);
  s.esc_index = 2;
  s.rpm = -777;
  p.rig.send(s, kNavNode);
  p.rig.poll(t);
  EXPECT_EQ(p.rig.fc().counters().esc_status_rejected, 2u);
  EXPECT_EQ(p.rig.fc().counters().esc_status_received, 1u);
  EXPECT_EQ(p.rig.fc().esc_rpm(1), 0);
  EXPECT_EQ(p.rig.fc().esc_rpm(2), -777);
  EXPECT_EQ(p.rig.fc().esc_rpm(3), 0);
  expect_unaffected();
}

// ---------------------------------------------------------------------------------------------
// 8. Property test: random frames and random messages with ticks in between.

// The documented acceptance rules (docs/bus.md), written again from the documentation, applied
// to every transfer the FC's receiver completes (found by a second receiver fed the same frames).
struct Model {
  fw::FcConfig cfg = fw::default_fc_config();
  bool have_nav = false, have_builtin = false;
  bool attitude_rejected = false;  // since the last accepted state: names the failsafe (README)
  uint64_t nav_stamp = 0, nav_rx = 0;
  FlightMode mode = FlightMode::Disarmed;
  uint32_t rejected[fw::kRejectionCount] = {};
  uint32_t nav_ok = 0, sp_ok = 0, cmd_ok = 0, esc_ok = 0, esc_rej = 0, peer_status = 0, undecodable = 0, failsafes = 0;
  uint32_t nav_rx_n = 0, sp_rx_n = 0, cmd_rx_n = 0;
  uint32_t service_requests = 0;  // GetNodeInfo and RestartNode requests that decoded
  uint32_t huge_nav_taken = 0, huge_scale_taken = 0;  // finite but absurd inputs that passed (must stay 0)

  bool fresh(uint64_t t) const { return have_nav && t >= nav_rx && t - nav_rx <= kNavTimeoutUs; }
  uint32_t total_rejected() const {
    uint32_t n = 0;
    for (int i = 1; i < fw::kRejectionCount; ++i)
      if (i != int(Rejection::kCommandNotForUs)) n += rejected[i];
    return n;
  }
  void rej(Rejection r) { ++rejected[int(r)]; }
  static bool commander(uint8_t s) { return s == kCommander; }
  static double norm(const float v[3]) {
    return std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
  }

  void on_transfer(const dronecan::RxTransfer& x, uint64_t t) {
    const uint8_t src = x.source_node_id;
    if (x.kind == dronecan::TransferKind::kServiceRequest) {  // answered, never the flight's business
      dronecan::RestartNodeRequest q;
      if (x.data_type_id == dronecan::RestartNodeRequest::kDataTypeId && !dronecan::decode_transfer(x, q))
        return void(++undecodable);
      ++service_requests;
      return;
    }
    switch (x.data_type_id) {
      case NavigationState::kDataTypeId: {
        NavigationState m;
        if (!dronecan::decode_transfer(x, m)) return void(++undecodable);
        ++nav_rx_n;
        bool finite = true;
        for (int i = 0; i < 10; ++i) finite &= std::isfinite(*nav_field(m, i));
        // Plausible: |position| <= 1e5 m, |velocities and rates| <= 100 (fields 0-2, 5-9).
        bool plausible = true;
        for (int i = 0; i < 10; ++i)
          if (i < 3 || i >= 5) plausible &= std::fabs(*nav_field(m, i)) <= (i < 3 ? 1.0e5f : 100.0f);
        if (src != kNavNode) rej(Rejection::kNavFromUnknownNode);
        else if (!finite) rej(Rejection::kNavNonFinite);
        else if (!(std::fabs(m.phi) < 1.5f && std::fabs(m.theta) < 1.5f)) {
          rej(Rejection::kNavAttitude);
          attitude_rejected = true;
        } else if (!plausible) rej(Rejection::kNavImplausible);
        // Up to 1 s older: reordered, rejected; more: the source restarted its clock, taken.
        else if (have_nav && m.timestamp_usec < nav_stamp && nav_stamp - m.timestamp_usec <= 1000000)
          rej(Rejection::kNavOutOfOrder);
        else {
          have_nav = true, nav_stamp = m.timestamp_usec, nav_rx = t;
          attitude_rejected = false;
          ++nav_ok;
          for (int i = 0; i < 10; ++i) huge_nav_taken += std::fabs(*nav_field(m, i)) >= 1e20f ? 1 : 0;
        }
        return;
      }
      case TrajectorySetpoint::kDataTypeId: {
        TrajectorySetpoint m;
        if (!dronecan::decode_transfer(x, m)) return void(++undecodable);
        ++sp_rx_n;
        bool finite = true;
        for (int i = 0; i < 9; ++i) finite &= std::isfinite(*setpoint_field(m, i));
        bool inside = norm(m.velocity) <= 2.75 && norm(m.acceleration) <= 2.0;
        for (float q : m.position) inside &= std::fabs(q) <= 1000.0f;
        if (!commander(src)) rej(Rejection::kSetpointFromUnknownNode);
        else if (!finite) rej(Rejection::kSetpointNonFinite);
        else if (!inside) rej(Rejection::kSetpointOutsideEnvelope);
        else ++sp_ok;
        return;
      }
      case TrajectoryCommand::kDataTypeId: {
        TrajectoryCommand m;
        if (!dronecan::decode_transfer(x, m)) return void(++undecodable);
        ++cmd_rx_n;
        const bool ok = m.kind <= 2 && std::isfinite(m.amplitude_scale) && m.amplitude_scale > 0 &&
                        m.amplitude_scale <= 100.0f && std::isfinite(m.frequency_scale) && m.frequency_scale > 0 &&
                        m.frequency_scale <= 100.0f && std::isfinite(m.start_offset_s) &&
                        std::fabs(m.start_offset_s) <= 86400.0f;
        if (!commander(src)) rej(Rejection::kCommandFromUnknownNode);
        else if (!ok) rej(Rejection::kCommandInvalid);
        else {
          have_builtin = true;
          ++cmd_ok;
          huge_scale_taken += m.amplitude_scale >= 1e30f || m.frequency_scale >= 1e30f ? 1 : 0;
        }
        return;
      }
      case ArmCommand::kDataTypeId: {
        ArmCommand m;
        if (!dronecan::decode_transfer(x, m)) return void(++undecodable);
        ++cmd_rx_n;
        if (!commander(src)) rej(Rejection::kCommandFromUnknownNode);
        else if (m.target_node_id != kFcNode) rej(Rejection::kCommandNotForUs);
        else if (m.mode > 3) rej(Rejection::kCommandInvalid);
        else if (m.mode == 0) {
          if (mode != FlightMode::Disarmed) have_builtin = false;  // a disarm forgets the plan
          mode = FlightMode::Disarmed;
          ++cmd_ok;
        } else if (!fresh(t)) rej(Rejection::kArmWithoutFreshNav);
        else if (m.mode == 3 && !have_builtin) rej(Rejection::kArmWithoutTrajectory);
        else {
          mode = FlightMode(m.mode);
          ++cmd_ok;
        }
        return;
      }
      case EscStatus::kDataTypeId: {
        EscStatus m;
        if (!dronecan::decode_transfer(x, m)) return void(++undecodable);
        if (src != kNavNode || m.esc_index > 3) ++esc_rej;
        else ++esc_ok;
        return;
      }
      case NodeStatus::kDataTypeId: {  // the other nodes' heartbeats: counted, nothing else
        NodeStatus m;
        if (!dronecan::decode_transfer(x, m)) return void(++undecodable);
        ++peer_status;
        return;
      }
      default: ADD_FAILURE() << "a completed transfer of a type the FC did not subscribe to: " << x.data_type_id;
    }
  }
  void on_tick(uint64_t t) {
    if (is_armed_mode(mode) && !fresh(t)) {
      mode = attitude_rejected ? FlightMode::FailsafeAttitude : FlightMode::FailsafeNav;
      ++failsafes;
      have_builtin = false;  // so does a failsafe
    }
  }
};

// Floats a fuzzer would pick: ordinary ones most of the time, and NaN, infinities, huge,
// tiny and boundary values.
class Fuzz {
 public:
  explicit Fuzz(uint32_t seed) : g_(seed) {}
  uint32_t u(uint32_t n) { return uint32_t(g_() % n); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(g_) < p; }
  float uni(float a, float b) { return std::uniform_real_distribution<float>(a, b)(g_); }
  float weird() {
    const float v[] = {kNaN, kInf, -kInf, std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                       1e30f, -1e30f, 1e20f, 1e-40f, -0.0f, 1.5f, -1.5f, 1000.0f, 1000.001f, 2.75f, 86400.0f,
                       std::numeric_limits<float>::min(), -std::numeric_limits<float>::quiet_NaN()};
    return v[u(std::size(v))];
  }
  float maybe_weird(float a, float b, double p) { return chance(p) ? weird() : uni(a, b); }
  uint8_t byte() { return uint8_t(g_()); }
  std::mt19937& g() { return g_; }

 private:
  std::mt19937 g_;
};

struct FuzzStats {
  uint32_t ticks = 0, armed_ticks = 0, live_ticks = 0, statuses = 0, messages = 0, random_frames = 0;
  uint32_t huge_nav_taken = 0, huge_scale_taken = 0;
};

// The ESC and peer checks off: the fuzzer's random ESC reports and NodeStatus would stop every
// flight, and the model below has neither monitor. They have their own tests (test_esc_monitor,
// test_peer_monitor, FcNodeEscFailsafe, FcNodePeers).
fw::FcConfig fuzz_config() {
  fw::FcConfig cfg = fw::default_fc_config();
  cfg.escs.status_timeout_us = cfg.escs.error_window_us = cfg.escs.speed_fault_us = 0;
  cfg.peer_offline_timeout_us = 0;
  return cfg;
}

FuzzStats run_fuzz(uint32_t seed, int ticks) {
  Rig rig(fuzz_config());
  Fuzz z(seed);
  Model model;
  dronecan::Receiver shadow(kFcNode);  // the FC serves two services at its node ID
  shadow.register_type(dronecan::registration_of<dronecan::GetNodeInfoRequest>());
  shadow.register_type(dronecan::registration_of<dronecan::RestartNodeRequest>());
  shadow.register_type(dronecan::registration_of<NavigationState>());
  shadow.register_type(dronecan::registration_of<TrajectorySetpoint>());
  shadow.register_type(dronecan::registration_of<TrajectoryCommand>());
  shadow.register_type(dronecan::registration_of<ArmCommand>());
  shadow.register_type(dronecan::registration_of<EscStatus>());
  shadow.register_type(dronecan::registration_of<NodeStatus>());
  FuzzStats st;
  uint64_t t = 0;
  size_t status_seen = 0;
  uint64_t last_status_t = 0;
  const uint16_t subscribed[] = {NavigationState::kDataTypeId, TrajectorySetpoint::kDataTypeId,
                                 TrajectoryCommand::kDataTypeId, ArmCommand::kDataTypeId, EscStatus::kDataTypeId,
                                 NodeStatus::kDataTypeId};
  const uint8_t sources[] = {kNavNode, kCommander, kStranger, 1, 127};

  for (int k = 0; k < ticks; ++k) {
    // Now and then a gap longer than the nav timeout, with no navigation state at its end.
    const bool gap = z.chance(0.01);
    t += gap ? 150000 : kPeriodUs;
    // The navigation node, most of the time with a clean state.
    if (!gap && z.chance(0.9)) {
      const float s = float(std::sin(t * 1e-6));
      NavigationState n = moving_nav(t, s);
      rig.send(n, kNavNode);
    }
    // Random messages.
    const int nmsg = int(z.u(4));
    st.messages += uint32_t(nmsg);
    for (int i = 0; i < nmsg; ++i) {
      const uint8_t src = z.chance(0.75) ? (z.chance(0.5) ? kCommander : kNavNode) : sources[z.u(std::size(sources))];
      switch (z.u(10)) {
        case 0:
        case 1: {
          const uint64_t back = z.u(50000);  // near the current time, now and then a little ahead
          NavigationState n = moving_nav(t + 5000 > back ? t + 5000 - back : 0, z.uni(-8, 8));
          for (int f = 0; f < 10; ++f)
            if (z.chance(0.15)) *nav_field(n, f) = z.weird();
          if (z.chance(0.2)) n.phi = z.uni(-1.7f, 1.7f);
          if (z.chance(0.1)) n.xi = z.chance(0.5) ? 3e38f : -1e30f;  // finite, huge: accepted
          rig.send(n, src);
          break;
        }
        case 2:
        case 3:
        case 4: {
          TrajectorySetpoint s = setpoint_msg(z.uni(-1200, 1200), z.uni(-30, 30), z.uni(-50, 5), z.uni(-1.4f, 1.4f),
                                              z.uni(-1.4f, 1.4f), z.uni(-1.4f, 1.4f), z.uni(-1.1f, 1.1f),
                                              z.uni(-1.1f, 1.1f), z.uni(-1.1f, 1.1f));
          for (int f = 0; f < 9; ++f)
            if (z.chance(0.08)) *setpoint_field(s, f) = z.weird();
          if (z.chance(0.1)) s.velocity[z.u(3)] = z.uni(3, 10) * (z.chance(0.5) ? 1 : -1);
          rig.send(s, z.chance(0.8) ? kCommander : src);
          break;
        }
        case 5: {
          const float scales[] = {1, 0.5f, 2, 0, -1, -0.0f, kNaN, kInf, 1e30f, 1e-30f, 3e38f};
          const float offsets[] = {0, -5, 20, 86400.0f, 86401.0f, 1e9f, kNaN, -kInf, -86400.0f};
          TrajectoryCommand c = traj_msg(uint8_t(z.chance(0.8) ? z.u(3) : z.u(256)), offsets[z.u(std::size(offsets))],
                                         scales[z.u(std::size(scales))], scales[z.u(std::size(scales))]);
          rig.send(c, z.chance(0.8) ? kCommander : src);
          break;
        }
        case 6:
        case 7: {
          const uint8_t mode = uint8_t(z.chance(0.85) ? 1 + z.u(3) : (z.chance(0.5) ? 0 : z.u(256)));
          const uint8_t target = z.chance(0.85) ? kFcNode : uint8_t(z.u(128));
          rig.send(arm_msg(mode, target), z.chance(0.85) ? kCommander : src);
          break;
        }
        case 8: {
          EscStatus e;
          e.rpm = int32_t(z.u(262144)) - 131072;
          e.esc_index = uint8_t(z.u(6));
          e.voltage = z.maybe_weird(0, 30, 0.2);
          rig.send(e, src);
          break;
        }
        default: {
          NodeStatus h;  // a peer's heartbeat, any content
          h.uptime_sec = uint32_t(z.g()());
          h.health = uint8_t(z.u(4));
          h.mode = uint8_t(z.u(8));
          h.vendor_specific_status_code = uint16_t(z.g()());
          rig.send(h, src);
        }
      }
    }
    // Random frames: well-formed IDs of the subscribed types from any node, or any ID at all;
    // any length and payload; now and then what only a driver can hand up.
    const int nframes = int(z.u(3));
    st.random_frames += uint32_t(nframes);
    for (int i = 0; i < nframes; ++i) {
      hal::CanFrame f;
      if (z.chance(0.6)) {
        f.id = dronecan::make_message_can_id(uint8_t(z.u(32)), subscribed[z.u(std::size(subscribed))],
                                             z.chance(0.5) ? sources[z.u(std::size(sources))] : uint8_t(1 + z.u(127)));
      } else {
        f.id = uint32_t(z.g()()) & hal::CanFrame::kExtendedIdMask;
      }
      if ((f.id & 0x7Fu) == kFcNode) f.id ^= 0x01u;  // not pretending to be the FC itself
      f.len = uint8_t(z.u(9));
      for (int b = 0; b < 8; ++b) f.data[b] = z.byte();
      if (f.len > 0 && z.chance(0.5)) f.data[f.len - 1] = uint8_t((z.chance(0.5) ? 0xC0 : 0x80) | (f.data[f.len - 1] & 0x3F));
      f.extended = !z.chance(0.05);
      f.rtr = z.chance(0.05);
      if (z.chance(0.03)) {
        f.fd = true;
        f.len = uint8_t(z.u(65));
        for (int b = 0; b < 64; ++b) f.data[b] = z.byte();
      }
      if (z.chance(0.03)) {
        f.error = z.chance(0.5);
        if (!f.error) f.len = uint8_t(9 + z.u(7)), f.fd = false;
        rig.inject(f);
      } else {
        EXPECT_TRUE(rig.send_frame(f));
      }
    }

    // The FC takes it all; the shadow receiver and the model follow frame by frame.
    rig.poll(t);
    for (const hal::CanFrame& f : rig.take_received()) {
      dronecan::RxTransfer x;
      if (shadow.on_frame(f, t, x).status == dronecan::RxStatus::kTransferComplete) model.on_transfer(x, t);
    }
    const fw::FcCounters& c = rig.ctl().counters();
    EXPECT_EQ(std::memcmp(&shadow.stats(), &rig.rx(), sizeof(RxStats)), 0) << "seed " << seed << " k " << k;
    for (int r = 1; r < fw::kRejectionCount; ++r)
      EXPECT_EQ(c.rejected[r], model.rejected[r]) << fw::rejection_name(Rejection(r)) << " seed " << seed << " k " << k;
    EXPECT_EQ(c.nav_accepted, model.nav_ok);
    EXPECT_EQ(c.setpoints_accepted, model.sp_ok);
    EXPECT_EQ(c.commands_accepted, model.cmd_ok);
    EXPECT_EQ(rig.fc().counters().node_info_requests + rig.fc().counters().restart_requests, model.service_requests);
    EXPECT_EQ(rig.ctl().mode(), model.mode) << "after poll, seed " << seed << " k " << k;

    // One control period.
    const fw::StepOutput o = rig.tick(t);
    model.on_tick(t);
    ++st.ticks;
    EXPECT_TRUE(output_finite(o)) << "seed " << seed << " k " << k;
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(o.raw[i], -8191);
      EXPECT_LE(o.raw[i], 8191);
    }
    EXPECT_EQ(rig.ctl().mode(), model.mode) << "after tick, seed " << seed << " k " << k;
    if (!is_armed_mode(rig.ctl().mode())) {
      EXPECT_TRUE(all_zero(o.raw)) << "not armed, yet a command; seed " << seed << " k " << k;
      EXPECT_FALSE(o.controller_ran);
    } else {
      ++st.armed_ticks;
      st.live_ticks += all_zero(o.raw) ? 0 : 1;
    }
    EXPECT_EQ(rig.ctl().counters().failsafe_entries, model.failsafes);
    // What NodeStatus said in this tick.
    for (; status_seen < rig.status.size(); ++status_seen) {
      const StatusRecord& s = rig.status[status_seen];
      ++st.statuses;
      EXPECT_EQ(s.s.vssc & kModeBits, uint16_t(model.mode)) << "seed " << seed << " k " << k;
      EXPECT_EQ((s.s.vssc & kBitNavFresh) != 0, model.fresh(t));
      EXPECT_EQ(unsigned(s.s.vssc >> 8), model.total_rejected() & 0xFFu);
      EXPECT_EQ(s.s.health == NodeStatus::kHealthError,
                model.mode == FlightMode::FailsafeNav || model.mode == FlightMode::FailsafeAttitude);
      EXPECT_EQ((s.s.vssc & kBitSaturated) != 0, (o.alloc_flags & 3u) != 0);
      if (status_seen > 0) {
        EXPECT_LE(s.t_us - last_status_t, 1000000u + 150000u);
      }
      last_status_t = s.t_us;
    }
  }
  // Everything adds up: every completed transfer went to exactly one account.
  const fw::FcCounters& c = rig.ctl().counters();
  const fw::FcNodeCounters& n = rig.fc().counters();
  uint32_t rejected_all = 0;
  for (int r = 1; r < fw::kRejectionCount; ++r) rejected_all += c.rejected[r];
  EXPECT_EQ(rig.rx().transfers_completed, c.nav_accepted + c.setpoints_accepted + c.commands_accepted + rejected_all +
                                              n.esc_status_received + n.esc_status_rejected +
                                              n.peer_status_received + n.undecodable + n.unexpected_type);
  const uint32_t nav_rej = c.count(Rejection::kNavFromUnknownNode) + c.count(Rejection::kNavNonFinite) +
                           c.count(Rejection::kNavAttitude) + c.count(Rejection::kNavOutOfOrder) +
                           c.count(Rejection::kNavImplausible);
  const uint32_t sp_rej = c.count(Rejection::kSetpointFromUnknownNode) + c.count(Rejection::kSetpointNonFinite) +
                          c.count(Rejection::kSetpointOutsideEnvelope);
  const uint32_t cmd_rej = c.count(Rejection::kCommandFromUnknownNode) + c.count(Rejection::kCommandNotForUs) +
                           c.count(Rejection::kCommandInvalid) + c.count(Rejection::kArmWithoutFreshNav) +
                           c.count(Rejection::kArmWithoutTrajectory);
  EXPECT_EQ(c.nav_accepted + nav_rej, model.nav_rx_n);
  EXPECT_EQ(c.setpoints_accepted + sp_rej, model.sp_rx_n);
  EXPECT_EQ(c.commands_accepted + cmd_rej, model.cmd_rx_n);
  EXPECT_EQ(n.esc_status_received, model.esc_ok);
  EXPECT_EQ(n.esc_status_rejected, model.esc_rej);
  EXPECT_EQ(n.peer_status_received, model.peer_status);
  EXPECT_EQ(n.undecodable, model.undecodable);
  EXPECT_EQ(n.unexpected_type, 0u);
  EXPECT_EQ(rig.ctl().total_rejected(), c.total_rejected()) << "the running total is the sum of the counters";
  EXPECT_EQ(rig.fc_loopback().stats().rx_overruns, 0u);
  EXPECT_EQ(rig.raw.size(), size_t(ticks));
  // The run went through what it was meant to.
  EXPECT_GT(model.nav_rx_n, uint32_t(ticks) / 2);
  EXPECT_GT(c.count(Rejection::kNavNonFinite), 10u);
  EXPECT_GT(c.count(Rejection::kSetpointNonFinite), 10u);
  EXPECT_GT(c.count(Rejection::kCommandInvalid), 10u);
  EXPECT_GT(c.count(Rejection::kNavImplausible), 10u);
  EXPECT_GT(c.failsafe_entries, 2u);
  EXPECT_GT(rig.rx().total_rejected(), uint32_t(ticks) / 2);
  st.huge_nav_taken = model.huge_nav_taken;
  st.huge_scale_taken = model.huge_scale_taken;
  return st;
}

TEST(FcNodeProperty, RandomFramesAndMessagesNeverGiveABadCommandAndAllCountersAddUp) {
  for (uint32_t seed : {1u, 2u, 3u, 4u, 5u, 20261213u}) {
    SCOPED_TRACE(seed);
    const FuzzStats st = run_fuzz(seed, 20000);
    std::printf("seed %u: %u ticks (%u armed, %u with a live command), %u random messages, %u random frames, "
                "%u NodeStatus; taken: %u huge nav fields, %u huge trajectory scales\n",
                seed, st.ticks, st.armed_ticks, st.live_ticks, st.messages, st.random_frames, st.statuses,
                st.huge_nav_taken, st.huge_scale_taken);
    EXPECT_EQ(st.huge_nav_taken, 0u) << "an absurd navigation value was taken";
    EXPECT_EQ(st.huge_scale_taken, 0u) << "an absurd trajectory scale was taken";
    EXPECT_GT(st.armed_ticks, st.ticks / 10) << "too little time armed to say anything";
    EXPECT_GT(st.live_ticks, st.ticks / 20);
    if (::testing::Test::HasFailure()) break;  // one seed's failures are enough to read
  }
}

// ---------------------------------------------------------------------------------------------
// 9. NodeStatus

TEST(FcNodeStatus, OneHertzAndAtOnceOnAModeChange) {
  Rig rig;
  // 5.5 s disarmed, no input: statuses at 0, 1, ..., 5 s with uptime 0..5.
  for (uint64_t t = 0; t <= 5500000; t += kPeriodUs) rig.tick(t);
  ASSERT_EQ(rig.status.size(), 6u);
  for (size_t i = 0; i < rig.status.size(); ++i) {
    EXPECT_EQ(rig.status[i].t_us, i * 1000000u);
    EXPECT_EQ(rig.status[i].s.uptime_sec, i);
    EXPECT_EQ(rig.status[i].s.sub_mode, 0);
  }
  // Arm at 5.73 s: a status in that tick; none of the periods is ever longer than 1 s.
  uint64_t t = 5510000;
  for (; t <= 9000000; t += kPeriodUs) {
    if (t == 5730000) rig.send(arm_msg(ArmCommand::kModeArmedHold), kCommander);
    if (t == 7770000) rig.send(arm_msg(ArmCommand::kModeDisarmed), kCommander);
    rig.nav_tick(t, nav_msg(t));
  }
  auto at = [&](uint64_t when) {
    for (const StatusRecord& s : rig.status)
      if (s.t_us == when) return &s;
    return static_cast<const StatusRecord*>(nullptr);
  };
  ASSERT_NE(at(5730000), nullptr) << "no status on arming";
  EXPECT_EQ(at(5730000)->s.vssc & kModeBits, 1);
  ASSERT_NE(at(7770000), nullptr) << "no status on disarming";
  EXPECT_EQ(at(7770000)->s.vssc & kModeBits, 0);
  for (size_t i = 1; i < rig.status.size(); ++i) {
    EXPECT_LE(rig.status[i].t_us - rig.status[i - 1].t_us, 1000000u);
    EXPECT_GE(rig.status[i].t_us - rig.status[i - 1].t_us, kPeriodUs) << "at most one per tick";
    EXPECT_EQ(rig.status[i].s.uptime_sec, rig.status[i].t_us / 1000000);
  }
  // No mode change and no rejected input: not more often than 1 Hz.
  EXPECT_LE(rig.status.size(), 6u + 4u + 2u);
}

// In lockstep, node time is the plant's and stands still while the plant waits: the host loop's
// keep_alive on its own clock keeps NodeStatus at 1 Hz of that clock.
TEST(FcNodeStatus, KeepAliveBeatsOnTheWallClockWhileNodeTimeStandsStill) {
  Rig rig;
  rig.keep_alive(5000000);  // before any period: at once, the node is on the bus
  ASSERT_EQ(rig.status.size(), 1u);
  EXPECT_EQ(rig.status[0].s.uptime_sec, 0u);
  rig.tick(0);  // the first period: the status just sent stands
  ASSERT_EQ(rig.status.size(), 1u);
  // 10 s of wall time, looked at every 30 ms, node time at 0: one status per second of it.
  for (uint64_t w = 5000000; w <= 15020000; w += 30000) rig.keep_alive(w);  // to 15.02 s
  ASSERT_EQ(rig.status.size(), 1u + 10u);
  for (size_t i = 1; i < rig.status.size(); ++i) {
    EXPECT_GE(rig.status[i].t_us - rig.status[i - 1].t_us, 970000u);
    EXPECT_LE(rig.status[i].t_us - rig.status[i - 1].t_us, 1030000u);
    EXPECT_EQ(rig.status[i].s.uptime_sec, 0u) << "uptime is node time";
    EXPECT_EQ(rig.status[i].s.vssc & kModeBits, 0);
  }
  // Node time running again (a tick per 10 ms of wall time): the ticks' own 1 Hz, keep_alive
  // adds none.
  const size_t before = rig.status.size();
  for (uint64_t k = 1; k <= 300; ++k) {
    rig.tick(k * kPeriodUs);
    rig.keep_alive(15000000 + k * kPeriodUs);
  }
  EXPECT_EQ(rig.status.size(), before + 3u);
}

// A streak of overruns (the board reports each period that ran too long): WARNING while it
// lasts, a LogMessage once per streak, back to OK with the first period on time.
TEST(FcNodeStatus, AnOverrunStreakWarnsOnceAndClears) {
  Rig rig;
  uint64_t t = 0;
  auto period = [&](bool overran) {
    rig.tick(t);
    if (overran) rig.report_overrun();
    t += kPeriodUs;
  };
  for (int k = 0; k < 100; ++k) period(k % 2 == 0);  // every other one: no streak
  EXPECT_TRUE(rig.logs.empty());
  EXPECT_EQ(rig.fc().counters().loop_overruns, 50u);
  for (int k = 0; k < 9; ++k) period(true);
  period(false);  // nine in a row: not yet
  EXPECT_TRUE(rig.logs.empty());
  for (int k = 0; k < 150; ++k) period(true);  // 150 in a row: one message, at the 11th tick
  ASSERT_EQ(rig.logs.size(), 1u);
  EXPECT_EQ(rig.logs[0].t_us, t - 140 * kPeriodUs);
  EXPECT_EQ(rig.logs[0].level, dronecan::LogMessage::kWarning);
  EXPECT_EQ(rig.logs[0].text, "loop overruns: 10 periods in a row took longer than 10000 us");
  EXPECT_EQ(rig.status.back().s.health, NodeStatus::kHealthWarning);
  for (int k = 0; k < 150; ++k) period(false);
  EXPECT_EQ(rig.status.back().s.health, NodeStatus::kHealthOk);
  for (int k = 0; k < 10; ++k) period(true);
  period(false);
  EXPECT_EQ(rig.logs.size(), 2u) << "a second streak is told again";
  EXPECT_EQ(rig.fc().counters().overrun_streaks, 2u);
}

TEST(FcNodeStatus, VendorCodeBits) {
  Rig rig;
  auto next_status = [&](uint64_t& t, auto&& each_tick) -> StatusRecord {
    const size_t n = rig.status.size();
    while (rig.status.size() == n) {
      t += kPeriodUs;
      each_tick(t);
      rig.tick(t);
    }
    return rig.status.back();
  };
  uint64_t t = 0;
  rig.tick(0);
  EXPECT_EQ(rig.status.back().s.vssc, 0u) << "disarmed, nothing received";
  // Nav fresh.
  auto nav_only = [&](uint64_t u) { rig.nav(u, nav_msg(u)); };
  EXPECT_EQ(next_status(t, nav_only).s.vssc, kBitNavFresh);
  // Setpoint fresh (taken while disarmed too).
  auto nav_sp = [&](uint64_t u) {
    rig.send(setpoint_msg(0, 0, -2), kCommander);
    rig.nav(u, nav_msg(u));
  };
  EXPECT_EQ(next_status(t, nav_sp).s.vssc, kBitNavFresh | kBitSetpointFresh);
  // TRACK_SETPOINT, at once.
  rig.send(arm_msg(ArmCommand::kModeTrackSetpoint), kCommander);
  t += kPeriodUs;
  rig.nav_tick(t, nav_msg(t));
  EXPECT_EQ(rig.status.back().t_us, t);
  EXPECT_EQ(rig.status.back().s.vssc & 0xFF, 2 | kBitNavFresh | kBitSetpointFresh);
  EXPECT_EQ(rig.status.back().s.health, NodeStatus::kHealthOk);
  // Setpoints stop: holding, no longer fresh, WARNING.
  for (int i = 0; i < 60; ++i) {
    t += kPeriodUs;
    rig.nav_tick(t, nav_msg(t));
  }
  const StatusRecord hold = next_status(t, nav_only);
  EXPECT_EQ(hold.s.vssc & 0xFF, 2 | kBitNavFresh | kBitHolding);
  EXPECT_EQ(hold.s.health, NodeStatus::kHealthWarning);
  // A setpoint 898 m down (inside the envelope): more reverse thrust than four thrusters give,
  // the allocation saturates (bit 6).
  auto deep = [&](uint64_t u) {
    rig.send(setpoint_msg(0, 0, -900), kCommander);
    rig.nav(u, nav_msg(u));
  };
  const StatusRecord sat = next_status(t, deep);
  ASSERT_NE(sat.out.alloc_flags & 3u, 0u) << "the scenario should saturate the allocation";
  EXPECT_EQ(sat.s.vssc & 0xFF, 2 | kBitNavFresh | kBitSetpointFresh | kBitSaturated);
  EXPECT_EQ(sat.s.health, NodeStatus::kHealthOk);
  // A pure-sway setpoint: the law refuses the reference (errata §2), bit 7 and WARNING.
  auto sway = [&](uint64_t u) {
    rig.send(setpoint_msg(0, 0, -2, 0, 0.5f, 0), kCommander);
    rig.nav(u, nav_msg(u));
  };
  const StatusRecord law = next_status(t, sway);
  ASSERT_TRUE(law.out.controller_ran);
  ASSERT_NE(law.out.control_flags & kCtrlRejected, 0u) << "the scenario should have the law reject";
  EXPECT_EQ(law.s.vssc & 0xFF, 2 | kBitNavFresh | kBitSetpointFresh | kBitLawRejected);
  EXPECT_EQ(law.s.health, NodeStatus::kHealthWarning);
  EXPECT_TRUE(all_zero(rig.raw.back().raw));
  // Rejected inputs: the high byte counts them (mod 256); an ArmCommand for another node is not one.
  const uint32_t before = rig.ctl().counters().total_rejected();
  EXPECT_EQ(before, 0u);
  // 300 bad setpoints, 10 a tick (a port holds 256 frames), and 3 disarms for node 11.
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 10; ++j) rig.send(setpoint_msg(0, 0, kNaN), kCommander);
    if (i == 0)
      for (int j = 0; j < 3; ++j) rig.send(arm_msg(ArmCommand::kModeDisarmed, 11), kCommander);
    t += kPeriodUs;
    rig.nav_tick(t, nav_msg(t));
  }
  const StatusRecord after = next_status(t, nav_only);
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kSetpointNonFinite), 300u);
  EXPECT_EQ(rig.ctl().counters().count(Rejection::kCommandNotForUs), 3u);
  EXPECT_EQ(unsigned(after.s.vssc >> 8), 300u % 256u);
  EXPECT_EQ(rig.ctl().mode(), FlightMode::TrackSetpoint);
}

}  // namespace
}  // namespace quv::fwtest
