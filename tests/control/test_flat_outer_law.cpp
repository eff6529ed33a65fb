// Unit tests of flat_outer_law.hpp (docs/outer_law.md) against expectations derived apart from the
// code: a hand-worked pitch-plane case, the two balance equations checked through the rotation
// matrix of frames.hpp, the earth acceleration across the axis by a finite difference of J1 ν
// moved with the model's own rows, the limiting case where the law is the paper's reference, and
// the current observer against a vehicle drifting in a known current.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>

#include "quv/control/flat_outer_law.hpp"
#include "quv/control/frames.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/control/vehicle_model.hpp"

namespace {

using quv::DesiredMotion;
using quv::FlatnessGains;
using quv::FlatnessState;
using quv::NavState;
using quv::TrajectoryPoint;
using quv::VehicleParams;

const VehicleParams<double> kVehicle = quv::paper_vehicle();
const double kMaxTilt = 1.4;

FlatnessGains<double> gains() { return quv::default_controller_config().flatness; }

DesiredMotion<double> reference(const TrajectoryPoint<double>& p) {
  return quv::desired_motion(p, quv::default_reference_limits<double>());
}

// The vehicle at the attitude (φ, θ) flying the earth velocity V over ground, rates (p, q).
NavState<double> flying(double phi, double theta, const Eigen::Vector3d& V, double p = 0, double q = 0) {
  const Eigen::Vector3d nu = quv::rotation_body_to_earth(phi, theta, 0.0).transpose() * V;
  NavState<double> x{};
  x.phi = phi;
  x.theta = theta;
  x.u = nu(0);
  x.v = nu(1);
  x.w = nu(2);
  x.p = p;
  x.q = q;
  return x;
}

TEST(FlatOuterLaw, NamesListThePapersFirst) {
  ASSERT_EQ(std::size(quv::kOuterLaws), 2u);
  EXPECT_EQ(quv::kOuterLaws[0], quv::OuterLawKind::Paper);
  EXPECT_STREQ(quv::outer_law_name(quv::OuterLawKind::Paper), "paper");
  EXPECT_STREQ(quv::outer_law_name(quv::OuterLawKind::Flatness), "flatness");
  // A configuration written without the new fields is the paper's law (zero-initialised).
  quv::ControllerConfig<double> c{};
  EXPECT_EQ(c.outer_law, quv::OuterLawKind::Paper);
  EXPECT_EQ(quv::default_controller_config().outer_law, quv::OuterLawKind::Paper);
}

// Vertical travel at V, level, on the path, asked to accelerate by a along ξ. By hand: the
// surge row across the axis needs M_x a = X_u u, so the axis must lean by θ with
// tan θ = M_x a / (|X_u| V) (the sideslip u = −V sin θ then drags the vehicle along +ξ); sway
// has nothing to do, φ = 0.
TEST(FlatOuterLaw, PitchPlaneAccelerationByHand) {
  const double V = 0.3, a = 0.004;
  const TrajectoryPoint<double> ref{{0, 0, 0}, {0, 0, V}, {a, 0, 0}};
  const NavState<double> x = flying(0, 0, {0, 0, V});
  const quv::FlatAngles<double> c =
      quv::flat_attitude_angles(kVehicle, x, quv::vehicle_trig(0.0, 0.0), ref, reference(ref), FlatnessState<double>{},
                                gains(), kMaxTilt);
  ASSERT_TRUE(c.solved);
  const double Mx = kVehicle.m - kVehicle.X_udot;
  EXPECT_NEAR(c.theta, std::atan(Mx * a / (-kVehicle.X_u * V)), 1e-12);
  EXPECT_NEAR(c.phi, 0.0, 1e-12);
  EXPECT_FALSE(c.limited);
  EXPECT_GT(c.theta, 0.05) << "a visible lean, not a rounding of zero";
}

// The limiting case: nothing to turn (no acceleration, no rates), on the path, flying the
// reference velocity: no sideslip is needed and the command is the paper's reference attitude (16).
TEST(FlatOuterLaw, StraightPathOnTrackIsThePapersReferenceAttitude) {
  const TrajectoryPoint<double> ref{{1, 2, 3}, {0.1, -0.05, 0.3}, {0, 0, 0}};
  const DesiredMotion<double> d = reference(ref);
  NavState<double> x = flying(d.phi_d, d.theta_d, {0.1, -0.05, 0.3});
  x.xi = 1;
  x.eta = 2;
  x.zeta = 3;
  const quv::FlatCommand<double> c = quv::flat_attitude_command(
      kVehicle, x, quv::vehicle_trig(x.phi, x.theta), ref, d, FlatnessState<double>{}, gains(), kMaxTilt);
  EXPECT_NEAR(c.motion.theta_d, d.theta_d, 1e-12);
  EXPECT_NEAR(c.motion.phi_d, d.phi_d, 1e-12);
  EXPECT_NEAR(c.motion.q_d, d.q_d, 1e-12);
  EXPECT_NEAR(c.motion.p_d, d.p_d, 1e-12);
  EXPECT_EQ(c.motion.w_d, d.w_d);
}

// The closed form solves the two balance equations of the header, checked with the body axes
// taken from the rotation matrix (frames.hpp), on a general state: off the path, sideslipping,
// turning, in a current.
TEST(FlatOuterLaw, CommandSolvesTheLateralBalance) {
  const TrajectoryPoint<double> ref{{1.0, -0.5, 2.0}, {0.15, -0.2, 0.3}, {0.003, 0.006, -0.001}};
  const DesiredMotion<double> d = reference(ref);
  NavState<double> x = flying(d.phi_d + 0.03, d.theta_d - 0.02, {0.16, -0.19, 0.31});
  x.xi = 1.05;
  x.eta = -0.52;
  x.zeta = 1.97;
  FlatnessState<double> s{};
  s.current[0] = 0.05;
  s.current[1] = -0.03;
  FlatnessGains<double> g = gains();
  g.max_offset = 1.0;  // the check is of the balance, not of the limit
  const quv::VehicleTrig<double> vt = quv::vehicle_trig(x.phi, x.theta);
  const quv::FlatAngles<double> c = quv::flat_attitude_angles(kVehicle, x, vt, ref, d, s, g, kMaxTilt);
  ASSERT_TRUE(c.solved);
  ASSERT_FALSE(c.limited);

  const Eigen::Matrix3d R = quv::rotation_body_to_earth(c.phi, c.theta, 0.0);
  const Eigen::Vector3d e1 = R.col(0), e2 = R.col(1);
  const Eigen::Matrix3d Rx = quv::rotation_body_to_earth(x.phi, x.theta, 0.0);
  const Eigen::Vector3d V = Rx * Eigen::Vector3d(x.u, x.v, x.w);
  const Eigen::Vector3d e(x.xi - 1.0, x.eta + 0.5, x.zeta - 2.0), vd(0.15, -0.2, 0.3), ad(0.003, 0.006, -0.001);
  const Eigen::Vector3d a_r = ad - g.k_vel * (V - vd) - g.k_pos * e;
  const Eigen::Vector3d water = V - Eigen::Vector3d(0.05, -0.03, 0.0);
  const double Mx = kVehicle.m - kVehicle.X_udot, My = kVehicle.m - kVehicle.Y_vdot, Mz = kVehicle.m - kVehicle.Z_wdot;
  // N at the reference's Euler rates, evaluated at the present attitude (the header's feed-forward).
  const double q = d.theta_d_dot / std::cos(x.phi);
  const double p = d.phi_d_dot - q * std::sin(x.phi) * std::tan(x.theta);
  const double wy = q * std::cos(x.phi) * std::cos(x.phi), wz = -q * std::sin(x.phi) * std::cos(x.phi);
  const double Nx = Mx * (wy * x.w - wz * x.v) - Mz * q * x.w;
  const double Ny = My * (wz * x.u - d.phi_d_dot * x.w) + Mz * p * x.w;
  EXPECT_NEAR(e1.dot(Mx * a_r - kVehicle.X_u * water), Nx, 1e-9);
  EXPECT_NEAR(e2.dot(My * a_r - kVehicle.Y_v * water), Ny, 1e-9);
}

// What the balance is for: with the vehicle at the commanded attitude, its velocity through the
// water as measured and its rates the feed-forward ones, the earth acceleration across the thrust
// axis is a_r's. The acceleration is a central difference of J1(φ, θ) ν, with φ, θ moved by eq. (5)
// and u, v by the model's surge and sway rows (vehicle_model.hpp), not by anything of the law.
TEST(FlatOuterLaw, AccelerationAcrossTheAxisIsTheWantedOneByFiniteDifference) {
  VehicleParams<double> vp = kVehicle;
  vp.W = vp.B;  // the balance takes the vehicle as neutral across the axis (docs/outer_law.md)
  const TrajectoryPoint<double> ref{{0, 0, 0}, {0.2, -0.1, 0.3}, {0.004, -0.003, 0}};
  const DesiredMotion<double> d = reference(ref);
  // Solve, put the vehicle on the command with the same earth velocity, and solve again: the
  // second command is where the vehicle already is (the fixed point the attitude loop reaches).
  NavState<double> x = flying(d.phi_d, d.theta_d, {0.2, -0.1, 0.3});
  FlatnessGains<double> g = gains();
  g.max_offset = 1.0;
  for (int i = 0; i < 30; ++i) {
    const quv::FlatAngles<double> c =
        quv::flat_attitude_angles(vp, x, quv::vehicle_trig(x.phi, x.theta), ref, d, FlatnessState<double>{}, g, kMaxTilt);
    const double q = d.theta_d_dot / std::cos(c.phi);
    x = flying(c.phi, c.theta, {0.2, -0.1, 0.3}, d.phi_d_dot - q * std::sin(c.phi) * std::tan(c.theta), q);
  }
  const quv::FlatAngles<double> c =
      quv::flat_attitude_angles(vp, x, quv::vehicle_trig(x.phi, x.theta), ref, d, FlatnessState<double>{}, g, kMaxTilt);
  ASSERT_NEAR(c.theta, x.theta, 1e-9);
  ASSERT_NEAR(c.phi, x.phi, 1e-9);

  auto earth_velocity_after = [&](double h) {
    double u_dot = 0, v_dot = 0;
    quv::sideslip_accel(vp, x, u_dot, v_dot);
    const double phi = x.phi + h * (x.p + x.q * std::sin(x.phi) * std::tan(x.theta));
    const double theta = x.theta + h * x.q * std::cos(x.phi);
    const Eigen::Vector3d nu(x.u + h * u_dot, x.v + h * v_dot, x.w);  // w: along the axis, not across
    return Eigen::Vector3d(quv::rotation_body_to_earth(phi, theta, 0.0) * nu);
  };
  const double h = 1e-5;
  const Eigen::Vector3d accel = (earth_velocity_after(h) - earth_velocity_after(-h)) / (2 * h);
  const Eigen::Matrix3d R = quv::rotation_body_to_earth(x.phi, x.theta, 0.0);
  const Eigen::Vector3d a_r(0.004, -0.003, 0);  // on the path with the reference velocity: a_d alone
  EXPECT_NEAR(R.col(0).dot(accel), R.col(0).dot(a_r), 2e-7);
  EXPECT_NEAR(R.col(1).dot(accel), R.col(1).dot(a_r), 2e-7);
  EXPECT_GT(std::fabs(R.col(0).dot(a_r)) + std::fabs(R.col(1).dot(a_r)), 1e-3) << "a case with something across the axis";
}

// The virtual controls give θ̇ = θ̇_d − k3 sin(θ − θ_c) and φ̇ = φ̇_d − k2 sin(φ − φ_c) through
// eq. (5), and α_w = n·v_d − k1 ζ^B.
TEST(FlatOuterLaw, VirtualControlsTrackTheCommandedAttitude) {
  const TrajectoryPoint<double> ref{{0, 0, 0}, {0.2, -0.1, 0.3}, {0.004, -0.003, 0}};
  const DesiredMotion<double> d = reference(ref);
  const DesiredMotion<double> c = quv::flat_motion(d, d.theta_d + 0.05, d.phi_d - 0.04);
  NavState<double> x = flying(d.phi_d + 0.1, d.theta_d - 0.07, {0.2, -0.1, 0.3}, 0.01, -0.02);
  x.zeta = 0.3;
  const quv::VehicleTrig<double> vt = quv::vehicle_trig(x.phi, x.theta);
  const quv::TrackingError<double> e = quv::tracking_error(x, vt, ref, c);
  const quv::ErrorTrig<double> et = quv::error_trig(vt, c);
  const quv::OuterGains<double> g = quv::default_outer_gains();
  const quv::VirtualControl<double> a = quv::flat_virtual_control(x, vt, ref, c, et, e, g, 1e9);
  // Eq. (5): θ̇ = q cφ with q = α_q; φ̇ = p + q sφ tθ with p = α_p and q the measured rate, which
  // α_p cancels (as the paper's α_p does).
  const double theta_dot = a.alpha_q * std::cos(x.phi);
  const double phi_dot = a.alpha_p + x.q * std::sin(x.phi) * std::tan(x.theta);
  EXPECT_NEAR(theta_dot, d.theta_d_dot - g.k3 * std::sin(x.theta - c.theta_d), 1e-12);
  EXPECT_NEAR(phi_dot, d.phi_d_dot - g.k2 * std::sin(x.phi - c.phi_d), 1e-12);
  const Eigen::Vector3d n = quv::rotation_body_to_earth(x.phi, x.theta, 0.0).col(2);
  EXPECT_NEAR(a.alpha_w, n.dot(Eigen::Vector3d(0.2, -0.1, 0.3)) - g.k1 * e.zeta_b, 1e-12);
  // Off the hover the position term is held within ±max_axis_correction; the rest stays.
  ASSERT_GT(std::fabs(g.k1 * e.zeta_b), 0.5);
  const quv::VirtualControl<double> held = quv::flat_virtual_control(x, vt, ref, c, et, e, g, 0.3);
  EXPECT_NEAR(held.alpha_w, n.dot(Eigen::Vector3d(0.2, -0.1, 0.3)) - std::copysign(0.3, e.zeta_b), 1e-12);
  EXPECT_EQ(held.alpha_p, a.alpha_p);
  EXPECT_EQ(held.alpha_q, a.alpha_q);
}

TEST(FlatOuterLaw, OffsetLimitHoldsALargeErrorNearTheFeedForward) {
  const TrajectoryPoint<double> ref{{0, 0, 0}, {0, 0, 0.3}, {0, 0, 0}};
  NavState<double> x = flying(0, 0, {0, 0, 0.3});
  x.xi = 5.0;  // far off the path: the feedback alone would lay the axis over
  const quv::FlatAngles<double> c = quv::flat_attitude_angles(
      kVehicle, x, quv::vehicle_trig(0.0, 0.0), ref, reference(ref), FlatnessState<double>{}, gains(), kMaxTilt);
  EXPECT_TRUE(c.limited);
  EXPECT_NEAR(c.theta, -gains().max_offset, 1e-12) << "toward the path (−ξ), by the limit";
}

TEST(FlatOuterLaw, HoverKeepsTheReference) {
  const TrajectoryPoint<double> ref{{0, 0, 5}, {0, 0, 0}, {0, 0, 0}};
  const DesiredMotion<double> d = reference(ref);
  ASSERT_TRUE(d.flags & quv::kRefHover);
  NavState<double> x{};
  x.xi = 1.0;
  const quv::FlatAngles<double> c = quv::flat_attitude_angles(kVehicle, x, quv::vehicle_trig(0.0, 0.0), ref, d,
                                                              FlatnessState<double>{}, gains(), kMaxTilt);
  EXPECT_FALSE(c.solved);
  EXPECT_EQ(c.theta, 0.0);
  EXPECT_EQ(c.phi, 0.0);
}

// The observer against a vehicle whose surge and sway rows feel a current of (0.2, −0.1, 0) m/s
// (X_u (u − c_x^B) …), held at a fixed tilted attitude: the estimate converges to it, at the
// rate its poles (−ω, twice) give; ω = 0 leaves it at zero.
TEST(FlatOuterLaw, ObserverFindsAConstantCurrent) {
  const double phi = 0.2, theta = -0.3;
  const Eigen::Vector3d c_earth(0.2, -0.1, 0.0);
  const Eigen::Vector3d c_body = quv::rotation_body_to_earth(phi, theta, 0.0).transpose() * c_earth;
  const double Mx = kVehicle.m - kVehicle.X_udot, My = kVehicle.m - kVehicle.Y_vdot, Mz = kVehicle.m - kVehicle.Z_wdot;
  for (double omega : {0.0, 1.5}) {
    FlatnessGains<double> g = gains();
    g.observer_rate = omega;
    g.max_current_rate = 10.0;  // the test is of the linear observer
    FlatnessState<double> s{};
    NavState<double> x{};
    x.phi = phi;
    x.theta = theta;
    x.w = 0.3;
    x.q = 0.01;
    x.p = -0.02;
    const quv::VehicleTrig<double> vt = quv::vehicle_trig(phi, theta);
    const double dt = 0.01;
    for (int k = 0; k < 2000; ++k) {  // 20 s: 30 time constants at ω = 1.5
      quv::update_current_estimate(s, kVehicle, x, vt, dt, g);
      x.u += dt * (kVehicle.X_u * (x.u - c_body(0)) - Mz * x.q * x.w) / Mx;
      x.v += dt * (kVehicle.Y_v * (x.v - c_body(1)) + Mz * x.p * x.w) / My;
    }
    if (omega == 0.0) {
      EXPECT_EQ(s.current[0], 0.0);
      EXPECT_EQ(s.current[1], 0.0);
    } else {
      EXPECT_NEAR(s.current[0], 0.2, 2e-3);
      EXPECT_NEAR(s.current[1], -0.1, 2e-3);
      EXPECT_EQ(s.current[2], 0.0);
    }
  }
}

TEST(FlatOuterLaw, SmoothingPassesTheFirstCommandAndThenLags) {
  FlatnessState<double> s{};
  double theta = 0.5, phi = -0.2;
  quv::smooth_attitude(s, theta, phi, 0.2);
  EXPECT_EQ(theta, 0.5);
  EXPECT_EQ(phi, -0.2);
  theta = 1.0;
  phi = 0.0;
  quv::smooth_attitude(s, theta, phi, 0.2);
  EXPECT_NEAR(theta, 0.6, 1e-15);
  EXPECT_NEAR(phi, -0.16, 1e-15);
}

}  // namespace
