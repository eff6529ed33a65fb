#pragma once
// The integer kernels behind the fixed-point functions (fixed_math.hpp, fixed_power.hpp): each works
// in Q30 (2^-30 = 9.3e-10), far finer than the formats the law uses (Q15.16: 1.5e-5), so that the
// result's error is its final rounding to the format (1/2 LSB) plus a small fraction of an LSB.
// Integer only (no float, no table): it must run on a Cortex-M3. The polynomials are Taylor series
// with exact rational coefficients 1/n!, 1/(2n+1), as in portable_math.hpp, truncated where the
// first neglected term on the reduced range is below one Q30 unit. The constants are the
// mathematical ones rounded to nearest at the scale their name says (checked in test_fixed_*.cpp).
#include <cstdint>

#include "quv/control/fixed_divide.hpp"

namespace quv::fixed_detail {

inline constexpr int kQ = 30;
inline constexpr int64_t kOneQ30 = int64_t(1) << kQ;

// pi/2 and the like at the scale of their suffix.
inline constexpr int64_t kPiQ30 = 3373259426;
inline constexpr int64_t kHalfPiQ30 = 1686629713;
inline constexpr int64_t kSixthPiQ30 = 562209904;
inline constexpr int64_t kHalfPiQ32 = 6746518852;
inline constexpr uint64_t kTurnPerRadQ64 = 2935890503282001226u;  // 2^64 / (2 pi)
inline constexpr int64_t kTanTwelfthPiQ32 = 1150833018;
inline constexpr int64_t kSqrt3Q30 = 1859775393;
inline constexpr int64_t kSqrt2Q30 = 1518500250;
inline constexpr int64_t kLn2Q30 = 744261118;
inline constexpr int64_t kLn2Q56 = 49946518145322874;
inline constexpr int64_t kLog2eQ30 = 1549082005;
inline constexpr int64_t kInvLn2Q16 = 94548;

/// v 2^s for either sign of v (a left shift of a negative value is undefined before C++20; the
/// product compiles to the same shift).
constexpr int64_t shl(int64_t v, int s) { return v * (int64_t(1) << s); }

/// v / 2^s to nearest, ties away from zero; s = 0 returns v.
constexpr int64_t round_shift(int64_t v, int s) {
  return s <= 0 ? v : (v + (int64_t(1) << (s - 1)) + (v < 0 ? -1 : 0)) >> s;
}
/// a b / 2^30 to nearest, ties up (inside a kernel the tie rule does not matter; the symmetric
/// rule is applied where a result is rounded to the format). Operands and result in int32: one
/// 32 x 32 -> 64 multiply (SMULL) on the Cortex-M3, for |a b| < 2^61.
constexpr int32_t mul_q30(int32_t a, int32_t b) {
  return static_cast<int32_t>((int64_t(a) * b + (int64_t(1) << (kQ - 1))) >> kQ);
}
/// 2^30 / n, rounded: the series' coefficients, folded at compile time.
constexpr int32_t inv_q30(int64_t n) { return static_cast<int32_t>((kOneQ30 + n / 2) / n); }
/// Q30 value -> format with F fraction bits (F <= 30), rounded.
constexpr int64_t q30_to_format(int64_t v, int frac_bits) { return round_shift(v, kQ - frac_bits); }

// --- sin and cos --------------------------------------------------------------------------------

/// |x| (raw, F fraction bits) in turns, mod 1, in units of 2^-32 turn: |x| 2^-F / (2 pi) 2^32 =
/// |x| (2^64 / 2 pi) / 2^(32 + F). The 62-bit constant goes in two 32-bit halves so that every
/// product fits 64 bits; the dropped low bits cost under one unit (1.5e-9 rad) for any |x|.
constexpr uint32_t turn_phase(uint32_t ax, int frac_bits) {
  const uint64_t hi = kTurnPerRadQ64 >> 32, lo = kTurnPerRadQ64 & 0xFFFFFFFFu;
  const uint64_t t = uint64_t(ax) * hi + ((uint64_t(ax) * lo) >> 32);  // |x| C / 2^32 < 2^62
  return static_cast<uint32_t>((t + (uint64_t(1) << (frac_bits - 1))) >> frac_bits);
}

struct SinCosQ30 {
  int32_t s, c;
};

/// sin r and cos r, |r| <= pi/4 in Q30: Taylor to r^11 and r^10 (the next terms are 7e-12 and
/// 1.1e-10 at pi/4, under a Q30 unit).
constexpr SinCosQ30 sincos_kernel(int32_t r) {
  const int32_t r2 = mul_q30(r, r);
  int32_t ps = -inv_q30(39916800);           // -1/11!
  ps = inv_q30(362880) + mul_q30(r2, ps);    // 1/9!
  ps = -inv_q30(5040) + mul_q30(r2, ps);     // -1/7!
  ps = inv_q30(120) + mul_q30(r2, ps);       // 1/5!
  ps = -inv_q30(6) + mul_q30(r2, ps);        // -1/3!
  int32_t pc = -inv_q30(3628800);            // -1/10!
  pc = inv_q30(40320) + mul_q30(r2, pc);     // 1/8!
  pc = -inv_q30(720) + mul_q30(r2, pc);      // -1/6!
  pc = inv_q30(24) + mul_q30(r2, pc);        // 1/4!
  pc = -inv_q30(2) + mul_q30(r2, pc);        // -1/2!
  return {r + mul_q30(mul_q30(r, r2), ps), static_cast<int32_t>(kOneQ30 + mul_q30(r2, pc))};
}

/// sin and cos of |x| (raw, F fraction bits) in Q30: the nearest quadrant k of the phase, the
/// remainder d (|d| <= 1/8 turn) to radians, the kernel, and the quadrant's symmetry.
constexpr SinCosQ30 sincos_abs(uint32_t ax, int frac_bits) {
  const uint32_t phase = turn_phase(ax, frac_bits);
  const uint32_t k = ((phase + (1u << 29)) >> 30) & 3u;  // wraps past a whole turn on purpose
  const int32_t d = static_cast<int32_t>(phase - (k << 30));
  const int32_t r = static_cast<int32_t>(round_shift(int64_t(d) * kHalfPiQ32, 32));  // d 2 pi / 2^32 rad, in Q30
  const SinCosQ30 v = sincos_kernel(r);
  switch (k) {
    case 0: return {v.s, v.c};
    case 1: return {v.c, -v.s};
    case 2: return {-v.s, -v.c};
    default: return {-v.c, v.s};
  }
}

// --- atan -----------------------------------------------------------------------------------------

/// atan t for |t| <= tan(pi/12) in Q30: Taylor to t^13 (the next term is 2e-10 at the end).
constexpr int32_t atan_kernel(int32_t t) {
  const int32_t t2 = mul_q30(t, t);
  int32_t p = inv_q30(13);
  p = -inv_q30(11) + mul_q30(t2, p);
  p = inv_q30(9) + mul_q30(t2, p);
  p = -inv_q30(7) + mul_q30(t2, p);
  p = inv_q30(5) + mul_q30(t2, p);
  p = -inv_q30(3) + mul_q30(t2, p);
  return t + mul_q30(mul_q30(t, t2), p);
}

inline int leading_zeros(uint32_t v) { return v == 0 ? 32 : __builtin_clz(v); }

/// atan(mn / mx) in Q30 for 0 <= mn <= mx, mx > 0 (the first octant). Above tan(pi/12) by
/// atan z = pi/6 + atan((sqrt3 z - 1)/(sqrt3 + z)), written on mn and mx so that one division serves.
inline int64_t atan_octant(uint32_t mn, uint32_t mx) {
  const int s = leading_zeros(mx) - 1;  // mx to [2^30, 2^31): the quotients keep 30 bits
  const int64_t a = int64_t(mn) << s, b = int64_t(mx) << s;
  if ((a << 32) <= kTanTwelfthPiQ32 * b) return atan_kernel(static_cast<int32_t>(div_round_32(a << kQ, b)));
  const int64_t num = kSqrt3Q30 * a - (b << kQ);  // in (-b 2^30, 0.74 b 2^30): |num| < 2^61
  const int64_t den = kSqrt3Q30 * b + (a << kQ);  // < 2^62.5
  // t in Q31 as num / (den 2^-31), the divisor in 32 bits, then to Q30.
  const int64_t t_q31 = div_round_32(num, round_shift(den, 31));
  return kSixthPiQ30 + atan_kernel(static_cast<int32_t>(round_shift(t_q31, 1)));
}

/// atan2 of raw values in Q30 (either sign, not both zero).
inline int64_t atan2_q30(int32_t y, int32_t x) {
  const uint32_t ay = y < 0 ? uint32_t(-int64_t(y)) : uint32_t(y);
  const uint32_t ax = x < 0 ? uint32_t(-int64_t(x)) : uint32_t(x);
  int64_t a = ay <= ax ? atan_octant(ay, ax) : kHalfPiQ30 - atan_octant(ax, ay);
  if (x < 0) a = kPiQ30 - a;
  return y < 0 ? -a : a;
}

// --- exp, log2 ------------------------------------------------------------------------------------

/// e^r for |r| <= 0.35 in Q30: Taylor to r^9 (the next term is 2.7e-11).
constexpr int32_t exp_kernel(int32_t r) {
  int32_t p = inv_q30(362880);          // 1/9!
  p = inv_q30(40320) + mul_q30(r, p);   // 1/8!
  p = inv_q30(5040) + mul_q30(r, p);
  p = inv_q30(720) + mul_q30(r, p);
  p = inv_q30(120) + mul_q30(r, p);
  p = inv_q30(24) + mul_q30(r, p);
  p = inv_q30(6) + mul_q30(r, p);
  p = inv_q30(2) + mul_q30(r, p);
  p = static_cast<int32_t>(kOneQ30) + mul_q30(r, p);  // 1/1!
  return static_cast<int32_t>(kOneQ30 + mul_q30(r, p));
}

/// p 2^k (p in Q30, 0 < p < 2^31) as a raw value with F fraction bits, or -1 if it exceeds int32.
constexpr int64_t scale_pow2(int64_t p, int k, int frac_bits) {
  const int shift = k + frac_bits - kQ;
  if (shift >= 32) return -1;
  if (shift >= 0) {
    const int64_t v = p << shift;
    return v > INT32_MAX ? -1 : v;
  }
  return shift < -40 ? 0 : round_shift(p, -shift);
}

/// e^x for x in Q30 (|x| < 2^40): x = k ln2 + r, |r| <= ln2/2 + a little; returns e^r in Q30 and k.
struct Pow2Q30 {
  int64_t p;
  int k;
};
constexpr Pow2Q30 exp_split(int64_t x) {
  const int k = static_cast<int>(round_shift(round_shift(x, 14) * kInvLn2Q16, 32));  // x / ln2
  const int64_t r = x - round_shift(int64_t(k) * kLn2Q56, 56 - kQ);
  return {exp_kernel(static_cast<int32_t>(r)), k};
}

/// 2^y for y in Q30: y = k + f, |f| <= 1/2, 2^f = e^(f ln2).
constexpr Pow2Q30 exp2_split(int64_t y) {
  const int64_t k = round_shift(y, kQ);
  const int32_t f = static_cast<int32_t>(y - shl(k, kQ));
  return {exp_kernel(mul_q30(f, static_cast<int32_t>(kLn2Q30))), static_cast<int>(k)};
}

/// log2 of ax 2^-F (ax > 0) in Q30: ax = m 2^e with m in [1/sqrt2, sqrt2), z = (m - 1)/(m + 1) in
/// [-0.172, 0.172], ln m = 2 (z + z^3/3 + ... + z^11/11) (the next term is 1.7e-10).
inline int64_t log2_q30(uint32_t ax, int frac_bits) {
  const int msb = 31 - leading_zeros(ax);
  int64_t m = int64_t(ax) << (kQ - msb);  // [1, 2) in Q30
  int e = msb - frac_bits;
  int64_t c = kOneQ30;
  if (m >= kSqrt2Q30) {
    c = 2 * kOneQ30;  // m/2 - 1 over m/2 + 1, without losing m's last bit
    ++e;
  }
  const int32_t z = static_cast<int32_t>(div_round_32(shl(m - c, kQ), m + c));
  const int32_t z2 = mul_q30(z, z);
  int32_t p = inv_q30(11);
  p = inv_q30(9) + mul_q30(z2, p);
  p = inv_q30(7) + mul_q30(z2, p);
  p = inv_q30(5) + mul_q30(z2, p);
  p = inv_q30(3) + mul_q30(z2, p);
  const int32_t ln_m = 2 * (z + mul_q30(mul_q30(z, z2), p));
  return shl(e, kQ) + mul_q30(ln_m, static_cast<int32_t>(kLog2eQ30));
}

// --- sqrt -----------------------------------------------------------------------------------------

/// floor(sqrt(n)) and n - floor(sqrt(n))^2, digit by digit (two bits of n per step).
struct IsqrtResult {
  uint64_t root, rem;
};
constexpr IsqrtResult isqrt64(uint64_t n) {
  uint64_t rem = n, root = 0, bit = uint64_t(1) << 62;
  while (bit > rem) bit >>= 2;
  while (bit != 0) {
    if (rem >= root + bit) {
      rem -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  return {root, rem};
}

/// The same for n = hi 2^32 + lo < 2^56 on 32-bit words (the remainder stays below 2^30): about
/// half the work of isqrt64 on a 32-bit core.
constexpr IsqrtResult isqrt_words(uint32_t hi, uint32_t lo) {
  uint32_t root = 0, rem = 0;
  const uint32_t words[2] = {hi, lo};
  for (int w = 0; w < 2; ++w) {
    uint32_t bits = words[w];
    int pairs = 16;
    if (w == 0 && root == 0) {  // skip the leading zero pairs of the top word
      const int lead = hi == 0 ? 32 : __builtin_clz(hi);
      pairs -= lead / 2;
      bits <<= (lead / 2) * 2 % 32;
      if (lead == 32) pairs = 0;
    }
    for (int i = 0; i < pairs; ++i) {
      rem = (rem << 2) | (bits >> 30);
      bits <<= 2;
      const uint32_t trial = (root << 2) | 1u;
      if (rem >= trial) {
        rem -= trial;
        root = (root << 1) | 1u;
      } else {
        root <<= 1;
      }
    }
  }
  return {root, rem};
}

}  // namespace quv::fixed_detail
