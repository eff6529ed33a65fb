#pragma once
// Division of a 64-bit numerator by a 32-bit divisor with a 32-bit quotient, from 32-bit divides
// only: the Cortex-M3 has UDIV (32 / 32) but no 64-bit divide, and the C library's 64 / 64 routine
// costs about 90 instructions there. Long division in base 2^16 (Knuth, TAOCP vol. 2, 4.3.1,
// algorithm D, for a two-digit divisor): the divisor is shifted until its top bit is set, so that
// each 16-bit quotient digit estimated from the divisor's top digit is at most two too large.
#include <cstdint>

namespace quv::fixed_detail {

struct Quotient32 {
  uint32_t q, r;
};

/// floor(n / d) and n mod d, for d > 0 and n < d 2^32 (the quotient fits 32 bits).
constexpr Quotient32 udiv_64_32(uint64_t n, uint32_t d) {
  const int s = __builtin_clz(d);
  const uint32_t v = d << s;
  const uint64_t u = n << s;  // no bits lost: n < d 2^32
  const uint32_t v1 = v >> 16, v0 = v & 0xFFFFu;
  const uint32_t u32 = static_cast<uint32_t>(u >> 32), u1 = static_cast<uint32_t>(u) >> 16,
                 u0 = static_cast<uint32_t>(u) & 0xFFFFu;
  // One quotient digit of (top, next) / v, with `top` < v: the estimate from v1, then corrected.
  uint32_t q1 = u32 / v1, rhat = u32 - q1 * v1;
  while (q1 > 0xFFFFu || q1 * v0 > ((rhat << 16) | u1)) {
    --q1;
    rhat += v1;
    if (rhat > 0xFFFFu) break;
  }
  const uint32_t u21 = ((u32 << 16) | u1) - q1 * v;  // the partial remainder, < v
  uint32_t q0 = u21 / v1;
  rhat = u21 - q0 * v1;
  while (q0 > 0xFFFFu || q0 * v0 > ((rhat << 16) | u0)) {
    --q0;
    rhat += v1;
    if (rhat > 0xFFFFu) break;
  }
  const uint32_t r = ((u21 << 16) | u0) - q0 * v;
  return {(q1 << 16) | q0, r >> s};
}

/// n / d to nearest, ties away from zero, where |n / d| < 2^31 - 1/2 (checked by the caller):
/// magnitudes, one udiv_64_32, and the remainder's comparison with d / 2.
constexpr int64_t div_round_32(int64_t n, int64_t d) {
  const bool negative = (n < 0) != (d < 0);
  const uint64_t un = n < 0 ? uint64_t(-n) : uint64_t(n);
  const uint32_t ud = static_cast<uint32_t>(d < 0 ? -d : d);
  const Quotient32 qr = udiv_64_32(un, ud);
  const int64_t q = int64_t(qr.q) + (qr.r >= ud - qr.r ? 1 : 0);  // 2r >= d, without overflow
  return negative ? -q : q;
}

/// True when |n| / |d| (d != 0) is at least 2^31: beyond every int32 result.
constexpr bool quotient_exceeds_31_bits(int64_t n, int64_t d) {
  const uint64_t un = n < 0 ? uint64_t(-n) : uint64_t(n);
  const uint64_t ud = d < 0 ? uint64_t(-d) : uint64_t(d);
  return (un >> 31) >= ud;
}

/// n / d to nearest, ties away from zero, for 0 < d < 2^16 and |n| < 2^62: schoolbook division
/// by a one-digit divisor, a 32-bit word then two 16-bit digits, each remainder below d.
constexpr int64_t div_round_small(int64_t n, uint32_t d) {
  const uint64_t un = (n < 0 ? uint64_t(-n) : uint64_t(n)) + d / 2;
  const uint32_t hi = static_cast<uint32_t>(un >> 32), lo = static_cast<uint32_t>(un);
  const uint32_t q2 = hi / d;
  uint32_t t = ((hi % d) << 16) | (lo >> 16);
  const uint32_t q1 = t / d;
  t = ((t % d) << 16) | (lo & 0xFFFFu);
  const uint32_t q0 = t / d;
  const int64_t q = static_cast<int64_t>((uint64_t(q2) << 32) | (q1 << 16) | q0);
  return n < 0 ? -q : q;
}

}  // namespace quv::fixed_detail
