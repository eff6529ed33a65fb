// Unit tests of frames.hpp: J1 (eq. 3 with E1) and J2 (eq. 4), checked against the kinematics (5)
// with the E2 correction written out by hand, and against elementary rotations built by hand.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "quv/control/frames.hpp"

namespace {

struct Angles {
  double phi, theta, psi;
};

const std::vector<Angles> kAngles = {{0.0, 0.0, 0.0},   {0.3, -0.2, 0.1},  {-1.1, 0.7, 2.5},
                                     {0.05, 1.3, -0.8}, {2.9, -1.4, -3.0}, {-0.4, 0.33, 0.0}};

Eigen::Matrix3d rot_x(double a) {
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return r;
}
Eigen::Matrix3d rot_y(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return r;
}
Eigen::Matrix3d rot_z(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}

// J1 is a proper rotation: JᵀJ = I and det J = +1 for several angle sets.
TEST(Frames, RotationIsOrthonormal) {
  for (const auto& a : kAngles) {
    const Eigen::Matrix3d j = quv::rotation_body_to_earth(a.phi, a.theta, a.psi);
    EXPECT_LT((j.transpose() * j - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(j.determinant(), 1.0, 1e-14);
  }
}

// J1 equals the Z-Y-X product Rz(ψ) Ry(θ) Rx(φ) built from elementary rotations.
TEST(Frames, RotationEqualsZyxProduct) {
  for (const auto& a : kAngles) {
    const Eigen::Matrix3d j = quv::rotation_body_to_earth(a.phi, a.theta, a.psi);
    const Eigen::Matrix3d ref = rot_z(a.psi) * rot_y(a.theta) * rot_x(a.phi);
    EXPECT_LT((j - ref).cwiseAbs().maxCoeff(), 1e-15) << a.phi << " " << a.theta << " " << a.psi;
  }
}

// Element [0][2] is the E1-corrected sψ sφ + cψ cφ sθ, not the printed sφ sψ + cψ sθ sφ.
TEST(Frames, ElementZeroTwoMatchesErrataE1) {
  for (const auto& a : kAngles) {
    const double want = std::sin(a.psi) * std::sin(a.phi) + std::cos(a.psi) * std::cos(a.phi) * std::sin(a.theta);
    EXPECT_NEAR(quv::rotation_body_to_earth(a.phi, a.theta, a.psi)(0, 2), want, 1e-15);
  }
  // At an angle set where the printed form differs, J1 must not equal it.
  const double phi = 1.0, theta = 0.6, psi = 0.2;
  const double printed = std::sin(phi) * std::sin(psi) + std::cos(psi) * std::sin(theta) * std::sin(phi);
  EXPECT_GT(std::abs(quv::rotation_body_to_earth(phi, theta, psi)(0, 2) - printed), 0.1);
}

// J1(φ, θ, 0)·(u, v, w) reproduces the position rows of (5), written out by hand with E2:
// ξ̇ = u cθ + v sφ sθ + w cφ sθ, η̇ = v cφ - w sφ, ζ̇ = -u sθ + v cθ sφ + w cφ cθ.
TEST(Frames, PositionKinematicsOfEq5WithE2) {
  const double u = 0.37, v = -0.21, w = 1.4;
  for (const auto& a : kAngles) {
    const double cf = std::cos(a.phi), sf = std::sin(a.phi), ct = std::cos(a.theta), st = std::sin(a.theta);
    const Eigen::Vector3d got = quv::rotation_body_to_earth(a.phi, a.theta, 0.0) * Eigen::Vector3d(u, v, w);
    EXPECT_NEAR(got(0), u * ct + v * sf * st + w * cf * st, 1e-14);
    EXPECT_NEAR(got(1), v * cf - w * sf, 1e-14);
    EXPECT_NEAR(got(2), -u * st + v * ct * sf + w * cf * ct, 1e-14);
  }
}

// euler_rate_matrix gives the angle rows of (5): φ̇ = p + q sφ tθ, θ̇ = q cφ (r = 0), and the full
// J2 against the textbook form with r ≠ 0.
TEST(Frames, EulerRatesOfEq5) {
  const double p = 0.12, q = -0.34, r = 0.05;
  for (const auto& a : kAngles) {
    if (std::abs(std::cos(a.theta)) < 0.2) continue;  // stay away from the θ = ±π/2 singularity
    const double cf = std::cos(a.phi), sf = std::sin(a.phi), ct = std::cos(a.theta), tt = std::tan(a.theta);
    const Eigen::Matrix3d j2 = quv::euler_rate_matrix(a.phi, a.theta);
    const Eigen::Vector3d rates0 = j2 * Eigen::Vector3d(p, q, 0.0);
    EXPECT_NEAR(rates0(0), p + q * sf * tt, 1e-14);
    EXPECT_NEAR(rates0(1), q * cf, 1e-14);
    const Eigen::Vector3d rates = j2 * Eigen::Vector3d(p, q, r);
    EXPECT_NEAR(rates(0), p + q * sf * tt + r * cf * tt, 1e-14);
    EXPECT_NEAR(rates(1), q * cf - r * sf, 1e-14);
    EXPECT_NEAR(rates(2), (q * sf + r * cf) / ct, 1e-13);
  }
}

// J2 is consistent with J1: the body rate ω satisfies S(ω) = J1ᵀ dJ1/dt with dJ1/dt by central
// finite difference along the Euler rates J2 ω (an independent check of both matrices).
TEST(Frames, EulerRatesConsistentWithRotationDerivative) {
  const double phi = 0.4, theta = -0.3, psi = 0.7;
  const Eigen::Vector3d omega(0.2, -0.5, 0.3);
  const Eigen::Vector3d rates = quv::euler_rate_matrix(phi, theta) * omega;
  const double h = 1e-6;
  const Eigen::Matrix3d jp = quv::rotation_body_to_earth(phi + h * rates(0), theta + h * rates(1), psi + h * rates(2));
  const Eigen::Matrix3d jm = quv::rotation_body_to_earth(phi - h * rates(0), theta - h * rates(1), psi - h * rates(2));
  const Eigen::Matrix3d s = quv::rotation_body_to_earth(phi, theta, psi).transpose() * (jp - jm) / (2 * h);
  EXPECT_NEAR(s(2, 1), omega(0), 1e-8);
  EXPECT_NEAR(s(0, 2), omega(1), 1e-8);
  EXPECT_NEAR(s(1, 0), omega(2), 1e-8);
  EXPECT_NEAR(s(1, 2), -omega(0), 1e-8);
}

// The float instantiation agrees with the double one to single precision.
TEST(Frames, FloatMatchesDouble) {
  const Eigen::Matrix3f jf = quv::rotation_body_to_earth(0.3f, -0.2f, 0.1f);
  const Eigen::Matrix3d jd = quv::rotation_body_to_earth(0.3, -0.2, 0.1);
  EXPECT_LT((jf.cast<double>() - jd).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
