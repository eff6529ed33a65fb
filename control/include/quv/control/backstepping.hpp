#pragma once
// Backstepping (BSC) inner loop: the baseline the paper compares against. Same outer law, same
// model cancellation. With V2 = V + (e_w2² + e_p2² + e_q2²)/2, the cross terms of V̇ are
// ζ^B e_w2 + sφ_e e_p2 + cφ sθ_e e_q2 (from w = α_w + e_w2 etc. in eq. 23), so
//   ẇ = α̇_w - c1 e_w2 - ζ^B,  ṗ = α̇_p - c2 e_p2 - sφ_e,  q̇ = α̇_q - c3 e_q2 - cφ sθ_e
// gives V̇2 = (30) - Σ c_i e_i2².
#include "quv/control/inner_loop.hpp"
#include "quv/control/scalar_math.hpp"

namespace quv {

template <class T> struct BacksteppingGains {
  T c[3];  // w, p, q error gains, 1/s

  template <class U> constexpr BacksteppingGains<U> cast() const { return {{U(c[0]), U(c[1]), U(c[2])}}; }
};

template <class T> class BacksteppingInnerLoop {
 public:
  using Gains = BacksteppingGains<T>;
  explicit BacksteppingInnerLoop(const Gains& g) : gains_(g) {}

  ChannelAccel<T> accel_command(const InnerLoopInput<T>& in) const {
    const T coupling[3] = {in.error.zeta_b, in.error_trig.sphi_e, in.cphi * in.error_trig.stheta_e};
    T out[3];
    for (int i = 0; i < 3; ++i) out[i] = in.alpha_dot[i] - gains_.c[i] * in.e2[i] - coupling[i];
    return {out[0], out[1], out[2]};
  }
  void integrate(const T (&)[3], T, const int (&)[3]) {}  // no integral state, nothing to wind up
  struct State {};
  State state() const { return {}; }
  void restore(const State&) {}
  void reset() {}
  bool take_saturation() { return false; }  // no state a saturation could feed
  const Gains& gains() const { return gains_; }

 private:
  Gains gains_;
};

}  // namespace quv
