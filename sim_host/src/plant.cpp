#include "quv/sim/plant.hpp"

#include <cmath>

#include "quv/control/frames.hpp"

namespace quv::sim {

namespace {
// An angle in (−π, π], as a navigation system reports it; unchanged to the bit when it is already.
double wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846, kTwoPi = 2.0 * kPi;
  if (a > -kPi && a <= kPi) return a;
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, kTwoPi);  // [−π, π]
  return a <= -kPi ? a + kTwoPi : a;
}
}  // namespace

// The plant integrates the Euler angles without bound: after a tumble its roll may read 2π while
// the vehicle is upright. The navigation state wraps them, as an INS does; the controller, which
// rejects |φ|, |θ| >= max_attitude, would otherwise refuse an upright vehicle for ever.
NavState<double> PlantState::nav() const {
  return {x(0), x(1), x(2), wrap_angle(x(3)), wrap_angle(x(4)), x(6), x(7), x(8), x(9), x(10)};
}

PlantState PlantState::from_nav(const NavState<double>& n) {
  PlantState s;
  s.x << n.xi, n.eta, n.zeta, n.phi, n.theta, 0.0, n.u, n.v, n.w, n.p, n.q, 0.0;
  return s;
}

Plant::Plant(const VehicleParams<double>& params, bool hold_yaw) : p_(params), hold_yaw_(hold_yaw) {
  Vec6 m_diag;
  m_diag << p_.m - p_.X_udot, p_.m - p_.Y_vdot, p_.m - p_.Z_wdot, p_.I_x - p_.K_pdot, p_.I_y - p_.M_qdot,
      p_.I_z - p_.N_rdot;
  mass_ = m_diag.asDiagonal();
  mass_inv_diag_ = m_diag.cwiseInverse();
  mass_inv_ = mass_inv_diag_.asDiagonal();
  Vec6 d_diag;
  d_diag << p_.X_u, p_.Y_v, p_.Z_w, p_.K_p, p_.M_q, p_.N_r;
  damping_diag_ = -d_diag;
  damping_ = damping_diag_.asDiagonal();
}

namespace {
// S(a) b = a × b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
  return s;
}
}  // namespace

// Both matrices are Fossen's skew forms (errata E3): C_RB for the CG at the origin, and C_A with
// A1 = (X_u̇ u, Y_v̇ v, Z_ẇ w), A2 = (K_ṗ p, M_q̇ q, N_ṙ r). The paper's (9), (10) are these written out.
Mat6 Plant::coriolis_rigid(const Vec6& nu) const {
  const Eigen::Vector3d v1 = nu.head<3>(), v2 = nu.tail<3>();
  const Eigen::Vector3d inertia(p_.I_x, p_.I_y, p_.I_z);
  Mat6 c_rb = Mat6::Zero();
  c_rb.block<3, 3>(0, 3) = -p_.m * skew(v1);
  c_rb.block<3, 3>(3, 0) = -p_.m * skew(v1);
  c_rb.block<3, 3>(3, 3) = -skew(inertia.cwiseProduct(v2));
  return c_rb;
}

Mat6 Plant::coriolis_added(const Vec6& nu) const {
  const Eigen::Vector3d a1(p_.X_udot * nu(0), p_.Y_vdot * nu(1), p_.Z_wdot * nu(2));
  const Eigen::Vector3d a2(p_.K_pdot * nu(3), p_.M_qdot * nu(4), p_.N_rdot * nu(5));
  Mat6 c_a = Mat6::Zero();
  c_a.block<3, 3>(0, 3) = skew(a1);
  c_a.block<3, 3>(3, 0) = skew(a1);
  c_a.block<3, 3>(3, 3) = skew(a2);
  return c_a;
}

Mat6 Plant::coriolis(const Vec6& nu) const { return coriolis_rigid(nu) + coriolis_added(nu); }

// C(ν)ν without the 6×6 matrices. C_RB and C_A (and their sum) are [0, B; B, E] with B and E in
// skew form, so only the six off-diagonal entries of each block are not zero. The entries are the
// matrices' own sums, and each row adds its products in column order as the matrix product did,
// leaving out the products with the zeros (they added ±0): the result is the matrix product's to
// the bit (the trajectories of every scenario and a campaign's results came out byte for byte).
namespace {
struct SkewBlocks {
  double b01, b02, b10, b12, b20, b21;  // B's off-diagonal entries
  double e01, e02, e10, e12, e20, e21;  // E's
};

Vec6 skew_blocks_times(const SkewBlocks& c, const Vec6& v) {
  Vec6 y;
  y(0) = c.b01 * v(4) + c.b02 * v(5);
  y(1) = c.b10 * v(3) + c.b12 * v(5);
  y(2) = c.b20 * v(3) + c.b21 * v(4);
  y(3) = c.b01 * v(1) + c.b02 * v(2) + c.e01 * v(4) + c.e02 * v(5);
  y(4) = c.b10 * v(0) + c.b12 * v(2) + c.e10 * v(3) + c.e12 * v(5);
  y(5) = c.b20 * v(0) + c.b21 * v(1) + c.e20 * v(3) + c.e21 * v(4);
  return y;
}
}  // namespace

// With S(a) = [0, −a2, a1; a2, 0, −a0; −a1, a0, 0]: C_RB has B = −m S(ν1), E = −S(I ν2).
Vec6 Plant::coriolis_rigid_times(const Vec6& nu) const {
  const double m = p_.m;
  const double iv[3] = {p_.I_x * nu(3), p_.I_y * nu(4), p_.I_z * nu(5)};
  return skew_blocks_times({-m * -nu(2), -m * nu(1), -m * nu(2), -m * -nu(0), -m * -nu(1), -m * nu(0),  //
                            iv[2], -iv[1], -iv[2], iv[0], iv[1], -iv[0]},
                           nu);
}

// C_A has B = S(A1), E = S(A2).
Vec6 Plant::coriolis_added_times(const Vec6& nu) const {
  const double a1[3] = {p_.X_udot * nu(0), p_.Y_vdot * nu(1), p_.Z_wdot * nu(2)};
  const double a2[3] = {p_.K_pdot * nu(3), p_.M_qdot * nu(4), p_.N_rdot * nu(5)};
  return skew_blocks_times({-a1[2], a1[1], a1[2], -a1[0], -a1[1], a1[0],  //
                            -a2[2], a2[1], a2[2], -a2[0], -a2[1], a2[0]},
                           nu);
}

// C = C_RB + C_A, entry by entry, then the product.
Vec6 Plant::coriolis_times(const Vec6& nu) const {
  const double m = p_.m;
  const double a1[3] = {p_.X_udot * nu(0), p_.Y_vdot * nu(1), p_.Z_wdot * nu(2)};
  const double a2[3] = {p_.K_pdot * nu(3), p_.M_qdot * nu(4), p_.N_rdot * nu(5)};
  const double iv[3] = {p_.I_x * nu(3), p_.I_y * nu(4), p_.I_z * nu(5)};
  return skew_blocks_times({-m * -nu(2) + -a1[2], -m * nu(1) + a1[1], -m * nu(2) + a1[2], -m * -nu(0) + -a1[0],
                            -m * -nu(1) + -a1[1], -m * nu(0) + a1[0],  //
                            iv[2] + -a2[2], -iv[1] + a2[1], -iv[2] + a2[2], iv[0] + -a2[0], iv[1] + -a2[1],
                            -iv[0] + a2[0]},
                           nu);
}

Plant::Trig Plant::trig_of(const Vec6& eta) {
  return {{std::sin(eta(3)), std::cos(eta(3))},
          {std::sin(eta(4)), std::cos(eta(4))},
          {std::sin(eta(5)), std::cos(eta(5))},
          std::tan(eta(4))};
}

Vec6 Plant::restoring(const Vec6& eta) const { return restoring(trig_of(eta)); }

Vec6 Plant::restoring(const Trig& t) const {
  const double cf = t.phi.c, sf = t.phi.s;
  const double ct = t.theta.c, st = t.theta.s;
  const double BmW = p_.B - p_.W;
  Vec6 g;
  g << BmW * st, -BmW * ct * sf, -BmW * ct * cf, p_.z_B * p_.B * ct * sf, p_.z_B * p_.B * st, 0.0;
  return g;
}

void Plant::split(const Vec12& x, Vec6& eta, Vec6& nu) const {
  eta = x.head<6>();
  nu = x.tail<6>();
  if (hold_yaw_) {
    eta(5) = 0.0;
    nu(5) = 0.0;
  }
}

Vec12 Plant::assemble(const Eigen::Matrix3d& R, const Trig& t, const Vec6& nu, const Vec6& nu_dot) const {
  Vec12 dx;
  dx.head<3>() = R * nu.head<3>();
  dx.segment<3>(3) = euler_rate_matrix(t.phi, t.theta.c, t.ttheta) * nu.tail<3>();
  dx.tail<6>() = nu_dot;
  if (hold_yaw_) {
    dx(5) = 0.0;
    dx(11) = 0.0;
  }
  return dx;
}

Vec12 Plant::derivative(const Vec12& x, const Vec6& tau) const {
  Vec6 eta, nu;
  split(x, eta, nu);
  const Trig t = trig_of(eta);
  // M and D are diagonal: their products are the diagonals' (the same values as the 6×6 products).
  const Vec6 nu_dot =
      mass_inv_diag_.cwiseProduct(tau - coriolis_times(nu) - damping_diag_.cwiseProduct(nu) - restoring(t));
  return assemble(rotation_body_to_earth(t.phi, t.theta, t.psi), t, nu, nu_dot);
}

Vec12 Plant::derivative(const Vec12& x, const Vec6& tau, const WaterMotion& water) const {
  if (water.still()) return derivative(x, tau);  // bit for bit the still-water runs
  Vec6 eta, nu;
  split(x, eta, nu);
  const Trig t = trig_of(eta);
  const Eigen::Matrix3d R = rotation_body_to_earth(t.phi, t.theta, t.psi);
  const Eigen::Vector3d omega = nu.tail<3>();
  const Eigen::Vector3d vc_body = R.transpose() * water.velocity;
  Vec6 nu_c = Vec6::Zero(), nu_c_dot = Vec6::Zero();
  nu_c.head<3>() = vc_body;
  // d/dt (Rᵀ v_c) = −S(ω) Rᵀ v_c + Rᵀ v̇_c, since Ṙ = R S(ω).
  nu_c_dot.head<3>() = -skew(omega) * vc_body + R.transpose() * water.acceleration;
  const Vec6 nu_r = nu - nu_c;
  Vec6 added_mass = Vec6::Zero();  // M_A: the diagonal of −(X_u̇, Y_v̇, Z_ẇ, K_ṗ, M_q̇, N_ṙ)
  added_mass << -p_.X_udot, -p_.Y_vdot, -p_.Z_wdot, -p_.K_pdot, -p_.M_qdot, -p_.N_rdot;
  // (M_RB + M_A) ν̇ = τ − C_RB(ν)ν − C_A(ν_r)ν_r − D ν_r − g(η) + M_A ν̇_c
  const Vec6 nu_dot =
      mass_inv_diag_.cwiseProduct(tau - coriolis_rigid_times(nu) - coriolis_added_times(nu_r) -
                                  damping_diag_.cwiseProduct(nu_r) - restoring(t) + added_mass.cwiseProduct(nu_c_dot));
  return assemble(R, t, nu, nu_dot);
}

Vec6 wrench_to_tau(const Wrench<double>& U) {
  Vec6 tau;
  tau << 0.0, 0.0, U.U1, U.U2, U.U3, 0.0;
  return tau;
}

double kinetic_energy(const Plant& plant, const Vec12& x) {
  const Vec6 nu = x.tail<6>();
  return 0.5 * nu.dot(plant.mass_matrix() * nu);
}

}  // namespace quv::sim
