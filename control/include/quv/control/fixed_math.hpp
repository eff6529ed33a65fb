#pragma once
// quv::sm's functions for Fixed<F>: what the control law calls on its scalar (abs, isfinite, sgn,
// sat, clamp, sqrt, sin, cos, sincos, tan, atan, atan2, exp, tanh, pow). Integer only
// (fixed_kernels.hpp). Each result carries its arguments' flags plus its own (fixed_point.hpp).
//
// Error bounds, against the exact function of the exact input value, in LSB of the format
// (2^-F); tests/control/test_fixed_math.cpp and test_fixed_trig.cpp sample each densely over its
// whole domain for F = 16 (and spot formats 8, 12, 20, 24, 29); docs/fixed_point.md has the measured
// figures:
//   sqrt                  correctly rounded (0.5 LSB)
//   sin, cos              0.5 LSB + 2^-26 absolute, any |x| (the reduction is exact to 2^-32 turn)
//   atan, atan2           0.5 LSB + 2^-26
//   tan                   0.5 LSB + 2^-26 (1 + tan^2 x)   (the kernel's error, amplified by tan')
//   exp                   0.5 LSB + 2^-26 e^x             (relative 1.5e-8 above the 1/2 LSB)
//   tanh                  0.5 LSB + 2^-26
//   pow(x, e), x > 0      0.5 LSB + 2^-25 (1 + |y|) x^e, y = e log2 x
// Defined values outside the domain or the range: sqrt(x < 0) = 0 with kFixInvalid; tan at or
// near its poles and exp, pow beyond the format saturate (kFixOverflow); pow(x < 0, e) = 0 with
// kFixInvalid; pow(0, e < 0) = max with kFixDivByZero; atan2(0, 0) = 0 (as C).
//
// This header is included at the end of scalar_math.hpp: the law calls sm::sin(x) qualified, and a
// qualified call in a template binds to the overloads declared before the template, so these must
// come before any law header, whatever the order of a translation unit's includes.
#include <cstdint>

#include "quv/control/fixed_kernels.hpp"
#include "quv/control/fixed_point.hpp"
#include "quv/control/scalar_math.hpp"

namespace quv::sm {

template <int F> constexpr Fixed<F> abs(Fixed<F> x) { return x < Fixed<F>(0) ? -x : x; }

/// False where IEEE would have given Inf or NaN (kFixNonFinite); a saturated value is finite.
template <int F> constexpr bool isfinite(Fixed<F> x) { return (x.flags() & kFixNonFinite) == 0; }

template <int F> Fixed<F> sqrt(Fixed<F> x) {
  if (x.raw() < 0) return Fixed<F>::from_raw(0, static_cast<uint8_t>(x.flags() | kFixInvalid));
  // sqrt(raw 2^-F) 2^F = sqrt(raw 2^F); n - s^2 > s exactly when n > (s + 1/2)^2 (no ties: n, s integers).
  const uint64_t n = uint64_t(x.raw()) << F;
  const fixed_detail::IsqrtResult r = F <= 24 ? fixed_detail::isqrt_words(uint32_t(n >> 32), uint32_t(n))
                                              : fixed_detail::isqrt64(n);
  return Fixed<F>::from_raw(static_cast<int64_t>(r.root + (r.rem > r.root ? 1 : 0)), x.flags());
}

/// sgn, sat and clamp as scalar_math.hpp's, keeping the rule that every result carries the flags of
/// every argument: sat(s) = +-1 outside the layer still says that s was fed by a saturation.
template <int F> constexpr Fixed<F> sgn(Fixed<F> x) {
  const Fixed<F> one = Fixed<F>(1).with_flags(x.flags());
  return x.raw() > 0 ? one : (x.raw() < 0 ? -one : Fixed<F>(0).with_flags(x.flags()));
}
template <int F> constexpr Fixed<F> sat(Fixed<F> s, Fixed<F> boundary) {
  const Fixed<F> x = s / boundary;
  const Fixed<F> one = Fixed<F>(1).with_flags(x.flags());
  return x > one ? one : (x < -one ? -one : x);
}
template <int F> constexpr Fixed<F> clamp(Fixed<F> x, Fixed<F> lo, Fixed<F> hi) {
  const uint8_t f = static_cast<uint8_t>(x.flags() | lo.flags() | hi.flags());
  return (x < lo ? lo : (x > hi ? hi : x)).with_flags(f);
}

/// A saturation fed this value (kFixOverflow), as the controller counts it.
template <int F> constexpr bool saturated(Fixed<F> x) { return (x.flags() & kFixOverflow) != 0; }
template <int F> constexpr Fixed<F> without_flags(Fixed<F> x) { return x.without_flags(); }

/// Ten more fraction bits (at most Q2.29): in Q15.16 the NITSMC integral's steady steps, about
/// 9e-7 (docs/fixed_point.md), are 0.06 LSB and would round away; in Q5.26 they are 58 LSB. Its
/// range, +-32, is 300 times the largest integral of the paper's runs.
template <int F> struct IntegralOf<Fixed<F>> {
  using type = Fixed<(F + 10 < 29 ? F + 10 : 29)>;
};

namespace fixed_math_detail {
template <int F> uint32_t magnitude(Fixed<F> x) { return uint32_t(x.raw() < 0 ? -int64_t(x.raw()) : x.raw()); }
template <int F> Fixed<F> from_q30(int64_t v, uint8_t flags) {
  return Fixed<F>::from_raw(fixed_detail::q30_to_format(v, F), flags);
}
}  // namespace fixed_math_detail

template <int F> SinCos<Fixed<F>> sincos(Fixed<F> x) {
  using namespace fixed_math_detail;
  const fixed_detail::SinCosQ30 v = fixed_detail::sincos_abs(magnitude(x), F);
  const int64_t s = x.raw() < 0 ? -v.s : v.s;  // sin is odd, cos even
  return {from_q30<F>(s, x.flags()), from_q30<F>(v.c, x.flags())};
}
template <int F> Fixed<F> sin(Fixed<F> x) { return sincos(x).s; }
template <int F> Fixed<F> cos(Fixed<F> x) { return sincos(x).c; }

/// sin/cos in one rounding: (s 2^F)/c from the Q30 kernel values. cos is 0 in Q30 only at a pole
/// (within 2^-30 rad of it), where tan is beyond every format: max with kFixOverflow.
template <int F> Fixed<F> tan(Fixed<F> x) {
  using namespace fixed_math_detail;
  const fixed_detail::SinCosQ30 v = fixed_detail::sincos_abs(magnitude(x), F);
  const int64_t s = x.raw() < 0 ? -v.s : v.s;
  const int64_t n = fixed_detail::shl(s, F);
  if (v.c == 0 || fixed_detail::quotient_exceeds_31_bits(n, v.c))
    return Fixed<F>::from_raw((s < 0) != (v.c < 0) ? INT64_MIN / 2 : INT64_MAX / 2, x.flags());
  return Fixed<F>::from_raw(fixed_detail::div_round_32(n, v.c), x.flags());
}

template <int F> Fixed<F> atan2(Fixed<F> y, Fixed<F> x) {
  const uint8_t flags = static_cast<uint8_t>(y.flags() | x.flags());
  if (y.raw() == 0 && x.raw() >= 0) return Fixed<F>::from_raw(0, flags);  // C's atan2(0, 0) = 0 too
  return fixed_math_detail::from_q30<F>(fixed_detail::atan2_q30(y.raw(), x.raw()), flags);
}
template <int F> Fixed<F> atan(Fixed<F> x) {
  return fixed_math_detail::from_q30<F>(fixed_detail::atan2_q30(x.raw(), int32_t(int64_t(1) << F)), x.flags());
}

/// e^x: saturates above ln(max) (kFixOverflow); 0 below ln of a quarter LSB.
template <int F> Fixed<F> exp(Fixed<F> x) {
  using namespace fixed_detail;
  // Outside [-(F + 2) ln2, 22] the result is 0 or beyond every format: no reduction needed.
  if (x.raw() < -((int64_t(F) + 2) * kLn2Q30 >> (kQ - F))) return Fixed<F>::from_raw(0, x.flags());
  if (x.raw() > (int64_t(22) << F)) return Fixed<F>::from_raw(INT64_MAX / 2, x.flags());
  const Pow2Q30 e = exp_split(shl(x.raw(), kQ - F));
  const int64_t raw = scale_pow2(e.p, e.k, F);
  return Fixed<F>::from_raw(raw < 0 ? INT64_MAX / 2 : raw, x.flags());
}

/// tanh x = (1 - e^-2|x|)/(1 + e^-2|x|) with the sign of x; exactly +-1 from |x| = 12 on.
/// No cancellation trouble near 0: the error that matters is absolute (LSB), and e^-2|x| has it
/// to a Q30 unit.
template <int F> Fixed<F> tanh(Fixed<F> x) {
  using namespace fixed_detail;
  const uint32_t a = fixed_math_detail::magnitude(x);
  int64_t t = kOneQ30;
  if (a < (uint64_t(12) << F)) {
    const Pow2Q30 e2 = exp_split(-(int64_t(a) << (kQ + 1 - F)));  // e^-2|x| = p 2^k, k <= 0
    const int64_t e = round_shift(e2.p, -e2.k);
    t = div_round_32((kOneQ30 - e) << kQ, kOneQ30 + e);
  }
  return fixed_math_detail::from_q30<F>(x.raw() < 0 ? -t : t, x.flags());
}

namespace fixed_math_detail {
/// 2^y (y in Q30) as a format value with `flags`: saturating (kFixOverflow).
template <int F> Fixed<F> exp2_q30(int64_t y, uint8_t flags) {
  using namespace fixed_detail;
  if (y >= (int64_t(32 - F) << kQ)) return Fixed<F>::from_raw(INT64_MAX / 2, flags);
  if (y < -(int64_t(F + 2) << kQ)) return Fixed<F>::from_raw(0, flags);
  const Pow2Q30 e = exp2_split(y);
  const int64_t raw = scale_pow2(e.p, e.k, F);
  return Fixed<F>::from_raw(raw < 0 ? INT64_MAX / 2 : raw, flags);
}
}  // namespace fixed_math_detail

/// x^e for x >= 0 as 2^(e log2 x), log2 x in Q30 (|log2 x| <= 31) times e exactly (e split in
/// 16-bit halves so that the products fit 64 bits).
template <int F> Fixed<F> pow(Fixed<F> x, Fixed<F> e) {
  using namespace fixed_detail;
  const uint8_t flags = static_cast<uint8_t>(x.flags() | e.flags());
  if (x.raw() < 0) return Fixed<F>::from_raw(0, static_cast<uint8_t>(flags | kFixInvalid));
  if (x.raw() == 0) {
    if (e.raw() > 0) return Fixed<F>::from_raw(0, flags);
    if (e.raw() == 0) return Fixed<F>(1).with_flags(flags);
    return Fixed<F>::from_raw(Fixed<F>::kMaxRaw, static_cast<uint8_t>(flags | kFixDivByZero));
  }
  const int64_t L = log2_q30(uint32_t(x.raw()), F);
  const int64_t eh = e.raw() >> 16, el = e.raw() & 0xFFFF;  // e.raw = eh 2^16 + el, el in [0, 2^16)
  const int64_t high = L * eh;
  // |L eh| >= 2^46 means |y| >= 2^(32 - F) >= 8: far beyond the range either way, saturate or 0.
  if (high >= (int64_t(1) << 46) || high <= -(int64_t(1) << 46))
    return fixed_math_detail::exp2_q30<F>(high > 0 ? (int64_t(40) << kQ) : -(int64_t(40) << kQ), flags);
  return fixed_math_detail::exp2_q30<F>(round_shift(high * 65536 + L * el, F), flags);
}

}  // namespace quv::sm
