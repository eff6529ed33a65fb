#pragma once
// The law in one scalar, the vehicle in another: `quv-sim run --scalar double|float|fixed` flies
// TrackingController<Inside> on states and references given in double (or float, on an MCU), and
// reads its output back in that scalar. Two changes of coordinates come before the conversion,
// made in the outer scalar, so that what reaches a fixed-point law fits its range:
//
// - Positions relative to the reference's. The law uses positions only as differences p - p_d
//   (outer_law.hpp, flat_outer_law.hpp), and absolute positions have no bound: the helix's
//   ζ_d = 0.3 t is 240 m at 800 s, beyond Q10.21 after 57 minutes. Passing p - p_d and a reference
//   at the origin gives the law the same differences. In floating point this is exact: the law then
//   forms (p - p_d) - 0, the same double as p - p_d.
// - The reference's velocity and acceleration within what the law's scalar can square
//   (kCtrlReferenceBounded when they are cut). desired_motion() forms |v|² before anything else;
//   the depth steps of eq. (38) ask for 630 m/s and 96,000 m/s² (errata E16), which no 32-bit
//   format with the law's resolution holds. The bound is the scalar's: none in floating point.
//
// docs/fixed_point.md has the formats and the rest of the rearrangements.
#include <cstdint>
#include <limits>
#include <type_traits>

#include "quv/control/controller.hpp"
#include "quv/control/scalar_math.hpp"

namespace quv {

inline constexpr unsigned kCtrlReferenceBounded = 1u << 15;  // see the header comment

/// The scalars the law can run in. Double is the default and the reference.
enum class LawScalar : unsigned char { Double = 0, Float = 1, Fixed = 2 };
inline constexpr LawScalar kLawScalars[] = {LawScalar::Double, LawScalar::Float, LawScalar::Fixed};
constexpr const char* law_scalar_name(LawScalar s) {
  return s == LawScalar::Fixed ? "fixed" : (s == LawScalar::Float ? "float" : "double");
}

/// The format of LawScalar::Fixed (docs/fixed_point.md, "Which format").
using LawFixed = Fixed<16>;

template <class To, class From> NavState<To> convert(const NavState<From>& x) {
  return {To(x.xi), To(x.eta), To(x.zeta), To(x.phi), To(x.theta), To(x.u), To(x.v), To(x.w), To(x.p), To(x.q)};
}
template <class To, class From> TrajectoryPoint<To> convert(const TrajectoryPoint<From>& r) {
  TrajectoryPoint<To> o;
  for (int i = 0; i < 3; ++i) {
    o.pos[i] = To(r.pos[i]);
    o.vel[i] = To(r.vel[i]);
    o.acc[i] = To(r.acc[i]);
  }
  return o;
}
template <class To, class From> Wrench<To> convert(const Wrench<From>& w) { return {To(w.U1), To(w.U2), To(w.U3)}; }
template <class To, class From> DesiredMotion<To> convert(const DesiredMotion<From>& d) {
  return {To(d.w_d),      To(d.phi_d),    To(d.theta_d),     To(d.sphi_d),      To(d.cphi_d),
          To(d.stheta_d), To(d.ctheta_d), To(d.ttheta_d),    To(d.phi_d_dot),   To(d.theta_d_dot),
          To(d.p_d),      To(d.q_d),      d.flags};
}
template <class To, class From> TrackingError<To> convert(const TrackingError<From>& e) {
  return {To(e.xi_b), To(e.eta_b), To(e.zeta_b), To(e.phi_e), To(e.theta_e)};
}
template <class To, class From> VirtualControl<To> convert(const VirtualControl<From>& a) {
  return {To(a.alpha_w), To(a.alpha_p), To(a.alpha_q)};
}
/// What a step applies: the wrench after the output limit, the law's demand, and the flags.
template <class T> struct ControlCommand {
  Wrench<T> U;
  Wrench<T> U_demand;
  unsigned flags;
  bool ok() const { return (flags & kCtrlRejected) == 0; }
};
template <class T> ControlCommand<T> command_of(const ControlOutput<T>& o) { return {o.U, o.U_demand, o.flags}; }

template <class To, class From> ControlOutput<To> convert(const ControlOutput<From>& o) {
  ControlOutput<To> r;
  r.U = convert<To>(o.U);
  r.U_demand = convert<To>(o.U_demand);
  r.desired = convert<To>(o.desired);
  r.error = convert<To>(o.error);
  r.alpha = convert<To>(o.alpha);
  for (int i = 0; i < 3; ++i) r.alpha_dot[i] = To(o.alpha_dot[i]);
  r.flags = o.flags;
  return r;
}

/// The largest reference speed and acceleration component the law's scalar takes (see above).
/// Floating point: no bound. Fixed<F>: |v|² of three components and the products of desired_motion
/// stay below a quarter of the range (Q15.16: 52 m/s, 8,192 m/s²).
template <class Inside> struct ReferenceRange {
  static constexpr double max_speed() { return std::numeric_limits<double>::infinity(); }
  static constexpr double max_accel() { return std::numeric_limits<double>::infinity(); }
};
template <int F> struct ReferenceRange<Fixed<F>> {
  static constexpr double max_speed() { return root(Fixed<F>::max().to_double() / 12.0); }
  static constexpr double max_accel() { return Fixed<F>::max().to_double() / 4.0; }

 private:
  static constexpr double root(double x) {  // Newton from above: compile time only
    double r = x;
    for (int i = 0; i < 64; ++i) r = 0.5 * (r + x / r);
    return r;
  }
};

template <class Inside, template <class> class InnerLoop> class ScalarBridge {
 public:
  using Law = TrackingController<Inside, InnerLoop<Inside>>;

  /// From the configuration and gains in the outer scalar (double in quv-sim, float on an MCU).
  template <class Outside>
  ScalarBridge(const ControllerConfig<Outside>& cfg, const typename InnerLoop<Outside>::Gains& gains)
      : law_(cfg.template cast<Inside>(), gains.template cast<Inside>()) {}

  template <class Outside>
  ControlOutput<Outside> step(const NavState<Outside>& x, const TrajectoryPoint<Outside>& ref, Outside dt_s) {
    // The same scalar outside and in: the plain law (the shift would give the same values, and
    // nothing is bounded), without the copies.
    if constexpr (std::is_same<Inside, Outside>::value) {
      return law_.step(x, ref, dt_s);
    } else {
      bool bounded = false;
      ControlOutput<Outside> out = convert<Outside>(step_inside(x, ref, dt_s, bounded));
      if (bounded) out.flags |= kCtrlReferenceBounded;
      return out;
    }
  }

  /// The same step, read back only as far as a flight controller uses it: on an MCU without an FPU
  /// each value converted back is a soft-float operation.
  template <class Outside>
  ControlCommand<Outside> step_command(const NavState<Outside>& x, const TrajectoryPoint<Outside>& ref, Outside dt_s) {
    if constexpr (std::is_same<Inside, Outside>::value) {
      return command_of(law_.step(x, ref, dt_s));
    } else {
      bool bounded = false;
      const ControlOutput<Inside> in = step_inside(x, ref, dt_s, bounded);
      return {convert<Outside>(in.U), convert<Outside>(in.U_demand), in.flags | (bounded ? kCtrlReferenceBounded : 0u)};
    }
  }

  void report_saturation(const SaturationSides& s) { law_.report_saturation(s); }
  void reset() {
    law_.reset();
    bounded_steps_ = 0;
  }
  /// A new configuration and gains in place, as TrackingController::configure (counts reset).
  template <class Outside>
  void configure(const ControllerConfig<Outside>& cfg, const typename InnerLoop<Outside>::Gains& gains) {
    law_.configure(cfg.template cast<Inside>(), gains.template cast<Inside>());
    bounded_steps_ = 0;
  }
  /// Steps the law's scalar saturated in (kCtrlSaturated), and steps whose reference was bounded.
  uint32_t saturated_steps() const { return law_.saturated_steps(); }
  uint32_t bounded_steps() const { return bounded_steps_; }
  const Law& law() const { return law_; }

 private:
  // The law's step on the converted state and reference (the header comment's two changes).
  template <class Outside>
  ControlOutput<Inside> step_inside(const NavState<Outside>& x, const TrajectoryPoint<Outside>& ref, Outside dt_s,
                                    bool& bounded) {
    NavState<Outside> rel = x;
    rel.xi -= ref.pos[0];
    rel.eta -= ref.pos[1];
    rel.zeta -= ref.pos[2];
    TrajectoryPoint<Outside> at_origin = ref;
    for (int i = 0; i < 3; ++i) {
      at_origin.pos[i] = Outside(0);
      bounded = bound(at_origin.vel[i], Outside(ReferenceRange<Inside>::max_speed())) || bounded;
      bounded = bound(at_origin.acc[i], Outside(ReferenceRange<Inside>::max_accel())) || bounded;
    }
    if (bounded) ++bounded_steps_;
    return law_.step(convert<Inside>(rel), convert<Inside>(at_origin), Inside(dt_s));
  }

  // NaN stays NaN (the law rejects it); an infinity is bounded like any other value.
  template <class Outside> static bool bound(Outside& v, Outside lim) {
    if (v > lim) {
      v = lim;
      return true;
    }
    if (v < -lim) {
      v = -lim;
      return true;
    }
    return false;
  }

  Law law_;
  uint32_t bounded_steps_ = 0;
};

}  // namespace quv
