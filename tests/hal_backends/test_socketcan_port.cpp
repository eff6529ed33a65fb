// SocketCanPort on a real kernel's SocketCAN: vcan0 and vcan1, up, MTU 72 (CAN FD), as
// tools/vcan-vm.sh provides them (in a throwaway VM where this kernel has no CAN). Linked
// statically. What the VM's vcan does, found out by these tests (kernel 6.1):
//  - an error frame (CAN_ERR_FLAG) written by a raw socket goes through vcan and reaches the
//    other sockets that asked for error frames (CAN_RAW_ERR_FILTER), so the counting is tested
//    with real error frames;
//  - writes never fail on vcan: the frame is looped back at once and the sender's buffer is
//    freed, so a burst far larger than the socket buffers gives no tx_dropped; a receiver that
//    does not read keeps about 278 frames (212992-byte SO_RCVBUF) and the kernel drops the rest.
//
// SocketCanCounting.* check what is counted as lost (they pinned two defects, since fixed: every
// controller error counted as an overrun, and receive-buffer drops not counted at all).
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "quv/hal/socketcan_port.hpp"

namespace quv::hal {
namespace {

using SteadyClock = std::chrono::steady_clock;

// Waits (poll on the socket) up to timeout_ms for receive() to return a frame.
bool receive_within(SocketCanPort& p, CanFrame& f, int timeout_ms = 2000) {
  const auto deadline = SteadyClock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    if (p.receive(f)) return true;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now()).count();
    if (left <= 0) return false;
    pollfd pfd{p.native_handle(), POLLIN, 0};
    poll(&pfd, 1, static_cast<int>(left));
  }
}

// Takes everything that arrives until the bus has been quiet for quiet_ms.
std::vector<CanFrame> drain(SocketCanPort& p, int quiet_ms = 200) {
  std::vector<CanFrame> out;
  CanFrame f;
  while (receive_within(p, f, quiet_ms)) out.push_back(f);
  return out;
}

CanFrame frame(uint32_t id, uint8_t len, bool extended = true, uint8_t seed = 0) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.extended = extended;
  for (int i = 0; i < 64; ++i) f.data[i] = static_cast<uint8_t>(seed * 31 + i * 3 + 1);
  return f;
}

void expect_same_frame(const CanFrame& want, const CanFrame& got) {
  EXPECT_EQ(want.id, got.id);
  EXPECT_EQ(want.len, got.len);
  EXPECT_EQ(want.extended, got.extended);
  EXPECT_EQ(want.rtr, got.rtr);
  EXPECT_FALSE(got.error);
  if (!want.rtr) {
    EXPECT_EQ(0, std::memcmp(want.data, got.data, want.len)) << "payload differs";
  }
}

// A raw CAN socket opened with the Linux API directly, bound to iface (for frames the port
// cannot send: error frames; and for watching the bus independently).
class RawSocket {
 public:
  explicit RawSocket(const char* iface, bool want_errors = false, bool fd = false) {
    s_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
    if (s_ < 0) return;
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, iface, IFNAMSIZ - 1);
    if (ioctl(s_, SIOCGIFINDEX, &ifr) < 0) {
      close_();
      return;
    }
    if (want_errors) {
      const can_err_mask_t all = CAN_ERR_MASK;
      setsockopt(s_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all, sizeof all);
    }
    const int on = 1;
    if (fd) setsockopt(s_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on);
    setsockopt(s_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(s_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) close_();
  }
  ~RawSocket() { close_(); }
  bool ok() const { return s_ >= 0; }
  bool write_classic(canid_t id, std::vector<uint8_t> data) {
    can_frame f{};
    f.can_id = id;
    f.can_dlc = static_cast<uint8_t>(data.size());
    if (!data.empty()) std::memcpy(f.data, data.data(), data.size());  // data() may be null
    return write(s_, &f, sizeof f) == static_cast<ssize_t>(sizeof f);
  }
  // Reads one frame within timeout_ms; returns its size (CAN_MTU/CANFD_MTU) or -1. drops gets
  // the socket's SO_RXQ_OVFL count carried by that frame.
  ssize_t read_within(canfd_frame& f, int timeout_ms, uint32_t* drops = nullptr) {
    pollfd pfd{s_, POLLIN, 0};
    if (poll(&pfd, 1, timeout_ms) != 1) return -1;
    char cbuf[CMSG_SPACE(sizeof(uint32_t))];
    iovec iov{&f, sizeof f};
    msghdr m{};
    m.msg_iov = &iov;
    m.msg_iovlen = 1;
    m.msg_control = cbuf;
    m.msg_controllen = sizeof cbuf;
    const ssize_t n = recvmsg(s_, &m, 0);
    for (cmsghdr* c = CMSG_FIRSTHDR(&m); n > 0 && c; c = CMSG_NXTHDR(&m, c))
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL && drops) std::memcpy(drops, CMSG_DATA(c), 4);
    return n;
  }

 private:
  void close_() {
    if (s_ >= 0) close(s_);
    s_ = -1;
  }
  int s_ = -1;
};

// vcan0 must be there (tools/vcan-vm.sh); every test but the refusal ones needs it.
#define REQUIRE_PORT(p)                                        \
  ASSERT_TRUE((p).ok()) << "cannot open vcan0: " << (p).error() \
                        << " (run through tools/vcan-vm.sh)"

// ---------------------------------------------------------------------------------------------
// Opening

TEST(SocketCanOpen, MissingInterfaceIsReportedByName) {
  SocketCanPort p("vcan9");
  EXPECT_FALSE(p.ok());
  EXPECT_NE(std::string::npos, p.error().find("vcan9")) << p.error();
  EXPECT_EQ(-1, p.native_handle());
  EXPECT_FALSE(p.fd_enabled());
  // A port that did not open refuses frames and counts them; receive() is simply empty.
  EXPECT_FALSE(p.send(frame(1, 1)));
  EXPECT_EQ(1u, p.stats().tx_dropped);
  EXPECT_EQ(0u, p.stats().tx_frames);
  CanFrame f;
  EXPECT_FALSE(p.receive(f));
  std::printf("[ info ] missing interface: \"%s\"\n", p.error().c_str());
}

TEST(SocketCanOpen, InvalidNamesAreRefused) {
  for (const std::string& name : {std::string(), std::string("abcdefghijklmnop"), std::string(40, 'x')}) {
    SocketCanPort p(name);
    EXPECT_FALSE(p.ok()) << name;
    EXPECT_NE(std::string::npos, p.error().find("invalid CAN interface name")) << p.error();
    EXPECT_NE(std::string::npos, p.error().find("'" + name + "'")) << p.error();
  }
  // 15 characters is the longest name the kernel takes: not refused as invalid, just missing.
  SocketCanPort p15("abcdefghijklmno");
  EXPECT_FALSE(p15.ok());
  EXPECT_EQ(std::string::npos, p15.error().find("invalid")) << p15.error();
  EXPECT_NE(std::string::npos, p15.error().find("abcdefghijklmno")) << p15.error();
}

TEST(SocketCanOpen, OpensVcan0NonBlocking) {
  SocketCanPort p("vcan0");
  REQUIRE_PORT(p);
  EXPECT_TRUE(p.error().empty()) << p.error();
  EXPECT_FALSE(p.fd_enabled());
  const int flags = fcntl(p.native_handle(), F_GETFL);
  ASSERT_GE(flags, 0);
  EXPECT_TRUE(flags & O_NONBLOCK);
  EXPECT_TRUE(fcntl(p.native_handle(), F_GETFD) & FD_CLOEXEC);
}

TEST(SocketCanOpen, DestructorClosesTheSocket) {
  int fd = -1;
  {
    SocketCanPort p("vcan0");
    REQUIRE_PORT(p);
    fd = p.native_handle();
    ASSERT_GE(fcntl(fd, F_GETFD), 0);
  }
  errno = 0;
  EXPECT_EQ(-1, fcntl(fd, F_GETFD));
  EXPECT_EQ(EBADF, errno);
}

// ---------------------------------------------------------------------------------------------
// Classic frames

TEST(SocketCanClassic, ExtendedFramesGoBetweenTwoPorts) {
  SocketCanPort a("vcan0"), b("vcan0");
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  std::vector<CanFrame> sent;
  for (uint8_t len = 0; len <= 8; ++len) sent.push_back(frame(0x1ABCDE00u + len, len, true, len));
  sent.push_back(frame(0x1FFFFFFF, 8, true, 77));
  sent.push_back(frame(0, 8, true, 78));
  sent.push_back(frame(0x00040601, 8, true, 79));
  for (const CanFrame& f : sent) ASSERT_TRUE(a.send(f));
  for (const CanFrame& f : sent) {
    CanFrame got;
    ASSERT_TRUE(receive_within(b, got)) << "frame 0x" << std::hex << f.id << " did not arrive";
    expect_same_frame(f, got);
    EXPECT_TRUE(got.extended);
    EXPECT_FALSE(got.fd);
  }
  CanFrame extra;
  EXPECT_FALSE(receive_within(b, extra, 100));
  EXPECT_FALSE(a.receive(extra)) << "the sender got its own frame back";
  // b -> a works the same way.
  ASSERT_TRUE(b.send(sent[3]));
  ASSERT_TRUE(receive_within(a, extra));
  expect_same_frame(sent[3], extra);
}

TEST(SocketCanClassic, StandardFrames) {
  SocketCanPort a("vcan0"), b("vcan0");
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  const std::vector<CanFrame> sent = {frame(0x123, 4, false, 1), frame(0x7FF, 8, false, 2), frame(0, 0, false, 3),
                                      frame(0x001, 1, false, 4)};
  for (const CanFrame& f : sent) ASSERT_TRUE(a.send(f));
  for (const CanFrame& f : sent) {
    CanFrame got;
    ASSERT_TRUE(receive_within(b, got));
    expect_same_frame(f, got);
    EXPECT_FALSE(got.extended);
  }
  // An extended frame with a small id stays extended (0x123 extended is not 0x123 standard).
  ASSERT_TRUE(a.send(frame(0x123, 1, true)));
  CanFrame got;
  ASSERT_TRUE(receive_within(b, got));
  EXPECT_TRUE(got.extended);
  EXPECT_EQ(0x123u, got.id);
}

TEST(SocketCanClassic, RemoteFramesKeepTheirFlag) {
  SocketCanPort a("vcan0"), b("vcan0");
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  CanFrame r_std = frame(0x321, 0, false);
  r_std.rtr = true;
  CanFrame r_ext = frame(0x1234567, 0, true);
  r_ext.rtr = true;
  CanFrame r_dlc = frame(0x222, 4, false);  // a remote frame asking for 4 bytes
  r_dlc.rtr = true;
  const CanFrame data = frame(0x321, 2, false);
  for (const CanFrame& f : {r_std, r_ext, r_dlc, data}) ASSERT_TRUE(a.send(f));
  for (const CanFrame& f : {r_std, r_ext, r_dlc, data}) {
    CanFrame got;
    ASSERT_TRUE(receive_within(b, got));
    EXPECT_EQ(f.id, got.id);
    EXPECT_EQ(f.extended, got.extended);
    EXPECT_EQ(f.rtr, got.rtr);
    EXPECT_EQ(f.len, got.len);
  }
}

TEST(SocketCanClassic, ReceiveNeverBlocks) {
  SocketCanPort p("vcan0");
  REQUIRE_PORT(p);
  CanFrame f;
  const auto t0 = SteadyClock::now();
  for (int i = 0; i < 1000; ++i) ASSERT_FALSE(p.receive(f));
  const double ms = std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
  std::printf("[ info ] 1000 empty receive() calls: %.2f ms\n", ms);
  EXPECT_LT(ms, 1000.0);  // a blocking read would never return; emulation is slow, hence wide
  EXPECT_EQ(0u, p.stats().rx_frames);
}

TEST(SocketCanClassic, StatsCountTxAndRx) {
  SocketCanPort a("vcan0"), b("vcan0"), c("vcan0");
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  REQUIRE_PORT(c);
  constexpr int kN = 50;
  for (int i = 0; i < kN; ++i) ASSERT_TRUE(a.send(frame(static_cast<uint32_t>(i), 8)));
  for (int i = 0; i < 7; ++i) ASSERT_TRUE(b.send(frame(0x1000u + static_cast<uint32_t>(i), 2)));
  const std::vector<CanFrame> at_c = drain(c);
  EXPECT_EQ(static_cast<size_t>(kN + 7), at_c.size());
  for (int i = 0; i < kN; ++i) ASSERT_EQ(static_cast<uint32_t>(i), at_c[static_cast<size_t>(i)].id) << "order";
  EXPECT_EQ(static_cast<size_t>(kN), drain(b).size());
  EXPECT_EQ(7u, drain(a).size());
  EXPECT_EQ(static_cast<uint64_t>(kN), a.stats().tx_frames);
  EXPECT_EQ(7u, a.stats().rx_frames);
  EXPECT_EQ(7u, b.stats().tx_frames);
  EXPECT_EQ(static_cast<uint64_t>(kN), b.stats().rx_frames);
  EXPECT_EQ(0u, c.stats().tx_frames);
  EXPECT_EQ(static_cast<uint64_t>(kN + 7), c.stats().rx_frames);
  for (const SocketCanPort* p : {&a, &b, &c}) {
    EXPECT_EQ(0u, p->stats().tx_dropped);
    EXPECT_EQ(0u, p->stats().error_frames);
    EXPECT_EQ(0u, p->stats().rx_overruns);
  }
}

TEST(SocketCanClassic, InvalidFramesAreRefusedAndCounted) {
  SocketCanPort a("vcan0"), b("vcan0");
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  CanFrame fd = frame(0x10, 8);
  fd.fd = true;  // FD on a port opened without FD
  CanFrame fd64 = frame(0x11, 64);
  fd64.fd = true;
  CanFrame nine = frame(0x12, 9);
  CanFrame err = frame(0x13, 8);
  err.error = true;
  EXPECT_FALSE(a.send(fd));
  EXPECT_FALSE(a.send(fd64));
  EXPECT_FALSE(a.send(nine));
  EXPECT_FALSE(a.send(err));
  EXPECT_EQ(4u, a.stats().tx_dropped);
  EXPECT_EQ(0u, a.stats().tx_frames);
  ASSERT_TRUE(a.send(frame(0x14, 8)));
  const std::vector<CanFrame> got = drain(b);
  ASSERT_EQ(1u, got.size()) << "a refused frame reached the bus";
  EXPECT_EQ(0x14u, got[0].id);
}

TEST(SocketCanClassic, PortsAreBoundToTheirInterface) {
  SocketCanPort a0("vcan0"), b0("vcan0"), b1("vcan1");
  REQUIRE_PORT(a0);
  REQUIRE_PORT(b0);
  ASSERT_TRUE(b1.ok()) << b1.error();
  ASSERT_TRUE(a0.send(frame(0x55, 1)));
  CanFrame got;
  ASSERT_TRUE(receive_within(b0, got));
  EXPECT_FALSE(receive_within(b1, got, 200)) << "vcan1 saw a vcan0 frame";
}

// ---------------------------------------------------------------------------------------------
// CAN FD

TEST(SocketCanFd, SixtyFourByteFramesGoThrough) {
  SocketCanPort a("vcan0", true), b("vcan0", true);
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  ASSERT_TRUE(a.fd_enabled()) << "vcan0 should have MTU 72 here";
  ASSERT_TRUE(b.fd_enabled());
  std::vector<CanFrame> sent;
  for (uint8_t len : {64, 0, 1, 8, 12, 16, 20, 24, 32, 48, 64}) {
    CanFrame f = frame(0x1E000000u + len, len, true, len);
    f.fd = true;
    sent.push_back(f);
  }
  CanFrame std_fd = frame(0x6AB, 64, false, 5);
  std_fd.fd = true;
  sent.push_back(std_fd);
  for (const CanFrame& f : sent) ASSERT_TRUE(a.send(f)) << "len " << int(f.len);
  for (const CanFrame& f : sent) {
    CanFrame got;
    ASSERT_TRUE(receive_within(b, got));
    // ids, lengths and payloads (vcan may set CANFD_FDF in the kernel frame's flags)
    EXPECT_EQ(f.id, got.id);
    EXPECT_EQ(f.extended, got.extended);
    ASSERT_EQ(f.len, got.len);
    EXPECT_EQ(0, std::memcmp(f.data, got.data, f.len)) << "len " << int(f.len);
    EXPECT_TRUE(got.fd);
  }
  EXPECT_EQ(sent.size(), a.stats().tx_frames);
  EXPECT_EQ(sent.size(), b.stats().rx_frames);
  EXPECT_EQ(0u, a.stats().tx_dropped);
}

TEST(SocketCanFd, FdPortsStillDoClassicAndClassicPortsSkipFd) {
  SocketCanPort fd_a("vcan0", true), fd_b("vcan0", true), classic("vcan0");
  REQUIRE_PORT(fd_a);
  REQUIRE_PORT(fd_b);
  REQUIRE_PORT(classic);
  CanFrame fdf = frame(0x100, 64, true, 1);
  fdf.fd = true;
  const CanFrame cc = frame(0x101, 8, true, 2);
  ASSERT_TRUE(fd_a.send(fdf));
  ASSERT_TRUE(fd_a.send(cc));
  // The FD port gets both, the classic one as classic.
  CanFrame got;
  ASSERT_TRUE(receive_within(fd_b, got));
  EXPECT_TRUE(got.fd);
  EXPECT_EQ(64, got.len);
  ASSERT_TRUE(receive_within(fd_b, got));
  EXPECT_FALSE(got.fd);
  EXPECT_EQ(0x101u, got.id);
  EXPECT_EQ(8, got.len);
  // The classic port only gets the classic frame (the kernel keeps FD frames from it).
  const std::vector<CanFrame> at_classic = drain(classic);
  ASSERT_EQ(1u, at_classic.size());
  EXPECT_EQ(0x101u, at_classic[0].id);
  EXPECT_FALSE(at_classic[0].fd);
  // And classic -> FD port.
  ASSERT_TRUE(classic.send(frame(0x102, 3)));
  ASSERT_TRUE(receive_within(fd_a, got));
  EXPECT_EQ(0x102u, got.id);
  EXPECT_FALSE(got.fd);
}

TEST(SocketCanFd, OversizedFdFrameRefused) {
  SocketCanPort a("vcan0", true);
  REQUIRE_PORT(a);
  CanFrame f = frame(1, 65);
  f.fd = true;
  EXPECT_FALSE(a.send(f));
  EXPECT_EQ(1u, a.stats().tx_dropped);
}

// enable_fd on an interface whose MTU is 16 (classic only): the port opens without FD.
// Changes vcan1's MTU (needs root and the interface down; restored afterwards).
TEST(SocketCanFd, ClassicMtuInterfaceOpensWithoutFd) {
  const int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(s, 0);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "vcan1", IFNAMSIZ - 1);
  ASSERT_EQ(0, ioctl(s, SIOCGIFFLAGS, &ifr));
  const short up_flags = ifr.ifr_flags;
  auto set_mtu = [&](int mtu) {
    ifreq r{};
    std::strncpy(r.ifr_name, "vcan1", IFNAMSIZ - 1);
    r.ifr_flags = static_cast<short>(up_flags & ~IFF_UP);
    if (ioctl(s, SIOCSIFFLAGS, &r) != 0) return false;
    r.ifr_mtu = mtu;
    const bool ok = ioctl(s, SIOCSIFMTU, &r) == 0;
    r.ifr_flags = up_flags;
    return ioctl(s, SIOCSIFFLAGS, &r) == 0 && ok;
  };
  if (!set_mtu(CAN_MTU)) {
    close(s);
    GTEST_SKIP() << "cannot change vcan1's MTU here: " << std::strerror(errno);
  }
  {
    SocketCanPort a("vcan1", true), b("vcan1", true);
    EXPECT_TRUE(a.ok()) << a.error();
    EXPECT_FALSE(a.fd_enabled());
    CanFrame f = frame(7, 12);
    f.fd = true;
    EXPECT_FALSE(a.send(f));
    EXPECT_EQ(1u, a.stats().tx_dropped);
    EXPECT_TRUE(a.send(frame(8, 8)));
    CanFrame got;
    EXPECT_TRUE(receive_within(b, got));
    EXPECT_EQ(8u, got.id);
  }
  EXPECT_TRUE(set_mtu(CANFD_MTU)) << "could not restore vcan1's MTU";
  close(s);
}

// ---------------------------------------------------------------------------------------------
// Error frames. vcan makes none itself, but one written by a raw socket goes through: found
// out here (the test says so if the kernel ever stops passing them).

TEST(SocketCanErrors, ErrorFramesAreCountedAndNeverReturnedAsData) {
  RawSocket raw("vcan0");
  ASSERT_TRUE(raw.ok());
  SocketCanPort p("vcan0");
  REQUIRE_PORT(p);
  // Controller problem: RX buffer overflow; then bus-off; then a data frame.
  ASSERT_TRUE(raw.write_classic(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_RX_OVERFLOW, 0, 0, 0, 0, 0, 0}))
      << "the kernel refused to send an error frame: " << std::strerror(errno);
  ASSERT_TRUE(raw.write_classic(CAN_ERR_FLAG | CAN_ERR_BUSOFF, {0, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(raw.write_classic(CAN_EFF_FLAG | 0x1234, {0xAB}));

  CanFrame got;
  ASSERT_TRUE(receive_within(p, got));
  EXPECT_EQ(0x1234u, got.id) << "an error frame came out as data";
  EXPECT_FALSE(got.error);
  EXPECT_EQ(1, got.len);
  EXPECT_FALSE(receive_within(p, got, 100));
  const CanPortStats s = p.stats();
  std::printf("[ info ] vcan passed the error frames: error_frames=%llu rx_overruns=%llu rx_frames=%llu\n",
              static_cast<unsigned long long>(s.error_frames), static_cast<unsigned long long>(s.rx_overruns),
              static_cast<unsigned long long>(s.rx_frames));
  EXPECT_EQ(2u, s.error_frames) << "vcan did not pass the error frames through";
  EXPECT_EQ(1u, s.rx_overruns);  // the controller's RX overflow
  EXPECT_EQ(1u, s.rx_frames);    // error frames are not rx_frames
}

TEST(SocketCanErrors, OnlyErrorFramesEverywhere) {
  RawSocket raw("vcan0");
  ASSERT_TRUE(raw.ok());
  SocketCanPort p("vcan0");
  REQUIRE_PORT(p);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(raw.write_classic(CAN_ERR_FLAG | CAN_ERR_ACK, {0, 0, 0, 0, 0, 0, 0, 0}));
  CanFrame got;
  EXPECT_FALSE(receive_within(p, got, 300)) << "an error frame came out as data";
  EXPECT_EQ(20u, p.stats().error_frames);
  EXPECT_EQ(0u, p.stats().rx_frames);
  EXPECT_EQ(0u, p.stats().rx_overruns);
}

// ---------------------------------------------------------------------------------------------
// A burst larger than the socket buffers.

TEST(SocketCanBurst, NoTxDropOnVcanAndTheSilentReceiverLosesFrames) {
  SocketCanPort a("vcan0"), b("vcan0");
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  int sndbuf = 0, rcvbuf = 0;
  socklen_t l = sizeof sndbuf;
  getsockopt(a.native_handle(), SOL_SOCKET, SO_SNDBUF, &sndbuf, &l);
  l = sizeof rcvbuf;
  getsockopt(b.native_handle(), SOL_SOCKET, SO_RCVBUF, &rcvbuf, &l);
  // 5000 frames of 16 bytes are 80 kB of frames but ~3.8 MB of kernel buffers (an skb per frame):
  // far more than either buffer.
  constexpr int kBurst = 5000;
  int sent_ok = 0;
  for (int i = 0; i < kBurst; ++i) sent_ok += a.send(frame(static_cast<uint32_t>(i), 8, true, static_cast<uint8_t>(i)));
  const std::vector<CanFrame> got = drain(b);
  std::printf(
      "[ info ] burst of %d frames (SO_SNDBUF %d, SO_RCVBUF %d): send() ok %d, tx_dropped %llu; the receiver, "
      "reading only afterwards, got %zu, rx_overruns %llu\n",
      kBurst, sndbuf, rcvbuf, sent_ok, static_cast<unsigned long long>(a.stats().tx_dropped), got.size(),
      static_cast<unsigned long long>(b.stats().rx_overruns));
  // What vcan does: every write succeeds (no tx_dropped); the receiver keeps what its buffer
  // holds, the oldest frames, in order, and the kernel drops the rest.
  EXPECT_EQ(kBurst, sent_ok);
  EXPECT_EQ(static_cast<uint64_t>(kBurst), a.stats().tx_frames);
  EXPECT_EQ(0u, a.stats().tx_dropped);
  ASSERT_GT(got.size(), 0u);
  EXPECT_LT(got.size(), static_cast<size_t>(kBurst));
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(static_cast<uint32_t>(i), got[i].id) << "not the oldest frames in order";
    ASSERT_EQ(0, std::memcmp(frame(static_cast<uint32_t>(i), 8, true, static_cast<uint8_t>(i)).data, got[i].data, 8));
  }
  // A reader that keeps up gets them all.
  int all = 0;
  CanFrame f;
  for (int i = 0; i < kBurst; ++i) {
    ASSERT_TRUE(a.send(frame(static_cast<uint32_t>(i), 8)));
    while (b.receive(f)) ++all;
  }
  all += static_cast<int>(drain(b).size());
  EXPECT_EQ(kBurst, all);
}

// ---------------------------------------------------------------------------------------------
// What counts as a lost frame (these pinned defects of socketcan_port.cpp, since fixed).

// socketcan_port.cpp:91: every error frame of class CAN_ERR_CRTL counts as an rx_overrun,
// whatever data[1] says. Only CAN_ERR_CRTL_RX_OVERFLOW (0x01) means lost frames; a warning
// level (CAN_ERR_CRTL_TX_WARNING 0x08) or the return to error-active (CAN_ERR_CRTL_ACTIVE 0x40,
// which most controllers report after each bus-off/passive episode) loses nothing, yet both
// are counted (CanPortStats::rx_overruns is "frames lost before we read them").
TEST(SocketCanCounting, ControllerWarningIsNotAnOverrun) {
  RawSocket raw("vcan0");
  ASSERT_TRUE(raw.ok());
  SocketCanPort p("vcan0");
  REQUIRE_PORT(p);
  ASSERT_TRUE(raw.write_classic(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_TX_WARNING, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(raw.write_classic(CAN_ERR_FLAG | CAN_ERR_CRTL, {0, CAN_ERR_CRTL_ACTIVE, 0, 0, 0, 0, 0, 0}));
  ASSERT_TRUE(raw.write_classic(CAN_EFF_FLAG | 1, {}));
  CanFrame got;
  ASSERT_TRUE(receive_within(p, got));
  EXPECT_EQ(2u, p.stats().error_frames);
  EXPECT_EQ(0u, p.stats().rx_overruns) << "controller warnings counted as lost frames";
}

// socketcan_port.cpp:20-56 / 82-104: frames the kernel drops because the port's receive buffer
// is full are not counted anywhere: rx_overruns stays 0 although SocketCAN can tell
// (SO_RXQ_OVFL gives the socket's drop count with each frame; shown here by a raw socket that
// sees the same burst). The doc says rx_overruns counts "frames lost before we read them,
// where the backend can tell".
TEST(SocketCanCounting, ReceiveBufferOverflowIsNotCounted) {
  SocketCanPort a("vcan0"), b("vcan0");
  REQUIRE_PORT(a);
  REQUIRE_PORT(b);
  RawSocket watcher("vcan0");
  ASSERT_TRUE(watcher.ok());
  constexpr int kBurst = 3000;
  for (int i = 0; i < kBurst; ++i) ASSERT_TRUE(a.send(frame(static_cast<uint32_t>(i), 8)));
  size_t got = drain(b).size();
  canfd_frame f{};
  uint32_t drops = 0;
  int watcher_got = 0;
  while (watcher.read_within(f, 200, &drops) > 0) ++watcher_got;
  // One more frame after the drops: the kernel attaches the drop count to it.
  ASSERT_TRUE(a.send(frame(0x7777, 1)));
  got += drain(b).size();
  while (watcher.read_within(f, 200, &drops) > 0) ++watcher_got;
  std::printf("[ info ] burst of %d + 1: port got %zu, rx_overruns %llu; raw watcher got %d, SO_RXQ_OVFL says %u dropped\n",
              kBurst, got, static_cast<unsigned long long>(b.stats().rx_overruns), watcher_got, drops);
  EXPECT_GT(drops, 0u) << "the kernel did not report drops (then this test proves nothing)";
  EXPECT_EQ(a.stats().tx_frames, b.stats().rx_frames + b.stats().rx_overruns)
      << "frames lost at the receiver are not counted";
}

}  // namespace
}  // namespace quv::hal
