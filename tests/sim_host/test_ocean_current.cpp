// The sea's current in the plant (ocean_current.hpp, Plant::derivative with WaterMotion). The
// expectations are worked out by hand from Fossen's relative-velocity form for states where
// most terms vanish: a vehicle drifting with the water feels nothing; one at rest in a current is
// pushed by the damping alone; one pitching while it drifts must turn its body velocity with the
// water (ẇ = q V); and without rotation only the velocity relative to the water matters.
#include <gtest/gtest.h>

#include <cmath>

#include "quv/control/vehicle_params.hpp"
#include "quv/sim/ocean_current.hpp"
#include "quv/sim/plant.hpp"

namespace quv::sim {
namespace {

// The paper's vehicle made neutral (W = B) with no buoyancy couple, so g(η) = 0 everywhere.
VehicleParams<double> neutral() {
  VehicleParams<double> p = paper_vehicle();
  p.W = p.B;
  p.z_B = 0.0;
  return p;
}

WaterMotion steady(double vx, double vy, double vz) {
  WaterMotion w;
  w.velocity << vx, vy, vz;
  return w;
}

Vec12 state(double phi, double theta, const Vec6& nu) {
  Vec12 x = Vec12::Zero();
  x(3) = phi;
  x(4) = theta;
  x.tail<6>() = nu;
  return x;
}

TEST(OceanCurrent, MeanPlusASineAndItsDerivative) {
  OceanCurrentParams c;
  c.mean_m_s = {0.3, -0.1, 0.0};
  c.amplitude_m_s = {0.0, 0.2, 0.05};
  c.period_s = 120.0;
  EXPECT_FALSE(c.still());
  EXPECT_TRUE(OceanCurrentParams{}.still());
  const WaterMotion at30 = current_at(c, 30.0);  // a quarter period: the sine at its top
  EXPECT_NEAR(at30.velocity(0), 0.3, 1e-15);
  EXPECT_NEAR(at30.velocity(1), -0.1 + 0.2, 1e-15);
  EXPECT_NEAR(at30.velocity(2), 0.05, 1e-15);
  EXPECT_NEAR(at30.acceleration(1), 0.0, 1e-15);
  for (double t : {0.0, 7.5, 61.0, 1000.0}) {  // the rate against a central difference
    const double h = 1e-3;
    const Eigen::Vector3d fd = (current_at(c, t + h).velocity - current_at(c, t - h).velocity) / (2 * h);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(current_at(c, t).acceleration(i), fd(i), 1e-9) << t;
  }
  EXPECT_NEAR(current_at(c, 0.0).acceleration(1), 0.2 * 2 * M_PI / 120.0, 1e-15);
}

TEST(OceanCurrent, StillWaterIsTheStillWaterDerivativeBitForBit) {
  const Plant plant(paper_vehicle(), true);
  Vec6 nu;
  nu << 0.4, -0.3, 1.2, 0.5, -0.7, 0.0;
  const Vec12 x = state(0.3, -0.2, nu);
  Vec6 tau;
  tau << 0, 0, 37, -1.3, 2.2, 0;
  const Vec12 a = plant.derivative(x, tau), b = plant.derivative(x, tau, WaterMotion{});
  for (int i = 0; i < 12; ++i) EXPECT_EQ(a(i), b(i)) << i;
}

// Drifting with a steady current at any attitude, not rotating: ν = ν_c, so ν_r = 0 and
// ν̇_c = 0; C_RB(ν)ν vanishes without rotation and g(η) = 0 for this vehicle. Nothing acts:
// ν̇ = 0, and the position moves with the water.
TEST(OceanCurrent, AVehicleDriftingWithTheWaterFeelsNothing) {
  const Plant plant(neutral(), true);
  for (double phi : {0.0, 0.3, -0.5})
    for (double theta : {0.0, -0.2, 0.6}) {
      const WaterMotion water = steady(0.3, -0.2, 0.1);
      // The water's velocity in the body frame, from the ZYX rotation written out (ψ = 0).
      const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
      Eigen::Matrix3d R;  // body -> earth
      R << ct, sf * st, cf * st, 0, cf, -sf, -st, sf * ct, cf * ct;
      Vec6 nu = Vec6::Zero();
      nu.head<3>() = R.transpose() * water.velocity;
      const Vec12 dx = plant.derivative(state(phi, theta, nu), Vec6::Zero(), water);
      for (int i = 6; i < 12; ++i) EXPECT_NEAR(dx(i), 0.0, 1e-13) << "ν̇ " << i << " at φ " << phi << ", θ " << theta;
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(dx(i), water.velocity(i), 1e-15) << "moves with the water";
    }
}

// At rest, level, in a current V along ξ: ν_r = (−V, 0, 0, 0, 0, 0). Only the damping acts:
// (m − X_u̇) u̇ = −X_u V (X_u < 0: the water drags the vehicle along).
TEST(OceanCurrent, AVehicleAtRestIsDraggedAlongByTheDamping) {
  const VehicleParams<double> p = neutral();
  const Plant plant(p, true);
  const double V = 0.3;
  const Vec12 dx = plant.derivative(state(0, 0, Vec6::Zero()), Vec6::Zero(), steady(V, 0, 0));
  EXPECT_NEAR(dx(6), -p.X_u * V / (p.m - p.X_udot), 1e-15);
  EXPECT_GT(dx(6), 0.0);
  for (int i = 7; i < 12; ++i) EXPECT_NEAR(dx(i), 0.0, 1e-15) << i;
  // A current along η does it through Y_v.
  const Vec12 dy = plant.derivative(state(0, 0, Vec6::Zero()), Vec6::Zero(), steady(0, V, 0));
  EXPECT_NEAR(dy(7), -p.Y_v * V / (p.m - p.Y_vdot), 1e-15);
}

// Pitching at rate q while drifting with a current V along ξ, level: to keep drifting, the body
// velocity must turn with the body, d/dt (Rᵀ v_c) = −ω × Rᵀ v_c = (0, 0, q V). By hand:
// −C_RB(ν)ν = (0, 0, m V q, 0, 0, 0), M_A ν̇_c = (0, 0, −Z_ẇ q V, 0, 0, 0), C_A(ν_r)ν_r = 0
// (ν_r = (0, 0, 0, 0, q, 0)), −D ν_r = (0, 0, 0, 0, M_q q, 0). So ẇ = q V and
// q̇ = M_q q / (I_y − M_q̇), the still-water pitch damping.
TEST(OceanCurrent, APitchingVehicleTurnsItsVelocityWithTheWater) {
  const VehicleParams<double> p = neutral();
  const Plant plant(p, true);
  const double V = 0.3, q = 0.4;
  Vec6 nu = Vec6::Zero();
  nu(0) = V;
  nu(4) = q;
  const Vec12 dx = plant.derivative(state(0, 0, nu), Vec6::Zero(), steady(V, 0, 0));
  EXPECT_NEAR(dx(8), q * V, 1e-14) << "ẇ";
  EXPECT_NEAR(dx(10), p.M_q * q / (p.I_y - p.M_qdot), 1e-14) << "q̇";
  EXPECT_NEAR(dx(6), 0.0, 1e-14);
  EXPECT_NEAR(dx(7), 0.0, 1e-14);
  EXPECT_NEAR(dx(9), 0.0, 1e-14);
}

// Without rotation only the motion through the water matters: a vehicle moving at ν in still
// water and one moving at ν + ν_c in a steady current ν_c accelerate alike (level, so that the
// body and earth axes agree).
TEST(OceanCurrent, WithoutRotationOnlyTheRelativeVelocityCounts) {
  const Plant plant(paper_vehicle(), true);
  Vec6 nu;
  nu << 0.4, -0.3, 0.8, 0, 0, 0;
  Vec6 tau;
  tau << 0, 0, 37, -1.3, 2.2, 0;
  const Vec12 still = plant.derivative(state(0, 0, nu), tau);
  Vec6 moved = nu;
  moved.head<3>() += Eigen::Vector3d(0.25, -0.1, 0.05);
  const Vec12 sea = plant.derivative(state(0, 0, moved), tau, steady(0.25, -0.1, 0.05));
  for (int i = 6; i < 12; ++i) EXPECT_NEAR(sea(i), still(i), 1e-13) << i;
}

}  // namespace
}  // namespace quv::sim
