// Unit tests of vehicle_model.hpp: the controller's 5-DOF model (eq. 15 with E5, E13, E14).
#include <gtest/gtest.h>

#include <cmath>

#include "quv/control/vehicle_model.hpp"
#include "quv/control/vehicle_params.hpp"
#include "quv/sim/plant.hpp"

namespace {

using quv::ChannelAccel;
using quv::NavState;
using quv::VehicleParams;
using quv::Wrench;

// Table 2 altered so that every term of (15) is visible: B ≠ W by 20 N, a larger z_B, and
// X_u̇ ≠ Z_ẇ so that the pitch Coriolis term (Z_ẇ - X_u̇)uw does not vanish.
VehicleParams<double> test_params() {
  VehicleParams<double> p = quv::paper_vehicle();
  p.B = p.W + 20.0;
  p.z_B = 0.05;
  p.X_udot = -20.0;
  p.Y_vdot = -3.0;
  return p;
}

// A state with every velocity, rate and angle nonzero.
NavState<double> test_state() { return {1.0, -2.0, 3.0, 0.4, -0.3, 0.25, -0.35, 1.2, 0.6, -0.45}; }

// channel_accel against eq. (15) as corrected (E5, E13, E14), written out by hand:
// (m-Z_ẇ)ẇ = U1 + Z_w w + (m-X_u̇)uq - (m-Y_v̇)pv + (B-W)cφcθ
// (I_x-K_ṗ)ṗ = U2 + K_p p - (Y_v̇-Z_ẇ)vw - B z_B cθ sφ
// (I_y-M_q̇)q̇ = U3 + M_q q + (X_u̇-Z_ẇ)uw - B z_B sθ
TEST(VehicleModel, ChannelAccelMatchesEq15) {
  const VehicleParams<double> p = test_params();
  const NavState<double> x = test_state();
  const Wrench<double> U{37.0, -1.3, 2.2};
  const double cf = std::cos(x.phi), sf = std::sin(x.phi), ct = std::cos(x.theta), st = std::sin(x.theta);
  const double w_dot = (U.U1 + p.Z_w * x.w + (p.m - p.X_udot) * x.u * x.q - (p.m - p.Y_vdot) * x.p * x.v +
                        (p.B - p.W) * cf * ct) /
                       (p.m - p.Z_wdot);
  const double p_dot =
      (U.U2 + p.K_p * x.p - (p.Y_vdot - p.Z_wdot) * x.v * x.w - p.B * p.z_B * ct * sf) / (p.I_x - p.K_pdot);
  const double q_dot =
      (U.U3 + p.M_q * x.q + (p.X_udot - p.Z_wdot) * x.u * x.w - p.B * p.z_B * st) / (p.I_y - p.M_qdot);
  const ChannelAccel<double> a = quv::channel_accel(p, x, U);
  EXPECT_NEAR(a.w_dot, w_dot, 1e-13);
  EXPECT_NEAR(a.p_dot, p_dot, 1e-12);
  EXPECT_NEAR(a.q_dot, q_dot, 1e-13);
}

// The surge and sway rows of (15): (m-X_u̇)u̇ = X_u u - (m-Z_ẇ)qw - (B-W)sθ, (m-Y_v̇)v̇ = Y_v v + (m-Z_ẇ)pw + (B-W)cθsφ.
TEST(VehicleModel, SideslipMatchesEq15) {
  const VehicleParams<double> p = test_params();
  const NavState<double> x = test_state();
  double u_dot = 0, v_dot = 0;
  quv::sideslip_accel(p, x, u_dot, v_dot);
  const double BmW = p.B - p.W;
  EXPECT_NEAR(u_dot, (p.X_u * x.u - (p.m - p.Z_wdot) * x.q * x.w - BmW * std::sin(x.theta)) / (p.m - p.X_udot), 1e-13);
  EXPECT_NEAR(v_dot,
              (p.Y_v * x.v + (p.m - p.Z_wdot) * x.p * x.w + BmW * std::cos(x.theta) * std::sin(x.phi)) /
                  (p.m - p.Y_vdot),
              1e-13);
}

// The model agrees with the 6-DOF Fossen plant (M ν̇ + Cν + Dν + g = τ, a separate implementation)
// with yaw held: all five accelerations.
TEST(VehicleModel, AgreesWithSixDofPlant) {
  const VehicleParams<double> p = test_params();
  const NavState<double> x = test_state();
  const Wrench<double> U{-12.0, 0.7, -3.1};
  const quv::sim::Plant plant(p, true);
  const quv::sim::Vec12 dx = plant.derivative(quv::sim::PlantState::from_nav(x).x, quv::sim::wrench_to_tau(U));
  const ChannelAccel<double> a = quv::channel_accel(p, x, U);
  double u_dot = 0, v_dot = 0;
  quv::sideslip_accel(p, x, u_dot, v_dot);
  EXPECT_NEAR(dx(6), u_dot, 1e-12);
  EXPECT_NEAR(dx(7), v_dot, 1e-12);
  EXPECT_NEAR(dx(8), a.w_dot, 1e-12);
  EXPECT_NEAR(dx(9), a.p_dot, 1e-12);
  EXPECT_NEAR(dx(10), a.q_dot, 1e-12);
}

// wrench_for_accel inverts channel_accel exactly, in both directions, at several states.
TEST(VehicleModel, InverseIsExact) {
  const VehicleParams<double> p = test_params();
  for (double k : {-1.0, 0.3, 2.0}) {
    NavState<double> x = test_state();
    x.u *= k;
    x.w *= -k;
    x.p *= k;
    x.phi *= k;
    const Wrench<double> U{150.0 * k, -4.0, 9.5 * k};
    const Wrench<double> back = quv::wrench_for_accel(p, x, quv::channel_accel(p, x, U));
    EXPECT_NEAR(back.U1, U.U1, 1e-11);
    EXPECT_NEAR(back.U2, U.U2, 1e-12);
    EXPECT_NEAR(back.U3, U.U3, 1e-12);
    const ChannelAccel<double> a{0.8 * k, -2.5, 1.1};
    const ChannelAccel<double> a2 = quv::channel_accel(p, x, quv::wrench_for_accel(p, x, a));
    EXPECT_NEAR(a2.w_dot, a.w_dot, 1e-13);
    EXPECT_NEAR(a2.p_dot, a.p_dot, 1e-12);
    EXPECT_NEAR(a2.q_dot, a.q_dot, 1e-13);
  }
}

// Channel inertias are the left-hand sides of (15): m - Z_ẇ, I_x - K_ṗ, I_y - M_q̇ (Table 2 values).
TEST(VehicleModel, ChannelInertias) {
  const VehicleParams<double> p = quv::paper_vehicle();
  EXPECT_NEAR(p.heave_inertia(), 30.48 + 35.50, 1e-12);
  EXPECT_NEAR(p.roll_inertia(), 0.177 + 0.0704, 1e-12);
  EXPECT_NEAR(p.pitch_inertia(), 3.45 + 4.880, 1e-12);
  EXPECT_NEAR(p.W, 299.0088, 1e-9);
}

}  // namespace
