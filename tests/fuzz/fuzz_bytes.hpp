#pragma once
// The fuzzer's input read as a stream of values. Past the end every read gives zeros, so a target
// never has to test the length before a read: a short input is a run that ends early, not an error.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace quv::fuzz {

class FuzzBytes {
 public:
  FuzzBytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  bool empty() const { return pos_ >= n_; }
  std::size_t left() const { return empty() ? 0 : n_ - pos_; }

  std::uint8_t u8() { return pos_ < n_ ? p_[pos_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return static_cast<std::uint64_t>(u32()) | (static_cast<std::uint64_t>(u32()) << 32); }
  bool flag() { return (u8() & 1u) != 0; }
  /// Any 32 bits as a float: NaNs, infinities and subnormals included.
  float raw_float() {
    const std::uint32_t b = u32();
    float f;
    std::memcpy(&f, &b, sizeof f);
    return f;
  }
  /// Mostly a plausible value (a signed byte times `scale`), now and then any float: the fuzzer
  /// reaches the states where the values are used as well as the checks that refuse them.
  float value(float scale) {
    const std::uint8_t sel = u8();
    if (sel >= 0xF0u) return raw_float();
    return static_cast<float>(static_cast<std::int8_t>(u8())) * scale;
  }
  /// Copies up to n bytes to out and returns how many there were; the rest of out is zeroed.
  std::size_t bytes(std::uint8_t* out, std::size_t n) {
    const std::size_t k = n < left() ? n : left();
    if (k) std::memcpy(out, p_ + pos_, k);
    if (k < n) std::memset(out + k, 0, n - k);
    pos_ += k;
    return k;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
};

}  // namespace quv::fuzz
