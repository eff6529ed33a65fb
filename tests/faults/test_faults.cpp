// The faults a vehicle meets, each injected (seeded, so every run is the same) into a 100 s helix
// flown over the loopback bus, with the outcome we expect written down first: what the vehicle
// does, how large the tracking error may grow, and that the ESCs never got a bad command. The
// figures each test prints are the README's fault table (ctest -L faults -V).
#include <gtest/gtest.h>

#include "fault_run.hpp"

namespace quv::faults {
namespace {

using sim::ScenarioKind;
constexpr double kDuration = 100.0;

const FaultRun& baseline() {
  static const FaultRun r = fly(ScenarioKind::Helix, kDuration, nullptr);
  return r;
}

void expect_clean(const FaultRun& r) {
  EXPECT_EQ(r.commands_out_of_range, 0u);
  EXPECT_LE(r.max_abs_raw, 8191);
}

TEST(Faults, NoneIsTheReference) {
  const FaultRun& r = baseline();
  print("none", r);
  expect_clean(r);
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_EQ(r.steps_answered, r.steps);
}

TEST(Faults, TwoPercentFrameLossBothWays) {
  hal::LinkFaults f;
  f.loss = 0.02;
  const FaultRun r = fly(ScenarioKind::Helix, kDuration, [&](testing::LoopbackRig& rig) {
    f.seed = 1;
    rig.set_fc_link_faults(f);
    f.seed = 2;
    rig.set_plant_link_faults(f);
  });
  print("2 % frame loss", r);
  expect_clean(r);
  // A lost frame costs its whole navigation transfer (8 frames: 15 % of them); the state 10 ms
  // older is used, and a lost command is held by the ESC: the flight goes on.
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_LT(r.worst_after_m, baseline().worst_after_m + 0.05);
}

TEST(Faults, DelayAndJitterOfTheNavigation) {
  hal::LinkFaults f;
  f.delay_us = 2000;
  f.jitter_us = 3000;
  const FaultRun r = fly(ScenarioKind::Helix, kDuration, [&](testing::LoopbackRig& rig) { rig.set_fc_link_faults(f); });
  print("delay 2 ms + jitter 3 ms", r);
  expect_clean(r);
  // Each state arrives after the step it was for: the law runs on states one period old.
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_LT(r.worst_after_m, baseline().worst_after_m + 0.05);
}

TEST(Faults, DuplicatedFramesChangeNothing) {
  hal::LinkFaults f;
  f.duplicate = 0.05;
  const FaultRun r = fly(ScenarioKind::Helix, kDuration, [&](testing::LoopbackRig& rig) {
    rig.set_fc_link_faults(f);
    rig.set_plant_link_faults(f);
  });
  print("5 % duplicated frames", r);
  expect_clean(r);
  // The receiver takes a repeated frame for what it is (its toggle, its transfer ID).
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_DOUBLE_EQ(r.worst_m, baseline().worst_m);
  EXPECT_DOUBLE_EQ(r.rms_m, baseline().rms_m);
}

TEST(Faults, ReorderedFramesCostTheirTransfer) {
  hal::LinkFaults f;
  f.reorder = 0.02;
  const FaultRun r = fly(ScenarioKind::Helix, kDuration, [&](testing::LoopbackRig& rig) { rig.set_fc_link_faults(f); });
  print("2 % reordered frames", r);
  expect_clean(r);
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_LT(r.worst_after_m, baseline().worst_after_m + 0.05);
}

TEST(Faults, CorruptedFramesFailTheTransferCrc) {
  hal::LinkFaults f;
  f.corrupt = 0.02;
  uint32_t bad_crc = 0;
  const FaultRun r = fly(
      ScenarioKind::Helix, kDuration, [&](testing::LoopbackRig& rig) { rig.set_fc_link_faults(f); },
      [&](testing::LoopbackRig& rig, uint64_t) { bad_crc = rig.fc().node().rx_stats().count(dronecan::RxReject::kBadCrc); });
  print("2 % corrupted frames", r);
  expect_clean(r);
  EXPECT_GT(bad_crc, 100u) << "caught by the transfer CRC";
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_LT(r.worst_after_m, baseline().worst_after_m + 0.05);
}

TEST(Faults, NavigationNoise) {
  sim::NavNoise n;
  n.position_m = 0.01;
  n.attitude_rad = 0.002;
  n.velocity_m_s = 0.01;
  n.rate_rad_s = 0.002;
  n.seed = 5;
  const FaultRun r = fly(ScenarioKind::Helix, kDuration, [&](testing::LoopbackRig& rig) { rig.plant_node().set_nav_noise(n); });
  print("navigation noise", r);
  expect_clean(r);
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_LT(r.worst_after_m, baseline().worst_after_m + 0.05);
}

TEST(Faults, NavigationOutliers) {
  sim::NavNoise n;
  n.outlier_probability = 0.01;
  n.outlier_m = 2.0;
  n.seed = 6;
  const FaultRun r = fly(ScenarioKind::Helix, kDuration, [&](testing::LoopbackRig& rig) { rig.plant_node().set_nav_noise(n); });
  print("1 % outliers of 2 m", r);
  expect_clean(r);
  // Plausible outliers (2 m) pass the plausibility checks and kick the law for one step each.
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_LT(r.worst_after_m, baseline().worst_after_m + 0.5);
}

TEST(Faults, OneEscDropsOut) {
  const FaultRun r = fly(ScenarioKind::Helix, 40.0, nullptr, [](testing::LoopbackRig& rig, uint64_t t) {
    if (t == 20'000'000) {
      rig.vehicle_for_faults().set_motor_fault(2, sim::MotorFault::kStopped);
      rig.plant_node().set_esc_report(2, sim::EscReport::kSilent);
    }
  });
  print("ESC 2 drops out at 20 s", r);
  expect_clean(r);
  // Its last Status at 19.9 s: silent for more than 500 ms from the first step after 20.4 s.
  EXPECT_EQ(r.esc_failsafes, 1u);
  EXPECT_NEAR(r.failsafe_at_s, 20.41, 0.005);
  EXPECT_EQ(r.final_mode, fw::FlightMode::FailsafeEsc);
}

TEST(Faults, OneEscStuckAtFullSpeed) {
  const double omega_max = sim::SimParams{}.thrusters.omega_max;
  const FaultRun r = fly(ScenarioKind::Helix, 40.0, nullptr, [&](testing::LoopbackRig& rig, uint64_t t) {
    if (t == 20'000'000) rig.vehicle_for_faults().set_motor_fault(1, sim::MotorFault::kStuck, omega_max);
  });
  print("ESC 1 stuck at full speed", r);
  expect_clean(r);
  // It reports its speed truthfully: far from its commands for 500 ms, a speed fault.
  EXPECT_EQ(r.esc_failsafes, 1u);
  EXPECT_GT(r.failsafe_at_s, 20.5);
  EXPECT_LT(r.failsafe_at_s, 20.7);
}

TEST(Faults, AnEscCountingErrors) {
  const FaultRun r = fly(ScenarioKind::Helix, 40.0, nullptr, [](testing::LoopbackRig& rig, uint64_t t) {
    if (t == 20'000'000) rig.plant_node().set_esc_report(0, sim::EscReport::kErrorsRising, 5);
  });
  print("ESC 0 counting errors", r);
  expect_clean(r);
  // 5 more per 100 ms report: past 10 new within a second at the third report.
  EXPECT_EQ(r.esc_failsafes, 1u);
  EXPECT_GT(r.failsafe_at_s, 20.0);
  EXPECT_LT(r.failsafe_at_s, 20.35);
}

TEST(Faults, ALowPriorityFloodChangesNothing) {
  uint32_t unknown = 0;
  const FaultRun r = fly(
      ScenarioKind::Helix, kDuration, [](testing::LoopbackRig& rig) { rig.set_flood(60); },
      [&](testing::LoopbackRig& rig, uint64_t) {
        unknown = rig.fc().node().rx_stats().count(dronecan::RxReject::kUnknownDataType);
      });
  print("flood of 60 frames/period", r);
  expect_clean(r);
  EXPECT_GT(unknown, 500000u) << "every flood frame dropped as an unknown type";
  EXPECT_EQ(r.failsafes, 0u);
  EXPECT_DOUBLE_EQ(r.worst_m, baseline().worst_m);
  EXPECT_DOUBLE_EQ(r.rms_m, baseline().rms_m);
}

}  // namespace
}  // namespace quv::faults
