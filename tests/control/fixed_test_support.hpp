#pragma once
// Shared by the test_fixed_*.cpp files: the error of a Fixed result against a reference in
// long double, in LSB of its format, and the raw values a dense sweep visits.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "quv/control/fixed_point.hpp"

namespace fixed_test {

template <int F> long double lsb_error(quv::Fixed<F> got, long double want) {
  return std::fabs(static_cast<long double>(got.raw()) - std::ldexp(want, F));
}

template <int F> long double value(int64_t raw) { return std::ldexp(static_cast<long double>(raw), -F); }

/// Every `stride`-th raw value in [lo, hi], then `random_count` raw values drawn uniformly over the whole int32
/// range and as many log-uniformly in magnitude (both signs), then the edges.
inline std::vector<int32_t> sweep(int64_t lo, int64_t hi, int random_count, uint32_t seed = 7, int64_t stride = 1) {
  std::vector<int32_t> v;
  for (int64_t r = lo; r <= hi; r += stride) v.push_back(static_cast<int32_t>(r));
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int64_t> uniform(-INT32_MAX, INT32_MAX);
  std::uniform_real_distribution<double> exponent(0.0, 31.0);
  for (int i = 0; i < random_count; ++i) {
    v.push_back(static_cast<int32_t>(uniform(rng)));
    const int64_t m = static_cast<int64_t>(std::exp2(exponent(rng)));
    const int64_t c = m > INT32_MAX ? INT32_MAX : m;
    v.push_back(static_cast<int32_t>(i % 2 ? c : -c));
  }
  for (int64_t e : {int64_t(0), int64_t(1), int64_t(-1), int64_t(2), int64_t(-2), int64_t(INT32_MAX),
                    int64_t(-INT32_MAX), int64_t(INT32_MAX - 1), int64_t(-INT32_MAX + 1)})
    v.push_back(static_cast<int32_t>(e));
  return v;
}

/// The largest error seen, printed so that docs/fixed_point.md can quote it.
struct MaxError {
  const char* name;
  const char* unit = "LSB";
  long double worst = 0, at = 0;
  void see(long double err, long double x) {
    if (err > worst) {
      worst = err;
      at = x;
    }
  }
  ~MaxError() { std::printf("[measured] %s: max error %.4Lg %s (at x = %.9Lg)\n", name, worst, unit, at); }
};

}  // namespace fixed_test
