// SlcanPort over an in-memory stream pair: the Host role's frames and counted answers, the
// Device role's answer to every command in every state, whole lines through a stream that takes
// them in part, chunked delivery, and a Host and a Device talking to each other.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "memory_stream.hpp"
#include "quv/hal/slcan_port.hpp"
#include "quv/slcan/slcan_format.hpp"

namespace quv::hal {
namespace {

using slcan::Command;
using slcan::Reject;

CanFrame frame(uint32_t id, bool extended, std::vector<uint8_t> data) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.len = static_cast<uint8_t>(data.size());
  if (!data.empty()) std::memcpy(f.data, data.data(), data.size());  // data() may be null
  return f;
}

std::vector<CanFrame> receive_all(SlcanPort& port) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (port.receive(f)) out.push_back(f);
  return out;
}

class FakeClock final : public Clock {
 public:
  uint64_t now_us() const override { return t_us; }
  uint64_t t_us = 0;
};

// ---------------------------------------------------------------------------------------------
// Host role

TEST(SlcanHost, SendWritesTheFramesLine) {
  test::MemoryPipe pipe;
  SlcanPort host(pipe.a);
  EXPECT_TRUE(host.send(frame(0x12ABCDEF, true, {0xAA, 0x55})));
  EXPECT_TRUE(host.send(frame(0x123, false, {})));
  EXPECT_EQ("T12ABCDEF2AA55\rt1230\r", pipe.take_written_by_a());
  EXPECT_EQ(2u, host.stats().tx_frames);
  EXPECT_EQ(0u, host.stats().tx_dropped);
}

TEST(SlcanHost, AFrameWithoutAClassicLineIsDroppedAndNothingWritten) {
  test::MemoryPipe pipe;
  SlcanPort host(pipe.a);
  CanFrame fd = frame(0x123, true, {1});
  fd.fd = true;
  EXPECT_FALSE(host.send(fd));
  EXPECT_EQ("", pipe.take_written_by_a());
  EXPECT_EQ(1u, host.stats().tx_dropped);
  EXPECT_EQ(0u, host.stats().tx_frames);
}

TEST(SlcanHost, ReceiveReturnsFramesAndCountsTheAdaptersAnswers) {
  test::MemoryPipe pipe;
  SlcanPort host(pipe.a);
  pipe.inject_to_a("\r\rZ\rT12ABCDEF2AA55\rz\r\aV1013\rF00\rt1231FF\rXYZ\r");
  const std::vector<CanFrame> got = receive_all(host);
  ASSERT_EQ(2u, got.size());
  EXPECT_EQ(0x12ABCDEFu, got[0].id);
  EXPECT_EQ(0x123u, got[1].id);
  EXPECT_EQ(0xFF, got[1].data[0]);
  const slcan::ParserStats& p = host.parser_stats();
  EXPECT_EQ(2u, p.acks);
  EXPECT_EQ(2u, p.tx_acks);
  EXPECT_EQ(1u, p.bells);
  EXPECT_EQ(2u, p.replies);
  EXPECT_EQ(1u, p.count(Reject::kUnknownCommand));
  EXPECT_EQ(2u, host.stats().rx_frames);
  EXPECT_EQ("", pipe.take_written_by_a());  // a host answers nothing
}

TEST(SlcanHost, ACommandFromTheOtherSideIsUnexpected) {
  test::MemoryPipe pipe;
  SlcanPort host(pipe.a);
  pipe.inject_to_a("O\rS8\r");
  EXPECT_TRUE(receive_all(host).empty());
  EXPECT_EQ(2u, host.counters().unexpected);
}

TEST(SlcanHost, SendCommandWritesCommandLines) {
  test::MemoryPipe pipe;
  SlcanPort host(pipe.a);
  EXPECT_TRUE(host.send_command(Command::kClose));
  EXPECT_TRUE(host.send_command(Command::kBitrate, 8));
  EXPECT_TRUE(host.send_command(Command::kOpen));
  EXPECT_FALSE(host.send_command(Command::kBitrate, 9));
  EXPECT_EQ("C\rS8\rO\r", pipe.take_written_by_a());
  EXPECT_EQ(1u, host.counters().output_dropped);
}

TEST(SlcanHost, ChunkedDeliveryGivesTheSameFrames) {
  std::mt19937 rng(99);
  std::string bytes;
  std::vector<CanFrame> sent;
  for (int i = 0; i < 300; ++i) {
    CanFrame f = frame(rng() & 0x1FFFFFFF, true, {uint8_t(rng()), uint8_t(rng()), uint8_t(i)});
    f.len = static_cast<uint8_t>(rng() % 9);
    char line[slcan::kMaxFrameLineLength];
    bytes.append(line, slcan::format_frame(f, line, sizeof line));
    if (i % 7 == 0) bytes += "z\r";  // answers in between
    sent.push_back(f);
  }
  for (size_t chunk : {1u, 2u, 3u, 7u, 64u}) {
    test::MemoryPipe pipe;
    pipe.b.set_max_read(0);
    pipe.a.set_max_read(chunk);
    SlcanPort host(pipe.a);
    pipe.inject_to_a(bytes);
    const std::vector<CanFrame> got = receive_all(host);
    ASSERT_EQ(sent.size(), got.size()) << "chunk " << chunk;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(sent[i].id, got[i].id);
      EXPECT_EQ(sent[i].len, got[i].len);
      EXPECT_EQ(0, std::memcmp(sent[i].data, got[i].data, sent[i].len));
    }
    EXPECT_EQ(0u, host.parser_stats().total_rejected());
  }
}

TEST(SlcanHost, AFullStreamNeverCutsALine) {
  test::MemoryPipe pipe;
  pipe.a_to_b.capacity = 20;
  SlcanPort host(pipe.a);
  const CanFrame f = frame(0x1FFFFFFF, true, {1, 2, 3, 4, 5, 6, 7, 8});  // 27 chars a line
  EXPECT_TRUE(host.send(f));   // 20 taken, 7 kept for later
  EXPECT_FALSE(host.send(f));  // the rest cannot go: this one is dropped whole
  EXPECT_EQ(1u, host.counters().partial_writes);
  EXPECT_EQ(1u, host.stats().tx_dropped);
  std::string out = pipe.take_written_by_a();
  EXPECT_EQ(20u, out.size());
  EXPECT_TRUE(host.flush());  // room again: the rest of the first line goes
  EXPECT_TRUE(host.send(f));  // 13 of the next one go, 14 wait
  EXPECT_FALSE(host.flush());
  out += pipe.take_written_by_a();
  EXPECT_TRUE(host.flush());
  out += pipe.take_written_by_a();
  EXPECT_EQ("T1FFFFFFF80102030405060708\rT1FFFFFFF80102030405060708\r", out);
  EXPECT_EQ(2u, host.stats().tx_frames);
}

// ---------------------------------------------------------------------------------------------
// Device role

struct DeviceRig {
  explicit DeviceRig(SlcanPortConfig cfg = device_config()) : port(pipe.b, cfg) {}
  static SlcanPortConfig device_config() {
    SlcanPortConfig c;
    c.role = SlcanRole::kDevice;
    return c;
  }
  // What the device answers to `host_bytes`, and the frames it takes from them.
  std::string say(const std::string& host_bytes, std::vector<CanFrame>* frames = nullptr) {
    pipe.inject_to_b(host_bytes);
    std::vector<CanFrame> got = receive_all(port);
    if (frames) *frames = got;
    return pipe.take_written_by_b();
  }
  test::MemoryPipe pipe;  // a: the host's side, b: the device's
  SlcanPort port;
};

TEST(SlcanDevice, ClosedItRefusesFramesBothWays) {
  DeviceRig d;
  std::vector<CanFrame> frames;
  EXPECT_EQ("\a", d.say("T12ABCDEF2AA55\r", &frames));
  EXPECT_TRUE(frames.empty());
  EXPECT_EQ(1u, d.port.counters().frames_refused);
  EXPECT_FALSE(d.port.send(frame(0x10, true, {1})));
  EXPECT_EQ("", d.pipe.take_written_by_b());
  EXPECT_EQ(1u, d.port.counters().tx_while_closed);
  EXPECT_EQ(1u, d.port.stats().tx_dropped);
}

TEST(SlcanDevice, OpenItTakesFramesAndAcknowledgesEachLikeLawicel) {
  DeviceRig d;
  EXPECT_EQ("\r", d.say("O\r"));
  EXPECT_TRUE(d.port.is_open());
  std::vector<CanFrame> frames;
  EXPECT_EQ("Z\rz\rz\rZ\r", d.say("T12ABCDEF2AA55\rt1230\rr0023\rR1FFFFFFF8\r", &frames));
  ASSERT_EQ(4u, frames.size());
  EXPECT_EQ(0x12ABCDEFu, frames[0].id);
  EXPECT_FALSE(frames[1].extended);
  EXPECT_TRUE(frames[2].rtr);
  EXPECT_TRUE(frames[3].rtr && frames[3].extended);
  EXPECT_EQ(4u, d.port.stats().rx_frames);
  EXPECT_TRUE(d.port.send(frame(0x10, true, {1})));
  EXPECT_EQ("T00000010101\r", d.pipe.take_written_by_b());
}

TEST(SlcanDevice, OpenCloseAndListenOnly) {
  DeviceRig d;
  EXPECT_EQ("\r", d.say("C\r"));  // closing a closed channel is harmless
  EXPECT_EQ("\r", d.say("O\r"));
  EXPECT_EQ("\a", d.say("O\r"));  // already open
  EXPECT_EQ("\a", d.say("L\r"));
  EXPECT_EQ("\r", d.say("C\r"));
  EXPECT_FALSE(d.port.is_open());
  EXPECT_EQ("\r", d.say("L\r"));
  EXPECT_TRUE(d.port.is_open());
  EXPECT_TRUE(d.port.listen_only());
  std::vector<CanFrame> frames;
  EXPECT_EQ("\a", d.say("t1230\r", &frames));  // listening only: nothing goes on the bus
  EXPECT_TRUE(frames.empty());
  EXPECT_TRUE(d.port.send(frame(0x123, false, {})));  // but the bus's frames still come out
  EXPECT_EQ("t1230\r", d.pipe.take_written_by_b());
  EXPECT_EQ("\r", d.say("C\r"));
  EXPECT_FALSE(d.port.listen_only());
}

TEST(SlcanDevice, BitrateOnlyWhileClosed) {
  DeviceRig d;
  EXPECT_EQ(-1, d.port.bitrate_code());
  EXPECT_EQ("\r", d.say("S6\r"));
  EXPECT_EQ(6, d.port.bitrate_code());
  EXPECT_EQ("\r\a", d.say("O\rS8\r"));
  EXPECT_EQ(6, d.port.bitrate_code());
  EXPECT_EQ("\a", d.say("s031C\r"));
}

TEST(SlcanDevice, AFixedBusBitrateRefusesOthers) {
  SlcanPortConfig cfg = DeviceRig::device_config();
  cfg.bus_bitrate_code = 8;
  DeviceRig d(cfg);
  EXPECT_EQ("\a", d.say("S6\r"));
  EXPECT_EQ("\r", d.say("S8\r"));
  EXPECT_EQ(8, d.port.bitrate_code());
  EXPECT_EQ("\a", d.say("s031C\r"));  // custom timing cannot be honoured either
}

TEST(SlcanDevice, BitTimingAndFiltersAreAcceptedWhileClosed) {
  DeviceRig d;
  EXPECT_EQ("\r\r\r", d.say("s031C\rM00000000\rmFFFFFFFF\r"));
  EXPECT_EQ("\r\a\a", d.say("O\rM00000000\rmFFFFFFFF\r"));
}

TEST(SlcanDevice, VersionSerialNumberAndStatusFlags) {
  DeviceRig d;
  EXPECT_EQ("V1010\r", d.say("V\r"));
  EXPECT_EQ("v1010\r", d.say("v\r"));
  EXPECT_EQ("NQUV0\r", d.say("N\r"));
  EXPECT_EQ("F00\r", d.say("F\r"));

  SlcanPortConfig cfg = DeviceRig::device_config();
  std::memcpy(cfg.version, "2107", 4);
  std::memcpy(cfg.serial_number, "A9B8", 4);
  DeviceRig e(cfg);
  EXPECT_EQ("V2107\rNA9B8\r", e.say("V\rN\r"));
}

TEST(SlcanDevice, StatusFlagsShowAFrameLostToAFullStreamUntilRead) {
  DeviceRig d;
  EXPECT_EQ("\r", d.say("O\r"));
  d.pipe.b_to_a.capacity = 0;  // the host stopped reading
  EXPECT_FALSE(d.port.send(frame(0x10, true, {1})));
  d.pipe.b_to_a.capacity = 1000;
  EXPECT_EQ("F01\r", d.say("F\r"));
  EXPECT_EQ("F00\r", d.say("F\r"));
}

TEST(SlcanDevice, TimestampsNeedAClockAndAClosedChannel) {
  DeviceRig no_clock;
  EXPECT_EQ("\a", no_clock.say("Z1\r"));
  EXPECT_EQ("\r", no_clock.say("Z0\r"));

  FakeClock clock;
  SlcanPortConfig cfg = DeviceRig::device_config();
  cfg.clock = &clock;
  DeviceRig d(cfg);
  EXPECT_EQ("\r", d.say("Z1\r"));
  EXPECT_TRUE(d.port.timestamps_enabled());
  EXPECT_EQ("\r\a", d.say("O\rZ0\r"));
  clock.t_us = 61'234'567;  // 61234 ms: 1234 = 0x04D2 after the 60000 ms wrap
  EXPECT_TRUE(d.port.send(frame(0x123, false, {0xAB})));
  EXPECT_EQ("t1231AB04D2\r", d.pipe.take_written_by_b());
}

TEST(SlcanDevice, MalformedLinesGetABellAndTheirReasonCounted) {
  DeviceRig d;
  EXPECT_EQ("\a\a\a\a", d.say("S9\rX\rd1230\rt12\r"));
  EXPECT_EQ(4u, d.port.counters().refused);
  EXPECT_EQ(1u, d.port.parser_stats().count(Reject::kBadBitrate));
  EXPECT_EQ(1u, d.port.parser_stats().count(Reject::kUnknownCommand));
  EXPECT_EQ(1u, d.port.parser_stats().count(Reject::kCanFdNotSupported));
  EXPECT_EQ(1u, d.port.parser_stats().count(Reject::kTooShort));
}

TEST(SlcanDevice, EmptyLinesFromAHostFlushingAreIgnored) {
  DeviceRig d;
  EXPECT_EQ("\r", d.say("\r\r\rO\r"));
  EXPECT_EQ(0u, d.port.counters().unexpected);
  EXPECT_EQ("", d.say("z\r\aV1013\r"));  // answers make no sense to a device: counted, not answered
  EXPECT_EQ(3u, d.port.counters().unexpected);
}

TEST(SlcanDevice, CrLfFromATerminalIsAnsweredOnce) {
  DeviceRig d;
  EXPECT_EQ("\r\rV1010\r", d.say("S8\r\nO\r\nV\n"));
}

// ---------------------------------------------------------------------------------------------
// A host and a device on one pipe

TEST(SlcanHostDevice, OpenSequenceThenFramesBothWays) {
  test::MemoryPipe pipe;
  SlcanPortConfig dev_cfg;
  dev_cfg.role = SlcanRole::kDevice;
  SlcanPort host(pipe.a), device(pipe.b, dev_cfg);
  pipe.a.set_max_read(5);
  pipe.b.set_max_read(3);
  ASSERT_TRUE(host.send_command(Command::kClose));
  ASSERT_TRUE(host.send_command(Command::kBitrate, 8));
  ASSERT_TRUE(host.send_command(Command::kOpen));
  EXPECT_TRUE(receive_all(device).empty());
  EXPECT_TRUE(receive_all(host).empty());
  EXPECT_EQ(3u, host.parser_stats().acks);
  EXPECT_TRUE(device.is_open());
  EXPECT_EQ(8, device.bitrate_code());

  std::mt19937 rng(5);
  std::vector<CanFrame> to_device, to_host;
  for (int i = 0; i < 400; ++i) {
    CanFrame f;
    f.extended = rng() % 4 != 0;
    f.id = rng() & (f.extended ? CanFrame::kExtendedIdMask : 0x7FFu);
    f.len = static_cast<uint8_t>(rng() % 9);
    for (int k = 0; k < f.len; ++k) f.data[k] = static_cast<uint8_t>(rng());
    if (i % 2) {
      ASSERT_TRUE(host.send(f));
      to_device.push_back(f);
    } else {
      ASSERT_TRUE(device.send(f));
      to_host.push_back(f);
    }
  }
  const std::vector<CanFrame> at_device = receive_all(device);
  const std::vector<CanFrame> at_host = receive_all(host);
  ASSERT_EQ(to_device.size(), at_device.size());
  ASSERT_EQ(to_host.size(), at_host.size());
  for (size_t i = 0; i < at_device.size(); ++i) {
    EXPECT_EQ(to_device[i].id, at_device[i].id);
    EXPECT_EQ(to_device[i].extended, at_device[i].extended);
    EXPECT_EQ(0, std::memcmp(to_device[i].data, at_device[i].data, to_device[i].len));
  }
  for (size_t i = 0; i < at_host.size(); ++i) {
    EXPECT_EQ(to_host[i].id, at_host[i].id);
    EXPECT_EQ(to_host[i].len, at_host[i].len);
    EXPECT_EQ(0, std::memcmp(to_host[i].data, at_host[i].data, to_host[i].len));
  }
  EXPECT_EQ(to_device.size(), host.parser_stats().tx_acks);  // one z/Z per frame the host sent
  EXPECT_EQ(0u, host.parser_stats().total_rejected());
  EXPECT_EQ(0u, device.parser_stats().total_rejected());
}

}  // namespace
}  // namespace quv::hal
