#pragma once
// |x|^(a/b) for small integers a, b, the powers of the NITSMC surface (eq. 26: a/b and 2 - a/b).
// One b-th root by Newton's method, then integer powers:
//   a/b = n + k/b with |k| <= b/2,  x^(a/b) = x^n y^k,  y = x^(1/b),
// so a root error of e ulp costs |k| e ulp, and both powers of a channel share one root
// (9/7 = 1 + 2/7 and 5/7 = 1 - 2/7: x y^2 and x / y^2). On the Cortex-M4F one root is about 60
// instructions, where powf is about 250 and NITSMC needs two per channel.
//
// Accuracy (tests/control/test_rational_power.cpp, dense sampling of the whole range against pow
// in long double): within 1.5 (|k| + 1) ulp, float and double, subnormal results likewise in units
// of the smallest subnormal; 4.5 ulp for 9/7 and 5/7 (3.5 seen). Exact for exact powers (128^(9/7) = 512). The root's seed is the float's bit
// pattern divided by b, Blinn's trick: the bits of a positive float are nearly 2^23 (log2 x + 127),
// so dividing the exponent field divides log2 x; the offset 0.043 is the one that best fits
// log2(1 + m) by m on [0, 1). The seed is within 3 %; Newton's error then falls as
// ((b - 1)/2) e^2 per step, and the loop stops when the correction is below an ulp: for b = 7,
// four steps in float (the last only confirms), five in double.
//
// Domain: x >= 0, 0 <= a <= 2b, 1 <= b <= kMaxRatioDenominator. A negative or NaN x gives NaN;
// +inf gives +inf (or 1 for a = 0). Other exponents: is_small_ratio() is false, use sm::pow.
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "quv/control/scalar_math.hpp"

namespace quv::sm {

inline constexpr int kMaxRatioDenominator = 99;

/// True if a and b are integers with 0 <= a <= 2b and 1 <= b <= kMaxRatioDenominator.
template <class T> bool is_small_ratio(T a, T b) {
  if (!(b >= T(1) && b <= T(kMaxRatioDenominator) && a >= T(0) && a <= T(2) * b)) return false;
  return T(static_cast<int>(a)) == a && T(static_cast<int>(b)) == b;
}

/// y^k for k >= 0 by squaring: exact for k = 0, 1; k - 1 roundings at most otherwise. The small
/// powers a root needs are written out, in the loop's own order of multiplication.
template <class T> T integer_power(T y, unsigned k) {
  switch (k) {
    case 0: return T(1);
    case 1: return y;
    case 2: return y * y;
    case 3: return y * (y * y);
    case 4: { const T y2 = y * y; return y2 * y2; }
    case 5: { const T y2 = y * y; return y * (y2 * y2); }
    case 6: { const T y2 = y * y; return y2 * (y2 * y2); }
    case 7: { const T y2 = y * y; return (y * y2) * (y2 * y2); }
    case 8: { const T y2 = y * y, y4 = y2 * y2; return y4 * y4; }
    default: break;
  }
  T result = T(1);
  bool first = true;
  while (k != 0) {
    if (k & 1u) {
      result = first ? y : result * y;
      first = false;
    }
    k >>= 1;
    if (k != 0) y = y * y;
  }
  return result;
}

namespace ratio_detail {

// Seeds: divide log2 x, held in the bit pattern, by q (see the header comment).
inline float root_seed(float x, unsigned q) {
  constexpr uint32_t kOffset = 0x3F7A7EFAu;  // (127 - 0.043) * 2^23
  uint32_t i;
  std::memcpy(&i, &x, sizeof i);
  i = i / q + (kOffset - kOffset / q);
  float y;
  std::memcpy(&y, &i, sizeof y);
  return y;
}
inline double root_seed(double x, unsigned q) {
  constexpr uint32_t kOffset = 0x3FEF4FDFu;  // (1023 - 0.043) * 2^20, in the upper word
  uint64_t i;
  std::memcpy(&i, &x, sizeof i);
  const uint32_t hi = static_cast<uint32_t>(i >> 32) / q + (kOffset - kOffset / q);
  i = static_cast<uint64_t>(hi) << 32;
  double y;
  std::memcpy(&y, &i, sizeof y);
  return y;
}

/// The seed's largest relative error, over every x and q (tests/control/test_rational_power.cpp):
/// the linear fit's error at y, plus its error at x divided by q, 0.064 in log2 for q = 2.
inline constexpr float kSeedError = 0.05f;
// Iterating to convergence, enough for b = 99 from the seed (an overshoot from below is worked off
// linearly before the quadratic phase).
inline constexpr int kMaxNewtonSteps = 40;

// 2^e for |e| below the exponent range, exactly, without libm.
template <class T> T power_of_two(int e) {
  T r = T(1);
  const T step = e > 0 ? T(2) : T(0.5);
  for (int i = e > 0 ? e : -e; i > 0; --i) r *= step;
  return r;
}

}  // namespace ratio_detail

/// Newton steps that take the seed to T's precision for a root of degree q, or 0 where the
/// quadratic phase does not start at the seed (then nth_root iterates to convergence). From
/// Newton's error recurrence for y^q = x, e' = ((q - 1)/2) e^2, with a fifth added for the cubic
/// term at the seed's error (3.4e-3 and 4.1e-3 after one step from +-3.5 % at q = 7, against 3.7e-3).
template <class T> int newton_steps_for(int q) {
  if (q <= 1) return 0;  // the root of degree 1 is x: nth_root returns it
  const float c = 1.2f * 0.5f * static_cast<float>(q - 1);
  const float target = std::numeric_limits<T>::epsilon() / 4;
  float e = ratio_detail::kSeedError;
  int steps = 0;
  while (e > target) {
    if (c * e >= 0.5f || steps == 8) return 0;
    e = c * e * e;
    ++steps;
  }
  return steps;
}

namespace ratio_detail {
// The root of a positive normal x (the seed needs an exponent field to divide).
template <class T> T normal_root(T x, int q, int steps) {
  const unsigned uq = static_cast<unsigned>(q);
  const T inv_q = T(1) / T(q);
  T y = root_seed(x, uq);
  // Newton on y^q = x, written as a correction so the last step adds little rounding.
  if (steps > 0) {
    for (int s = 0; s < steps; ++s) y -= (y - x / integer_power(y, uq - 1)) * inv_q;
    return y;
  }
  const T tolerance = std::numeric_limits<T>::epsilon();
  for (int s = 0; s < kMaxNewtonSteps; ++s) {
    const T delta = (y - x / integer_power(y, uq - 1)) * inv_q;
    y -= delta;
    if (abs(delta) <= y * tolerance) break;
  }
  return y;
}
}  // namespace ratio_detail

/// x^(1/q) for x >= 0 and 1 <= q <= kMaxRatioDenominator, with `steps` Newton steps from the seed
/// (newton_steps_for) or, for 0, until the correction is below an ulp.
template <class T> T nth_root(T x, int q, int steps) {
  if (!(x > T(0))) return x == T(0) ? T(0) : std::numeric_limits<T>::quiet_NaN();
  if (q == 1 || x == std::numeric_limits<T>::infinity()) return x;
  if (x < std::numeric_limits<T>::min()) {
    // A subnormal has no exponent field to divide: scale by 2^(q m) into the normal range, where
    // the root scales by exactly 2^m.
    const int m = (std::numeric_limits<T>::digits + q - 1) / q;
    return ratio_detail::normal_root(x * ratio_detail::power_of_two<T>(q * m), q, steps) *
           ratio_detail::power_of_two<T>(-m);
  }
  return ratio_detail::normal_root(x, q, steps);
}

template <class T> T nth_root(T x, int q) { return nth_root(x, q, newton_steps_for<T>(q)); }

namespace ratio_detail {
// x^n y^k from y_k = y^|k|, y = x^(1/b), ordered so that no intermediate overflows or underflows
// where the result does not (|k| <= b/2, so y^|k| lies between 1 and sqrt(x)).
template <class T> T combine(T x, T y_k, int n, int k) {
  if (k >= 0) return integer_power(x, static_cast<unsigned>(n)) * y_k;
  return x / y_k * integer_power(x, static_cast<unsigned>(n - 1));
}
inline unsigned magnitude(int k) { return static_cast<unsigned>(k < 0 ? -k : k); }
// a/b = n + k/b with |k| <= b/2.
inline void split(int a, int b, int& n, int& k) {
  n = a / b;
  k = a % b;
  if (2 * k > b) {
    ++n;
    k -= b;
  }
}
template <class T> bool special(T x, int a, T& out) {
  if (x > T(0) && x < std::numeric_limits<T>::infinity()) return false;
  if (x == T(0)) out = a == 0 ? T(1) : T(0);
  else if (x > T(0)) out = a == 0 ? T(1) : x;  // +inf
  else out = std::numeric_limits<T>::quiet_NaN();
  return true;
}
}  // namespace ratio_detail

/// The two powers of a NITSMC channel: x^(a/b) and x^(2 - a/b), or their signed forms.
template <class T> struct RatioPowers {
  T first, second;
};

/// The work for the pair a/b and 2 - a/b, decided once: the root's degree, each exponent as
/// n + k/q, and the Newton steps.
template <class T> struct RatioPlan {
  int a = 0, q = 1;
  int n1 = 0, k1 = 0, n2 = 0, k2 = 0;
  int steps = 0;
};

template <class T> RatioPlan<T> plan_ratio(int a, int b) {
  RatioPlan<T> p;
  p.a = a;
  p.q = b;
  ratio_detail::split(a, b, p.n1, p.k1);
  ratio_detail::split(2 * b - a, b, p.n2, p.k2);
  p.steps = newton_steps_for<T>(b);
  return p;
}

/// x^(a/b) and x^(2 - a/b) for x >= 0 from one root.
template <class T> RatioPowers<T> pow_pair(T x, const RatioPlan<T>& p) {
  T first;
  if (ratio_detail::special(x, p.a, first)) {
    T second = T(0);
    ratio_detail::special(x, 2 * p.q - p.a, second);  // special for one exponent, so for both
    return {first, second};
  }
  const T y = p.k1 == 0 && p.k2 == 0 ? T(1) : nth_root(x, p.q, p.steps);
  // a/b and 2 - a/b have opposite k (k2 = -k1 for odd b), so one y^|k| serves both.
  const T y_k1 = integer_power(y, ratio_detail::magnitude(p.k1));
  const T y_k2 = p.k2 == p.k1 || p.k2 == -p.k1 ? y_k1 : integer_power(y, ratio_detail::magnitude(p.k2));
  return {ratio_detail::combine(x, y_k1, p.n1, p.k1), ratio_detail::combine(x, y_k2, p.n2, p.k2)};
}

/// x^(a/b) for x >= 0 (domain in the header comment).
template <class T> T pow_ratio(T x, int a, int b) { return pow_pair(x, plan_ratio<T>(a, b)).first; }

/// x^(a/b) and x^(2 - a/b) from one root.
template <class T> RatioPowers<T> pow_ratio_pair(T x, int a, int b) { return pow_pair(x, plan_ratio<T>(a, b)); }

/// sig(x)^(a/b) = |x|^(a/b) sgn(x).
template <class T> T sig_pow_ratio(T x, int a, int b) {
  if (x == T(0)) return T(0);
  const T p = pow_ratio(abs(x), a, b);
  return x < T(0) ? -p : p;
}

/// sig(x)^(a/b) and sig(x)^(2 - a/b) for exponents held as scalars (the gains), planned once: one
/// root for both when a, b are a small integer ratio, else sm::pow.
template <class T> class SignedPowerPair {
 public:
  SignedPowerPair() = default;
  SignedPowerPair(T a, T b) : ratio_(is_small_ratio(a, b)), r_(a / b) {
    if (ratio_) plan_ = plan_ratio<T>(static_cast<int>(a), static_cast<int>(b));
  }
  RatioPowers<T> operator()(T x) const {
    if (!ratio_) return {sig_pow(x, r_), sig_pow(x, T(2) - r_)};
    if (x == T(0)) return {T(0), T(0)};
    const RatioPowers<T> p = pow_pair(abs(x), plan_);
    return x < T(0) ? RatioPowers<T>{-p.first, -p.second} : p;
  }

 private:
  bool ratio_ = false;
  T r_ = T(1);
  RatioPlan<T> plan_{};
};

/// sig(x)^(a/b) for exponents held as scalars: the root path when a, b are a small integer ratio,
/// else sm::pow.
template <class T> T sig_pow_gains(T x, T a, T b) { return SignedPowerPair<T>(a, b)(x).first; }

/// Both signed powers for exponents held as scalars, planned on the spot (SignedPowerPair plans once).
template <class T> RatioPowers<T> sig_pow_pair_gains(T x, T a, T b) { return SignedPowerPair<T>(a, b)(x); }

}  // namespace quv::sm

// Fixed<F>'s powers and its SignedPowerPair, before any law template instantiates it.
#include "quv/control/fixed_power.hpp"
