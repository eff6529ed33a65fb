#pragma once
// A line of text appended into a caller's fixed buffer, NUL-terminated, silently cut at its end:
// the texts the node puts in LogMessages (no printf, no heap, the same on the MCU).
#include <cstddef>
#include <cstdint>

namespace quv::fw {

class TextLine {
 public:
  TextLine(char* out, size_t capacity) : out_(out), cap_(capacity) {
    if (cap_ > 0) out_[0] = '\0';
  }
  TextLine& text(const char* s) {
    while (*s != '\0') put(*s++);
    return *this;
  }
  TextLine& dec(uint32_t v) {
    char d[10];
    int n = 0;
    do {
      d[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0);
    while (n > 0) put(d[--n]);
    return *this;
  }
  TextLine& hex(uint32_t v) {
    text("0x");
    for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(v >> shift) & 0xFu]);
    return *this;
  }
  size_t length() const { return len_; }

 private:
  void put(char c) {
    if (len_ + 1 >= cap_) return;
    out_[len_++] = c;
    out_[len_] = '\0';
  }
  char* out_;
  size_t cap_, len_ = 0;
};

}  // namespace quv::fw
