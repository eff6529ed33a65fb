#pragma once
// Fixed<F>: a signed Q(31-F).F number in an int32_t, the scalar for MCUs without an FPU (the
// Cortex-M3 has no floating point; soft float costs ~15x). docs/fixed_point.md has the formats,
// the error bounds and the range table of the law's quantities.
//
// Arithmetic: + - * / and negation saturate at +-kMaxRaw LSB. The range is symmetric (the raw
// value INT32_MIN is never produced), so negation and abs cannot overflow and -(a*b) == (-a)*b
// exactly. Products and quotients are formed exactly in int64 and rounded once to the nearest LSB,
// ties away from zero (the symmetric rule: an odd function stays odd to the last bit). Division
// uses 32-bit divides only (fixed_divide.hpp): the Cortex-M3 has no 64-bit divide.
//
// Saturation never goes unnoticed, without globals: every value carries sticky flags (FixedFlag),
// and every operation ORs its operands' flags into its result and adds its own. A controller output
// with flags set was fed by a saturation (or a division by zero, or an invalid input) somewhere
// upstream; the controller can count such outputs and clear the flags of its state
// (without_flags()) once counted. Comparisons look at the value only.
//
// Conversions: from double/float to nearest, ties away from zero, saturating (+-inf gives +-max
// with kFixOverflow; NaN gives 0 with kFixInvalid). To double exactly; to float rounded to nearest;
// to int toward zero, as C++ converts a float. The floating-point conversions are for the
// boundaries (parameters at start-up or at compile time, logs, tests); nothing else here uses
// floating point.
//
// Relies on GCC/Clang's arithmetic right shift of negative integers (implementation-defined before
// C++20, arithmetic on every compiler this project builds with).
#include <cstdint>
#include <type_traits>

#include "quv/control/fixed_divide.hpp"

namespace quv {

enum FixedFlag : uint8_t {
  kFixOverflow = 1u << 0,   // a result beyond +-max was saturated to it
  kFixDivByZero = 1u << 1,  // x / 0, pow(0, e < 0): the value is +-max (0 for 0/0)
  kFixInvalid = 1u << 2,    // NaN converted, or outside a function's domain (sqrt(x < 0)): value 0
};

/// The flags under which sm::isfinite() is false: where IEEE arithmetic would have given an
/// infinity or a NaN, so that the law's NaN/Inf checks reject the step as they do in float.
/// A plain saturation is finite (it is counted instead).
inline constexpr uint8_t kFixNonFinite = kFixDivByZero | kFixInvalid;

template <int FracBits> class Fixed {
  static_assert(FracBits >= 1 && FracBits <= 29, "Q(31-F).F with 1 <= F <= 29 (pi must fit)");

 public:
  static constexpr int kFracBits = FracBits;
  static constexpr int32_t kMaxRaw = INT32_MAX;  // and -kMaxRaw: symmetric
  static constexpr int64_t kOne = int64_t(1) << FracBits;

  constexpr Fixed() = default;
  template <class I, std::enable_if_t<std::is_integral<I>::value && !std::is_same<I, bool>::value, int> = 0>
  explicit constexpr Fixed(I n) : Fixed(from_integer(clamp_to_int64(n))) {}
  explicit constexpr Fixed(double x) : Fixed(from_double(x)) {}
  explicit constexpr Fixed(float x) : Fixed(from_float(x)) {}
  /// From another format: rounded to nearest (ties away from zero), saturating, flags kept.
  template <int G, std::enable_if_t<G != FracBits, int> = 0>
  explicit constexpr Fixed(Fixed<G> o) : Fixed(convert(o)) {}

  /// The value raw * 2^-F, saturated to +-kMaxRaw (with kFixOverflow) if it does not fit.
  static constexpr Fixed from_raw(int64_t raw, uint8_t flags = 0) {
    if (raw > kMaxRaw) return Fixed(kMaxRaw, static_cast<uint8_t>(flags | kFixOverflow));
    if (raw < -int64_t(kMaxRaw)) return Fixed(-kMaxRaw, static_cast<uint8_t>(flags | kFixOverflow));
    return Fixed(static_cast<int32_t>(raw), flags);
  }
  static constexpr Fixed max() { return Fixed(kMaxRaw, 0); }
  static constexpr Fixed lowest() { return Fixed(-kMaxRaw, 0); }
  static constexpr Fixed lsb() { return Fixed(1, 0); }

  constexpr int32_t raw() const { return raw_; }
  constexpr uint8_t flags() const { return flags_; }
  constexpr Fixed without_flags() const { return Fixed(raw_, 0); }
  constexpr Fixed with_flags(uint8_t f) const { return Fixed(raw_, static_cast<uint8_t>(flags_ | f)); }

  constexpr double to_double() const { return static_cast<double>(raw_) / static_cast<double>(kOne); }
  // raw rounded to float once, then an exact power of two: what the exact double would round to,
  // without double arithmetic (soft float on every Cortex-M this runs on).
  constexpr float to_float() const { return static_cast<float>(raw_) * (1.0f / static_cast<float>(kOne)); }
  explicit constexpr operator double() const { return to_double(); }
  explicit constexpr operator float() const { return to_float(); }
  explicit constexpr operator int() const { return static_cast<int>(raw_ / kOne); }  // toward zero

  friend constexpr Fixed operator-(Fixed a) { return Fixed(-a.raw_, a.flags_); }
  friend constexpr Fixed operator+(Fixed a) { return a; }
  friend constexpr Fixed operator+(Fixed a, Fixed b) {
    return from_raw(int64_t(a.raw_) + b.raw_, static_cast<uint8_t>(a.flags_ | b.flags_));
  }
  friend constexpr Fixed operator-(Fixed a, Fixed b) {
    return from_raw(int64_t(a.raw_) - b.raw_, static_cast<uint8_t>(a.flags_ | b.flags_));
  }
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    return from_raw(round_shift(int64_t(a.raw_) * b.raw_, FracBits), static_cast<uint8_t>(a.flags_ | b.flags_));
  }
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    const uint8_t f = static_cast<uint8_t>(a.flags_ | b.flags_);
    if (b.raw_ == 0) {
      const uint8_t z = static_cast<uint8_t>(f | kFixDivByZero);
      return a.raw_ == 0 ? Fixed(0, z) : Fixed(a.raw_ > 0 ? kMaxRaw : -kMaxRaw, z);
    }
    const int64_t n = int64_t(a.raw_) * kOne;
    if (fixed_detail::quotient_exceeds_31_bits(n, b.raw_))
      return Fixed((a.raw_ < 0) != (b.raw_ < 0) ? -kMaxRaw : kMaxRaw, static_cast<uint8_t>(f | kFixOverflow));
    return from_raw(fixed_detail::div_round_32(n, b.raw_), f);
  }
  constexpr Fixed& operator+=(Fixed b) { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.raw_ >= b.raw_; }

  /// v / 2^s rounded to nearest, ties away from zero (s >= 1): adding half, less one for a
  /// negative v, then an arithmetic shift.
  static constexpr int64_t round_shift(int64_t v, int s) {
    return (v + (int64_t(1) << (s - 1)) + (v < 0 ? -1 : 0)) >> s;
  }

 private:
  template <int G> friend class Fixed;
  constexpr Fixed(int32_t raw, uint8_t flags) : raw_(raw), flags_(flags) {}

  // An unsigned 64-bit value above INT64_MAX would turn negative in the cast: it saturates first.
  template <class I> static constexpr int64_t clamp_to_int64(I n) {
    if (std::is_unsigned<I>::value && static_cast<uint64_t>(n) > uint64_t(INT64_MAX)) return INT64_MAX;
    return static_cast<int64_t>(n);
  }
  static constexpr Fixed from_integer(int64_t n) {
    if (n > (kMaxRaw >> FracBits)) return Fixed(kMaxRaw, kFixOverflow);
    if (n < -(kMaxRaw >> FracBits)) return Fixed(-kMaxRaw, kFixOverflow);
    return Fixed(static_cast<int32_t>(n * kOne), 0);
  }
  static constexpr Fixed from_double(double x) {
    if (x != x) return Fixed(0, kFixInvalid);
    const double scaled = x * static_cast<double>(kOne);  // exact: a power of two
    // The rounded value exceeds kMaxRaw from kMaxRaw + 1/2 on (exact in double), inf included.
    if (scaled >= double(kMaxRaw) + 0.5) return Fixed(kMaxRaw, kFixOverflow);
    if (scaled <= -(double(kMaxRaw) + 0.5)) return Fixed(-kMaxRaw, kFixOverflow);
    // Not floor(scaled + 1/2): that sum rounds up for the double just below a half. |scaled| < 2^31,
    // so the truncation and the fraction it leaves are exact.
    const double a = scaled < 0 ? -scaled : scaled;
    const int64_t whole = static_cast<int64_t>(a);
    const int64_t r = whole + (a - static_cast<double>(whole) >= 0.5 ? 1 : 0);
    return Fixed(static_cast<int32_t>(scaled < 0 ? -r : r), 0);
  }
  // The same rule in single precision, for the MCU's float app (no double on the path): the same
  // result as from_double(double(x)). A float below 2^31 in magnitude is at most 2^31 - 128, so
  // it fits; the fraction of one below 2^24 is exact, and one above has none.
  static constexpr Fixed from_float(float x) {
    if (x != x) return Fixed(0, kFixInvalid);
    const float scaled = x * static_cast<float>(kOne);  // exact: a power of two
    if (scaled >= 2147483648.0f) return Fixed(kMaxRaw, kFixOverflow);
    if (scaled <= -2147483648.0f) return Fixed(-kMaxRaw, kFixOverflow);
    const float a = scaled < 0 ? -scaled : scaled;
    const int32_t whole = static_cast<int32_t>(a);
    const int32_t r = whole + (a - static_cast<float>(whole) >= 0.5f ? 1 : 0);
    return Fixed(scaled < 0 ? -r : r, 0);
  }
  template <int G> static constexpr Fixed convert(Fixed<G> o) {
    if (G > FracBits) return from_raw(round_shift(o.raw_, G > FracBits ? G - FracBits : 1), o.flags_);
    return from_raw(int64_t(o.raw_) * (int64_t(1) << (FracBits > G ? FracBits - G : 0)), o.flags_);
  }

  int32_t raw_ = 0;
  uint8_t flags_ = 0;
};

}  // namespace quv
