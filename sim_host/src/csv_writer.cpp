#include "quv/sim/csv_writer.hpp"

#include <charconv>
#include <cstring>

namespace quv::sim {

namespace {
// 1 MiB: an 800 s run's 80,001 rows (about 30 MB) go out in some thirty writes.
constexpr std::size_t kBufferBytes = std::size_t(1) << 20;
}  // namespace

char* put_number(char* out, double x) {
  // Without a format or precision, to_chars gives the shortest text that round-trips.
  return std::to_chars(out, out + kMaxNumberChars, x).ptr;
}

char* put_count(char* out, unsigned n) { return std::to_chars(out, out + kMaxCountChars, n).ptr; }

CsvWriter::CsvWriter(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "w")) {
  if (file_) buffer_.resize(kBufferBytes);
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

char* CsvWriter::reserve(std::size_t max_chars) {
  if (buffer_.size() - used_ < max_chars) flush();
  if (buffer_.size() < max_chars) buffer_.resize(max_chars);
  return buffer_.data() + used_;
}

void CsvWriter::line(const char* text) {
  const std::size_t n = std::strlen(text);
  char* at = reserve(n + 1);
  std::memcpy(at, text, n);
  at[n] = '\n';
  commit(at + n + 1);
}

void CsvWriter::flush() {
  if (used_ > 0 && std::fwrite(buffer_.data(), 1, used_, file_) != used_) write_failed_ = true;
  used_ = 0;
}

std::string CsvWriter::finish() {
  if (!file_) return "cannot write " + path_;
  flush();
  const bool ok = !write_failed_ && std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;  // a full disk may only show here
  file_ = nullptr;
  return ok && closed ? "" : "error while writing " + path_;
}

}  // namespace quv::sim
