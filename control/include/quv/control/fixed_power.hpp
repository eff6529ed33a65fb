#pragma once
// The NITSMC surface's powers for Fixed<F>: |x|^(a/b) and |x|^(2 - a/b) (rational_power.hpp's
// pow_ratio_pair, pow_ratio and SignedPowerPair, here for the fixed scalar). Where the float path
// takes one b-th root by Newton (a division per step, slow without an FPU), this one takes one
// log2 |x| and two 2^y: y = log2|x| a / b in Q30 (exact to rounding), so any a/b costs the same.
// Exponents 0, 1 and 2 are products (exact to the product's rounding), not logarithms.
//
// Error bound (tests/control/test_fixed_power.cpp, every raw value of a dense sweep of the whole
// range of Q15.16): 0.5 LSB + 2^-25 (1 + |y|) x^r, y = r log2 x: the 1/2 LSB of the final
// rounding and the kernels' relative 2^-28 or so, which matters only for results above 2^8 in
// Q15.16 (the law's |e2|^(9/7) stays below 1 in the helix and aggressive runs).
//
// Included at the end of rational_power.hpp (the specialisation must be seen before the law
// instantiates SignedPowerPair<Fixed<F>>).
#include <cstdint>

#include "quv/control/fixed_math.hpp"
#include "quv/control/fixed_point.hpp"
#include "quv/control/rational_power.hpp"

namespace quv::sm {

/// x^(a/b) and x^(2 - a/b) for x >= 0 and 0 <= a <= 2b, 1 <= b < 2^16.
template <int F> RatioPowers<Fixed<F>> pow_ratio_pair(Fixed<F> x, int a, int b) {
  using T = Fixed<F>;
  const uint8_t flags = x.flags();
  // Outside the domain (x < 0, or not 0 <= a <= 2b with 1 <= b < 2^16, which keeps the division
  // below to three 32-bit divides): 0 with kFixInvalid, never a division by zero.
  if (x.raw() < 0 || b < 1 || b >= 0x10000 || a < 0 || a > 2 * b) {
    const T bad = T::from_raw(0, static_cast<uint8_t>(flags | kFixInvalid));
    return {bad, bad};
  }
  const T one = T(1).with_flags(flags);
  if (a == 0) return {one, x * x};
  if (a == b) return {x, x};
  if (a == 2 * b) return {x * x, one};
  if (x.raw() == 0) return {x, x};  // both exponents are positive here
  const int64_t L = fixed_detail::log2_q30(uint32_t(x.raw()), F);
  const uint32_t ub = static_cast<uint32_t>(b);
  return {fixed_math_detail::exp2_q30<F>(fixed_detail::div_round_small(L * a, ub), flags),
          fixed_math_detail::exp2_q30<F>(fixed_detail::div_round_small(L * (2 * b - a), ub), flags)};
}

template <int F> Fixed<F> pow_ratio(Fixed<F> x, int a, int b) { return pow_ratio_pair(x, a, b).first; }

/// sig(x)^(a/b) = |x|^(a/b) sgn(x).
template <int F> Fixed<F> sig_pow_ratio(Fixed<F> x, int a, int b) {
  const Fixed<F> p = pow_ratio(abs(x), a, b);
  return x < Fixed<F>(0) ? -p : p;
}

/// The law's form: exponents held as scalars, planned once. A small integer ratio (is_small_ratio)
/// takes pow_ratio_pair; any other exponent sm::pow. The exponents' flags go into every result.
template <int F> class SignedPowerPair<Fixed<F>> {
  using T = Fixed<F>;

 public:
  SignedPowerPair() = default;
  SignedPowerPair(T a, T b) : ratio_(is_small_ratio(a, b)), flags_(static_cast<uint8_t>(a.flags() | b.flags())) {
    if (ratio_) {
      a_ = static_cast<int>(a);
      b_ = static_cast<int>(b);
    } else {
      r1_ = a / b;
      r2_ = T(2) - r1_;
    }
  }
  RatioPowers<T> operator()(T x) const {
    const T ax = abs(x).with_flags(flags_);
    if (ax.raw() == 0) return {ax, ax};  // sig(0)^r = 0 for every r, as the float path
    const RatioPowers<T> p = ratio_ ? pow_ratio_pair(ax, a_, b_) : RatioPowers<T>{pow(ax, r1_), pow(ax, r2_)};
    return x.raw() < 0 ? RatioPowers<T>{-p.first, -p.second} : p;
  }

 private:
  bool ratio_ = false;
  uint8_t flags_ = 0;
  int a_ = 1, b_ = 1;
  T r1_{1}, r2_{1};
};

}  // namespace quv::sm
