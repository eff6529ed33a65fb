#pragma once
// One control step: reference (16) -> tracking errors (18) -> virtual controls (24, or the
// flatness law of docs/outer_law.md) -> filtered α̇ -> inner loop (NITSMC or BSC) -> model
// inversion (28) -> per-channel output limit with anti-windup. No heap, no exceptions, no I/O:
// the same source builds for the host and the MCU.
#include <cstdint>

#include "quv/control/derivative_filter.hpp"
#include "quv/control/flat_outer_law.hpp"
#include "quv/control/inner_loop.hpp"
#include "quv/control/outer_law.hpp"
#include "quv/control/reference.hpp"
#include "quv/control/scalar_math.hpp"
#include "quv/control/state.hpp"
#include "quv/control/vehicle_model.hpp"
#include "quv/control/vehicle_params.hpp"

namespace quv {

enum ControlFlag : unsigned {
  // bits 0..3 are the ReferenceFlag bits of the desired motion
  kCtrlInvalidState = 1u << 8,   // NaN/Inf or |φ|, |θ| beyond the limit in the navigation state
  kCtrlInvalidStep = 1u << 9,    // dt not finite and positive
  kCtrlLimitedU1 = 1u << 10,     // an output limit cut the demand (anti-windup active)
  kCtrlLimitedU2 = 1u << 11,
  kCtrlLimitedU3 = 1u << 12,
  kCtrlNonFiniteOutput = 1u << 13,  // the law produced NaN/Inf (should never happen): zero output
  // A fixed-point saturation fed the demand or the state this step moved (never in floating point,
  // where an overflow is an infinity and rejects the step). Applied as computed, and counted.
  kCtrlSaturated = 1u << 14,
};

/// Flags under which the output is a zero wrench and no internal state moved.
inline constexpr unsigned kCtrlRejected =
    kCtrlInvalidState | kCtrlInvalidStep | kCtrlNonFiniteOutput | kRefTiltLimit | kRefNonFinite;

template <class T> struct ControllerConfig {
  VehicleParams<T> model;  // the controller's own copy of the vehicle
  OuterGains<T> outer;
  ReferenceLimits<T> reference;
  T filter_tau_s;          // time constant of the α̇ filter
  Wrench<T> output_limit;  // |U_i| limit per channel; +inf for none
  T max_attitude;          // |φ|, |θ| of the navigation state beyond this are rejected, rad
  // Last, so that a configuration written without them is the paper's law (zero is Paper).
  OuterLawKind outer_law;
  FlatnessGains<T> flatness;  // used by OuterLawKind::Flatness only

  template <class U> constexpr ControllerConfig<U> cast() const {
    return {model.template cast<U>(),
            {U(outer.k1), U(outer.k2), U(outer.k3), sm::limit_cast<U>(outer.max_travel_speed)},
            {U(reference.min_planar_speed), U(reference.max_tilt)},
            U(filter_tau_s),
            {sm::limit_cast<U>(output_limit.U1), sm::limit_cast<U>(output_limit.U2),
             sm::limit_cast<U>(output_limit.U3)},
            U(max_attitude),
            outer_law,
            flatness.template cast<U>()};
  }
};

template <class T> struct ControlOutput {
  Wrench<T> U;         // what to apply (after the limit)
  Wrench<T> U_demand;  // what the law asked for
  DesiredMotion<T> desired;
  TrackingError<T> error;
  VirtualControl<T> alpha;
  T alpha_dot[3];
  unsigned flags;
  bool ok() const { return (flags & kCtrlRejected) == 0; }
};

template <class T> bool nav_state_valid(const NavState<T>& x, T max_attitude) {
  const T v[10] = {x.xi, x.eta, x.zeta, x.phi, x.theta, x.u, x.v, x.w, x.p, x.q};
  for (T c : v)
    if (!sm::isfinite(c)) return false;
  return sm::abs(x.phi) < max_attitude && sm::abs(x.theta) < max_attitude;
}

template <class T, class InnerLoop> class TrackingController {
 public:
  TrackingController(const ControllerConfig<T>& cfg, const typename InnerLoop::Gains& gains)
      : cfg_(cfg), inner_(gains) {}

  ControlOutput<T> step(const NavState<T>& x, const TrajectoryPoint<T>& ref, T dt_s) {
    // Not zeroed up front (a call to memset on every step): an accepted step sets every field, a
    // rejection zeroes what the step had not computed. One named result on every return, so
    // nothing is copied on the way out.
    ControlOutput<T> out;
    last_step_accepted_ = false;
    if (!(dt_s > T(0)) || !sm::isfinite(dt_s)) {
      reject_before_reference(out, kCtrlInvalidStep);
      return out;
    }
    if (!nav_state_valid(x, cfg_.max_attitude)) {
      reject_before_reference(out, kCtrlInvalidState);
      return out;
    }
    out.desired = desired_motion(ref, cfg_.reference);
    out.flags = out.desired.flags;
    if (!out.desired.usable()) {
      reject_after_reference(out, out.flags);
      return out;
    }

    // From here the step changes the inner loop's state and the filters, and puts back what it
    // saved if it fails, so a rejected sample leaves no trace in the controller. Only the state is
    // saved: the inner loop's gains and plans are read-only.
    const typename InnerLoop::State saved_state = inner_.state();
    const DerivativeFilter<T> saved_filter[3] = {filter_[0], filter_[1], filter_[2]};
    if (pending_valid_) inner_.integrate(pending_e2_, pending_dt_s_, pending_windup().side);
    // The attitude's trig once for the whole step (attitude_trig.hpp).
    const VehicleTrig<T> vt = vehicle_trig(x.phi, x.theta);
    ErrorTrig<T> et;
    const FilterGain<T>& filter_gain = filter_gain_for(dt_s);
    const bool flat_law = cfg_.outer_law == OuterLawKind::Flatness;
    if (flat_law) {
      et = flatness_outer_law(x, vt, ref, dt_s, filter_gain.fraction, out);
    } else {
      out.error = tracking_error(x, vt, ref, out.desired);
      et = error_trig(vt, out.desired);
      out.alpha = virtual_control(x, vt, out.desired, et, out.error, cfg_.outer);
    }

    InnerLoopInput<T> in;  // every field is set below
    const T alpha[3] = {out.alpha.alpha_w, out.alpha.alpha_p, out.alpha.alpha_q};
    const T rate[3] = {x.w, x.p, x.q};
    for (int i = 0; i < 3; ++i) {
      in.e2[i] = rate[i] - alpha[i];
      in.alpha_dot[i] = out.alpha_dot[i] = filter_[i].update_with_gain(alpha[i], filter_gain);
    }
    in.error = out.error;
    in.error_trig = et;
    in.cphi = vt.cphi;

    out.U_demand = wrench_for_accel(cfg_.model, x, vt, inner_.accel_command(in));
    if (!sm::isfinite(out.U_demand.U1) || !sm::isfinite(out.U_demand.U2) || !sm::isfinite(out.U_demand.U3)) {
      inner_.restore(saved_state);
      for (int i = 0; i < 3; ++i) filter_[i] = saved_filter[i];
      reject(out, out.flags | kCtrlNonFiniteOutput);
      return out;
    }
    out.U = {limit(out.U_demand.U1, cfg_.output_limit.U1), limit(out.U_demand.U2, cfg_.output_limit.U2),
             limit(out.U_demand.U3, cfg_.output_limit.U3)};
    if (out.U.U1 != out.U_demand.U1) out.flags |= kCtrlLimitedU1;
    if (out.U.U2 != out.U_demand.U2) out.flags |= kCtrlLimitedU2;
    if (out.U.U3 != out.U_demand.U3) out.flags |= kCtrlLimitedU3;

    if (flat_law) {
      flat_ = flat_next_;
      update_current_estimate(flat_, cfg_.model, x, vt, dt_s, cfg_.flatness);
    }
    for (int i = 0; i < 3; ++i) pending_e2_[i] = in.e2[i];
    pending_dt_s_ = dt_s;
    pending_own_sides_ = {clamp_side(out.U_demand.U1, out.U.U1), clamp_side(out.U_demand.U2, out.U.U2),
                          clamp_side(out.U_demand.U3, out.U.U3)};
    pending_actuator_sides_ = SaturationSides{};
    pending_valid_ = true;
    last_step_accepted_ = true;
    if (took_saturation(out.U_demand)) {
      out.flags |= kCtrlSaturated;
      ++saturated_steps_;
    }
    return out;
  }

  /// Accepted steps a fixed-point saturation fed (kCtrlSaturated), since construction or reset().
  /// Always 0 in floating point.
  uint32_t saturated_steps() const { return saturated_steps_; }

  /// Where the actuators cut the last step's wrench (for example the thrust allocation's
  /// desaturation, AllocationResult::limited). The inner loop's anti-windup then stops integrating
  /// toward those sides, besides the sides of the controller's own output limit. Ignored after a
  /// rejected step: that step applied nothing of the controller's, and the pending integral belongs
  /// to the last accepted one.
  void report_saturation(const SaturationSides& actuators) {
    if (last_step_accepted_) pending_actuator_sides_ = actuators;
  }

  void reset() {
    inner_.reset();
    for (auto& f : filter_) f.reset();
    flat_ = FlatnessState<T>{};
    pending_valid_ = false;
    last_step_accepted_ = false;
    saturated_steps_ = 0;
  }

  /// A new configuration and gains, in place: the controller is then as one constructed with
  /// them (its state reset). In place rather than by assigning a new controller, which puts a
  /// second one on the stack (on the MCU, a parameter set over the bus).
  void configure(const ControllerConfig<T>& cfg, const typename InnerLoop::Gains& gains) {
    cfg_ = cfg;
    gain_dt_s_ = T(-1);  // τ may have changed
    inner_ = InnerLoop(gains);
    reset();
  }

  const InnerLoop& inner() const { return inner_; }
  /// The flatness law's state: its current estimate (zero under the paper's law).
  const FlatnessState<T>& flatness_state() const { return flat_; }
  const ControllerConfig<T>& config() const { return cfg_; }

 private:
  static T limit(T u, T lim) { return sm::clamp(u, -lim, lim); }

  // The α̇ filters' gain for this step's dt: an exp() and a division, formed again only when dt
  // changes (a periodic loop forms it once). A pure function of dt and τ, so the result is the same
  // bits either way.
  const FilterGain<T>& filter_gain_for(T dt_s) {
    if (!(dt_s == gain_dt_s_)) {
      gain_ = DerivativeFilter<T>::gain(dt_s, cfg_.filter_tau_s);
      gain_dt_s_ = dt_s;
    }
    return gain_;
  }

  // The flatness law's outer step (flat_outer_law.hpp): out.desired becomes the law's attitude
  // command, out.error and out.alpha follow from it; returns the errors' trig. The attitude to track
  // is the law's command, so the log and BSC's coupling terms see it. The law's state moves in a
  // copy, kept only if the step is accepted. Out of line: what it inlines must not shape the
  // paper's law, the default, which the MCU's instruction count measures.
  [[gnu::noinline]] ErrorTrig<T> flatness_outer_law(const NavState<T>& x, const VehicleTrig<T>& vt,
                                                     const TrajectoryPoint<T>& ref, T dt_s, T smoothing,
                                                     ControlOutput<T>& out) {
    flat_next_ = flat_;
    filter_position_error(flat_next_, x, ref, dt_s, cfg_.flatness);
    FlatAngles<T> c =
        flat_attitude_angles(cfg_.model, x, vt, ref, out.desired, flat_next_, cfg_.flatness, cfg_.reference.max_tilt);
    if (c.solved) {
      smooth_attitude(flat_next_, c.theta, c.phi, smoothing);
      out.desired = flat_motion(out.desired, c.theta, c.phi);
    } else {
      flat_next_.smooth_primed = false;
    }
    out.error = tracking_error(x, vt, ref, out.desired);
    const ErrorTrig<T> et = error_trig(vt, out.desired);
    out.alpha = flat_virtual_control(x, vt, ref, out.desired, et, out.error, cfg_.outer, cfg_.flatness.max_axis_correction);
    return et;
  }

  // Whether a saturation fed the demand or the state the step moved. The state then forgets its
  // flags, which are sticky: an integral saturated once would otherwise flag every later step. In
  // floating point every term is a constant false and this is no code at all.
  bool took_saturation(const Wrench<T>& demand) {
    bool fed = sm::saturated(demand.U1) || sm::saturated(demand.U2) || sm::saturated(demand.U3);
    if (inner_.take_saturation()) fed = true;
    for (DerivativeFilter<T>& f : filter_)
      if (f.take_saturation()) fed = true;
    if (take_flat_saturation(flat_)) fed = true;
    return fed;
  }
  static bool take_flat_saturation(FlatnessState<T>& s) {
    T* const values[] = {&s.nu_hat[0], &s.nu_hat[1], &s.force[0], &s.force[1], &s.current[0],
                         &s.current[1], &s.current[2], &s.theta_smooth, &s.phi_smooth};
    bool fed = false;
    for (T* v : values) {
      if (sm::saturated(*v)) fed = true;
      *v = sm::without_flags(*v);
    }
    return fed;
  }

  // A rejected step applies nothing: zero wrenches, the reason in the flags; what the step had
  // computed before it failed stays for the log, the rest is zero.
  static void reject(ControlOutput<T>& out, unsigned flags) {
    out.flags = flags;
    out.U = out.U_demand = {T(0), T(0), T(0)};
  }
  static void reject_after_reference(ControlOutput<T>& out, unsigned flags) {
    const DesiredMotion<T> desired = out.desired;
    out = ControlOutput<T>{};
    out.desired = desired;
    reject(out, flags);
  }
  static void reject_before_reference(ControlOutput<T>& out, unsigned flags) {
    out = ControlOutput<T>{};
    reject(out, flags);
  }

  // The integral of the previous step's error is taken at the start of the next one, so that a
  // saturation reported in between decides the anti-windup. The controller's own limit comes first:
  // the actuators only ever saw what it let through.
  struct Windup {
    int side[3];
  };
  static int side_of(int own, int actuator) { return own != 0 ? own : actuator; }
  Windup pending_windup() const {
    return {{side_of(pending_own_sides_.U1, pending_actuator_sides_.U1),
             side_of(pending_own_sides_.U2, pending_actuator_sides_.U2),
             side_of(pending_own_sides_.U3, pending_actuator_sides_.U3)}};
  }

  ControllerConfig<T> cfg_;
  InnerLoop inner_;
  DerivativeFilter<T> filter_[3];
  FlatnessState<T> flat_{};
  FlatnessState<T> flat_next_{};  // flat_ as the step being computed moves it (see step)
  T pending_e2_[3]{};
  T pending_dt_s_{0};
  SaturationSides pending_own_sides_{};
  SaturationSides pending_actuator_sides_{};
  bool pending_valid_{false};
  bool last_step_accepted_{false};
  uint32_t saturated_steps_{0};
  T gain_dt_s_{-1};  // the dt gain_ was formed for (-1: none yet; dt > 0 always)
  FilterGain<T> gain_{};
};

}  // namespace quv
