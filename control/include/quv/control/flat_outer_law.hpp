#pragma once
// An outer law beyond the paper's (docs/outer_law.md): the attitude comes from the lateral force
// balance of the vehicle instead of from the direction of the desired velocity.
//
// The vehicle pushes only along its thrust axis; what bends its path is the water's drag on the
// sideslip (u, v) and, in sway, the added-mass (Munk) force of a roll rate. So to follow an
// acceleration a_r the thrust axis must be tilted off the velocity by just the sideslip whose drag
// gives a_r's part across the axis. The paper's law points the axis along the desired velocity and
// lets a position error build until its feedback tilts the axis: that error is its steady error.
// Here, with V the velocity over ground, ĉ the estimated current and N_x, N_y the rest of the surge
// and sway rows of eq. (15) (their Coriolis terms) at the reference's turn rate,
//   a_r = a_d − k_vel (V − v_d) − k_pos (p − p_d),
//   e1(θ)·(M_x a_r − X_u (V − ĉ)) = N_x,  e2(φ, θ)·(M_y a_r − Y_v (V − ĉ)) = N_y,
// two equations in (θ_c, φ_c) solved in closed form (e1 depends on θ only). The attitude then
// tracks (φ_c, θ_c) with the paper's gains k2, k3 and the reference's Euler rates as feed-forward,
// and α_w is the paper's. With the attitude on its command, the position error across the axis
// obeys ë = −k_vel ė − k_pos e + d (c − ĉ), d = −X_u/M_x or −Y_v/M_y, with c the current and ĉ
// its estimate by a disturbance observer on the same rows (update_current_estimate), which
// converges on its own, whatever e does. The balance takes the vehicle as neutrally buoyant across
// the axis (the model's B − W is not trusted there; docs/outer_law.md says why).
#include "quv/control/attitude_trig.hpp"
#include "quv/control/outer_law.hpp"
#include "quv/control/reference.hpp"
#include "quv/control/scalar_math.hpp"
#include "quv/control/state.hpp"
#include "quv/control/vehicle_params.hpp"

namespace quv {

/// Which outer law gives the virtual controls. The paper's stays the default.
enum class OuterLawKind : unsigned char { Paper = 0, Flatness = 1 };

/// Every law, the paper's first (quv-sim outer-laws lists them in this order).
inline constexpr OuterLawKind kOuterLaws[] = {OuterLawKind::Paper, OuterLawKind::Flatness};

constexpr const char* outer_law_name(OuterLawKind k) {
  return k == OuterLawKind::Flatness ? "flatness" : "paper";
}

template <class T> struct FlatnessGains {
  T k_pos;        // position-error gain, 1/s² (the lateral loop's ω_n²)
  T k_vel;        // velocity-error gain, 1/s (its 2 ζ ω_n)
  T observer_rate;  // ω of the current observer (both poles at −ω), rad/s; 0 switches it off
  // The estimated force across the axis (body x, y) is held within the drag of this current…
  T max_current;       // m/s (and so is each earth component of the current estimate)
  // …and moves at most as fast as that of a current changing at this rate: the start's transients
  // are no disturbance, and one that swings the commanded attitude must do so gently. m/s².
  T max_current_rate;
  T max_offset;   // the command within this of the feed-forward attitude, rad: large errors
                  // saturate here
  T max_tilt;     // |θ_c|, |φ_c| at most this, rad (and at most the reference's limit): a margin
                  // below the 1.5 rad at which the controller rejects the navigation state, which a
                  // command at 1.4 rad overshoots in a strong current on the aggressive curve
  T error_tau;    // time constant of the low-pass on the position error fed back, s; 0: none
  T max_axis_correction;  // |k1 ζ^B| in α_w at most this off the hover, m/s

  template <class U> constexpr FlatnessGains<U> cast() const {
    return {U(k_pos),      U(k_vel),    U(observer_rate), U(max_current),          U(max_current_rate),
            U(max_offset), U(max_tilt), U(error_tau),     U(max_axis_correction)};
  }
};

/// What the flatness law carries from step to step: the current observer's (update_current_estimate)
/// and the command after its low-pass (smooth_attitude).
template <class T> struct FlatnessState {
  T nu_hat[2];   // the observer's u, v, m/s
  T force[2];    // its force across the axis the rows lack, body x and y, N
  T current[3];  // that force read as a horizontal current, earth frame, m/s (ζ: 0)
  T theta_smooth, phi_smooth;
  bool smooth_primed;
  bool observer_primed;  // nu_hat has been seeded from a measurement (update_current_estimate)
  T error[3];            // the position error after its low-pass (filter_position_error), m
  bool error_primed;
};

/// The commanded attitude, rad, and whether the offset limit cut it. Not `solved`: hover, or a
/// force too small to give a direction; the reference's attitude stands.
template <class T> struct FlatAngles {
  T theta, phi;
  bool limited, solved;
};

/// The attitude the law asks for, as a DesiredMotion (w_d, flags and Euler rates the reference's),
/// and whether the offset limit cut it.
template <class T> struct FlatCommand {
  DesiredMotion<T> motion;
  bool limited;
};

namespace flat_detail {
/// asin(x) for |x| < 1 through atan2 and sqrt, which every scalar of sm:: has.
template <class T> T asin_small(T x) { return sm::atan2(x, sm::sqrt(T(1) - x * x)); }
// The lateral terms are a small correction: their sideslip stays below 30° of the force vector.
template <class T> T sideslip_ratio(T n, T r) { return sm::clamp(n / r, T(-0.5), T(0.5)); }
}  // namespace flat_detail

/// Earth-frame velocity over ground, J1(φ, θ, 0) (u, v, w).
template <class T> void earth_velocity(T u, T vv, T w, const VehicleTrig<T>& v, T (&V)[3]) {
  V[0] = v.ctheta * u + v.sphi * v.stheta * vv + v.cphi * v.stheta * w;
  V[1] = v.cphi * vv - v.sphi * w;
  V[2] = -v.stheta * u + v.ctheta * v.sphi * vv + v.ctheta * v.cphi * w;
}
template <class T> void earth_velocity(const NavState<T>& x, const VehicleTrig<T>& v, T (&V)[3]) {
  earth_velocity(x.u, x.v, x.w, v, V);
}

namespace flat_detail {
/// The surge and sway rows' masses and drags, and the rest of those rows (N_x, N_y).
template <class T> struct LateralRows {
  T Mx, My, X_u, Y_v, Nx, Ny;
};

/// The (θ, φ) for which e1(θ)·(M_x a − X_u w) = N_x and e2(φ, θ)·(M_y a − Y_v w) = N_y, with a the
/// wanted acceleration and w the velocity through the water, earth frame. Each equation has two
/// roots π apart: the one whose thrust axis is nearer the hint's. False when a force is too small
/// to give a direction.
template <class T>
bool solve_attitude(const LateralRows<T>& r, const T (&a)[3], const T (&w)[3], T s_hint_theta, T c_hint_theta,
                    T s_hint_phi, T c_hint_phi, T& theta, T& phi) {
  T A[3], B[3];
  for (int i = 0; i < 3; ++i) {
    A[i] = r.Mx * a[i] - r.X_u * w[i];
    B[i] = r.My * a[i] - r.Y_v * w[i];
  }
  const T sA = A[0] * s_hint_theta + A[2] * c_hint_theta < T(0) ? T(-1) : T(1);
  const T rA = sm::sqrt(A[0] * A[0] + A[2] * A[2]);
  if (!(rA > T(1e-6))) return false;
  theta = sm::atan2(sA * A[0], sA * A[2]) - asin_small(sideslip_ratio(sA * r.Nx, rA));
  // e2(φ, θ)·B = sφ ρ + cφ B_η with ρ = sθ B_ξ + cθ B_ζ.
  const sm::SinCos<T> t = sm::sincos(theta);
  const T rho_raw = t.s * B[0] + t.c * B[2];
  const T sB = rho_raw * c_hint_phi - B[1] * s_hint_phi < T(0) ? T(-1) : T(1);
  const T rho = sB * rho_raw, Beta = sB * B[1];
  const T rB = sm::sqrt(rho * rho + Beta * Beta);
  if (!(rB > T(1e-6))) return false;
  phi = asin_small(sideslip_ratio(sB * r.Ny, rB)) - sm::atan2(Beta, rho);
  return true;
}

/// x clamped to centre ± half_width; `cut` is set when that changed it.
template <class T> T clamp_around(T x, T centre, T half_width, bool& cut) {
  const T y = sm::clamp(x, centre - half_width, centre + half_width);
  if (y != x) cut = true;
  return y;
}
}  // namespace flat_detail

/// The commanded attitude of the header's balance, in two solves: the feed-forward attitude f that
/// flies the reference (a_d, v_d) in the estimated current, then the command with the feedback,
/// held within f ± max_offset (so that large errors saturate, while a strong current may still tilt
/// the axis as far as it must) and within ±max_tilt. Hover (the depth steps between their moves)
/// and a force too small to give a direction keep the reference's attitude.
// flat_attitude_angles, flat_virtual_control and update_current_estimate are kept out of line:
// inlined into TrackingController::step they cost the paper's law, the default, which never calls
// them, 53 instructions a step on the Cortex-M4F (register spills); out of line, 19.
template <class T>
[[gnu::noinline]] FlatAngles<T> flat_attitude_angles(const VehicleParams<T>& vp, const NavState<T>& x, const VehicleTrig<T>& vt,
                                   const TrajectoryPoint<T>& ref, const DesiredMotion<T>& d,
                                   const FlatnessState<T>& s, const FlatnessGains<T>& g, T reference_max_tilt) {
  FlatAngles<T> out{d.theta_d, d.phi_d, false, false};
  const T max_tilt = g.max_tilt < reference_max_tilt ? g.max_tilt : reference_max_tilt;
  if (d.flags & kRefHover) return out;
  // The rest of the surge and sway rows at the reference's turn rate: feed-forward only, so that
  // the command does not feed back the inner loop's rate transients (docs/outer_law.md).
  flat_detail::LateralRows<T> rows;
  rows.Mx = vp.m - vp.X_udot;
  rows.My = vp.m - vp.Y_vdot;
  rows.X_u = vp.X_u;
  rows.Y_v = vp.Y_v;
  const T Mz = vp.m - vp.Z_wdot;
  // The sideslip the law reads: the observer's (û, v̂) once it runs, not the measured (u, v). The
  // observer follows the model's rows and corrects toward the measurement with its own bandwidth
  // (2ω), so navigation noise and the inner loop's period-two ripple reach the command through a
  // filter of about 2ω = 3 rad/s, while the rows' own motion passes without lag. The gain from a
  // velocity error across the axis to the pitch command is |M_x k_vel + X_u| / |A| with
  // |A| ≈ |X_u| |V| ≈ 5 N, about 4 rad per m/s on the paper's curves: 1 cm/s of noise read raw is
  // 0.04 rad of command (docs/outer_law.md, "Noise").
  const bool filtered = g.observer_rate > T(0) && s.observer_primed;
  const T u_s = filtered ? s.nu_hat[0] : x.u, v_s = filtered ? s.nu_hat[1] : x.v;
  const T q_ff = d.theta_d_dot / vt.cphi;
  const T p_ff = d.phi_d_dot - q_ff * vt.sphi * vt.ttheta;
  const T wx = d.phi_d_dot, wy = q_ff * vt.cphi * vt.cphi, wz = -q_ff * vt.sphi * vt.cphi;
  rows.Nx = rows.Mx * (wy * x.w - wz * v_s) - Mz * q_ff * x.w;
  rows.Ny = rows.My * (wz * u_s - wx * x.w) + Mz * p_ff * x.w;

  T V[3];
  earth_velocity(u_s, v_s, x.w, vt, V);
  // The position error after its low-pass once filter_position_error has run, else the raw one.
  T e[3] = {x.xi - ref.pos[0], x.eta - ref.pos[1], x.zeta - ref.pos[2]};
  if (s.error_primed)
    for (int i = 0; i < 3; ++i) e[i] = s.error[i];
  T a_ff[3], w_ff[3], a_r[3], w[3];
  for (int i = 0; i < 3; ++i) {
    a_ff[i] = ref.acc[i];
    w_ff[i] = ref.vel[i] - s.current[i];
    a_r[i] = ref.acc[i] - g.k_vel * (V[i] - ref.vel[i]) - g.k_pos * e[i];
    w[i] = V[i] - s.current[i];
  }
  T theta_f, phi_f;
  if (!flat_detail::solve_attitude(rows, a_ff, w_ff, d.stheta_d, d.ctheta_d, d.sphi_d, d.cphi_d, theta_f, phi_f))
    return out;
  bool tilt_cut = false;
  theta_f = flat_detail::clamp_around(theta_f, T(0), max_tilt, tilt_cut);
  phi_f = flat_detail::clamp_around(phi_f, T(0), max_tilt, tilt_cut);
  const sm::SinCos<T> tf = sm::sincos(theta_f), ff = sm::sincos(phi_f);
  T theta_c, phi_c;
  if (!flat_detail::solve_attitude(rows, a_r, w, tf.s, tf.c, ff.s, ff.c, theta_c, phi_c)) {
    theta_c = theta_f;
    phi_c = phi_f;
  }
  theta_c = flat_detail::clamp_around(theta_c, theta_f, g.max_offset, out.limited);
  phi_c = flat_detail::clamp_around(phi_c, phi_f, g.max_offset, out.limited);
  out.theta = flat_detail::clamp_around(theta_c, T(0), max_tilt, out.limited);
  out.phi = flat_detail::clamp_around(phi_c, T(0), max_tilt, out.limited);
  out.solved = true;
  return out;
}

/// The reference's motion with the attitude (θ_c, φ_c) in place of its own.
template <class T> DesiredMotion<T> flat_motion(const DesiredMotion<T>& d, T theta_c, T phi_c) {
  const sm::SinCos<T> tc = sm::sincos(theta_c), fc = sm::sincos(phi_c);
  DesiredMotion<T> m = d;
  m.theta_d = theta_c;
  m.phi_d = phi_c;
  m.stheta_d = tc.s;
  m.ctheta_d = tc.c;
  m.ttheta_d = tc.s / tc.c;
  m.sphi_d = fc.s;
  m.cphi_d = fc.c;
  // The reference's Euler rates stay the feed-forward; the body rates are those of the command.
  m.q_d = m.theta_d_dot / m.cphi_d;
  m.p_d = m.phi_d_dot - m.q_d * m.sphi_d * m.ttheta_d;
  return m;
}

/// flat_attitude_angles as a DesiredMotion, unsmoothed.
template <class T>
FlatCommand<T> flat_attitude_command(const VehicleParams<T>& vp, const NavState<T>& x, const VehicleTrig<T>& vt,
                                     const TrajectoryPoint<T>& ref, const DesiredMotion<T>& d,
                                     const FlatnessState<T>& s, const FlatnessGains<T>& g, T max_tilt) {
  const FlatAngles<T> a = flat_attitude_angles(vp, x, vt, ref, d, s, g, max_tilt);
  return {a.solved ? flat_motion(d, a.theta, a.phi) : d, a.limited};
}

/// A first-order low-pass on the command (gain 1 − exp(−dt/τ), the α̇ filter's). The command reads
/// the measured velocity, which carries the inner loop's period-two limit cycle; passed on, that
/// ripple feeds the pitch channel's own cycle (mean |ΔU3| +17 % on the aggressive curve without
/// it). τ = 0.05 s is nothing to the lateral loop (0.3 rad/s). The first call passes the command.
template <class T> void smooth_attitude(FlatnessState<T>& s, T& theta, T& phi, T gain) {
  if (!s.smooth_primed) {
    s.theta_smooth = theta;
    s.phi_smooth = phi;
    s.smooth_primed = true;
  }
  s.theta_smooth += gain * (theta - s.theta_smooth);
  s.phi_smooth += gain * (phi - s.phi_smooth);
  theta = s.theta_smooth;
  phi = s.phi_smooth;
}

/// The position error the law feeds back, through a first-order low-pass of time constant
/// g.error_tau (gain 1 − exp(−dt/τ)); τ = 0 passes it. The navigation's position noise, and the
/// per-sample steps of its wandering bias, reach the command through k_pos M_x / |A|, about
/// 1.2 rad per metre on the paper's curves (the pitch-plane drag is weak: |X_u| |V| ≈ 5 N): ten times
/// the paper law's w_d / k3. τ = 0.3 s is a pole at 3.3 rad/s, twelve times the lateral loop's
/// 0.28 rad/s: 5° of phase there. The first call passes the error.
template <class T>
[[gnu::noinline]] void filter_position_error(FlatnessState<T>& s, const NavState<T>& x, const TrajectoryPoint<T>& ref, T dt_s,
                           const FlatnessGains<T>& g) {
  const T e[3] = {x.xi - ref.pos[0], x.eta - ref.pos[1], x.zeta - ref.pos[2]};
  const T gain = g.error_tau > T(0) && s.error_primed ? T(1) - sm::exp(-dt_s / g.error_tau) : T(1);
  for (int i = 0; i < 3; ++i) s.error[i] += gain * (e[i] - s.error[i]);
  s.error_primed = true;
}

/// The virtual controls for a commanded attitude c: φ̇ = φ̇_d − k2 sin(φ − φ_c),
/// θ̇ = θ̇_d − k3 sin(θ − θ_c) through eq. (5), and α_w = n·v_d − sat(k1 ζ^B), the paper's with
/// its position term held within ±max_axis_correction (m/s) except in hover.
/// `e` holds the position error in the body frame and the attitude error to the command.
template <class T>
[[gnu::noinline]] VirtualControl<T> flat_virtual_control(const NavState<T>& x, const VehicleTrig<T>& v, const TrajectoryPoint<T>& ref,
                                       const DesiredMotion<T>& c, const ErrorTrig<T>& et, const TrackingError<T>& e,
                                       const OuterGains<T>& g, T max_axis_correction) {
  const T n_dot_vd = v.cphi * v.stheta * ref.vel[0] - v.sphi * ref.vel[1] + v.cphi * v.ctheta * ref.vel[2];
  VirtualControl<T> a;
  // Off the hover, the position term is held within ±max_axis_correction (docs/outer_law.md,
  // "The along-axis correction"): leaning into a cross-current, the axis takes up part of the
  // lateral error, and k1 = 4 /s closing it along the axis at up to 2.75 m/s swung the vehicle
  // through the water (w from −1 to +1.5 m/s, thrust reversing every few seconds).
  const T lim = (c.flags & kRefHover) ? g.max_travel_speed : max_axis_correction;
  a.alpha_w = sm::clamp(n_dot_vd - sm::clamp(g.k1 * e.zeta_b, -lim, lim), -g.max_travel_speed, g.max_travel_speed);
  a.alpha_p = c.phi_d_dot - x.q * v.sphi * v.ttheta - g.k2 * et.sphi_e;
  a.alpha_q = (c.theta_d_dot - g.k3 * et.stheta_e) / v.cphi;
  return a;
}

/// The current estimate: a disturbance observer on the surge and sway rows of eq. (15),
///   M_x u̇ = X_u u − M_z q w + F_x,  M_y v̇ = Y_v v + M_z p w + F_y,
/// with F what those rows lack, body frame. û, v̂ integrate the rows plus 2ω (ν − ν̂) and F̂
/// integrates ω² M (ν − ν̂): with a constant F the error e = ν − ν̂ obeys ë + 2ω ė + ω² e = 0, both
/// poles at −ω. F̂ is then read as the drag of a horizontal current c, F = D J1ᵀ (c_ξ, c_η, 0) with
/// D = −diag(X_u, Y_v): two equations, two unknowns. The rows leave out the model's restoring force,
/// and the balance assumes none across the axis: the drag can give only a few newtons there at
/// these speeds, and the model's 2 % of weight (6 N) taken on trust tilts the axis over (the heave
/// row, where the inner loop's integral takes the weight error, does not enter). The heave row is
/// left out of the observer too: the nav delay and the motors' lag make its thrust term wrong by
/// far more than a current's drag. ω = 0 switches the observer off.
template <class T>
[[gnu::noinline]] void update_current_estimate(FlatnessState<T>& s, const VehicleParams<T>& vp, const NavState<T>& x,
                             const VehicleTrig<T>& vt, T dt_s, const FlatnessGains<T>& g) {
  if (!(g.observer_rate > T(0))) return;
  const T Mx = vp.m - vp.X_udot, My = vp.m - vp.Y_vdot, Mz = vp.m - vp.Z_wdot;
  const T accel[2] = {(vp.X_u * x.u - Mz * x.q * x.w + s.force[0]) / Mx,
                      (vp.Y_v * x.v + Mz * x.p * x.w + s.force[1]) / My};
  const T nu[2] = {x.u, x.v};
  if (!s.observer_primed) {  // the first measurement seeds the estimate: no kick at the start
    s.nu_hat[0] = nu[0];
    s.nu_hat[1] = nu[1];
    s.observer_primed = true;
  }
  const T M[2] = {Mx, My};
  const T D[2] = {-vp.X_u, -vp.Y_v};
  const T w = g.observer_rate;
  for (int i = 0; i < 2; ++i) {
    const T e = nu[i] - s.nu_hat[i];
    s.nu_hat[i] += dt_s * (accel[i] + T(2) * w * e);
    // The limits are given as a current: the force its drag makes across each axis.
    const T f_max = D[i] * g.max_current, f_step = D[i] * g.max_current_rate * dt_s;
    s.force[i] = sm::clamp(s.force[i] + sm::clamp(dt_s * w * w * M[i] * e, -f_step, f_step), -f_max, f_max);
  }
  // J1ᵀ (c_ξ, c_η, 0) = (cθ c_ξ, sφ sθ c_ξ + cφ c_η, ·).
  const T c_xi = s.force[0] / (D[0] * vt.ctheta);
  const T c_eta = (s.force[1] / D[1] - vt.sphi * vt.stheta * c_xi) / vt.cphi;
  s.current[0] = sm::clamp(c_xi, -g.max_current, g.max_current);
  s.current[1] = sm::clamp(c_eta, -g.max_current, g.max_current);
  s.current[2] = T(0);
}

}  // namespace quv
