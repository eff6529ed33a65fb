#pragma once
// Derivative of a virtual control through a first-order low-pass filter (the paper's remedy for the
// "explosion of terms" of differentiating α analytically). The filter state follows α with time
// constant τ, discretised exactly for a zero-order-held input; the estimate is the filter state's
// own rate over the step. For a ramp α = c t it converges to exactly c.
#include "quv/control/scalar_math.hpp"

namespace quv {

/// What the filter covers of the distance to α in one step, 1 - exp(-dt/τ), and that fraction per
/// second. The rate is formed once with the step, not the filter's step divided by dt afterwards:
/// in fixed point that division would blow the step's rounding up by 1/dt (100 LSB at 100 Hz).
template <class T> struct FilterGain {
  T fraction;
  T rate;  // fraction / dt, 1/s
};

template <class T> class DerivativeFilter {
 public:
  /// Returns dα/dt estimated from the sample α taken dt_s after the previous one. The first call
  /// only seeds the filter and returns 0, so a run does not start with a derivative kick.
  T update(T alpha, T dt_s, T tau_s) { return update_with_gain(alpha, gain(dt_s, tau_s)); }

  /// The same with the step's gain given: filters that share dt and τ (the three of the controller)
  /// share one exp() and one division.
  T update_with_gain(T alpha, const FilterGain<T>& g) {
    if (!primed_) {
      filtered_ = alpha;
      primed_ = true;
      return T(0);
    }
    const T gap = alpha - filtered_;
    filtered_ += g.fraction * gap;
    return g.rate * gap;
  }

  static FilterGain<T> gain(T dt_s, T tau_s) {
    const T fraction = T(1) - sm::exp(-dt_s / tau_s);
    return {fraction, fraction / dt_s};
  }
  T filtered() const { return filtered_; }
  void reset() { primed_ = false; filtered_ = T(0); }

  /// Whether a saturation fed the filter's state since the last call, which then forgets it
  /// (the controller counts it once, not on every later step it feeds).
  bool take_saturation() {
    const bool s = sm::saturated(filtered_);
    filtered_ = sm::without_flags(filtered_);
    return s;
  }

 private:
  T filtered_{0};
  bool primed_{false};
};

}  // namespace quv
