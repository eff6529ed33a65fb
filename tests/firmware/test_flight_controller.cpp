// FlightController on its own (no bus): its reaction to bad input. The expectations come from
// docs/bus.md ("The flight controller's behaviour", "Bad input") and the header comments, not
// from the implementation. Where a rejected input must leave no trace, the controller is compared
// bit for bit with a twin that never saw it.
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>
#include <limits>
#include <vector>

#include "fc_test_support.hpp"

namespace quv::fwtest {
namespace {

using dronecan::ArmCommand;
using dronecan::NavigationState;
using dronecan::TrajectoryCommand;
using dronecan::TrajectorySetpoint;
using fw::FlightController;
using fw::FlightMode;
using fw::Rejection;

fw::FcConfig cfg() { return fw::default_fc_config(); }

// Feeds a nav state that must be accepted.
void good_nav(FlightController& fc, const NavigationState& m, uint64_t t) {
  ASSERT_EQ(fc.on_nav(kNavNode, m, t), Rejection::kNone) << "t=" << t;
}

// Fresh nav at rest at t, then the arm command; expects it accepted.
void arm_at(FlightController& fc, uint8_t mode, uint64_t t) {
  good_nav(fc, nav_msg(t), t);
  ASSERT_EQ(fc.on_arm_command(kCommander, arm_msg(mode), t), Rejection::kNone);
}

// Both controllers: nav at rest and Hold at t=0, then k steps with a moving nav, so that the law
// has history and its output is not zero.
void armed_history(FlightController& a, FlightController& b, int steps) {
  for (FlightController* fc : {&a, &b}) arm_at(*fc, ArmCommand::kModeArmedHold, 0);
  for (int k = 0; k <= steps; ++k) {
    const uint64_t t = k * kPeriodUs;
    if (k > 0) {
      good_nav(a, moving_nav(t, 0.1f * k), t);
      good_nav(b, moving_nav(t, 0.1f * k), t);
    }
    ASSERT_TRUE(same_bits(a.step(t), b.step(t)));
  }
}

// ---------------------------------------------------------------------------------------------
// 1. Boot

TEST(FlightControllerBoot, BootsDisarmedAndCommandsZeroEveryStep) {
  FlightController fc(cfg());
  EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  for (int k = 0; k < 300; ++k) {
    const uint64_t t = k * kPeriodUs;
    if (k >= 100) good_nav(fc, moving_nav(t, 1.0f), t);  // fresh navigation does not arm it
    const fw::StepOutput o = fc.step(t);
    EXPECT_TRUE(all_zero(o.raw)) << "t=" << t;
    EXPECT_FALSE(o.controller_ran);
    EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  }
  EXPECT_EQ(fc.counters().control_steps, 0u);
  EXPECT_EQ(fc.counters().failsafe_entries, 0u);
}

// ---------------------------------------------------------------------------------------------
// 2. Arming

TEST(FlightControllerArming, RefusedWithoutNavigationState) {
  FlightController fc(cfg());
  for (uint8_t mode : {ArmCommand::kModeArmedHold, ArmCommand::kModeTrackSetpoint})
    EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(mode), 1000), Rejection::kArmWithoutFreshNav);
  EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  EXPECT_EQ(fc.counters().count(Rejection::kArmWithoutFreshNav), 2u);
  EXPECT_EQ(fc.counters().commands_accepted, 0u);
  EXPECT_TRUE(all_zero(fc.step(1000).raw));
}

TEST(FlightControllerArming, RefusedWithStaleNavigationStateAcceptedAtTheLimit) {
  const uint64_t rx = 250000;
  FlightController stale(cfg()), limit(cfg());
  good_nav(stale, nav_msg(rx), rx);
  good_nav(limit, nav_msg(rx), rx);
  // "received within 100 ms": older than that is stale.
  EXPECT_EQ(stale.on_arm_command(kCommander, arm_msg(ArmCommand::kModeArmedHold), rx + kNavTimeoutUs + 1),
            Rejection::kArmWithoutFreshNav);
  EXPECT_EQ(stale.mode(), FlightMode::Disarmed);
  EXPECT_EQ(stale.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackSetpoint), rx + 10 * kNavTimeoutUs),
            Rejection::kArmWithoutFreshNav);
  EXPECT_EQ(stale.counters().count(Rejection::kArmWithoutFreshNav), 2u);
  EXPECT_EQ(limit.on_arm_command(kCommander, arm_msg(ArmCommand::kModeArmedHold), rx + kNavTimeoutUs),
            Rejection::kNone);
  EXPECT_EQ(limit.mode(), FlightMode::Hold);
}

TEST(FlightControllerArming, RefusedFromANodeThatIsNotACommander) {
  FlightController fc(cfg());
  good_nav(fc, nav_msg(0), 0);
  // 0 is the unused-slot marker of BusNodes::commanders, and must not make node 0 a commander.
  const uint8_t sources[] = {kStranger, kNavNode, 0, kFcNode, 127, 99, 101};
  for (uint8_t src : sources)
    EXPECT_EQ(fc.on_arm_command(src, arm_msg(ArmCommand::kModeArmedHold), 0), Rejection::kCommandFromUnknownNode)
        << int(src);
  EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  EXPECT_EQ(fc.counters().count(Rejection::kCommandFromUnknownNode), sizeof sources);
  EXPECT_EQ(fc.counters().commands_accepted, 0u);
}

TEST(FlightControllerArming, ForAnotherNodeCountedAsNotForUs) {
  FlightController fc(cfg());
  good_nav(fc, nav_msg(0), 0);
  for (uint8_t target : {11, 0, 127, 9})
    EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeArmedHold, target), 0), Rejection::kCommandNotForUs);
  EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  EXPECT_EQ(fc.counters().count(Rejection::kCommandNotForUs), 4u);
  EXPECT_EQ(fc.counters().count(Rejection::kCommandFromUnknownNode), 0u);
}

TEST(FlightControllerArming, UnknownModeIsInvalid) {
  FlightController fc(cfg());
  good_nav(fc, nav_msg(0), 0);
  const uint8_t modes[] = {4, 5, 7, 8, 128, 255};
  for (uint8_t m : modes) EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(m), 0), Rejection::kCommandInvalid) << int(m);
  EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  EXPECT_EQ(fc.counters().count(Rejection::kCommandInvalid), sizeof modes);
  // An unknown mode is invalid while armed too, and does not disarm or change the mode.
  ASSERT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeArmedHold), 0), Rejection::kNone);
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(4), 0), Rejection::kCommandInvalid);
  EXPECT_EQ(fc.mode(), FlightMode::Hold);
}

TEST(FlightControllerArming, TrackBuiltinRefusedWithoutAStartedTrajectory) {
  FlightController fc(cfg());
  good_nav(fc, nav_msg(0), 0);
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), 0), Rejection::kArmWithoutTrajectory);
  EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  EXPECT_EQ(fc.counters().count(Rejection::kArmWithoutTrajectory), 1u);
  ASSERT_EQ(fc.on_trajectory_command(kCommander, traj_msg(), 0), Rejection::kNone);
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), 0), Rejection::kNone);
  EXPECT_EQ(fc.mode(), FlightMode::TrackBuiltin);
  EXPECT_TRUE(fc.step(0).controller_ran);
}

TEST(FlightControllerArming, AcceptedWithFreshNavigationFromACommander) {
  struct Case {
    uint8_t cmd;
    FlightMode mode;
  };
  for (Case c : {Case{ArmCommand::kModeArmedHold, FlightMode::Hold}, Case{ArmCommand::kModeTrackSetpoint, FlightMode::TrackSetpoint}}) {
    FlightController fc(cfg());
    good_nav(fc, nav_msg(0), 0);
    EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(c.cmd), 50000), Rejection::kNone);
    EXPECT_EQ(fc.mode(), c.mode);
    EXPECT_EQ(fc.counters().commands_accepted, 1u);
    EXPECT_EQ(fc.counters().total_rejected(), 0u);
    EXPECT_TRUE(fc.step(50000).controller_ran);
  }
}

TEST(FlightControllerArming, DisarmAlwaysWorksFromACommander) {
  // From every mode, with fresh, stale or no navigation at all.
  for (int from = 0; from < 5; ++from) {
    for (bool stale : {false, true}) {
      FlightController fc(cfg());
      ASSERT_EQ(fc.on_trajectory_command(kCommander, traj_msg(), 0), Rejection::kNone);
      if (from > 0) {
        const uint8_t arm_mode = from == 4 ? ArmCommand::kModeArmedHold : uint8_t(from);
        arm_at(fc, arm_mode, 0);
        fc.step(0);
      }
      uint64_t t = stale ? 5 * kNavTimeoutUs : 0;
      if (from == 4) {
        fc.step(2 * kNavTimeoutUs);
        ASSERT_EQ(fc.mode(), FlightMode::FailsafeNav);
        t = 3 * kNavTimeoutUs;
      }
      EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeDisarmed), t), Rejection::kNone)
          << "from " << from << " stale " << stale;
      EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
      const fw::StepOutput o = fc.step(t + kPeriodUs);
      EXPECT_TRUE(all_zero(o.raw));
      EXPECT_FALSE(o.controller_ran);
    }
  }
  FlightController never_navigated(cfg());
  EXPECT_EQ(never_navigated.on_arm_command(kCommander, arm_msg(ArmCommand::kModeDisarmed), 0), Rejection::kNone);
}

TEST(FlightControllerArming, DisarmFromANonCommanderOrForAnotherNodeIsIgnored) {
  FlightController fc(cfg());
  arm_at(fc, ArmCommand::kModeArmedHold, 0);
  EXPECT_EQ(fc.on_arm_command(kStranger, arm_msg(ArmCommand::kModeDisarmed), 0), Rejection::kCommandFromUnknownNode);
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeDisarmed, 11), 0), Rejection::kCommandNotForUs);
  EXPECT_EQ(fc.mode(), FlightMode::Hold);
}

// ---------------------------------------------------------------------------------------------
// 3. Navigation state

TEST(FlightControllerNav, NonFiniteInAnyFieldRejectedAndLeavesNoTrace) {
  FlightController a(cfg()), b(cfg());
  armed_history(a, b, 5);
  const float bad[3] = {kNaN, kInf, -kInf};
  int k = 6, n = 0;
  for (int field = 0; field < 10; ++field) {
    for (float v : bad) {
      const uint64_t t = k * kPeriodUs;
      good_nav(a, moving_nav(t, 0.1f * k), t);
      good_nav(b, moving_nav(t, 0.1f * k), t);
      // Newer than anything (were its stamp taken, every later nav would be out of order).
      NavigationState m = moving_nav(t + 1000000000ull, 3.0f);
      *nav_field(m, field) = v;
      EXPECT_EQ(a.on_nav(kNavNode, m, t), Rejection::kNavNonFinite) << nav_field_name(field) << "=" << v;
      ++n;
      const fw::StepOutput oa = a.step(t), ob = b.step(t);
      EXPECT_FALSE(all_zero(ob.raw)) << "the comparison needs a live command";
      EXPECT_TRUE(same_bits(oa, ob)) << nav_field_name(field) << "=" << v;
      ++k;
    }
  }
  EXPECT_EQ(a.counters().count(Rejection::kNavNonFinite), uint32_t(n));
  EXPECT_EQ(a.counters().nav_accepted, b.counters().nav_accepted);
  EXPECT_EQ(a.mode(), FlightMode::Hold);
}

TEST(FlightControllerNav, AttitudeAtOrBeyondTheLimitRejected) {
  FlightController a(cfg()), b(cfg());
  ASSERT_FLOAT_EQ(cfg().controller.max_attitude, 1.5f);  // docs/bus.md: |φ|, |θ| ≥ 1.5 rad
  armed_history(a, b, 3);
  struct Att {
    float phi, theta;
  };
  const Att bad[] = {{1.5f, 0}, {-1.5f, 0}, {0, 1.5f}, {0, -1.5f}, {1.6f, 0.1f}, {0.1f, -2.0f}, {3.2f, 3.2f}};
  int k = 4;
  for (Att at : bad) {
    const uint64_t t = k * kPeriodUs;
    good_nav(a, moving_nav(t, 0.1f * k), t);
    good_nav(b, moving_nav(t, 0.1f * k), t);
    NavigationState m = moving_nav(t + 1, 2.0f);
    m.phi = at.phi;
    m.theta = at.theta;
    EXPECT_EQ(a.on_nav(kNavNode, m, t), Rejection::kNavAttitude) << at.phi << " " << at.theta;
    EXPECT_TRUE(same_bits(a.step(t), b.step(t)));
    ++k;
  }
  EXPECT_EQ(a.counters().count(Rejection::kNavAttitude), std::size(bad));
  // Just inside the limit is a valid state.
  NavigationState ok = moving_nav(k * kPeriodUs, 1.0f);
  ok.phi = 1.49f;
  ok.theta = -1.49f;
  EXPECT_EQ(a.on_nav(kNavNode, ok, k * kPeriodUs), Rejection::kNone);
}

// A finite sample rejected for its sender or its stamp: it leaves no trace, and the comparison
// could tell, since the same values accepted change the command.
void expect_finite_rejection_leaves_no_trace(uint8_t source, bool older, Rejection want) {
  FlightController a(cfg()), b(cfg()), c(cfg());
  armed_history(a, b, 5);
  {
    FlightController scratch(cfg());
    armed_history(c, scratch, 5);
  }
  const uint64_t t = 6 * kPeriodUs;
  for (FlightController* fc : {&a, &b, &c}) good_nav(*fc, moving_nav(t, 0.6f), t);
  const NavigationState bad = moving_nav(older ? t - 5000 : t + 5000, -2.0f);
  EXPECT_EQ(a.on_nav(source, bad, t), want);
  NavigationState accepted = bad;
  accepted.timestamp_usec = t + 5000;
  ASSERT_EQ(c.on_nav(kNavNode, accepted, t), Rejection::kNone);
  const fw::StepOutput oa = a.step(t), ob = b.step(t), oc = c.step(t);
  EXPECT_TRUE(same_bits(oa, ob));
  EXPECT_FALSE(same_bits(oc, ob)) << "the test could not see the sample had it been used";
  EXPECT_EQ(a.counters().count(want), 1u);
  EXPECT_EQ(a.counters().total_rejected(), 1u);
}

TEST(FlightControllerNav, FromAnUnknownNodeRejected) {
  for (uint8_t src : {kStranger, kCommander, kFcNode, uint8_t(0), uint8_t(21)}) {
    SCOPED_TRACE(int(src));
    expect_finite_rejection_leaves_no_trace(src, false, Rejection::kNavFromUnknownNode);
  }
}

TEST(FlightControllerNav, OlderTimestampRejected) {
  expect_finite_rejection_leaves_no_trace(kNavNode, true, Rejection::kNavOutOfOrder);
}

TEST(FlightControllerNav, RejectedSamplesDoNotKeepTheNavigationFresh) {
  FlightController fc(cfg());
  const uint64_t last_good = 500000;
  arm_at(fc, ArmCommand::kModeArmedHold, 0);
  for (uint64_t t = kPeriodUs; t <= last_good; t += kPeriodUs) {
    good_nav(fc, moving_nav(t, 0.2f), t);
    fc.step(t);
  }
  int i = 0;
  for (uint64_t t = last_good + kPeriodUs; t <= last_good + 3 * kNavTimeoutUs; t += kPeriodUs, ++i) {
    NavigationState m = moving_nav(t, 0.2f);
    Rejection want;
    switch (i % 4) {
      case 0: m.w = kNaN; want = Rejection::kNavNonFinite; break;
      case 1: m.theta = 1.55f; want = Rejection::kNavAttitude; break;
      case 2: m.timestamp_usec = last_good - 1; want = Rejection::kNavOutOfOrder; break;
      default: want = Rejection::kNavFromUnknownNode;
    }
    EXPECT_EQ(fc.on_nav(want == Rejection::kNavFromUnknownNode ? kStranger : kNavNode, m, t), want);
    fc.step(t);
    const bool fresh_expected = t - last_good <= kNavTimeoutUs;
    EXPECT_EQ(fc.nav_fresh(t), fresh_expected) << "t=" << t;
    // Among the rejected states some were beyond the attitude limit: that names the failsafe.
    EXPECT_EQ(fc.mode(), fresh_expected ? FlightMode::Hold : FlightMode::FailsafeAttitude) << "t=" << t;
  }
  EXPECT_EQ(fc.counters().failsafe_entries, 1u);
  EXPECT_EQ(fc.last_failsafe().kind, fw::FailsafeKind::kAttitude);
  EXPECT_EQ(fc.last_failsafe().detail, 1550u) << "the worst |theta| rejected, in mrad";
}

// What the stale state's failsafe is called follows what was rejected since the last good one.
TEST(FlightControllerNav, TheFailsafeSaysWhyNavigationWentStale) {
  struct Case {
    const char* what;
    void (*spoil)(NavigationState&);
    FlightMode mode;
    fw::FailsafeKind kind;
  };
  const Case cases[] = {
      {"nothing arrives", nullptr, FlightMode::FailsafeNav, fw::FailsafeKind::kNavStale},
      {"NaN", [](NavigationState& m) { m.u = kNaN; }, FlightMode::FailsafeNav, fw::FailsafeKind::kNavImplausible},
      {"implausible", [](NavigationState& m) { m.xi = 2e5f; }, FlightMode::FailsafeNav, fw::FailsafeKind::kNavImplausible},
      {"flipped", [](NavigationState& m) { m.phi = -2.5f; }, FlightMode::FailsafeAttitude, fw::FailsafeKind::kAttitude},
  };
  for (const Case& c : cases) {
    FlightController fc(cfg());
    arm_at(fc, ArmCommand::kModeArmedHold, 0);
    uint64_t t = 0;
    for (; t <= 200000; t += kPeriodUs) {
      good_nav(fc, moving_nav(t, 0.2f), t);
      fc.step(t);
    }
    const uint64_t last_good = t - kPeriodUs;
    for (; t <= last_good + kNavTimeoutUs + kPeriodUs; t += kPeriodUs) {
      NavigationState m = moving_nav(t, 0.2f);
      if (c.spoil) {
        c.spoil(m);
        EXPECT_NE(fc.on_nav(kNavNode, m, t), Rejection::kNone) << c.what;
      }
      fc.step(t);
    }
    EXPECT_EQ(fc.mode(), c.mode) << c.what;
    EXPECT_EQ(fc.last_failsafe().kind, c.kind) << c.what;
    if (c.kind == fw::FailsafeKind::kAttitude) {
      EXPECT_EQ(fc.last_failsafe().detail, 2500u) << c.what;
    } else {
      EXPECT_EQ(fc.last_failsafe().detail, kNavTimeoutUs + kPeriodUs) << c.what << ": µs since the last good state";
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 4. Stale navigation while armed

TEST(FlightControllerFailsafe, StaleNavigationStopsThrustersUntilRearmed) {
  FlightController fc(cfg());
  arm_at(fc, ArmCommand::kModeArmedHold, 0);
  const uint64_t last_nav = 1000000;
  bool some_live = false;
  for (uint64_t t = 0; t <= last_nav; t += kPeriodUs) {
    if (t > 0) good_nav(fc, moving_nav(t, 1.0f), t);
    some_live |= !all_zero(fc.step(t).raw);
  }
  ASSERT_TRUE(some_live) << "needs a live command to see it stop";
  // No more navigation: armed while the last one is within 100 ms, failsafe after.
  for (uint64_t t = last_nav + kPeriodUs; t <= last_nav + 500000; t += kPeriodUs) {
    const fw::StepOutput o = fc.step(t);
    if (t <= last_nav + kNavTimeoutUs) {
      EXPECT_EQ(fc.mode(), FlightMode::Hold) << t;
    } else {
      EXPECT_EQ(fc.mode(), FlightMode::FailsafeNav) << t;
      EXPECT_TRUE(all_zero(o.raw)) << t;
      EXPECT_FALSE(o.controller_ran);
    }
  }
  EXPECT_EQ(fc.counters().failsafe_entries, 1u);
  // Navigation comes back: still in failsafe, still stopped.
  for (uint64_t t = last_nav + 510000; t <= last_nav + 2000000; t += kPeriodUs) {
    good_nav(fc, moving_nav(t, 1.0f), t);
    const fw::StepOutput o = fc.step(t);
    EXPECT_EQ(fc.mode(), FlightMode::FailsafeNav);
    EXPECT_TRUE(all_zero(o.raw));
  }
  EXPECT_EQ(fc.counters().failsafe_entries, 1u);
  // Re-armed: the law runs again.
  const uint64_t t = last_nav + 2000000;
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeArmedHold), t), Rejection::kNone);
  EXPECT_EQ(fc.mode(), FlightMode::Hold);
  EXPECT_TRUE(fc.step(t + kPeriodUs).controller_ran);
}

TEST(FlightControllerFailsafe, RearmingStartsAFreshLaw) {
  // After failsafe, re-arming gives the same command as a controller armed for the first time at
  // the same navigation state ("a fresh law: no integral or filter state from before").
  FlightController a(cfg()), fresh(cfg());
  arm_at(a, ArmCommand::kModeArmedHold, 0);
  for (uint64_t t = kPeriodUs; t <= 2000000; t += kPeriodUs) {
    good_nav(a, moving_nav(t, 1.5f), t);
    a.step(t);
  }
  a.step(2200000);
  ASSERT_EQ(a.mode(), FlightMode::FailsafeNav);
  const uint64_t t = 3000000;
  const NavigationState n = moving_nav(t, 0.7f);
  for (FlightController* fc : {&a, &fresh}) {
    good_nav(*fc, n, t);
    ASSERT_EQ(fc->on_arm_command(kCommander, arm_msg(ArmCommand::kModeArmedHold), t), Rejection::kNone);
  }
  for (int k = 0; k < 20; ++k) {
    const uint64_t tk = t + k * kPeriodUs;
    if (k > 0)
      for (FlightController* fc : {&a, &fresh}) good_nav(*fc, moving_nav(tk, 0.7f + 0.05f * k), tk);
    EXPECT_TRUE(same_bits(a.step(tk), fresh.step(tk))) << k;
  }
}

// ---------------------------------------------------------------------------------------------
// 5. Setpoints

// Both controllers armed in TrackSetpoint, tracking a setpoint, with a moving nav.
void setpoint_history(FlightController& a, FlightController& b) {
  for (FlightController* fc : {&a, &b}) {
    arm_at(*fc, ArmCommand::kModeTrackSetpoint, 0);
    ASSERT_EQ(fc->on_setpoint(kCommander, setpoint_msg(1, -1, -1.5f, 0.3f, 0.1f, 0.2f, 0.1f, 0, 0.05f), 0), Rejection::kNone);
  }
  for (int k = 0; k <= 5; ++k) {
    const uint64_t t = k * kPeriodUs;
    if (k > 0)
      for (FlightController* fc : {&a, &b}) good_nav(*fc, moving_nav(t, 0.1f * k), t);
    ASSERT_TRUE(same_bits(a.step(t), b.step(t)));
  }
}

TEST(FlightControllerSetpoint, NonFiniteRejectedAndLeavesNoTrace) {
  FlightController a(cfg()), b(cfg());
  setpoint_history(a, b);
  int k = 6, n = 0;
  for (int field = 0; field < 9; ++field) {
    for (float v : {kNaN, kInf, -kInf}) {
      const uint64_t t = k * kPeriodUs;
      for (FlightController* fc : {&a, &b}) good_nav(*fc, moving_nav(t, 0.1f * k), t);
      TrajectorySetpoint s = setpoint_msg(3, 2, -4, 0.5f, 0.5f, 0.5f, 0.2f, 0.2f, 0.2f);
      *setpoint_field(s, field) = v;
      EXPECT_EQ(a.on_setpoint(kCommander, s, t), Rejection::kSetpointNonFinite) << field << " " << v;
      ++n;
      const fw::StepOutput oa = a.step(t), ob = b.step(t);
      EXPECT_FALSE(all_zero(ob.raw));
      EXPECT_TRUE(same_bits(oa, ob)) << field;
      ++k;
    }
  }
  EXPECT_EQ(a.counters().count(Rejection::kSetpointNonFinite), uint32_t(n));
  EXPECT_EQ(a.counters().setpoints_accepted, b.counters().setpoints_accepted);
}

TEST(FlightControllerSetpoint, OutsideTheEnvelopeRejected) {
  // docs/bus.md: |position| ≤ 1000 m per axis, |v| ≤ 2.75 m/s, |a| ≤ 2 m/s² (norms, not per axis).
  const TrajectorySetpoint outside[] = {
      setpoint_msg(1000.5f, 0, 0),  setpoint_msg(0, -1000.5f, 0), setpoint_msg(0, 0, 1e6f),
      setpoint_msg(0, 0, -3e38f),   setpoint_msg(0, 0, 0, 2.0f, 2.0f, 0),  // |v| 2.83, each axis < 2.75
      setpoint_msg(0, 0, 0, 0, 0, -2.76f), setpoint_msg(0, 0, 0, 1e20f, 0, 0),
      setpoint_msg(0, 0, 0, 0, 0, 0, 1.5f, 1.5f, 0),  // |a| 2.12
      setpoint_msg(0, 0, 0, 0, 0, 0, 0, 0, 2.01f), setpoint_msg(0, 0, 0, 0, 0, 0, -3e38f, 3e38f, 0)};
  FlightController a(cfg()), b(cfg());
  setpoint_history(a, b);
  int k = 6;
  for (const TrajectorySetpoint& s : outside) {
    const uint64_t t = k * kPeriodUs;
    for (FlightController* fc : {&a, &b}) good_nav(*fc, moving_nav(t, 0.1f * k), t);
    EXPECT_EQ(a.on_setpoint(kCommander, s, t), Rejection::kSetpointOutsideEnvelope) << k;
    EXPECT_TRUE(same_bits(a.step(t), b.step(t)));
    ++k;
  }
  EXPECT_EQ(a.counters().count(Rejection::kSetpointOutsideEnvelope), std::size(outside));
  // On the boundary: accepted.
  for (const TrajectorySetpoint& s : {setpoint_msg(1000, -1000, 1000), setpoint_msg(0, 0, 0, 2.75f, 0, 0),
                                      setpoint_msg(0, 0, 0, 0, 0, 0, 0, 0, -2.0f)})
    EXPECT_EQ(a.on_setpoint(kCommander, s, k * kPeriodUs), Rejection::kNone);
}

TEST(FlightControllerSetpoint, FromANonCommanderRejected) {
  FlightController a(cfg()), b(cfg());
  setpoint_history(a, b);
  const uint8_t sources[] = {kStranger, kNavNode, 0, kFcNode, 127};
  int k = 6;
  for (uint8_t src : sources) {
    const uint64_t t = k * kPeriodUs;
    for (FlightController* fc : {&a, &b}) good_nav(*fc, moving_nav(t, 0.1f * k), t);
    EXPECT_EQ(a.on_setpoint(src, setpoint_msg(-5, 5, -8, 1, 1, 1), t), Rejection::kSetpointFromUnknownNode) << int(src);
    EXPECT_TRUE(same_bits(a.step(t), b.step(t)));
    ++k;
  }
  EXPECT_EQ(a.counters().count(Rejection::kSetpointFromUnknownNode), sizeof sources);
}

TEST(FlightControllerSetpoint, HoldsTheLastSetpointsPositionWhenSetpointsStopAndResumes) {
  // a: one setpoint with velocity and acceleration at t=0, then none. b: the same, and from the
  // moment a should start holding, setpoints with a's last position and zero velocity and
  // acceleration. They must command the same, bit for bit.
  const TrajectorySetpoint moving = setpoint_msg(2, -1, -3, 0.5f, -0.4f, 0.3f, 0.2f, 0.1f, -0.1f);
  const TrajectorySetpoint held = setpoint_msg(2, -1, -3);
  FlightController a(cfg()), b(cfg());
  for (FlightController* fc : {&a, &b}) {
    arm_at(*fc, ArmCommand::kModeTrackSetpoint, 0);
    ASSERT_EQ(fc->on_setpoint(kCommander, moving, 0), Rejection::kNone);
  }
  for (uint64_t t = 0; t <= 1500000; t += kPeriodUs) {
    if (t > 0)
      for (FlightController* fc : {&a, &b}) good_nav(*fc, moving_nav(t, 0.5f + t * 1e-6f), t);
    const bool should_hold = t > kSetpointTimeoutUs;
    if (should_hold) {
      ASSERT_EQ(b.on_setpoint(kCommander, held, t), Rejection::kNone);
    }
    const fw::StepOutput oa = a.step(t), ob = b.step(t);
    EXPECT_TRUE(same_bits(oa, ob)) << "t=" << t;
    EXPECT_EQ(a.holding_last_setpoint(), should_hold) << "t=" << t;
    EXPECT_EQ(a.setpoint_fresh(t), !should_hold) << "t=" << t;
    EXPECT_EQ(a.mode(), FlightMode::TrackSetpoint);
  }
  EXPECT_EQ(a.counters().setpoint_hold_entries, 1u);
  EXPECT_FALSE(b.holding_last_setpoint());
  // While holding, the held point differs from the moving setpoint (else the check above is void).
  {
    FlightController c(cfg()), d(cfg());
    for (FlightController* fc : {&c, &d}) arm_at(*fc, ArmCommand::kModeTrackSetpoint, 0);
    ASSERT_EQ(c.on_setpoint(kCommander, moving, 0), Rejection::kNone);
    ASSERT_EQ(d.on_setpoint(kCommander, held, 0), Rejection::kNone);
    EXPECT_FALSE(same_bits(c.step(0), d.step(0)));
  }
  // A new setpoint: tracked at once, holding ends; when it stops again, a second hold.
  uint64_t t = 1510000;
  const TrajectorySetpoint next = setpoint_msg(-1, 1, -2, 0.1f, 0.1f, -0.1f);
  for (FlightController* fc : {&a, &b}) {
    good_nav(*fc, moving_nav(t, 2.0f), t);
    ASSERT_EQ(fc->on_setpoint(kCommander, next, t), Rejection::kNone);
  }
  EXPECT_FALSE(a.holding_last_setpoint());
  EXPECT_TRUE(same_bits(a.step(t), b.step(t)));
  for (t += kPeriodUs; t <= 1510000 + kSetpointTimeoutUs + 100000; t += kPeriodUs) {
    good_nav(a, moving_nav(t, 2.0f), t);
    a.step(t);
  }
  EXPECT_TRUE(a.holding_last_setpoint());
  EXPECT_EQ(a.counters().setpoint_hold_entries, 2u);
}

// Holding the last setpoint is a TRACK_SETPOINT state (docs/bus.md: "when setpoints stop for
// 500 ms in TRACK_SETPOINT"). Once disarmed, nothing is held. (Up to b9cbd9a the flag survived a
// disarm and a failsafe; fixed in f2f56e3.)
TEST(FlightControllerSetpoint, DisarmEndsHoldingTheLastSetpoint) {
  FlightController fc(cfg());
  arm_at(fc, ArmCommand::kModeTrackSetpoint, 0);
  ASSERT_EQ(fc.on_setpoint(kCommander, setpoint_msg(1, 1, -1), 0), Rejection::kNone);
  for (uint64_t t = 0; t <= 700000; t += kPeriodUs) {
    good_nav(fc, nav_msg(t), t);
    fc.step(t);
  }
  ASSERT_TRUE(fc.holding_last_setpoint());
  ASSERT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeDisarmed), 710000), Rejection::kNone);
  fc.step(710000);
  EXPECT_EQ(fc.mode(), FlightMode::Disarmed);
  EXPECT_FALSE(fc.holding_last_setpoint()) << "disarmed, yet reported as holding the last setpoint";
}

// The same after a navigation failsafe: the thrusters are stopped, nothing is held.
TEST(FlightControllerSetpoint, FailsafeEndsHoldingTheLastSetpoint) {
  FlightController fc(cfg());
  arm_at(fc, ArmCommand::kModeTrackSetpoint, 0);
  ASSERT_EQ(fc.on_setpoint(kCommander, setpoint_msg(1, 1, -1), 0), Rejection::kNone);
  for (uint64_t t = 0; t <= 700000; t += kPeriodUs) {
    good_nav(fc, nav_msg(t), t);
    fc.step(t);
  }
  ASSERT_TRUE(fc.holding_last_setpoint());
  fc.step(900000);
  ASSERT_EQ(fc.mode(), FlightMode::FailsafeNav);
  EXPECT_FALSE(fc.holding_last_setpoint()) << "in failsafe (thrusters stopped), yet reported as holding";
}

// ---------------------------------------------------------------------------------------------
// 6. TrajectoryCommand

TEST(FlightControllerTrajectory, InvalidCommandsRejected) {
  const float kHugeOffset = 86401.0f;  // docs/bus.md "bad ... offset"; the code's limit is a day
  const TrajectoryCommand bad[] = {
      traj_msg(3), traj_msg(4), traj_msg(255),                                   // unknown kind
      traj_msg(0, 0, kNaN), traj_msg(0, 0, kInf), traj_msg(0, 0, -kInf),         // amplitude
      traj_msg(0, 0, 0.0f), traj_msg(0, 0, -0.0f), traj_msg(0, 0, -1.0f),
      traj_msg(1, 0, 1, kNaN), traj_msg(1, 0, 1, kInf), traj_msg(1, 0, 1, 0.0f),  // frequency
      traj_msg(1, 0, 1, -2.0f), traj_msg(1, 0, 1, -kInf),
      traj_msg(2, kNaN), traj_msg(2, kInf), traj_msg(2, -kInf),                  // offset
      traj_msg(2, kHugeOffset), traj_msg(2, -kHugeOffset), traj_msg(2, 1e9f), traj_msg(2, -3e38f)};
  FlightController fc(cfg());
  good_nav(fc, nav_msg(0), 0);
  for (const TrajectoryCommand& c : bad)
    EXPECT_EQ(fc.on_trajectory_command(kCommander, c, 0), Rejection::kCommandInvalid)
        << int(c.kind) << " " << c.start_offset_s << " " << c.amplitude_scale << " " << c.frequency_scale;
  EXPECT_EQ(fc.counters().count(Rejection::kCommandInvalid), std::size(bad));
  EXPECT_EQ(fc.counters().commands_accepted, 0u);
  // None of them started a trajectory.
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), 0), Rejection::kArmWithoutTrajectory);
  // From a non-commander, even a valid one is refused.
  EXPECT_EQ(fc.on_trajectory_command(kStranger, traj_msg(), 0), Rejection::kCommandFromUnknownNode);
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), 0), Rejection::kArmWithoutTrajectory);
  // The limits themselves are valid.
  for (const TrajectoryCommand& c : {traj_msg(0, 86400.0f), traj_msg(1, -86400.0f), traj_msg(2, 0, 1e-30f, 1e-30f)})
    EXPECT_EQ(fc.on_trajectory_command(kCommander, c, 0), Rejection::kNone);
}

TEST(FlightControllerTrajectory, AnInvalidCommandDoesNotChangeTheRunningTrajectory) {
  FlightController a(cfg()), b(cfg());
  for (FlightController* fc : {&a, &b}) {
    good_nav(*fc, nav_msg(0), 0);
    ASSERT_EQ(fc->on_trajectory_command(kCommander, traj_msg(TrajectoryCommand::kKindHelix), 0), Rejection::kNone);
    ASSERT_EQ(fc->on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), 0), Rejection::kNone);
  }
  const TrajectoryCommand bad[] = {traj_msg(7), traj_msg(1, 0, kNaN), traj_msg(1, 0, 2, -1), traj_msg(1, 1e7f)};
  for (int k = 0; k < 200; ++k) {
    const uint64_t t = k * kPeriodUs;
    if (k > 0)
      for (FlightController* fc : {&a, &b}) good_nav(*fc, moving_nav(t, 0.01f * k), t);
    if (k % 50 == 25) {
      EXPECT_EQ(a.on_trajectory_command(kCommander, bad[(k / 50) % 4], t), Rejection::kCommandInvalid);
    }
    EXPECT_TRUE(same_bits(a.step(t), b.step(t))) << k;
  }
  EXPECT_EQ(a.mode(), FlightMode::TrackBuiltin);
}

}  // namespace
}  // namespace quv::fwtest

namespace quv::fwtest {
namespace {

// Finite but absurd navigation values are a sensor fault: |position| > 1e5 m, or a velocity or
// rate beyond 100, is rejected; the limits themselves are taken.
TEST(FlightControllerNav, ImplausibleMagnitudesRejected) {
  FlightController fc(cfg());
  NavigationState far = nav_msg(0);
  far.eta = 1.0e5f * 1.001f;
  EXPECT_EQ(fc.on_nav(kNavNode, far, 0), Rejection::kNavImplausible);
  NavigationState fast = nav_msg(0);
  fast.q = -101.0f;
  EXPECT_EQ(fc.on_nav(kNavNode, fast, 0), Rejection::kNavImplausible);
  EXPECT_EQ(fc.counters().count(Rejection::kNavImplausible), 2u);
  EXPECT_FALSE(fc.nav_fresh(0));
  NavigationState edge = nav_msg(0);
  edge.xi = 1.0e5f;
  edge.w = 100.0f;
  EXPECT_EQ(fc.on_nav(kNavNode, edge, 0), Rejection::kNone);
}

// A timestamp up to 1 s older than the last is a reordered sample (rejected); one more than 1 s
// older is the navigation source restarting its clock, or recovering from a sample stamped far
// ahead: it is taken and counted, so navigation is not locked out for good.
TEST(FlightControllerNav, ClockRestartOfTheSourceIsTakenNotLockedOut) {
  FlightController fc(cfg());
  good_nav(fc, nav_msg(5'000'000), 0);
  EXPECT_EQ(fc.on_nav(kNavNode, nav_msg(4'000'000), 10), Rejection::kNavOutOfOrder);  // 1 s back: reordered
  EXPECT_EQ(fc.on_nav(kNavNode, nav_msg(3'999'999), 20), Rejection::kNone);           // more: a restart
  EXPECT_EQ(fc.counters().nav_time_resets, 1u);
  good_nav(fc, nav_msg(4'000'000), 30);  // and on from there
}

// After a disarm (or a failsafe) the old plan is gone: track-builtin needs a new trajectory
// command, and track-setpoint holds the position at arming, not a setpoint from before.
TEST(FlightControllerArming, ADisarmForgetsTheOldPlan) {
  FlightController fc(cfg());
  good_nav(fc, nav_msg(0), 0);
  ASSERT_EQ(fc.on_trajectory_command(kCommander, traj_msg(), 0), Rejection::kNone);
  ASSERT_EQ(fc.on_setpoint(kCommander, setpoint_msg(3, 3, 3), 0), Rejection::kNone);
  arm_at(fc, ArmCommand::kModeTrackBuiltin, 0);
  ASSERT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeDisarmed), 10), Rejection::kNone);
  good_nav(fc, nav_msg(20), 20);
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), 20), Rejection::kArmWithoutTrajectory);
  EXPECT_FALSE(fc.setpoint_fresh(20));
  ASSERT_EQ(fc.on_trajectory_command(kCommander, traj_msg(), 20), Rejection::kNone);
  EXPECT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), 20), Rejection::kNone);
}

// Trajectory scales beyond 100 are refused (a 1e6-fold helix is a unit mistake, not a plan).
TEST(FlightControllerTrajectory, ScalesBeyondAHundredRejected) {
  FlightController fc(cfg());
  EXPECT_EQ(fc.on_trajectory_command(kCommander, traj_msg(0, 0, 100.5f), 0), Rejection::kCommandInvalid);
  EXPECT_EQ(fc.on_trajectory_command(kCommander, traj_msg(0, 0, 1, 101.0f), 0), Rejection::kCommandInvalid);
  EXPECT_EQ(fc.on_trajectory_command(kCommander, traj_msg(0, 0, 100.0f, 100.0f), 0), Rejection::kNone);
}

}  // namespace
}  // namespace quv::fwtest

namespace quv::fwtest {
namespace {

// The same flight at node times near 2^63 µs (reachable in lockstep, where node time comes from the
// bus) and near zero behaves alike: the trajectory's start, now + offset, saturates instead of
// overflowing. (Before, now was cast to int64: beyond 2^63 it turned negative, the start clamped to
// 0, and the FC flew the helix at t = 2.9e5 years.)
TEST(FlightControllerTrajectory, StartOffsetNearTheEndOfNodeTimeDoesNotOverflow) {
  uint64_t bases[2] = {1'000'000, (uint64_t(1) << 63) + 1'000'000};
  FlightController a(cfg()), b(cfg());
  FlightController* fcs[2] = {&a, &b};
  for (const float offset_s : {10.0f, -0.5f}) {
    for (int i = 0; i < 2; ++i) {
      FlightController& fc = *fcs[i];
      const uint64_t t0 = bases[i];
      good_nav(fc, moving_nav(t0), t0);
      ASSERT_EQ(fc.on_trajectory_command(kCommander, traj_msg(TrajectoryCommand::kKindAggressive, offset_s), t0),
                Rejection::kNone);
      ASSERT_EQ(fc.on_arm_command(kCommander, arm_msg(ArmCommand::kModeTrackBuiltin), t0), Rejection::kNone);
    }
    for (int k = 0; k < 30; ++k) {
      const fw::StepOutput oa = a.step(bases[0] + k * kPeriodUs);
      const fw::StepOutput ob = b.step(bases[1] + k * kPeriodUs);
      ASSERT_TRUE(oa.controller_ran);
      EXPECT_TRUE(same_bits(oa, ob)) << "offset " << offset_s << " step " << k;
      good_nav(a, moving_nav(bases[0] + (k + 1) * kPeriodUs), bases[0] + (k + 1) * kPeriodUs);
      good_nav(b, moving_nav(bases[1] + (k + 1) * kPeriodUs), bases[1] + (k + 1) * kPeriodUs);
    }
    for (FlightController* fc : fcs) ASSERT_EQ(fc->on_arm_command(kCommander, arm_msg(ArmCommand::kModeDisarmed), 0), Rejection::kNone);
    bases[0] += 10'000'000;
    bases[1] += 10'000'000;
  }
}

}  // namespace
}  // namespace quv::fwtest
