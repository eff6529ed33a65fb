// format_frame / format_command against hand-written lines. The frame lines are the examples of
// documents describing the Lawicel format: the Linux slcan driver's header comment ("t1230",
// "t4563112233", "T12ABCDEF2AA55", "r1230"), the Titan USB-2CAN manual §8.3.5-8.3.6
// ("t00231199FF", "r0023"), and the esd CAN-USB/Micro manual ("t123499887766").
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "quv/slcan/slcan_format.hpp"

namespace quv::slcan {
namespace {

hal::CanFrame frame(uint32_t id, bool extended, std::vector<uint8_t> data, bool rtr = false) {
  hal::CanFrame f;
  f.id = id;
  f.extended = extended;
  f.rtr = rtr;
  f.len = static_cast<uint8_t>(data.size());
  if (!data.empty()) std::memcpy(f.data, data.data(), data.size());  // data() may be null
  return f;
}

std::string line_of(const hal::CanFrame& f) {
  char buf[64];
  const size_t n = format_frame(f, buf, sizeof buf);
  return std::string(buf, n);
}

TEST(SlcanFormat, StandardDataFramesFromTheDocuments) {
  EXPECT_EQ("t1230\r", line_of(frame(0x123, false, {})));
  EXPECT_EQ("t4563112233\r", line_of(frame(0x456, false, {0x11, 0x22, 0x33})));
  EXPECT_EQ("t00231199FF\r", line_of(frame(0x002, false, {0x11, 0x99, 0xFF})));
  EXPECT_EQ("t123499887766\r", line_of(frame(0x123, false, {0x99, 0x88, 0x77, 0x66})));
  EXPECT_EQ("t7FF80102030405060708\r", line_of(frame(0x7FF, false, {1, 2, 3, 4, 5, 6, 7, 8})));
}

TEST(SlcanFormat, ExtendedDataFrames) {
  EXPECT_EQ("T12ABCDEF2AA55\r", line_of(frame(0x12ABCDEF, true, {0xAA, 0x55})));
  EXPECT_EQ("T000000000\r", line_of(frame(0, true, {})));
  EXPECT_EQ("T1FFFFFFF81122334455667788\r",
            line_of(frame(0x1FFFFFFF, true, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88})));
}

TEST(SlcanFormat, RemoteFramesCarryTheLengthAndNoData) {
  EXPECT_EQ("r1230\r", line_of(frame(0x123, false, {}, true)));
  EXPECT_EQ("r0023\r", line_of(frame(0x002, false, {0xAA, 0xBB, 0xCC}, true)));  // data bytes are not written
  EXPECT_EQ("R1FFFFFFF8\r", line_of(frame(0x1FFFFFFF, true, {1, 2, 3, 4, 5, 6, 7, 8}, true)));
}

TEST(SlcanFormat, HexIsUppercase) {
  EXPECT_EQ("T0ABCDEF03ABCDEF\r", line_of(frame(0x0ABCDEF0, true, {0xAB, 0xCD, 0xEF})));
}

TEST(SlcanFormat, TimestampFollowsTheData) {
  char buf[64];
  size_t n = format_frame_with_timestamp(frame(0x123, false, {0x55}), 0xEA5F, buf, sizeof buf);
  EXPECT_EQ("t123155EA5F\r", std::string(buf, n));
  n = format_frame_with_timestamp(frame(0x123, false, {}, true), 7, buf, sizeof buf);
  EXPECT_EQ("r12300007\r", std::string(buf, n));
}

TEST(SlcanFormat, FramesWithoutAClassicLineAreRefused) {
  char buf[64];
  hal::CanFrame fd = frame(0x123, true, {1});
  fd.fd = true;
  EXPECT_EQ(0u, format_frame(fd, buf, sizeof buf));
  hal::CanFrame err = frame(0x123, true, {1});
  err.error = true;
  EXPECT_EQ(0u, format_frame(err, buf, sizeof buf));
  hal::CanFrame long_frame = frame(0x123, true, {1, 2, 3, 4, 5, 6, 7, 8});
  long_frame.len = 9;
  EXPECT_EQ(0u, format_frame(long_frame, buf, sizeof buf));
  EXPECT_EQ(0u, format_frame(frame(0x800, false, {}), buf, sizeof buf));
  EXPECT_EQ(0u, format_frame(frame(0x20000000, true, {}), buf, sizeof buf));
}

TEST(SlcanFormat, TooSmallABufferWritesNothing) {
  const hal::CanFrame f = frame(0x456, false, {0x11, 0x22, 0x33});  // "t4563112233\r": 12 chars
  char buf[16];
  std::memset(buf, '#', sizeof buf);
  EXPECT_EQ(0u, format_frame(f, buf, 11));
  EXPECT_EQ(std::string(16, '#'), std::string(buf, 16));
  EXPECT_EQ(12u, format_frame(f, buf, 12));
  EXPECT_EQ(0u, format_frame_with_timestamp(f, 1, buf, 15));
  EXPECT_EQ(16u, format_frame_with_timestamp(f, 1, buf, 16));
}

TEST(SlcanFormat, TheLongestLineFitsTheDeclaredMaximum) {
  char buf[kMaxFrameLineLength];
  const hal::CanFrame f = frame(0x1FFFFFFF, true, {1, 2, 3, 4, 5, 6, 7, 8});
  EXPECT_EQ(kMaxFrameLineLength, format_frame_with_timestamp(f, 0xFFFF, buf, sizeof buf));
}

std::string command_line(Command c, uint32_t arg = 0) {
  char buf[16];
  const size_t n = format_command(c, arg, buf, sizeof buf);
  return std::string(buf, n);
}

TEST(SlcanFormat, Commands) {
  EXPECT_EQ("O\r", command_line(Command::kOpen));
  EXPECT_EQ("L\r", command_line(Command::kListenOnly));
  EXPECT_EQ("C\r", command_line(Command::kClose));
  EXPECT_EQ("V\r", command_line(Command::kVersion));
  EXPECT_EQ("v\r", command_line(Command::kSoftwareVersion));
  EXPECT_EQ("N\r", command_line(Command::kSerialNumber));
  EXPECT_EQ("F\r", command_line(Command::kStatusFlags));
  EXPECT_EQ("S0\r", command_line(Command::kBitrate, 0));
  EXPECT_EQ("S8\r", command_line(Command::kBitrate, 8));
  EXPECT_EQ("Z0\r", command_line(Command::kTimestamps, 0));
  EXPECT_EQ("Z1\r", command_line(Command::kTimestamps, 1));
  EXPECT_EQ("s031C\r", command_line(Command::kBitTiming, 0x031C));  // Lawicel's BTR0=03, BTR1=1C
  EXPECT_EQ("M00000000\r", command_line(Command::kAcceptanceCode, 0));
  EXPECT_EQ("mFFFFFFFF\r", command_line(Command::kAcceptanceMask, 0xFFFFFFFF));
}

TEST(SlcanFormat, CommandArgumentsOutOfRangeAreRefused) {
  EXPECT_EQ("", command_line(Command::kBitrate, 9));
  EXPECT_EQ("", command_line(Command::kTimestamps, 2));
  EXPECT_EQ("", command_line(Command::kBitTiming, 0x10000));
  char buf[2];
  EXPECT_EQ(0u, format_command(Command::kBitrate, 8, buf, sizeof buf));  // "S8\r" needs 3
}

TEST(SlcanFormat, BitrateCodesAreLawicelsTable) {
  const uint32_t table[] = {10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};
  for (int code = 0; code < 9; ++code) {
    EXPECT_EQ(code, bitrate_code(table[code]));
    EXPECT_EQ(table[code], bitrate_of_code(code));
  }
  EXPECT_EQ(-1, bitrate_code(750000));  // python-can's S7 (750k) is not Lawicel's (800k)
  EXPECT_EQ(-1, bitrate_code(83333));
  EXPECT_EQ(-1, bitrate_code(0));
  EXPECT_EQ(0u, bitrate_of_code(-1));
  EXPECT_EQ(0u, bitrate_of_code(9));
}

}  // namespace
}  // namespace quv::slcan
