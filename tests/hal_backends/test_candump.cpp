// candump log format: candump_line against hand-written lines, parse_candump_line round trips
// and rejections, and CandumpLogPort (one line per frame sent and received, the clock's time).
//
// Tests named CandumpStrictParsing.* pinned defects of hal/candump/src/candump_log.cpp, since
// fixed (each test's comment says what the old code did). The reference for the format is can-utils'
// lib.c (sprint_canframe / parse_canframe), which candump -l writes and canplayer reads.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "quv/hal/candump_log.hpp"
#include "quv/hal/loopback_bus.hpp"

namespace quv::hal {
namespace {

CanFrame ext(uint32_t id, std::vector<uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.len = static_cast<uint8_t>(bytes.size());
  if (!bytes.empty()) std::memcpy(f.data, bytes.data(), bytes.size());  // data() may be null
  return f;
}

CanFrame std11(uint32_t id, std::vector<uint8_t> bytes) {
  CanFrame f = ext(id, std::move(bytes));
  f.extended = false;
  return f;
}

std::string hex_0_to(int n) {  // "000102..." for bytes 0..n-1
  std::string s;
  char b[3];
  for (int i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02X", i);
    s += b;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// candump_line

TEST(CandumpLine, ExtendedClassicFrame) {
  const CanFrame f = ext(0x00040601, {0x00, 0x03, 0xA0, 0x31, 0x8F, 0x3F, 0xDF, 0xC0});
  EXPECT_EQ("(1.000000) vcan0 00040601#0003A0318F3FDFC0", candump_line(f, 1000000, "vcan0"));
  EXPECT_EQ("(0.000000) can1 1FFFFFFF#FF", candump_line(ext(0x1FFFFFFF, {0xFF}), 0, "can1"));
  EXPECT_EQ("(0.000001) vcan0 00000000#00", candump_line(ext(0, {0x00}), 1, "vcan0"));
}

TEST(CandumpLine, TimeIsSecondsAndSixDigitMicroseconds) {
  const CanFrame f = ext(0x10, {});
  EXPECT_EQ("(0.999999) vcan0 00000010#", candump_line(f, 999999, "vcan0"));
  EXPECT_EQ("(1234567.890123) vcan0 00000010#", candump_line(f, 1234567890123ull, "vcan0"));
  EXPECT_EQ("(1700000000.000042) vcan0 00000010#", candump_line(f, 1700000000000042ull, "vcan0"));
  EXPECT_EQ("(18446744073709.551615) vcan0 00000010#", candump_line(f, UINT64_MAX, "vcan0"));
}

TEST(CandumpLine, StandardIdsHaveThreeDigits) {
  EXPECT_EQ("(2.500000) vcan0 123#DEADBEEF", candump_line(std11(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), 2500000, "vcan0"));
  EXPECT_EQ("(2.500000) vcan0 005#01", candump_line(std11(0x5, {0x01}), 2500000, "vcan0"));
  EXPECT_EQ("(2.500000) vcan0 7FF#", candump_line(std11(0x7FF, {}), 2500000, "vcan0"));
  EXPECT_EQ("(2.500000) vcan0 000#0102030405060708",
            candump_line(std11(0, {1, 2, 3, 4, 5, 6, 7, 8}), 2500000, "vcan0"));
}

TEST(CandumpLine, IdsAreMaskedToTheirWidth) {
  EXPECT_EQ("(1.000000) vcan0 1FFFFFFF#", candump_line(ext(0xFFFFFFFF, {}), 1000000, "vcan0"));
  EXPECT_EQ("(1.000000) vcan0 7FF#", candump_line(std11(0xFFFF, {}), 1000000, "vcan0"));
}

TEST(CandumpLine, ZeroLengthFrames) {
  EXPECT_EQ("(1.000000) vcan0 00000001#", candump_line(ext(1, {}), 1000000, "vcan0"));
  EXPECT_EQ("(1.000000) vcan0 001#", candump_line(std11(1, {}), 1000000, "vcan0"));
}

TEST(CandumpLine, RemoteFrames) {
  CanFrame r = std11(0x123, {});
  r.rtr = true;
  EXPECT_EQ("(1.000000) vcan0 123#R", candump_line(r, 1000000, "vcan0"));
  CanFrame re = ext(0x00040601, {});
  re.rtr = true;
  EXPECT_EQ("(1.000000) vcan0 00040601#R", candump_line(re, 1000000, "vcan0"));
}

TEST(CandumpLine, FdFrames) {
  CanFrame f = ext(0x123, {});
  f.fd = true;
  f.len = 64;
  for (int i = 0; i < 64; ++i) f.data[i] = static_cast<uint8_t>(i);
  EXPECT_EQ(
      "(1.000000) vcan0 00000123##0"
      "000102030405060708090A0B0C0D0E0F101112131415161718191A1B1C1D1E1F"
      "202122232425262728292A2B2C2D2E2F303132333435363738393A3B3C3D3E3F",
      candump_line(f, 1000000, "vcan0"));
  f.len = 12;
  EXPECT_EQ("(1.000000) vcan0 00000123##0000102030405060708090A0B", candump_line(f, 1000000, "vcan0"));
  f.len = 0;
  EXPECT_EQ("(1.000000) vcan0 00000123##0", candump_line(f, 1000000, "vcan0"));
  CanFrame s = std11(0x7AB, {0xAA});
  s.fd = true;
  EXPECT_EQ("(1.000000) vcan0 7AB##0AA", candump_line(s, 1000000, "vcan0"));
}

// ---------------------------------------------------------------------------------------------
// parse_candump_line

TEST(ParseCandump, TheDocumentedLine) {
  CanFrame f;
  uint64_t t = 0;
  std::string iface;
  ASSERT_TRUE(parse_candump_line("(1.000000) vcan0 00040601#0003A0318F3FDFC0", f, t, iface));
  EXPECT_EQ(1000000u, t);
  EXPECT_EQ("vcan0", iface);
  EXPECT_EQ(0x00040601u, f.id);
  EXPECT_TRUE(f.extended);
  EXPECT_FALSE(f.rtr);
  EXPECT_FALSE(f.fd);
  EXPECT_FALSE(f.error);
  ASSERT_EQ(8, f.len);
  const uint8_t want[8] = {0x00, 0x03, 0xA0, 0x31, 0x8F, 0x3F, 0xDF, 0xC0};
  EXPECT_EQ(0, std::memcmp(want, f.data, 8));
}

TEST(ParseCandump, LowerCaseHexAndWhatCandumpAppends) {
  CanFrame f;
  uint64_t t = 0;
  std::string iface;
  ASSERT_TRUE(parse_candump_line("(1700000000.123456) can0 1abcdef0#deadbeef", f, t, iface));
  EXPECT_EQ(1700000000123456ull, t);
  EXPECT_EQ(0x1ABCDEF0u, f.id);
  ASSERT_EQ(4, f.len);
  EXPECT_EQ(0xDE, f.data[0]);
  EXPECT_EQ(0xEF, f.data[3]);
  // candump -l may append a direction flag (" T"/" R"); a trailing newline is common too.
  ASSERT_TRUE(parse_candump_line("(1.000000) vcan0 123#11 R", f, t, iface));
  EXPECT_EQ(1, f.len);
  ASSERT_TRUE(parse_candump_line("(1.000000) vcan0 123#11\n", f, t, iface));
  EXPECT_EQ(1, f.len);
}

// Random frames of every kind through candump_line and back. Remote frames are generated with
// len 0 only: see CandumpStrictParsing.RemoteFrameLengthIsLost for len > 0.
TEST(ParseCandump, RoundTripOfRandomFrames) {
  std::mt19937 rng(20240611u);
  const char* ifaces[] = {"vcan0", "can1", "slcan0", "c"};
  for (int n = 0; n < 5000; ++n) {
    CanFrame f;
    f.extended = rng() % 2 == 0;
    f.fd = rng() % 3 == 0;
    f.rtr = !f.fd && rng() % 8 == 0;
    f.id = static_cast<uint32_t>(rng()) & (f.extended ? CanFrame::kExtendedIdMask : 0x7FFu);
    f.len = f.rtr ? 0 : static_cast<uint8_t>(rng() % ((f.fd ? 64 : 8) + 1));
    for (int i = 0; i < f.len; ++i) f.data[i] = static_cast<uint8_t>(rng());
    const uint64_t t = (static_cast<uint64_t>(rng()) << 20) ^ rng();
    const std::string iface = ifaces[rng() % 4];

    const std::string line = candump_line(f, t, iface);
    CanFrame g;
    g.len = 99;
    uint64_t t2 = 0;
    std::string iface2;
    ASSERT_TRUE(parse_candump_line(line, g, t2, iface2)) << line;
    SCOPED_TRACE(line);
    ASSERT_EQ(t, t2);
    ASSERT_EQ(iface, iface2);
    ASSERT_EQ(f.id, g.id);
    ASSERT_EQ(f.extended, g.extended);
    ASSERT_EQ(f.rtr, g.rtr);
    ASSERT_EQ(f.fd, g.fd);
    ASSERT_FALSE(g.error);
    ASSERT_EQ(f.len, g.len);
    ASSERT_EQ(0, std::memcmp(f.data, g.data, f.len));
    ASSERT_EQ(line, candump_line(g, t2, iface2));  // and the line is stable
  }
}

TEST(ParseCandump, RejectsMalformedLines) {
  const char* bad[] = {
      "",
      "garbage",
      "(1.000000) vcan0",                          // no frame
      "(1.000000)",                                // nothing after the time
      "1.000000 vcan0 123#11",                     // no parentheses
      "(x.000000) vcan0 123#11",                   // time not a number
      "(1.000000) vcan0 12311",                    // no '#'
      "(1.000000) vcan0 123#1G",                   // bad hex in the data
      "(1.000000) vcan0 123#G1",
      "(1.000000) vcan0 123#zz",
      "(1.000000) vcan0 00000123#11223x",
      "(1.000000) vcan0 123#123",                  // odd number of digits
      "(1.000000) vcan0 123#1",
      "(1.000000) vcan0 00000123##0123",
      "(1.000000) vcan0 123#112233445566778899",   // 9 bytes in a classic frame
      "(1.000000) vcan0 00000123##0" /* 65 bytes */
      "000102030405060708090A0B0C0D0E0F101112131415161718191A1B1C1D1E1F"
      "202122232425262728292A2B2C2D2E2F303132333435363738393A3B3C3D3E3F40",
      "(1.000000) vcan0 #11",                      // wrong ID widths
      "(1.000000) vcan0 1#11",
      "(1.000000) vcan0 12#11",
      "(1.000000) vcan0 1234#11",
      "(1.000000) vcan0 1234567#11",
      "(1.000000) vcan0 123456789#11",
  };
  for (const char* line : bad) {
    CanFrame f;
    uint64_t t = 0;
    std::string iface;
    EXPECT_FALSE(parse_candump_line(line, f, t, iface)) << "accepted: \"" << line << "\"";
  }
}

// ---------------------------------------------------------------------------------------------
// Strict parsing and writing (these pinned defects of candump_log.cpp, since fixed).

// candump_log.cpp:18-21: for a remote frame the writer puts "R" and then the data bytes
// (f.len of them), where candump writes "R" and the DLC digit (can-utils lib.c, sprint_canframe:
// "print a given CAN 2.0B DLC if it's not zero"); the reader (candump_log.cpp:42-44) returns on
// 'R' with len 0 and ignores whatever follows. So an RTR frame with DLC 3 is written as
// "123#R000000" and read back with len 0; canplayer would read the first '0' as DLC 0.
TEST(CandumpStrictParsing, RemoteFrameLengthIsLost) {
  CanFrame r = std11(0x123, {0, 0, 0});
  r.rtr = true;
  EXPECT_EQ("(1.000000) vcan0 123#R3", candump_line(r, 1000000, "vcan0"));
  CanFrame g;
  uint64_t t = 0;
  std::string iface;
  ASSERT_TRUE(parse_candump_line("(1.000000) vcan0 123#R3", g, t, iface));
  EXPECT_TRUE(g.rtr);
  EXPECT_EQ(3, g.len);
  ASSERT_TRUE(parse_candump_line(candump_line(r, 1000000, "vcan0"), g, t, iface));
  EXPECT_EQ(3, g.len) << "round trip of an RTR frame with DLC 3";
  EXPECT_FALSE(parse_candump_line("(1.000000) vcan0 123#Rxyz", g, t, iface)) << "junk after R accepted";
}

// candump_log.cpp:37: the ID is converted with strtoul and no end check, so non-hex characters
// end it early ("12G" -> 0x12), and "0x1" or "-12" pass as IDs.
TEST(CandumpStrictParsing, NonHexIdAccepted) {
  for (const char* line : {"(1.000000) vcan0 12G#11", "(1.000000) vcan0 0x1#11", "(1.000000) vcan0 -12#11",
                           "(1.000000) vcan0 1234567G#11", "(1.000000) vcan0 +1234567#11"}) {
    CanFrame f;
    uint64_t t = 0;
    std::string iface;
    EXPECT_FALSE(parse_candump_line(line, f, t, iface)) << "accepted: \"" << line << "\" as id 0x" << std::hex << f.id;
  }
}

// candump_log.cpp:36-37: an 8-digit ID is taken as a 29-bit extended ID without a range check.
// candump -l writes error frames with CAN_ERR_FLAG (0x20000000) in the 8 digits (can-utils
// lib.c: put_eff_id(buf, can_id & (CAN_ERR_MASK|CAN_ERR_FLAG))), so a real log's error frame
// comes back as an extended *data* frame whose id does not fit 29 bits.
TEST(ParseCandump, ErrorFramesRoundTripWithTheirFlag) {
  CanFrame e = ext(0x00000004, {0x00, 0x04, 0, 0, 0, 0, 0, 0});
  e.error = true;
  const std::string line = candump_line(e, 1000000, "can0");
  EXPECT_EQ(line, "(1.000000) can0 20000004#0004000000000000");
  CanFrame g;
  uint64_t t = 0;
  std::string iface;
  ASSERT_TRUE(parse_candump_line(line, g, t, iface));
  EXPECT_TRUE(g.error);
  EXPECT_EQ(g.id, 0x4u);
  EXPECT_EQ(candump_line(g, t, iface), line) << "formatting again keeps it an error frame";
}

TEST(ParseCandump, SecondsBeyondWhatMicrosecondsHoldAreRefused) {
  CanFrame g;
  uint64_t t = 0;
  std::string iface;
  // 18,446,744,073,709 s is the last whole second that 64-bit microseconds hold.
  ASSERT_TRUE(parse_candump_line("(18446744073709.000000) can0 123#", g, t, iface));
  EXPECT_EQ(t, 18446744073709000000ull);
  EXPECT_FALSE(parse_candump_line("(18446744073710.000000) can0 123#", g, t, iface)) << "it wrapped";
  EXPECT_FALSE(parse_candump_line("(9999999999999999999.000000) can0 123#", g, t, iface));
}

TEST(CandumpStrictParsing, ErrorFrameLineReadAsDataFrame) {
  CanFrame f;
  uint64_t t = 0;
  std::string iface;
  const bool ok = parse_candump_line("(1.000000) can0 20000004#0004000000000000", f, t, iface);
  if (ok) {
    EXPECT_TRUE(f.error || f.id <= CanFrame::kExtendedIdMask)
        << "parsed as a data frame with id 0x" << std::hex << f.id << " (more than 29 bits)";
  }
}

// candump_log.cpp:49-52: each data byte is converted with strtoul, which takes a sign, so
// "+1" reads as 0x01 and "-1" as 0xFF.
TEST(CandumpStrictParsing, SignedDataBytesAccepted) {
  for (const char* line : {"(1.000000) vcan0 123#+1", "(1.000000) vcan0 123#-1", "(1.000000) vcan0 123#11-1"}) {
    CanFrame f;
    uint64_t t = 0;
    std::string iface;
    const bool ok = parse_candump_line(line, f, t, iface);
    EXPECT_FALSE(ok) << "accepted: \"" << line << "\", last byte 0x" << std::hex << (ok && f.len ? +f.data[f.len - 1] : 0);
  }
}

// candump_log.cpp:39-41: after "##" the flags nibble is skipped unchecked: "123##" (no nibble;
// the pointer steps past the string's terminator) and "123##G11" are accepted.
TEST(CandumpStrictParsing, FdFlagsNibbleNotChecked) {
  for (const char* line : {"(1.000000) vcan0 123##", "(1.000000) vcan0 123##G11"}) {
    CanFrame f;
    uint64_t t = 0;
    std::string iface;
    EXPECT_FALSE(parse_candump_line(line, f, t, iface)) << "accepted: \"" << line << "\"";
  }
}

// candump_log.cpp:28: "%6llu" takes 1 to 6 digits as microseconds, so "(1.5)" reads as
// 1.000005 s, not 1.5 s (candump always writes 6 digits; a shorter fraction is not its line).
TEST(CandumpStrictParsing, ShortFractionReadAsMicroseconds) {
  CanFrame f;
  uint64_t t = 0;
  std::string iface;
  const bool ok = parse_candump_line("(1.5) vcan0 123#11", f, t, iface);
  EXPECT_TRUE(!ok || t == 1500000u) << "(1.5) read as " << t << " us";
}

// candump_log.cpp:11-21: the line is built in a 256-byte buffer; the data loop stops silently
// when the buffer is nearly full, so with a long interface name (any std::string is accepted)
// a 64-byte FD frame is cut short (here to 55 bytes: a valid-looking but wrong line). With a
// name of about 250 characters or more, n passes sizeof buf and `sizeof buf - n` wraps to a
// huge size_t: snprintf writes past the buffer (not exercised here: undefined behaviour).
TEST(CandumpStrictParsing, LongInterfaceNameTruncatesData) {
  CanFrame f = ext(0x123, {});
  f.fd = true;
  f.len = 64;
  for (int i = 0; i < 64; ++i) f.data[i] = static_cast<uint8_t>(i);
  const std::string iface(120, 'i');
  EXPECT_EQ("(1.000000) " + iface + " 00000123##0" + hex_0_to(64), candump_line(f, 1000000, iface));
}

// ---------------------------------------------------------------------------------------------
// CandumpLogPort

class FakeClock final : public Clock {
 public:
  uint64_t now_us() const override {
    ++reads;
    return t;
  }
  uint64_t t = 0;
  mutable int reads = 0;
};

std::string temp_path(const char* tag) {
  std::string p = testing::TempDir() + "quv_candump_" + tag + "_" + std::to_string(getpid()) + ".log";
  std::remove(p.c_str());
  return p;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(CandumpLogPort, OneLinePerFrameSentAndReceivedWithTheClocksTime) {
  const std::string path = temp_path("port");
  LoopbackBus bus;
  LoopbackPort& inner = bus.attach();
  LoopbackPort& peer = bus.attach();
  FakeClock clock;
  const CanFrame tx1 = ext(0x00040601, {0x00, 0x03, 0xA0, 0x31, 0x8F, 0x3F, 0xDF, 0xC0});
  const CanFrame rx1 = std11(0x123, {0xBE, 0xEF});
  CanFrame tx2 = ext(0x1ABCDE, {});
  tx2.fd = true;
  tx2.len = 64;
  for (int i = 0; i < 64; ++i) tx2.data[i] = static_cast<uint8_t>(i);
  CanFrame rx2 = std11(0x7FF, {});
  rx2.rtr = true;
  {
    CandumpLogPort log(inner, clock, path, "vcan0");
    ASSERT_TRUE(log.ok());
    CanFrame got;
    clock.t = 500;
    EXPECT_FALSE(log.receive(got));  // nothing pending: nothing logged

    clock.t = 1000000;
    ASSERT_TRUE(log.send(tx1));
    ASSERT_TRUE(peer.receive(got));  // the frame went through to the bus
    EXPECT_EQ(tx1.id, got.id);

    CanFrame bad = ext(1, {});
    bad.len = 9;
    clock.t = 1500000;
    EXPECT_FALSE(log.send(bad));  // refused by the inner port: not logged

    clock.t = 2500000;
    ASSERT_TRUE(peer.send(rx1));
    ASSERT_TRUE(log.receive(got));
    EXPECT_EQ(rx1.id, got.id);  // handed to the caller unchanged
    EXPECT_FALSE(got.extended);
    ASSERT_EQ(2, got.len);
    EXPECT_EQ(0xBE, got.data[0]);
    EXPECT_EQ(0xEF, got.data[1]);

    clock.t = 3000001;
    ASSERT_TRUE(log.send(tx2));
    clock.t = 4294967296123456ull;
    ASSERT_TRUE(peer.send(rx2));
    ASSERT_TRUE(log.receive(got));

    // The counters are the inner port's.
    const CanPortStats s = log.stats(), i = inner.stats();
    EXPECT_EQ(i.tx_frames, s.tx_frames);
    EXPECT_EQ(i.rx_frames, s.rx_frames);
    EXPECT_EQ(i.tx_dropped, s.tx_dropped);
    EXPECT_EQ(2u, s.tx_frames);
    EXPECT_EQ(2u, s.rx_frames);
    EXPECT_EQ(1u, s.tx_dropped);
  }
  const std::vector<std::string> want = {
      "(1.000000) vcan0 00040601#0003A0318F3FDFC0",
      "(2.500000) vcan0 123#BEEF",
      "(3.000001) vcan0 001ABCDE##0" + hex_0_to(64),
      "(4294967296.123456) vcan0 7FF#R",
  };
  const std::vector<std::string> lines = read_lines(path);
  EXPECT_EQ(want, lines);

  // Every line reads back as the frame and time it was written for.
  const CanFrame frames[] = {tx1, rx1, tx2, rx2};
  const uint64_t times[] = {1000000, 2500000, 3000001, 4294967296123456ull};
  ASSERT_EQ(4u, lines.size());
  for (size_t k = 0; k < lines.size(); ++k) {
    CanFrame g;
    uint64_t t = 0;
    std::string iface;
    ASSERT_TRUE(parse_candump_line(lines[k], g, t, iface)) << lines[k];
    EXPECT_EQ(times[k], t);
    EXPECT_EQ("vcan0", iface);
    EXPECT_EQ(frames[k].id, g.id);
    EXPECT_EQ(frames[k].extended, g.extended);
    EXPECT_EQ(frames[k].rtr, g.rtr);
    EXPECT_EQ(frames[k].fd, g.fd);
    ASSERT_EQ(frames[k].len, g.len);
    EXPECT_EQ(0, std::memcmp(frames[k].data, g.data, g.len));
  }
  std::remove(path.c_str());
}

TEST(CandumpLogPort, ReadsTheClockOncePerLoggedFrame) {
  const std::string path = temp_path("clock");
  LoopbackBus bus;
  LoopbackPort& inner = bus.attach();
  LoopbackPort& peer = bus.attach();
  FakeClock clock;
  {
    CandumpLogPort log(inner, clock, path, "can0");
    CanFrame got;
    for (int i = 0; i < 10; ++i) {
      clock.t = 1000u * static_cast<uint64_t>(i);
      ASSERT_TRUE(log.send(ext(static_cast<uint32_t>(i), {static_cast<uint8_t>(i)})));
      ASSERT_TRUE(peer.send(std11(static_cast<uint32_t>(i), {})));
      ASSERT_TRUE(log.receive(got));
      EXPECT_FALSE(log.receive(got));
    }
    EXPECT_EQ(20, clock.reads);
  }
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(20u, lines.size());
  for (size_t k = 0; k < lines.size(); ++k) {
    CanFrame g;
    uint64_t t = 0;
    std::string iface;
    ASSERT_TRUE(parse_candump_line(lines[k], g, t, iface)) << lines[k];
    EXPECT_EQ(1000u * (k / 2), t);
    EXPECT_EQ(k / 2, g.id);
    EXPECT_EQ(k % 2 == 0, g.extended);  // sent (extended) and received (standard) alternate
    EXPECT_EQ("can0", iface);
  }
  std::remove(path.c_str());
}

TEST(CandumpLogPort, UnopenableFileStillPassesFramesThrough) {
  LoopbackBus bus;
  LoopbackPort& inner = bus.attach();
  LoopbackPort& peer = bus.attach();
  FakeClock clock;
  CandumpLogPort log(inner, clock, "/nonexistent-dir-quv/x/y.log", "vcan0");
  EXPECT_FALSE(log.ok());
  CanFrame got;
  EXPECT_TRUE(log.send(ext(5, {1})));
  EXPECT_TRUE(peer.receive(got));
  EXPECT_TRUE(peer.send(ext(6, {2})));
  EXPECT_TRUE(log.receive(got));
  EXPECT_EQ(6u, got.id);
  EXPECT_EQ(0, clock.reads);
}

// with_optional_log: no path, the port itself; a path, a logging port; a path that cannot be
// written, nullptr (the programs turn that into an error, not a silent run without a log).
TEST(CandumpLogPort, WithOptionalLogPicksThePortOrFails) {
  LoopbackBus bus;
  LoopbackPort& inner = bus.attach();
  LoopbackPort& peer = bus.attach();
  FakeClock clock;
  std::unique_ptr<CandumpLogPort> holder;
  EXPECT_EQ(with_optional_log(inner, clock, "", "vcan0", holder), &inner);
  EXPECT_EQ(holder, nullptr);
  EXPECT_EQ(with_optional_log(inner, clock, "/nonexistent-dir/x.log", "vcan0", holder), nullptr);
  const std::string path = temp_path("optional");
  CanPort* logged = with_optional_log(inner, clock, path, "vcan0", holder);
  ASSERT_NE(logged, nullptr);
  EXPECT_NE(logged, &inner);
  CanFrame f;
  f.id = 0x123;
  f.len = 1;
  f.data[0] = 0xAB;
  clock.t = 2000001;
  ASSERT_TRUE(logged->send(f));
  CanFrame got;
  EXPECT_TRUE(peer.receive(got));
  holder.reset();  // closes the file
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "(2.000001) vcan0 00000123#AB");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace quv::hal
