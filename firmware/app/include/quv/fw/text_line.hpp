#pragma once
// A line of text appended into a caller's fixed buffer, NUL-terminated, silently cut at its end:
// the texts the node puts in LogMessages and the measurement image prints (no printf, no heap,
// the same on the MCU). Out of line on purpose: at -O3 every inlined call unrolls its loops, and
// the texts are far off the step's path (describe_failsafe alone was 10 KB of flash inlined).
#include <cstddef>
#include <cstdint>

namespace quv::fw {

class TextLine {
 public:
  TextLine(char* out, size_t capacity);
  TextLine& text(const char* s);
  TextLine& dec(uint32_t v);
  TextLine& hex(uint32_t v);
  size_t length() const { return len_; }

 private:
  void put(char c);
  char* out_;
  size_t cap_, len_ = 0;
};

}  // namespace quv::fw
