#include "quv/fw/text_line.hpp"

namespace quv::fw {

TextLine::TextLine(char* out, size_t capacity) : out_(out), cap_(capacity) {
  if (cap_ > 0) out_[0] = '\0';
}

TextLine& TextLine::text(const char* s) {
  while (*s != '\0') put(*s++);
  return *this;
}

TextLine& TextLine::dec(uint32_t v) {
  char d[10];
  int n = 0;
  do {
    d[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) put(d[--n]);
  return *this;
}

TextLine& TextLine::hex(uint32_t v) {
  text("0x");
  for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(v >> shift) & 0xFu]);
  return *this;
}

void TextLine::put(char c) {
  if (len_ + 1 >= cap_) return;
  out_[len_++] = c;
  out_[len_] = '\0';
}

}  // namespace quv::fw
