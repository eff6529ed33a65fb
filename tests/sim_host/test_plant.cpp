// Plant unit tests. Every expectation is written out independently of sim_host/src/plant.cpp:
// eq. (15) with errata E5/E13/E14 by hand, eq. (5) with E2 by hand, the Coriolis matrices (9), (10)
// entry by entry, the restoring vector from first principles (errata E4, ζ up), energy balance,
// and the closed-form pure-heave solution for the RK4 order.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "quv/control/vehicle_params.hpp"
#include "quv/sim/plant.hpp"
#include "quv/sim/rk4.hpp"

namespace quv::sim {
namespace {

// Relative-plus-absolute closeness.
::testing::AssertionResult Near(double got, double want, double rel = 1e-12, double abs = 1e-12) {
  const double tol = abs + rel * std::fabs(want);
  if (std::fabs(got - want) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "got " << got << ", want " << want << " (diff " << got - want
                                       << ", tol " << tol << ")";
}

// Paper vehicle, but heavy (W = 1.05 B) so the (B - W) signs matter, and with X_u̇ ≠ Z_ẇ so the
// pitch Coriolis term (X_u̇ - Z_ẇ) u w of (15) is not identically zero.
VehicleParams<double> heavy_params() {
  VehicleParams<double> p = paper_vehicle();
  p.W = 1.05 * p.B;
  p.X_udot = -20.0;
  return p;
}

struct S5 {
  double xi, eta, zeta, phi, theta, u, v, w, p, q;
};

Vec12 to_x(const S5& s, double psi = 0.0, double r = 0.0) {
  Vec12 x;
  x << s.xi, s.eta, s.zeta, s.phi, s.theta, psi, s.u, s.v, s.w, s.p, s.q, r;
  return x;
}

const std::vector<S5>& test_states() {
  static const std::vector<S5> states = {
      {1.0, -2.0, 3.0, 0.3, -0.2, 0.4, -0.3, 1.2, 0.5, -0.7},
      {-4.0, 0.5, -1.0, -0.6, 0.45, -0.8, 0.6, -0.4, -0.9, 0.35},
      {0.0, 0.0, 0.0, 1.1, -1.0, 0.05, 0.9, 2.0, 1.5, 0.8},
      {10.0, 8.0, -5.0, -0.05, 0.7, 1.3, -1.1, 0.2, -0.25, -1.4},
  };
  return states;
}

struct U3 {
  double U1, U2, U3;
};
const std::vector<U3>& test_inputs() {
  static const std::vector<U3> in = {{0.0, 0.0, 0.0}, {37.0, -1.3, 2.2}, {-120.0, 0.4, -3.5}};
  return in;
}

// ---------------------------------------------------------------------------------------------
// 1. eq. (15) (errata E5, E13, E14) and eq. (5) (errata E2), written out by hand.
// ---------------------------------------------------------------------------------------------

void expect_eq15_and_eq5(const Plant& plant, const VehicleParams<double>& P, const S5& s, const U3& U,
                         const Vec12& dx) {
  const double cf = std::cos(s.phi), sf = std::sin(s.phi);
  const double ct = std::cos(s.theta), st = std::sin(s.theta), tt = std::tan(s.theta);
  const double BmW = P.B - P.W;
  const double m = P.m;
  // 0 = -(m - X_u̇) u̇ + X_u u - (m - Z_ẇ) q w - sθ (B - W)
  const double u_dot = (P.X_u * s.u - (m - P.Z_wdot) * s.q * s.w - st * BmW) / (m - P.X_udot);
  // 0 = -(m - Y_v̇) v̇ + Y_v v + (m - Z_ẇ) p w + cθ sφ (B - W)
  const double v_dot = (P.Y_v * s.v + (m - P.Z_wdot) * s.p * s.w + ct * sf * BmW) / (m - P.Y_vdot);
  // U1 = (m - Z_ẇ) ẇ - Z_w w - (m - X_u̇) q u + (m - Y_v̇) p v - cφ cθ (B - W)
  const double w_dot =
      (U.U1 + P.Z_w * s.w + (m - P.X_udot) * s.q * s.u - (m - P.Y_vdot) * s.p * s.v + cf * ct * BmW) /
      (m - P.Z_wdot);
  // U2 = (I_x - K_ṗ) ṗ - K_p p + (Y_v̇ - Z_ẇ) v w + B z_B cθ sφ
  const double p_dot =
      (U.U2 + P.K_p * s.p - (P.Y_vdot - P.Z_wdot) * s.v * s.w - P.B * P.z_B * ct * sf) / (P.I_x - P.K_pdot);
  // U3 = (I_y - M_q̇) q̇ - M_q q + (Z_ẇ - X_u̇) u w + B z_B sθ     (E14: +(X_u̇ - Z_ẇ) u w on the q̇ side)
  const double q_dot =
      (U.U3 + P.M_q * s.q + (P.X_udot - P.Z_wdot) * s.u * s.w - P.B * P.z_B * st) / (P.I_y - P.M_qdot);

  // eq. (5), ζ̇ row per E2.
  const double xi_dot = s.u * ct + s.v * sf * st + s.w * cf * st;
  const double eta_dot = s.v * cf - s.w * sf;
  const double zeta_dot = -s.u * st + s.v * ct * sf + s.w * cf * ct;
  const double phi_dot = s.p + s.q * sf * tt;
  const double theta_dot = s.q * cf;

  (void)plant;
  EXPECT_TRUE(Near(dx(0), xi_dot)) << "xi_dot";
  EXPECT_TRUE(Near(dx(1), eta_dot)) << "eta_dot";
  EXPECT_TRUE(Near(dx(2), zeta_dot)) << "zeta_dot";
  EXPECT_TRUE(Near(dx(3), phi_dot)) << "phi_dot";
  EXPECT_TRUE(Near(dx(4), theta_dot)) << "theta_dot";
  EXPECT_EQ(dx(5), 0.0) << "psi_dot must be held at 0";
  EXPECT_TRUE(Near(dx(6), u_dot)) << "u_dot";
  EXPECT_TRUE(Near(dx(7), v_dot)) << "v_dot";
  EXPECT_TRUE(Near(dx(8), w_dot)) << "w_dot";
  EXPECT_TRUE(Near(dx(9), p_dot)) << "p_dot";
  EXPECT_TRUE(Near(dx(10), q_dot)) << "q_dot";
  EXPECT_EQ(dx(11), 0.0) << "r_dot must be held at 0";
}

TEST(PlantEq15, HeldYawMatchesHandWrittenEq15AndEq5) {
  const VehicleParams<double> P = heavy_params();
  const Plant plant(P, /*hold_yaw=*/true);
  ASSERT_TRUE(plant.holds_yaw());
  for (const S5& s : test_states())
    for (const U3& U : test_inputs()) {
      Vec6 tau;
      tau << 0, 0, U.U1, U.U2, U.U3, 0;
      SCOPED_TRACE(::testing::Message() << "phi=" << s.phi << " theta=" << s.theta << " U1=" << U.U1);
      expect_eq15_and_eq5(plant, P, s, U, plant.derivative(to_x(s), tau));
    }
}

TEST(PlantEq15, PaperParamsNeutralish) {
  // Same check with the paper's own Table 2 (W = m g, X_u̇ = Z_ẇ).
  const VehicleParams<double> P = paper_vehicle();
  const Plant plant(P, true);
  for (const S5& s : test_states()) {
    const U3 U{12.0, 0.3, -0.8};
    Vec6 tau;
    tau << 0, 0, U.U1, U.U2, U.U3, 0;
    expect_eq15_and_eq5(plant, P, s, U, plant.derivative(to_x(s), tau));
  }
}

TEST(PlantEq15, HeldYawIgnoresPsiAndRInTheState) {
  // With yaw held, whatever sits in ψ and r is treated as 0: the result is still eq. (15)/(5) at ψ = r = 0.
  const VehicleParams<double> P = heavy_params();
  const Plant plant(P, true);
  for (const S5& s : test_states()) {
    const U3 U{-15.0, 0.7, 1.9};
    Vec6 tau;
    tau << 0, 0, U.U1, U.U2, U.U3, 0;
    expect_eq15_and_eq5(plant, P, s, U, plant.derivative(to_x(s, 0.9, -0.4), tau));
  }
}

TEST(PlantEq15, WrenchToTauIsEq13) {
  const Vec6 tau = wrench_to_tau(Wrench<double>{3.0, -4.0, 5.0});
  Vec6 want;
  want << 0, 0, 3.0, -4.0, 5.0, 0;
  EXPECT_EQ(tau, want);
}

TEST(PlantKinematics, FullSixDofMatchesZyxRotationAndEulerRates) {
  // hold_yaw = false: position rates are Rz(ψ) Ry(θ) Rx(φ) ν1 (built from elementary rotations, not
  // from frames.hpp) and the Euler rates are eq. (4) written out by hand.
  const Plant plant(heavy_params(), false);
  const double psi = 0.8, r = -0.45;
  for (const S5& s : test_states()) {
    const Vec12 x = to_x(s, psi, r);
    const Vec12 dx = plant.derivative(x, Vec6::Zero());
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(s.theta, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(s.phi, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d pos_dot = R * Eigen::Vector3d(s.u, s.v, s.w);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(Near(dx(i), pos_dot(i))) << i;
    const double cf = std::cos(s.phi), sf = std::sin(s.phi), ct = std::cos(s.theta), tt = std::tan(s.theta);
    EXPECT_TRUE(Near(dx(3), s.p + s.q * sf * tt + r * cf * tt));
    EXPECT_TRUE(Near(dx(4), s.q * cf - r * sf));
    EXPECT_TRUE(Near(dx(5), (s.q * sf + r * cf) / ct));
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Coriolis: skew-symmetric form, and entries of (9), (10) by hand.
// ---------------------------------------------------------------------------------------------

TEST(PlantCoriolis, QuadraticFormVanishesAndMatrixIsSkew) {
  const Plant plant(heavy_params(), false);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    Vec6 nu;
    for (int i = 0; i < 6; ++i) nu(i) = d(rng);
    const Mat6 C = plant.coriolis(nu);
    const double scale = (plant.mass_matrix().diagonal().maxCoeff()) * nu.squaredNorm() * nu.norm();
    EXPECT_LE(std::fabs(nu.dot(C * nu)), 1e-13 * scale) << "k=" << k;
    EXPECT_LE((C + C.transpose()).cwiseAbs().maxCoeff(), 1e-13 * scale) << "k=" << k;
  }
}

Mat6 hand_C_RB(const VehicleParams<double>& P, const Vec6& n) {
  const double m = P.m, u = n(0), v = n(1), w = n(2), p = n(3), q = n(4), r = n(5);
  Mat6 c;
  // eq. (10)
  c << 0, 0, 0, 0, m * w, -m * v,                        //
      0, 0, 0, -m * w, 0, m * u,                         //
      0, 0, 0, m * v, -m * u, 0,                         //
      0, m * w, -m * v, 0, P.I_z * r, -P.I_y * q,        //
      -m * w, 0, m * u, -P.I_z * r, 0, P.I_x * p,        //
      m * v, -m * u, 0, P.I_y * q, -P.I_x * p, 0;
  return c;
}

Mat6 hand_C_A(const VehicleParams<double>& P, const Vec6& n) {
  const double Xu = P.X_udot * n(0), Yv = P.Y_vdot * n(1), Zw = P.Z_wdot * n(2);
  const double Kp = P.K_pdot * n(3), Mq = P.M_qdot * n(4), Nr = P.N_rdot * n(5);
  Mat6 c;
  // eq. (9)
  c << 0, 0, 0, 0, -Zw, Yv,     //
      0, 0, 0, Zw, 0, -Xu,      //
      0, 0, 0, -Yv, Xu, 0,      //
      0, -Zw, Yv, 0, -Nr, Mq,   //
      Zw, 0, -Xu, Nr, 0, -Kp,   //
      -Yv, Xu, 0, -Mq, Kp, 0;
  return c;
}

void expect_mat_near(const Mat6& got, const Mat6& want, const char* what) {
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) EXPECT_TRUE(Near(got(i, j), want(i, j))) << what << "(" << i << "," << j << ")";
}

TEST(PlantCoriolis, EntriesMatchEq9AndEq10) {
  Vec6 nu;
  nu << 0.7, -1.3, 2.1, 0.45, -0.8, 1.6;
  VehicleParams<double> P = heavy_params();
  // Distinct inertias so that an I_x/I_y/I_z mix-up cannot hide (the paper has I_y = I_z).
  P.I_z = 2.2;
  P.N_rdot = -3.3;

  // C_RB alone: switch off the added mass (the mass matrix stays positive through m, I).
  VehicleParams<double> rb = P;
  rb.X_udot = rb.Y_vdot = rb.Z_wdot = rb.K_pdot = rb.M_qdot = rb.N_rdot = 0.0;
  expect_mat_near(Plant(rb, false).coriolis(nu), hand_C_RB(P, nu), "C_RB");

  // C_A alone: switch off the rigid body.
  VehicleParams<double> a = P;
  a.m = a.I_x = a.I_y = a.I_z = 0.0;
  expect_mat_near(Plant(a, false).coriolis(nu), hand_C_A(P, nu), "C_A");

  // Both.
  expect_mat_near(Plant(P, false).coriolis(nu), hand_C_RB(P, nu) + hand_C_A(P, nu), "C_RB + C_A");
}

// The derivative takes C(ν)ν without building C (coriolis_times and its two halves): it must be
// the matrix product's very doubles, not just near them, for the runs to stay what they were.
TEST(PlantCoriolis, ProductsWithoutTheMatricesAreTheMatrixProductsBitForBit) {
  VehicleParams<double> P = heavy_params();
  P.I_z = 2.2;  // distinct inertias, as above
  P.N_rdot = -3.3;
  const Plant plant(P, false);
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int k = 0; k < 1000; ++k) {
    Vec6 nu;
    for (int i = 0; i < 6; ++i) nu(i) = k % 7 == 3 && i % 2 ? 0.0 : d(rng);  // some zero rates too
    const Vec6 full = plant.coriolis(nu) * nu, rigid = plant.coriolis_rigid(nu) * nu,
               added = plant.coriolis_added(nu) * nu;
    const Vec6 full_fast = plant.coriolis_times(nu), rigid_fast = plant.coriolis_rigid_times(nu),
               added_fast = plant.coriolis_added_times(nu);
    for (int i = 0; i < 6; ++i) {
      ASSERT_EQ(full_fast(i), full(i)) << "k=" << k << " row " << i;
      ASSERT_EQ(rigid_fast(i), rigid(i)) << "k=" << k << " row " << i;
      ASSERT_EQ(added_fast(i), added(i)) << "k=" << k << " row " << i;
    }
  }
}

TEST(PlantMatrices, MassAndDampingAreEq7Eq8Eq11) {
  const VehicleParams<double> P = heavy_params();
  const Plant plant(P, false);
  Vec6 m_diag, d_diag;
  m_diag << P.m - P.X_udot, P.m - P.Y_vdot, P.m - P.Z_wdot, P.I_x - P.K_pdot, P.I_y - P.M_qdot, P.I_z - P.N_rdot;
  d_diag << -P.X_u, -P.Y_v, -P.Z_w, -P.K_p, -P.M_q, -P.N_r;
  const Mat6 M = plant.mass_matrix(), D = plant.damping();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      EXPECT_EQ(M(i, j), i == j ? m_diag(i) : 0.0);
      EXPECT_EQ(D(i, j), i == j ? d_diag(i) : 0.0);
    }
  // D must be dissipative (positive diagonal) for Table 2's negative derivatives.
  EXPECT_GT(D.diagonal().minCoeff(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// 3. restoring(): first principles, earth ζ up, CB a height z_B above the CG.
// ---------------------------------------------------------------------------------------------

TEST(PlantRestoring, FirstPrinciplesZetaUp) {
  for (const VehicleParams<double>& P : {heavy_params(), paper_vehicle()}) {
    const Plant plant(P, false);
    const double angles[][3] = {{0.0, 0.0, 0.0}, {0.3, -0.2, 0.0}, {-0.7, 0.5, 1.2}, {1.2, 1.1, -2.5},
                                {0.05, -1.3, 0.4}};
    for (const auto& a : angles) {
      const double phi = a[0], theta = a[1], psi = a[2];
      const Eigen::Matrix3d J1 = (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
      // Buoyancy +B along earth ζ (up), weight -W. In the body frame: J1ᵀ f_earth.
      const Eigen::Vector3d f_net_body = J1.transpose() * Eigen::Vector3d(0, 0, P.B - P.W);
      const Eigen::Vector3d f_buoy_body = J1.transpose() * Eigen::Vector3d(0, 0, P.B);
      const Eigen::Vector3d r_B(0, 0, P.z_B);  // weight acts at the origin (CG): no moment
      const Eigen::Vector3d moment = r_B.cross(f_buoy_body);
      // g(η) sits on the left of (6): it is minus the generalised restoring force.
      Vec6 eta;
      eta << 1.0, 2.0, 3.0, phi, theta, psi;
      const Vec6 g = plant.restoring(eta);
      for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(Near(g(i), -f_net_body(i), 1e-12, 1e-13)) << "force " << i << " phi=" << phi;
        EXPECT_TRUE(Near(g(3 + i), -moment(i), 1e-12, 1e-13)) << "moment " << i << " phi=" << phi;
      }
    }
  }
}

TEST(PlantRestoring, HeavyVehicleSinksAndUprights) {
  // Physical sanity, sign by sign: level and heavy -> ζ̈ < 0 (sinks, ζ is up); rolled right -> rolls back.
  const VehicleParams<double> P = heavy_params();
  const Plant plant(P, true);
  const Vec12 dx = plant.derivative(Vec12::Zero(), Vec6::Zero());
  EXPECT_LT(dx(8), 0.0);  // ẇ < 0 with body z = earth ζ
  Vec12 x = Vec12::Zero();
  x(3) = 0.2;
  EXPECT_LT(plant.derivative(x, Vec6::Zero())(9), 0.0);  // ṗ < 0 for φ > 0
  x(3) = 0.0;
  x(4) = 0.2;
  EXPECT_LT(plant.derivative(x, Vec6::Zero())(10), 0.0);  // q̇ < 0 for θ > 0
}

// ---------------------------------------------------------------------------------------------
// 4. Energy along RK4 trajectories with τ = 0 and W = B.
// ---------------------------------------------------------------------------------------------

Vec12 random_state(std::mt19937_64& rng, bool hold_yaw) {
  std::uniform_real_distribution<double> lin(-1.0, 1.0), ang(-0.3, 0.3);
  Vec12 x = Vec12::Zero();
  x(0) = lin(rng), x(1) = lin(rng), x(2) = lin(rng);
  x(3) = ang(rng), x(4) = ang(rng), x(5) = hold_yaw ? 0.0 : ang(rng);
  x(6) = lin(rng), x(7) = lin(rng), x(8) = lin(rng);
  x(9) = ang(rng), x(10) = ang(rng), x(11) = hold_yaw ? 0.0 : ang(rng);
  return x;
}

// Potential energy of the buoyancy couple: B z_B (1 - cφ cθ). Its time derivative along (4) is
// B z_B (cθ sφ p + sθ q) = νᵀ g_moment (hand-derived), so KE + PE can only fall.
double couple_potential(const VehicleParams<double>& P, const Vec12& x) {
  return P.B * P.z_B * (1.0 - std::cos(x(3)) * std::cos(x(4)));
}

struct EnergyRun {
  int increases = 0;
  double worst_rel_increase = 0.0;
  double e0 = 0.0, e_end = 0.0;
};

EnergyRun run_energy(const VehicleParams<double>& P, bool hold_yaw, double dt, double T, unsigned seed,
                     bool with_potential) {
  const Plant plant(P, hold_yaw);
  std::mt19937_64 rng(seed);
  Vec12 x = random_state(rng, hold_yaw);
  const auto f = [&](const Vec12& s) { return plant.derivative(s, Vec6::Zero()); };
  const auto energy = [&](const Vec12& s) {
    return kinetic_energy(plant, s) + (with_potential ? couple_potential(P, s) : 0.0);
  };
  EnergyRun r;
  r.e0 = energy(x);
  double e = r.e0;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < n; ++k) {
    x = rk4_step(f, x, dt);
    const double e_next = energy(x);
    if (e_next > e) {
      ++r.increases;
      r.worst_rel_increase = std::max(r.worst_rel_increase, (e_next - e) / r.e0);
    }
    e = e_next;
  }
  r.e_end = e;
  return r;
}

TEST(PlantEnergy, KineticEnergyNeverIncreasesWithoutRestoringTerms) {
  // W = B and z_B = 0: g ≡ 0, so d(KE)/dt = -νᵀ D ν ≤ 0 (C skew). Strictly, every RK4 step.
  VehicleParams<double> P = paper_vehicle();
  P.W = P.B;
  P.z_B = 0.0;
  for (bool hold : {false, true})
    for (double dt : {0.01, 0.001})
      for (unsigned seed : {1u, 2u, 3u}) {
        const EnergyRun r = run_energy(P, hold, dt, 20.0, seed, false);
        EXPECT_EQ(r.increases, 0) << "hold_yaw=" << hold << " dt=" << dt << " seed=" << seed
                                  << " worst relative increase " << r.worst_rel_increase;
        EXPECT_LT(r.e_end, 1e-3 * r.e0);
      }
}

TEST(PlantEnergy, KineticPlusCouplePotentialNeverIncreasesNeutralBuoyancy) {
  // W = B with the paper's z_B: the buoyancy couple stores energy, so the conserved-or-falling
  // quantity is KE + B z_B (1 - cφ cθ). Allow only round-off/RK4-truncation-sized blips.
  VehicleParams<double> P = paper_vehicle();
  P.W = P.B;
  for (bool hold : {false, true})
    for (double dt : {0.01, 0.001})
      for (unsigned seed : {1u, 2u, 3u}) {
        const EnergyRun r = run_energy(P, hold, dt, 20.0, seed, true);
        EXPECT_LE(r.worst_rel_increase, 1e-12)
            << "hold_yaw=" << hold << " dt=" << dt << " seed=" << seed << " increases=" << r.increases;
        EXPECT_LT(r.e_end, r.e0);
      }
}

TEST(PlantEnergy, KineticEnergyAloneCanRiseWhenTheCoupleActs) {
  // Documents a physical fact (and that the comment on kinetic_energy() in plant.hpp, "with τ = 0 and
  // neutral buoyancy it can only fall", needs z_B = 0 too): with the paper's z_B the pitch mode is
  // under-damped (ζ ≈ 0.49), so the couple gives kinetic energy back on the swing.
  VehicleParams<double> P = paper_vehicle();
  P.W = P.B;
  const Plant plant(P, true);
  Vec12 x = Vec12::Zero();
  x(4) = 0.3;  // pitched, at rest
  const auto f = [&](const Vec12& s) { return plant.derivative(s, Vec6::Zero()); };
  const double ke0 = kinetic_energy(plant, x);
  x = rk4_step(f, x, 0.01);
  EXPECT_GT(kinetic_energy(plant, x), ke0);
}

// ---------------------------------------------------------------------------------------------
// 5. RK4 order on pure heave: ẇ = (U + Z_w w)/(m - Z_ẇ), closed form exponential.
// ---------------------------------------------------------------------------------------------

struct HeaveCase {
  VehicleParams<double> P;
  double U, w0;
  double lambda() const { return -P.Z_w / (P.m - P.Z_wdot); }
  double w_inf() const { return -U / P.Z_w; }
  double w(double t) const { return w_inf() + (w0 - w_inf()) * std::exp(-lambda() * t); }
  double zeta(double t) const { return w_inf() * t + (w0 - w_inf()) * (1.0 - std::exp(-lambda() * t)) / lambda(); }
};

HeaveCase heave_case() {
  HeaveCase c{paper_vehicle(), 40.0, 1.5};
  c.P.W = c.P.B;
  return c;
}

// Integrates to t = 1 s; returns |w - closed form| and checks the other channels stay at rest.
double heave_error(const HeaveCase& c, bool hold_yaw, double dt, double* zeta_err = nullptr) {
  const Plant plant(c.P, hold_yaw);
  Vec12 x = Vec12::Zero();
  x(8) = c.w0;
  Vec6 tau;
  tau << 0, 0, c.U, 0, 0, 0;
  const auto f = [&](const Vec12& s) { return plant.derivative(s, tau); };
  const int n = static_cast<int>(std::lround(1.0 / dt));
  for (int k = 0; k < n; ++k) x = rk4_step(f, x, dt);
  for (int i : {0, 1, 3, 4, 5, 6, 7, 9, 10, 11}) EXPECT_EQ(x(i), 0.0) << "channel " << i << " moved";
  if (zeta_err) *zeta_err = std::fabs(x(2) - c.zeta(n * dt));
  return std::fabs(x(8) - c.w(n * dt));
}

TEST(Rk4, PureHeaveIsFourthOrder) {
  const HeaveCase c = heave_case();
  for (bool hold : {true, false}) {
    std::vector<double> dts = {0.2, 0.1, 0.05, 0.025}, errs;
    for (double dt : dts) errs.push_back(heave_error(c, hold, dt));
    for (size_t i = 1; i < errs.size(); ++i) {
      const double ratio = errs[i - 1] / errs[i];
      EXPECT_GT(ratio, 14.0) << "dt " << dts[i - 1] << " -> " << dts[i] << " errors " << errs[i - 1] << ", "
                             << errs[i];
      EXPECT_LT(ratio, 18.0) << "dt " << dts[i - 1] << " -> " << dts[i];
    }
    double zeta_err = 0.0;
    const double e = heave_error(c, hold, 0.01, &zeta_err);
    EXPECT_LT(e, 1e-9);
    EXPECT_GT(e, 0.0);  // an exact match would mean the test is not measuring anything
    EXPECT_LT(zeta_err, 1e-9);
  }
}

TEST(Rk4, ScalarExponentialOneStepIsTaylorToFourthOrder) {
  // For ẋ = λx one RK4 step is exactly 1 + z + z²/2 + z³/6 + z⁴/24, z = λ dt.
  const double lambda = -1.7, dt = 0.3, z = lambda * dt;
  const double x1 = rk4_step([&](double x) { return lambda * x; }, 2.0, dt);
  EXPECT_TRUE(Near(x1, 2.0 * (1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24), 1e-15, 0.0));
}

// The navigation state reports the Euler angles in (−π, π], as an INS does, although the plant
// integrates them without bound. Campaign run 37 (aggressive curve, BSC, paper's law, 0.26 m/s
// current) tumbled and came to rest upright at φ = −2π: the controller, which rejects |φ| >= 1.5,
// refused every step from 320 s to the end and the vehicle drifted 130 m away.
TEST(PlantState, NavWrapsTheAnglesAndLeavesTheUsualOnesAlone) {
  PlantState s;
  s.x(3) = -2.0 * M_PI + 0.25;
  s.x(4) = 2.0 * M_PI - 0.5;
  EXPECT_TRUE(Near(s.nav().phi, 0.25, 0.0, 1e-15));
  EXPECT_TRUE(Near(s.nav().theta, -0.5, 0.0, 1e-15));
  s.x(3) = 3.0 * M_PI;
  EXPECT_TRUE(Near(s.nav().phi, M_PI, 0.0, 1e-15));
  EXPECT_GT(s.nav().phi, 0.0) << "(−π, π]: π stays π";
  for (double a : {0.0, 0.3, -1.4999, 3.0, -M_PI + 1e-12, 1e-300}) {
    s.x(3) = a;
    s.x(4) = -a;
    EXPECT_EQ(s.nav().phi, a) << "bit for bit";
    EXPECT_EQ(s.nav().theta, -a);
  }
  s.x(3) = std::nan("");
  EXPECT_TRUE(std::isnan(s.nav().phi)) << "a diverged state stays one";
}

}  // namespace
}  // namespace quv::sim
