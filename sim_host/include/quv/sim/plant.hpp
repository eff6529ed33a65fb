#pragma once
// The simulated vehicle: Fossen's 6-DOF form M ν̇ + C(ν)ν + D ν + g(η) = τ with the paper's
// matrices (7)-(11) and the first-principles restoring vector of errata E4 (ζ up).
// "Yaw held" freezes ψ and r at zero, standing in for the ideal yaw loop the paper assumes
// (errata §0); with it the model reduces to eq. (15).
#include <Eigen/Core>

#include "quv/control/scalar_math.hpp"
#include "quv/control/state.hpp"
#include "quv/control/vehicle_params.hpp"
#include "quv/sim/ocean_current.hpp"

namespace quv::sim {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

/// x = [η; ν] = [ξ, η, ζ, φ, θ, ψ, u, v, w, p, q, r].
struct PlantState {
  Vec12 x = Vec12::Zero();
  NavState<double> nav() const;
  static PlantState from_nav(const NavState<double>& n);
};

class Plant {
 public:
  Plant(const VehicleParams<double>& params, bool hold_yaw);

  Mat6 mass_matrix() const { return mass_; }       // M = M_RB + M_A, eqs. (7), (8)
  Mat6 coriolis(const Vec6& nu) const;             // C = C_RB + C_A, eqs. (9), (10)
  Mat6 coriolis_rigid(const Vec6& nu) const;       // C_RB alone
  Mat6 coriolis_added(const Vec6& nu) const;       // C_A alone
  Mat6 damping() const { return damping_; }        // D, eq. (11)
  Vec6 restoring(const Vec6& eta) const;           // g(η), errata E4
  /// coriolis(ν) ν, coriolis_rigid(ν) ν and coriolis_added(ν) ν, the same doubles without building
  /// the matrices (what the derivative uses).
  Vec6 coriolis_times(const Vec6& nu) const;
  Vec6 coriolis_rigid_times(const Vec6& nu) const;
  Vec6 coriolis_added_times(const Vec6& nu) const;

  /// ẋ for body forces/moments τ, in still water.
  Vec12 derivative(const Vec12& x, const Vec6& tau) const;
  /// ẋ in water moving as `water` (earth frame): Fossen's (2011, eq. 10.6) form with the current
  /// irrotational, M_RB ν̇ + C_RB(ν) ν + M_A ν̇_r + C_A(ν_r) ν_r + D ν_r + g(η) = τ, where
  /// ν_r = ν − ν_c, ν_c = [Rᵀ v_c; 0] and ν̇_c = [−ω × Rᵀ v_c + Rᵀ v̇_c; 0]. The rigid body feels
  /// its absolute motion; added mass and damping feel the water's. Still water is exactly the
  /// other derivative(). ν stays the velocity over ground, as a DVL measures it.
  Vec12 derivative(const Vec12& x, const Vec6& tau, const WaterMotion& water) const;
  bool holds_yaw() const { return hold_yaw_; }
  const VehicleParams<double>& params() const { return p_; }

 private:
  // The sines and cosines of φ, θ, ψ and tan θ, taken once per derivative: J1, J2 and g(η) all
  // need them (three times the same libm calls before).
  struct Trig {
    sm::SinCos<double> phi, theta, psi;
    double ttheta;
  };
  static Trig trig_of(const Vec6& eta);
  Vec6 restoring(const Trig& t) const;
  // x's η and ν, with ψ = r = 0 when yaw is held; and ẋ from them and ν̇ (R: body to earth).
  void split(const Vec12& x, Vec6& eta, Vec6& nu) const;
  Vec12 assemble(const Eigen::Matrix3d& R, const Trig& t, const Vec6& nu, const Vec6& nu_dot) const;
  VehicleParams<double> p_;
  bool hold_yaw_;
  Mat6 mass_, mass_inv_, damping_;
  Vec6 mass_inv_diag_, damping_diag_;  // the diagonals of M⁻¹ and D, for the derivative
};

/// τ = [0, 0, U1, U2, U3, 0] (eq. 13).
Vec6 wrench_to_tau(const Wrench<double>& U);

/// 0.5 νᵀ M ν. With τ = 0, W = B and z_B = 0 it can only fall (damping is dissipative, C is skew);
/// with z_B ≠ 0 the buoyancy couple stores energy, and KE + B z_B (1 - cφ cθ) is what cannot rise.
double kinetic_energy(const Plant& plant, const Vec12& x);

}  // namespace quv::sim
