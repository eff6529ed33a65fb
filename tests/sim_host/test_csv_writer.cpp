// The CSV number text and the buffered writer: every double's text reads back to the same bits
// (with std::from_chars and with strtod, as the C++ and the Python readers do), and a file larger
// than the writer's buffer comes out whole and in order.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "quv/hal/seeded_random.hpp"
#include "quv/sim/csv_writer.hpp"

namespace quv::sim {
namespace {

uint64_t bits_of(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
double from_bits(uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

std::string text_of(double x) {
  char buf[kMaxNumberChars];
  return std::string(buf, put_number(buf, x));
}

// The text of x must read back to x's own bits, with both readers, and use every character.
void expect_round_trip(double x) {
  const std::string t = text_of(x);
  ASSERT_LE(t.size(), kMaxNumberChars) << t;
  double back = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), back);
  EXPECT_EQ(r.ec, std::errc()) << t;
  EXPECT_EQ(r.ptr, t.data() + t.size()) << t;
  EXPECT_EQ(bits_of(back), bits_of(x)) << t;
  char* end = nullptr;
  const double by_strtod = std::strtod(t.c_str(), &end);
  EXPECT_EQ(end, t.c_str() + t.size()) << t;
  EXPECT_EQ(bits_of(by_strtod), bits_of(x)) << t;
}

TEST(PutNumber, SimpleValuesAreShort) {
  EXPECT_EQ(text_of(0.0), "0");
  EXPECT_EQ(text_of(-0.0), "-0");
  EXPECT_EQ(text_of(8.0), "8");
  EXPECT_EQ(text_of(0.3), "0.3");
  EXPECT_EQ(text_of(250.0), "250");
  EXPECT_EQ(text_of(1e-7), "1e-07");
  EXPECT_EQ(text_of(0.1 + 0.2), "0.30000000000000004");  // not 0.3: that would read back as another double
}

TEST(PutNumber, NonFiniteAreNamed) {
  EXPECT_EQ(text_of(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(text_of(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(text_of(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(PutNumber, ExtremesAndLongestRoundTrip) {
  for (double x : {std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::min(), -std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::denorm_min(), -2.2250738585072014e-308 * (1 - 1e-16),
                   1.0 / 3, -2.0 / 7, 1e16 + 2, 123456789.123456789, 9007199254740993.0})
    expect_round_trip(x);
  // The longest text there is: a sign, 17 digits, a point and a three-digit negative exponent.
  EXPECT_EQ(text_of(-std::numeric_limits<double>::min()), "-2.2250738585072014e-308");
  EXPECT_EQ(text_of(-std::numeric_limits<double>::min()).size(), kMaxNumberChars);
}

TEST(PutNumber, RandomBitPatternsAndSimulationLikeValuesRoundTrip) {
  hal::SeededRandom r(20261220);
  for (int i = 0; i < 200000; ++i) {
    const double any = from_bits(r.next());
    if (std::isfinite(any)) expect_round_trip(any);
    expect_round_trip((r.uniform() - 0.5) * 20.0);   // metres, radians
    expect_round_trip(i * 0.01);                      // the time column
    if (HasFailure()) return;                         // one report, not 200,000
  }
}

TEST(PutCount, Decimal) {
  char buf[kMaxCountChars];
  EXPECT_EQ(std::string(buf, put_count(buf, 0)), "0");
  EXPECT_EQ(std::string(buf, put_count(buf, 1024)), "1024");
  EXPECT_EQ(std::string(buf, put_count(buf, 0xFFFFFFFFu)), "4294967295");
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "quv_csv_writer_" + name; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(CsvWriter, ManyBuffersOfRowsComeOutWholeAndInOrder) {
  const std::string path = temp_path("big.csv");
  std::string expected = "a,b\n";
  {
    CsvWriter csv(path);
    ASSERT_TRUE(csv.ok());
    csv.line("a,b");
    for (unsigned i = 0; i < 300000; ++i) {  // about 6 MB: several times the buffer
      char* out = csv.reserve(kMaxCountChars + kMaxNumberChars + 2);
      char* start = out;
      out = put_count(out, i);
      *out++ = ',';
      out = put_number(out, i * 0.001);
      *out++ = '\n';
      expected.append(start, out);
      csv.commit(out);
    }
    ASSERT_EQ(csv.finish(), "");
  }
  const std::string got = read_all(path);
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_TRUE(got == expected);
}

TEST(CsvWriter, RowLargerThanTheBufferIsWritten) {
  const std::string path = temp_path("wide.csv");
  const std::string wide(3u << 20, 'x');
  CsvWriter csv(path);
  ASSERT_TRUE(csv.ok());
  csv.line("h");
  csv.line(wide.c_str());
  ASSERT_EQ(csv.finish(), "");
  EXPECT_EQ(read_all(path), "h\n" + wide + "\n");
}

TEST(CsvWriter, UnwritablePath) {
  const std::string path = ::testing::TempDir() + "quv_no_such_dir/x.csv";
  CsvWriter csv(path);
  EXPECT_FALSE(csv.ok());
  EXPECT_EQ(csv.finish(), "cannot write " + path);
}

TEST(CsvWriter, FullDiskIsReported) {
  std::FILE* probe = std::fopen("/dev/full", "w");  // Linux: opens, every write fails
  if (!probe) GTEST_SKIP() << "no /dev/full";
  std::fclose(probe);
  CsvWriter csv("/dev/full");
  ASSERT_TRUE(csv.ok());
  csv.line("t");
  EXPECT_EQ(csv.finish(), "error while writing /dev/full");
}

}  // namespace
}  // namespace quv::sim
