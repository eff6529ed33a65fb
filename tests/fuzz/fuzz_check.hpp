#pragma once
// A property of the code under test that does not hold: say which, where, and abort, which is
// what libFuzzer records as a finding (and keeps the input as crash-<sha1>). A handled error of
// the code (a false return, a rejection counted) is never reported through this.
#include <cstdio>
#include <cstdlib>

#define QUV_FUZZ_CHECK(cond, ...)                                                          \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "property violated: %s (%s:%d): ", #cond, __FILE__, __LINE__); \
      std::fprintf(stderr, __VA_ARGS__);                                                   \
      std::fprintf(stderr, "\n");                                                          \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)
