#pragma once
// Scalar helpers the control law is written in. The law is a template on the scalar type; it calls
// math only through this namespace, so a fixed-point type can join later by adding overloads here
// (found by ADL for a class type) without touching the law. In float, the transcendental functions
// are our own (portable_math.hpp): the C libraries of the host and the MCU differ in the last bit,
// ours give both the same result. sqrt is IEEE's correctly rounded one everywhere.
#include <cmath>
#include <type_traits>

#include "quv/control/portable_math.hpp"

namespace quv::sm {

template <class T> constexpr T zero() { return T(0); }
template <class T> constexpr T one() { return T(1); }

inline float sin(float x) { return portable::sin(x); }
inline double sin(double x) { return std::sin(x); }
inline float cos(float x) { return portable::cos(x); }
inline double cos(double x) { return std::cos(x); }

/// sin and cos of one angle (one reduction for both in float).
template <class T> struct SinCos {
  T s, c;
};
inline SinCos<float> sincos(float x) {
  const portable::SinCos r = portable::sincos(x);
  return {r.s, r.c};
}
inline SinCos<double> sincos(double x) { return {std::sin(x), std::cos(x)}; }
inline float tan(float x) { return std::tan(x); }
inline double tan(double x) { return std::tan(x); }
inline float atan(float x) { return portable::atan(x); }
inline double atan(double x) { return std::atan(x); }
inline float atan2(float y, float x) { return portable::atan2(y, x); }
inline double atan2(double y, double x) { return std::atan2(y, x); }
inline float sqrt(float x) { return std::sqrt(x); }
inline double sqrt(double x) { return std::sqrt(x); }
inline float pow(float x, float e) { return std::pow(x, e); }
inline double pow(double x, double e) { return std::pow(x, e); }
inline float exp(float x) { return portable::exp(x); }
inline double exp(double x) { return std::exp(x); }
inline float tanh(float x) { return portable::tanh(x); }
inline double tanh(double x) { return std::tanh(x); }
inline float abs(float x) { return std::fabs(x); }
inline double abs(double x) { return std::fabs(x); }
inline bool isfinite(float x) { return std::isfinite(x); }
inline bool isfinite(double x) { return std::isfinite(x); }

/// sgn(x) in {-1, 0, +1}.
template <class T> T sgn(T x) {
  if (x > zero<T>()) return one<T>();
  if (x < zero<T>()) return -one<T>();
  return zero<T>();
}

/// sig(x)^r = |x|^r sgn(x): the sign-preserving power the corrected eq. (26) needs (errata E12).
/// pow(0, r) is 0 for r > 0, so the value is continuous at 0 without a special case beyond sgn.
template <class T> T sig_pow(T x, T r) {
  if (x == zero<T>()) return zero<T>();
  return pow(abs(x), r) * sgn(x);
}

/// Boundary-layer saturation of eq. (29): sat(s) = s/Δ inside |s| <= Δ, sgn(s) outside.
template <class T> T sat(T s, T boundary) {
  const T x = s / boundary;
  if (x > one<T>()) return one<T>();
  if (x < -one<T>()) return -one<T>();
  return x;
}

template <class T> T clamp(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }

/// Whether a saturation fed this value. Never in floating point: there an overflow gives an
/// infinity, which the law's isfinite() checks reject instead. Fixed<F> overloads it.
template <class T> constexpr bool saturated(T) { return false; }

/// The value without what its past says (Fixed<F>'s sticky flags): for state the controller has
/// counted. The identity in floating point.
template <class T> constexpr T without_flags(T x) { return x; }

/// The scalar an integral of T sums in. T itself in floating point; Fixed<F> sums in a finer
/// format (fixed_math.hpp), because the NITSMC integral's steps, e2·dt, are below its LSB.
template <class T> struct IntegralOf {
  using type = T;
};

/// A limit given in floating point (+inf for none) in the scalar U. A scalar without infinities
/// takes a limit beyond its range as its largest value, unflagged: nothing it holds can pass that
/// limit anyway, and a flag here would mark every output the limit touches as saturated.
template <class U, class T> constexpr U limit_cast(T limit) {
  if constexpr (std::is_floating_point<U>::value) {
    return U(limit);
  } else {
    if (!(limit < static_cast<T>(U::max()))) return U::max();
    if (!(limit > static_cast<T>(U::lowest()))) return U::lowest();
    return U(limit);
  }
}

}  // namespace quv::sm

// Fixed<F>'s overloads, declared here so that they precede every law template: the law calls
// sm::sin(x) qualified, and a qualified call in a template binds to the overloads declared before
// the template (fixed_math.hpp).
#include "quv/control/fixed_math.hpp"
