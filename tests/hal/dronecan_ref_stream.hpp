#pragma once
// An independent DSDL bit stream for the service tests' expected payloads: written from the rule's
// wording in the facts file (§1.6), one bit at a time, with none of the codec's code.
//   "Split the N-bit value into little-endian chunks: chunk k = bits [8k .. 8k+7] of v; the last
//    chunk holds the remaining N mod 8 most-significant bits. Append the chunks in order, each
//    MSB-first with its own width. Stream bit i lives in byte i/8, at bit position 7 - (i mod 8).
//    Zero-pad the end to a byte boundary."
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace quv::dronecan::test {

class RefStream {
 public:
  /// An N-bit field holding the low N bits of v (two's complement for signed values).
  RefStream& put(std::uint64_t v, unsigned n) {
    for (unsigned k = 0; 8 * k < n; ++k) {
      const unsigned width = n - 8 * k >= 8 ? 8 : n - 8 * k;
      for (unsigned b = width; b-- > 0;) bits_.push_back(((v >> (8 * k + b)) & 1u) != 0);
    }
    return *this;
  }
  RefStream& put_signed(std::int64_t v, unsigned n) { return put(static_cast<std::uint64_t>(v), n); }
  RefStream& put_float32(float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, sizeof u);
    return put(u, 32);
  }
  RefStream& pad(unsigned n) { return put(0, n); }  // a voidN field
  /// Bytes, each a uint8 element of an array.
  RefStream& text(const std::string& s) {
    for (unsigned char c : s) put(c, 8);
    return *this;
  }
  std::size_t bit_count() const { return bits_.size(); }
  std::vector<std::uint8_t> bytes() const {
    std::vector<std::uint8_t> out((bits_.size() + 7) / 8, 0);
    for (std::size_t i = 0; i < bits_.size(); ++i)
      if (bits_[i]) out[i / 8] = static_cast<std::uint8_t>(out[i / 8] | (1u << (7 - i % 8)));
    return out;
  }

 private:
  std::vector<bool> bits_;
};

}  // namespace quv::dronecan::test
