// A parameter set over the bus changes the flight as it should: the depth steps of eq. (38) flown
// over the loopback bus, once with the build's thrust limit (|U1| <= 250 N) and once with
// controller.output_limit.U1_N set to 120 N by a DroneCAN tool before arming. The second never
// asks for more than 120 N, and takes longer for the first 5 m (a 30.48 kg vehicle with 35.5 kg of
// added mass: at 120 N the step needs about twice the time).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdio>
#include <cstring>

#include "loopback_rig.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/hal/dronecan_node.hpp"
#include "quv/sim/scenario.hpp"

namespace quv {
namespace {

using dronecan::ArmCommand;
using dronecan::ParamGetSetRequest;
using dronecan::ParamGetSetResponse;
using testing::LoopbackRig;

struct DepthFlight {
  bool set_answered = false;
  float limit_answered = 0.0f;
  double max_abs_u1 = 0.0;      // of the thrust the propellers were commanded to give, N
  double zeta_error_2s5 = 0.0;  // |ζ − ζ_d| 2.5 s into the first step, m
};

DepthFlight fly_depth_steps(float u1_limit_n) {
  LoopbackRig rig(sim::ScenarioKind::Depth, ArmCommand::kModeDisarmed);
  EXPECT_EQ(rig.fc().controller().mode(), fw::FlightMode::Disarmed);
  hal::ToolDronecanNode tool(rig.attach_port(), 125);
  tool.accept_responses<ParamGetSetResponse>();
  DepthFlight out;
  if (u1_limit_n > 0) {
    ParamGetSetRequest q;
    const char name[] = "controller.output_limit.U1_N";
    q.name_len = sizeof name - 1;
    std::memcpy(q.name, name, q.name_len);
    q.value.tag = dronecan::ParamValue::Tag::kReal;
    q.value.real_value = u1_limit_n;
    EXPECT_TRUE(tool.request(q, LoopbackRig::kFcNode, 30));
  }
  rig.exchange(0);
  rig.advance();
  hal::ToolDronecanNode::Transfer t;
  ParamGetSetResponse r;
  while (tool.next_transfer(0, t))
    if (dronecan::decode_transfer(t, r)) {
      out.set_answered = true;
      out.limit_answered = r.value.real_value;
    }
  ArmCommand arm;
  arm.target_node_id = LoopbackRig::kFcNode;
  arm.mode = ArmCommand::kModeTrackBuiltin;
  rig.command(arm);
  for (uint64_t t_us = LoopbackRig::kNavPeriodUs; t_us <= 4000000; t_us += LoopbackRig::kNavPeriodUs) {
    rig.exchange(t_us);
    EXPECT_EQ(rig.fc().controller().mode(), fw::FlightMode::TrackBuiltin) << t_us;
    out.max_abs_u1 = std::max(out.max_abs_u1, std::fabs(double(rig.fc().controller().last_output().achieved.U1)));
    rig.advance();
    if (t_us == 2500000)
      out.zeta_error_2s5 = std::fabs(rig.vehicle().nav().zeta - sim::desired_trajectory(sim::ScenarioKind::Depth, 2.5).pos[2]);
  }
  return out;
}

TEST(ParamsInFlight, AThrustLimitSetOverTheBusLimitsTheFlight) {
  const DepthFlight build = fly_depth_steps(0.0f);
  const DepthFlight limited = fly_depth_steps(120.0f);
  std::printf("max |U1| %.2f N and %.2f N; depth error at 2.5 s %.3f m and %.3f m\n", build.max_abs_u1,
              limited.max_abs_u1, build.zeta_error_2s5, limited.zeta_error_2s5);
  ASSERT_TRUE(limited.set_answered);
  EXPECT_EQ(limited.limit_answered, 120.0f) << "the flight controller took it (disarmed)";
  EXPECT_GT(build.max_abs_u1, 240.0) << "the build's flight uses its 250 N";
  EXPECT_LE(build.max_abs_u1, 250.0 + 1e-3);
  EXPECT_LE(limited.max_abs_u1, 120.0 + 1e-3) << "never more than the new limit";
  EXPECT_GT(limited.max_abs_u1, 115.0) << "and it does use it";
  EXPECT_GT(limited.zeta_error_2s5, build.zeta_error_2s5 + 0.5) << "so the first 5 m take longer";
}

}  // namespace
}  // namespace quv
