#pragma once
// decode -> encode -> decode for one DroneCAN type: whatever payload decodes must encode again
// (into kMaxPayloadLen bytes), that encoding must decode, to the same message field by field, and
// encoding that message must give the same bytes once more. same_message(a, b) is the target's
// own field-by-field comparison of the type (messages and services each have theirs).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"

namespace quv::fuzz {

/// The first field in which two decoded messages differ, or nullptr.
class Differ {
 public:
  template <class T> void eq(const char* name, const T& a, const T& b) {
    if (!first_ && !(a == b)) first_ = name;
  }
  /// Floats: the same bits, or NaN both (a half-precision NaN's payload may change through float).
  void eq(const char* name, float a, float b) {
    std::uint32_t x, y;
    std::memcpy(&x, &a, sizeof x);
    std::memcpy(&y, &b, sizeof y);
    if (!first_ && x != y && !(std::isnan(a) && std::isnan(b))) first_ = name;
  }
  template <class T> void array(const char* name, const T* a, const T* b, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) eq(name, a[i], b[i]);
  }
  const char* first() const { return first_; }

 private:
  const char* first_ = nullptr;
};

template <class T> void same_message(const T& a, const T& b, Differ& d);

template <class T> void round_trip(const std::uint8_t* data, std::size_t size, const char* type_name) {
  T first;
  if (!decode(data, size, first)) return;  // refused: a handled error
  std::uint8_t wire[T::kMaxPayloadLen + 1] = {};
  std::size_t wire_len = 0;
  QUV_FUZZ_CHECK(encode(first, wire, T::kMaxPayloadLen, wire_len), "%s decoded from %zu bytes does not encode",
                 type_name, size);
  QUV_FUZZ_CHECK(wire_len <= T::kMaxPayloadLen, "%s encoded to %zu bytes", type_name, wire_len);
  T second;
  QUV_FUZZ_CHECK(decode(wire, wire_len, second), "%s: its own encoding (%zu bytes) does not decode", type_name,
                 wire_len);
  Differ d;
  same_message(first, second, d);
  QUV_FUZZ_CHECK(d.first() == nullptr, "%s: field %s differs after encode and decode", type_name, d.first());
  std::uint8_t again[T::kMaxPayloadLen + 1] = {};
  std::size_t again_len = 0;
  QUV_FUZZ_CHECK(encode(second, again, T::kMaxPayloadLen, again_len), "%s: re-decoded message does not encode",
                 type_name);
  QUV_FUZZ_CHECK(again_len == wire_len && std::memcmp(again, wire, wire_len) == 0,
                 "%s: the same message encodes to other bytes (%zu, then %zu)", type_name, wire_len, again_len);
}

}  // namespace quv::fuzz
