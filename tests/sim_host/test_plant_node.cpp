// PlantNode on the in-process loopback bus: frames are built with the DroneCAN codec by nodes
// standing in for the flight controller and for a stranger, and what the plant node publishes is
// decoded by a listener and compared with values worked out here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "quv/control/paper_defaults.hpp"
#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/hal/dronecan_node.hpp"
#include "quv/hal/loopback_bus.hpp"
#include "quv/sim/plant_node.hpp"
#include "quv/sim/sim_params.hpp"

namespace quv::sim {
namespace {

using namespace quv::dronecan;

constexpr uint8_t kFcId = 10;
constexpr uint8_t kPlantId = 20;
constexpr uint8_t kStrangerId = 33;

class PlantNodeTest : public ::testing::Test {
 protected:
  explicit PlantNodeTest(const NavState<double>& x0 = {})
      : fc_port_(bus_.attach()),
        plant_port_(bus_.attach()),
        stranger_port_(bus_.attach()),
        listener_port_(bus_.attach()),
        plant_(paper_vehicle(), true),
        // The commands are held while the motors settle (the ESCs' timeout is Thrusters' test).
        vehicle_(plant_, ActuatorKind::Thrusters, SimParams{}.actuator_limit, t200_thrusters(), x0, kNoCommandTimeout),
        node_(plant_port_, PlantNodeConfig{kPlantId, kFcId}, vehicle_),
        fc_(fc_port_, kFcId),
        stranger_(stranger_port_, kStrangerId),
        listener_(listener_port_, 99) {
    listener_.subscribe<NavigationState>();
    listener_.subscribe<CompactNavigationState>();
    listener_.subscribe<EscStatus>();
    listener_.subscribe<NodeStatus>();
  }

  static EscRawCommand raw_command(std::initializer_list<int16_t> cmds) {
    EscRawCommand m;
    for (int16_t c : cmds) m.cmd[m.count++] = c;
    return m;
  }
  static NodeStatus status(uint16_t vendor_code) {
    NodeStatus s;
    s.vendor_specific_status_code = vendor_code;
    return s;
  }

  // Every transfer the listener has, in order.
  std::vector<RxTransfer> received() {
    std::vector<RxTransfer> out;
    RxTransfer t;
    while (listener_.next_transfer(now_us_, t)) out.push_back(t);
    return out;
  }

  void expect_raw(int16_t a, int16_t b, int16_t c, int16_t d) {
    const int16_t want[4] = {a, b, c, d};
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(vehicle_.thrusters().raw_command(i), want[i]) << "ESC " << i;
      EXPECT_DOUBLE_EQ(vehicle_.thrusters().commanded_speed(i), want[i] * t200_thrusters().omega_max / 8191.0);
    }
  }

  hal::LoopbackBus bus_;
  hal::LoopbackPort &fc_port_, &plant_port_, &stranger_port_, &listener_port_;
  const Plant plant_;
  ActuatedPlant vehicle_;
  PlantNode node_;
  hal::DronecanNode fc_, stranger_, listener_;
  uint64_t now_us_ = 1000;
};

// ---------------------------------------------------------------- ESC commands

TEST_F(PlantNodeTest, RawCommandFromTheFlightControllerIsApplied) {
  EXPECT_EQ(node_.poll(now_us_), 0);  // nothing yet
  expect_raw(0, 0, 0, 0);
  ASSERT_TRUE(fc_.publish(raw_command({1000, -2000, 3000, 8191}), 0));
  EXPECT_EQ(node_.poll(now_us_), 1);
  expect_raw(1000, -2000, 3000, 8191);
  EXPECT_EQ(node_.counters().esc_commands, 1u);
  EXPECT_EQ(node_.counters().esc_commands_rejected, 0u);

  // Two in one poll: both applied, the last one holds.
  ASSERT_TRUE(fc_.publish(raw_command({1, 2, 3, 4}), 0));
  ASSERT_TRUE(fc_.publish(raw_command({-5, -6, -7, -8}), 0));
  EXPECT_EQ(node_.poll(now_us_ + 100), 2);
  expect_raw(-5, -6, -7, -8);
  EXPECT_EQ(node_.counters().esc_commands, 3u);
}

TEST_F(PlantNodeTest, MoreThanFourElementsUsesTheFirstFour) {
  ASSERT_TRUE(fc_.publish(raw_command({100, 200, 300, 400, 500, 600}), 0));
  EXPECT_EQ(node_.poll(now_us_), 1);
  expect_raw(100, 200, 300, 400);
}

TEST_F(PlantNodeTest, RawCommandFromAnotherNodeIsRejectedAndCounted) {
  ASSERT_TRUE(fc_.publish(raw_command({10, 20, 30, 40}), 0));
  ASSERT_EQ(node_.poll(now_us_), 1);
  ASSERT_TRUE(stranger_.publish(raw_command({8191, 8191, 8191, 8191}), 0));
  EXPECT_EQ(node_.poll(now_us_), 0);
  expect_raw(10, 20, 30, 40);
  EXPECT_EQ(node_.counters().esc_commands, 1u);
  EXPECT_EQ(node_.counters().esc_commands_rejected, 1u);
}

TEST_F(PlantNodeTest, RawCommandWithFewerThanFourElementsIsRejectedAndCounted) {
  ASSERT_TRUE(fc_.publish(raw_command({10, 20, 30, 40}), 0));
  ASSERT_EQ(node_.poll(now_us_), 1);
  ASSERT_TRUE(fc_.publish(raw_command({8191, 8191, 8191}), 0));
  ASSERT_TRUE(fc_.publish(raw_command({-8191}), 0));
  ASSERT_TRUE(fc_.publish(raw_command({}), 0));
  EXPECT_EQ(node_.poll(now_us_), 0);
  expect_raw(10, 20, 30, 40);
  EXPECT_EQ(node_.counters().esc_commands, 1u);
  EXPECT_EQ(node_.counters().esc_commands_rejected, 3u);
}

TEST_F(PlantNodeTest, AppliedCommandDrivesTheMotors) {
  ASSERT_TRUE(fc_.publish(raw_command({8191, 0, -8191, 4096}), 0));
  ASSERT_EQ(node_.poll(now_us_), 1);
  const double tau_m = t200_thrusters().tau_m, om_max = t200_thrusters().omega_max;
  for (int k = 0; k < 50; ++k) vehicle_.step(0.001);
  const double f = 1.0 - std::exp(-0.05 / tau_m);  // one time constant
  EXPECT_NEAR(vehicle_.thrusters().speed(0), om_max * f, 1e-9);
  EXPECT_NEAR(vehicle_.thrusters().speed(2), -om_max * f, 1e-9);
  EXPECT_NEAR(vehicle_.thrusters().speed(3), 4096.0 / 8191 * om_max * f, 1e-9);
}

// ---------------------------------------------------------------- navigation state

class PlantNodeNavTest : public PlantNodeTest {
 protected:
  // Values a float cannot hold exactly, so the rounding shows.
  static constexpr NavState<double> kX0 = {1.0 / 3, -2.0 / 7, 123.456789012345, 0.1, -0.2,
                                           0.3333333333333, -1e-7, 2.0 / 3, 1.0 / 9, -1.0 / 11};
  PlantNodeNavTest() : PlantNodeTest(kX0) {}
};

TEST_F(PlantNodeNavTest, PublishNavSendsTheStateRoundedToFloat) {
  node_.publish_nav(123456789012ull);
  const std::vector<RxTransfer> got = received();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].source_node_id, kPlantId);
  NavigationState m;
  ASSERT_TRUE(decode_transfer(got[0], m));
  EXPECT_EQ(m.timestamp_usec, 123456789012ull);
  EXPECT_EQ(m.xi, static_cast<float>(1.0 / 3));
  EXPECT_EQ(m.eta, static_cast<float>(-2.0 / 7));
  EXPECT_EQ(m.zeta, static_cast<float>(123.456789012345));
  EXPECT_EQ(m.phi, static_cast<float>(0.1));
  EXPECT_EQ(m.theta, static_cast<float>(-0.2));
  EXPECT_EQ(m.u, static_cast<float>(0.3333333333333));
  EXPECT_EQ(m.v, static_cast<float>(-1e-7));
  EXPECT_EQ(m.w, static_cast<float>(2.0 / 3));
  EXPECT_EQ(m.p, static_cast<float>(1.0 / 9));
  EXPECT_EQ(m.q, static_cast<float>(-1.0 / 11));
}

// --nav-message compact: the same state in quv.CompactNavigationState, rounded to its units by
// hand here; a state beyond the compact range (zeta 123.5 m is inside, 9 km is not) goes out as the
// full message, counted.
TEST_F(PlantNodeNavTest, CompactNavCarriesTheStateOrFallsBackToTheFullMessage) {
  hal::LoopbackPort& port = bus_.attach();
  PlantNode compact(port, PlantNodeConfig{kPlantId, kFcId, NavMessage::kCompact}, vehicle_);
  compact.publish_nav(0x1234567890ull);
  std::vector<RxTransfer> got = received();
  ASSERT_EQ(got.size(), 1u);
  CompactNavigationState c;
  ASSERT_TRUE(decode_transfer(got[0], c)) << "data type " << got[0].data_type_id;
  EXPECT_EQ(c.timestamp_usec, 0x567890u) << "the low 24 bits";
  EXPECT_EQ(c.xi_mm, 333);       // 1/3 m
  EXPECT_EQ(c.eta_mm, -286);     // -2/7 m = -285.71 mm
  EXPECT_EQ(c.zeta_mm, 123457);  // 123.456789 m
  EXPECT_EQ(c.phi_100urad, 1000);
  EXPECT_EQ(c.theta_100urad, -2000);
  EXPECT_EQ(c.u_mm_s, 333);
  EXPECT_EQ(c.v_mm_s, 0);
  EXPECT_EQ(c.w_mm_s, 667);
  EXPECT_EQ(c.p_mrad_s, 111);
  EXPECT_EQ(c.q_mrad_s, -91);
  EXPECT_EQ(compact.counters().nav_full_fallbacks, 0u);

  ActuatedPlant far(plant_, ActuatorKind::Ideal, SimParams{}.actuator_limit, t200_thrusters(),
                    NavState<double>{9000.0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  hal::LoopbackPort& port2 = bus_.attach();
  PlantNode far_node(port2, PlantNodeConfig{kPlantId, kFcId, NavMessage::kCompact}, far);
  far_node.publish_nav(7);
  got = received();
  ASSERT_EQ(got.size(), 1u);
  NavigationState m;
  ASSERT_TRUE(decode_transfer(got[0], m)) << "the full message: 9 km is beyond int24 mm";
  EXPECT_EQ(m.xi, 9000.0f);
  EXPECT_EQ(far_node.counters().nav_full_fallbacks, 1u);
}

TEST_F(PlantNodeNavTest, PublishNavFollowsTheVehicle) {
  for (int k = 0; k < 100; ++k) vehicle_.step(0.001);
  const NavState<double> x = vehicle_.nav();
  ASSERT_NE(x.zeta, kX0.zeta);  // it moved
  node_.publish_nav(5);
  const std::vector<RxTransfer> got = received();
  ASSERT_EQ(got.size(), 1u);
  NavigationState m;
  ASSERT_TRUE(decode_transfer(got[0], m));
  EXPECT_EQ(m.timestamp_usec, 5u);
  EXPECT_EQ(m.xi, static_cast<float>(x.xi));
  EXPECT_EQ(m.zeta, static_cast<float>(x.zeta));
  EXPECT_EQ(m.theta, static_cast<float>(x.theta));
  EXPECT_EQ(m.w, static_cast<float>(x.w));
  EXPECT_EQ(m.q, static_cast<float>(x.q));
}

// ---------------------------------------------------------------- ESC status

std::vector<EscStatus> esc_statuses(const std::vector<RxTransfer>& got) {
  std::vector<EscStatus> out;
  for (const RxTransfer& t : got) {
    EscStatus s;
    if (decode_transfer(t, s)) out.push_back(s);
  }
  return out;
}

TEST_F(PlantNodeTest, EscStatusAtRest) {
  node_.publish_esc_status();
  const std::vector<EscStatus> s = esc_statuses(received());
  ASSERT_EQ(s.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s[i].esc_index, i);
    EXPECT_EQ(s[i].rpm, 0);
    EXPECT_EQ(s[i].voltage, 20.0f);
    EXPECT_TRUE(std::isnan(s[i].current));
    EXPECT_TRUE(std::isnan(s[i].temperature));
    EXPECT_EQ(s[i].error_count, 0u);
    EXPECT_EQ(s[i].power_rating_pct, 0u);
  }
}

TEST_F(PlantNodeTest, EscStatusReportsTheMotorSpeedsInRpm) {
  ASSERT_TRUE(fc_.publish(raw_command({8191, 4096, -2000, 0}), 0));
  ASSERT_EQ(node_.poll(now_us_), 1);
  for (int k = 0; k < 2000; ++k) vehicle_.step(0.001);  // 40 τ_m: at the commands
  node_.publish_esc_status();
  const std::vector<RxTransfer> got = received();
  ASSERT_EQ(got.size(), 4u);
  const std::vector<EscStatus> s = esc_statuses(got);
  ASSERT_EQ(s.size(), 4u);
  // omega_max is 3900 rev/min, so rpm = round(3900 raw / 8191):
  //   8191 -> 3900, 4096 -> 1950.24 -> 1950, -2000 -> -952.26 -> -952, 0 -> 0.
  const int32_t want_rpm[4] = {3900, 1950, -952, 0};
  // power = round(100 |raw| / 8191): 100, 50.006 -> 50, 24.42 -> 24, 0.
  const uint8_t want_power[4] = {100, 50, 24, 0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(got[i].source_node_id, kPlantId);
    EXPECT_EQ(s[i].esc_index, i);
    EXPECT_EQ(s[i].rpm, want_rpm[i]) << i;
    EXPECT_EQ(s[i].power_rating_pct, want_power[i]) << i;
    EXPECT_EQ(s[i].voltage, 20.0f);
    EXPECT_TRUE(std::isnan(s[i].current));
    EXPECT_TRUE(std::isnan(s[i].temperature));
  }
}

TEST_F(PlantNodeTest, EscStatusRpmIsRoundedNotTruncated) {
  // One time constant after a full command: Ω = (1 − 1/e) Ω_max = 2465.3 rev/min -> 2465;
  // after 0.9 τ_m: 3900 (1 − e^−0.9) = 2314.4 -> 2314. Reverse: −2465.
  ASSERT_TRUE(fc_.publish(raw_command({8191, -8191, 8191, -8191}), 0));
  ASSERT_EQ(node_.poll(now_us_), 1);
  const double tau = t200_thrusters().tau_m;
  vehicle_.step(0.9 * tau);
  node_.publish_esc_status();
  std::vector<EscStatus> s = esc_statuses(received());
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].rpm, std::lround(3900.0 * (1 - std::exp(-0.9))));
  EXPECT_EQ(s[0].rpm, 2314);
  EXPECT_EQ(s[1].rpm, -2314);
  vehicle_.step(0.1 * tau);
  node_.publish_esc_status();
  s = esc_statuses(received());
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[2].rpm, 2465);
  EXPECT_EQ(s[3].rpm, -2465);
}

// ---------------------------------------------------------------- the flight controller's mode

TEST_F(PlantNodeTest, FcModeFollowsBits0To2OfTheVendorCode) {
  EXPECT_EQ(node_.fc_mode(), -1);  // nothing heard yet
  struct Case {
    uint16_t code;
    int mode;
  };
  uint32_t n = 0;
  for (const Case& c : {Case{0x0003, 3}, Case{0x0004, kFcModeFailsafe}, Case{0xFFF4, 4}, Case{0x0008, kFcModeDisarmed},
                        Case{0x0007, 7}, Case{0x1235, 5}}) {
    ASSERT_TRUE(fc_.publish(status(c.code), 31));
    EXPECT_EQ(node_.poll(now_us_), 0);  // a status is not an ESC command
    EXPECT_EQ(node_.fc_mode(), c.mode) << std::hex << c.code;
    EXPECT_EQ(node_.counters().fc_status, ++n);
  }
}

TEST_F(PlantNodeTest, FcModeIgnoresOtherNodes) {
  ASSERT_TRUE(stranger_.publish(status(0x0002), 31));
  node_.poll(now_us_);
  EXPECT_EQ(node_.fc_mode(), -1);
  EXPECT_EQ(node_.counters().fc_status, 0u);
  ASSERT_TRUE(fc_.publish(status(0x0001), 31));
  node_.poll(now_us_);
  EXPECT_EQ(node_.fc_mode(), 1);
  ASSERT_TRUE(stranger_.publish(status(0x0004), 31));
  node_.poll(now_us_);
  EXPECT_EQ(node_.fc_mode(), 1);
  EXPECT_EQ(node_.counters().fc_status, 1u);
}

// ---------------------------------------------------------------- own heartbeat

TEST_F(PlantNodeTest, NodeStatusUptimeCountsFromTheFirstOne) {
  node_.publish_node_status(5'000'000);
  node_.publish_node_status(7'999'999);
  node_.publish_node_status(8'000'000);
  std::vector<NodeStatus> s;
  for (const RxTransfer& t : received()) {
    NodeStatus m;
    ASSERT_TRUE(decode_transfer(t, m));
    EXPECT_EQ(t.source_node_id, kPlantId);
    s.push_back(m);
  }
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].uptime_sec, 0u);
  EXPECT_EQ(s[1].uptime_sec, 2u);
  EXPECT_EQ(s[2].uptime_sec, 3u);
  for (const NodeStatus& m : s) {
    EXPECT_EQ(m.health, NodeStatus::kHealthOk);
    EXPECT_EQ(m.mode, NodeStatus::kModeOperational);
  }
}

TEST_F(PlantNodeTest, NodeIdIsTheConfiguredOne) { EXPECT_EQ(node_.node().node_id(), kPlantId); }

// ---------------------------------------------------------------- fault injection

TEST_F(PlantNodeTest, ASilentEscSendsNoStatusAndErrorsRiseWhereAsked) {
  node_.set_esc_report(1, EscReport::kSilent);
  node_.set_esc_report(3, EscReport::kErrorsRising, 7);
  for (int k = 1; k <= 3; ++k) {
    node_.publish_esc_status();
    const std::vector<EscStatus> s = esc_statuses(received());
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s[0].esc_index, 0);
    EXPECT_EQ(s[1].esc_index, 2);
    EXPECT_EQ(s[2].esc_index, 3);
    EXPECT_EQ(s[0].error_count, 0u);
    EXPECT_EQ(s[2].error_count, 7u * k);
  }
  node_.set_esc_report(1, EscReport::kTruthful);
  node_.set_esc_report(9, EscReport::kSilent);  // no such ESC: ignored
  node_.publish_esc_status();
  EXPECT_EQ(esc_statuses(received()).size(), 4u);
}

TEST_F(PlantNodeTest, EscErrorsCountTheCommandTimeouts) {
  // A vehicle whose ESCs time out (the fixture's hold their commands).
  ActuatedPlant v(plant_, ActuatorKind::Thrusters, SimParams{}.actuator_limit, t200_thrusters(), {}, 0.05);
  hal::LoopbackPort& port = bus_.attach();
  PlantNode n(port, PlantNodeConfig{kPlantId, kFcId}, v);
  const int16_t raw[4] = {100, 100, 100, 100};
  for (int gap = 0; gap < 2; ++gap) {
    v.command_raw(raw);
    for (int k = 0; k < 100; ++k) v.step(0.001);  // 0.1 s without a command: one timeout
  }
  n.publish_esc_status();
  const std::vector<EscStatus> s = esc_statuses(received());
  ASSERT_EQ(s.size(), 4u);
  for (const EscStatus& e : s) EXPECT_EQ(e.error_count, 2u);
}

TEST_F(PlantNodeNavTest, NavNoiseHasItsSpreadAndOutliersTheirRate) {
  NavNoise noise;
  noise.position_m = 0.01;
  noise.attitude_rad = 0.002;
  noise.outlier_probability = 0.02;
  noise.outlier_m = 5.0;
  noise.seed = 11;
  node_.set_nav_noise(noise);
  const int n = 4000;
  double sum2 = 0, att2 = 0;
  int outliers = 0, inliers = 0;
  for (int k = 0; k < n; ++k) {
    node_.publish_nav(uint64_t(k) * 10000);
    NavigationState m;
    const std::vector<RxTransfer> got = received();
    ASSERT_EQ(got.size(), 1u);
    ASSERT_TRUE(decode_transfer(got[0], m));
    const double dx = m.xi - kX0.xi;
    if (std::fabs(dx) > 1.0) {
      ++outliers;
      EXPECT_NEAR(std::fabs(dx), 5.0, 0.1);
      EXPECT_NEAR(std::fabs(m.eta - kX0.eta), 5.0, 0.1) << "every axis jumps";
      continue;
    }
    ++inliers;
    sum2 += dx * dx;
    att2 += (m.phi - kX0.phi) * (m.phi - kX0.phi);
  }
  EXPECT_NEAR(std::sqrt(sum2 / inliers), 0.01, 0.01 * 5 / std::sqrt(2.0 * inliers));
  EXPECT_NEAR(std::sqrt(att2 / inliers), 0.002, 0.002 * 5 / std::sqrt(2.0 * inliers) + 1e-8);
  const double sd = std::sqrt(n * 0.02 * 0.98);
  EXPECT_NEAR(outliers, n * 0.02, 5 * sd);
}

}  // namespace
}  // namespace quv::sim
