#pragma once
// Writing numeric CSV files fast: each double as its shortest text that reads back to the same
// bits (std::to_chars), rows built in a buffer and written in large blocks. printf's %g spent more
// time turning an 800 s run into text than the simulation spent flying it (README, "Speed").
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace quv::sim {

/// The longest text put_number writes: "-2.2250738585072014e-308".
inline constexpr std::size_t kMaxNumberChars = 24;
/// The longest text put_count writes: 4294967295.
inline constexpr std::size_t kMaxCountChars = 10;

/// Writes x at `out` in the shortest form that strtod / std::from_chars / Python's float() read
/// back to exactly x ("nan", "inf", "-inf" for the non-finite); returns the end. `out` must have
/// kMaxNumberChars free.
char* put_number(char* out, double x);

/// Writes n in decimal at `out`; returns the end. `out` must have kMaxCountChars free.
char* put_count(char* out, unsigned n);

/// A CSV file being written: rows go to a buffer, the buffer to the file when it fills.
class CsvWriter {
 public:
  /// Opens `path` for writing; ok() says whether that worked.
  explicit CsvWriter(const std::string& path);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  bool ok() const { return file_ != nullptr; }

  /// Room for one row of at most `max_chars` characters: write into it, then call commit with
  /// the row's end. Flushes the buffer first if the row might not fit.
  char* reserve(std::size_t max_chars);
  void commit(char* end) { used_ = static_cast<std::size_t>(end - buffer_.data()); }

  /// A whole line as given (the header), followed by a newline.
  void line(const char* text);

  /// Writes what is left and closes the file; returns "" or the problem, naming `path`.
  std::string finish();

 private:
  void flush();
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  bool write_failed_ = false;
};

}  // namespace quv::sim
