#pragma once
// Nonsingular integral terminal sliding mode inner loop, eqs. (25)-(29) with errata E12-E13.
// Per channel: e1 = ∫ e2 dt, s = e1 + (1/β) sig(e2)^(a/b), and the wanted acceleration
//   ν̇ = α̇ - β (b/a) sig(e2)^(2 - a/b) - h sat(s/Δ),
// which makes ṡ = -(h/β)(a/b)|e2|^(a/b - 1) sat(s/Δ) when the model is exact.
#include "quv/control/inner_loop.hpp"
#include "quv/control/rational_power.hpp"
#include "quv/control/scalar_math.hpp"

namespace quv {

template <class T> struct NitsmcChannelGains {
  T beta;      // > 0, 1/s
  T a, b;      // positive odd integers with 1 < a/b < 2 (stored as T)
  T h;         // reaching gain, channel acceleration units
  T boundary;  // Δ of sat(), same units as s
};

template <class T> struct NitsmcGains {
  NitsmcChannelGains<T> ch[3];  // w, p, q

  template <class U> constexpr NitsmcGains<U> cast() const {
    NitsmcGains<U> o{};
    for (int i = 0; i < 3; ++i) o.ch[i] = {U(ch[i].beta), U(ch[i].a), U(ch[i].b), U(ch[i].h), U(ch[i].boundary)};
    return o;
  }
};

// The powers go through sm::sig_pow_gains: one b-th root for both when a and b are small integers,
// as the paper asks (rational_power.hpp), instead of two general powers.
template <class T> T nitsmc_surface(T e1, T e2, const NitsmcChannelGains<T>& g) {
  return e1 + sm::sig_pow_gains(e2, g.a, g.b) / g.beta;
}

/// ν̇ with the channel's two powers planned beforehand (NitsmcInnerLoop plans them once).
template <class T>
T nitsmc_accel(T e1, T e2, T alpha_dot, const NitsmcChannelGains<T>& g, const sm::SignedPowerPair<T>& powers_of) {
  const sm::RatioPowers<T> powers = powers_of(e2);  // sig(e2)^(a/b), sig(e2)^(2 - a/b)
  const T s = e1 + powers.first / g.beta;
  return alpha_dot - g.beta * (g.b / g.a) * powers.second - g.h * sm::sat(s, g.boundary);
}

template <class T> T nitsmc_accel(T e1, T e2, T alpha_dot, const NitsmcChannelGains<T>& g) {
  return nitsmc_accel(e1, e2, alpha_dot, g, sm::SignedPowerPair<T>(g.a, g.b));
}

/// ṡ on the ideal sliding dynamics: the closed form the law is built to produce.
template <class T> T nitsmc_surface_rate_ideal(T e1, T e2, const NitsmcChannelGains<T>& g) {
  const T r = g.a / g.b;
  return -(g.h / g.beta) * r * sm::pow(sm::abs(e2), r - T(1)) * sm::sat(nitsmc_surface(e1, e2, g), g.boundary);
}

template <class T> class NitsmcInnerLoop {
 public:
  using Gains = NitsmcGains<T>;
  using Integral = typename sm::IntegralOf<T>::type;  // T in floating point
  explicit NitsmcInnerLoop(const Gains& g)
      : gains_(g), powers_{{g.ch[0].a, g.ch[0].b}, {g.ch[1].a, g.ch[1].b}, {g.ch[2].a, g.ch[2].b}} {}

  ChannelAccel<T> accel_command(const InnerLoopInput<T>& in) const {
    T out[3];
    for (int i = 0; i < 3; ++i)
      out[i] = nitsmc_accel(integral(i), in.e2[i], in.alpha_dot[i], gains_.ch[i], powers_[i]);
    return {out[0], out[1], out[2]};
  }

  /// e1 += e2 dt, except toward a side where the output is limited (conditional integration):
  /// U falls as e1 rises (∂U/∂e1 = -inertia h/Δ inside the layer), so integrating e2 moves U by -e2.
  void integrate(const T (&e2)[3], T dt_s, const int (&windup)[3]) {
    for (int i = 0; i < 3; ++i) {
      const bool pushes_up = e2[i] < T(0);
      const bool pushes_down = e2[i] > T(0);
      if ((windup[i] > 0 && pushes_up) || (windup[i] < 0 && pushes_down)) continue;
      e1_[i] += Integral(e2[i]) * Integral(dt_s);
    }
  }

  /// What a step changes (the integrals), for the controller to put back after a rejected step.
  struct State {
    Integral e1[3];
  };
  State state() const { return {{e1_[0], e1_[1], e1_[2]}}; }
  void restore(const State& s) {
    for (int i = 0; i < 3; ++i) e1_[i] = s.e1[i];
  }

  T integral(int channel) const { return T(e1_[channel]); }
  T surface(int channel, T e2) const { return nitsmc_surface(integral(channel), e2, gains_.ch[channel]); }
  void reset() { e1_[0] = e1_[1] = e1_[2] = Integral(0); }

  /// Whether a saturation fed an integral since the last call; the integrals then forget it (the
  /// controller counts it once, not on every later step it feeds).
  bool take_saturation() {
    bool s = false;
    for (Integral& e : e1_) {
      s = s || sm::saturated(e);
      e = sm::without_flags(e);
    }
    return s;
  }
  const Gains& gains() const { return gains_; }

 private:
  Gains gains_;
  sm::SignedPowerPair<T> powers_[3];  // each channel's exponents, planned once
  Integral e1_[3]{Integral(0), Integral(0), Integral(0)};
};

}  // namespace quv
