// can_echo: the smallest proof that real SocketCAN works where it runs (vcan0 up).
// Opens a raw CAN socket on vcan0 (or argv[1]) with CAN_RAW_RECV_OWN_MSGS, sends a classic
// extended-id frame and, if the interface's MTU allows, a CAN FD frame, receives both back and
// compares id, length and payload (not flags: vcan may add CANFD_FDF). Prints "can_echo ok"
// and exits 0; prints the failing step and exits 1 otherwise.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace {

int fail(const char* what) {
  std::fprintf(stderr, "can_echo: %s: %s\n", what, errno ? std::strerror(errno) : "mismatch");
  return 1;
}

// Receives one frame (classic or FD) within timeout_ms; returns its byte count or -1.
ssize_t receive(int s, canfd_frame& f, int timeout_ms) {
  pollfd p{s, POLLIN, 0};
  if (poll(&p, 1, timeout_ms) != 1) {
    if (errno == 0) errno = ETIMEDOUT;
    return -1;
  }
  return read(s, &f, sizeof f);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string ifname = argc > 1 ? argv[1] : "vcan0";
  errno = 0;
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) return fail("socket(PF_CAN, SOCK_RAW, CAN_RAW)");

  int on = 1;
  if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) != 0)
    return fail("setsockopt(CAN_RAW_RECV_OWN_MSGS)");

  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname.c_str(), IFNAMSIZ - 1);
  if (ioctl(s, SIOCGIFINDEX, &ifr) != 0) return fail(("SIOCGIFINDEX " + ifname).c_str());
  const int ifindex = ifr.ifr_ifindex;
  if (ioctl(s, SIOCGIFMTU, &ifr) != 0) return fail("SIOCGIFMTU");
  const bool fd_capable = ifr.ifr_mtu == CANFD_MTU;
  if (fd_capable && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
    return fail("setsockopt(CAN_RAW_FD_FRAMES)");

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return fail("bind");

  // Classic frame, 29-bit id.
  can_frame tx{};
  tx.can_id = 0x1abcdef5u | CAN_EFF_FLAG;
  tx.can_dlc = 8;
  for (int i = 0; i < 8; ++i) tx.data[i] = static_cast<__u8>(0xa0 + i);
  if (write(s, &tx, sizeof tx) != static_cast<ssize_t>(sizeof tx)) return fail("write classic frame");

  canfd_frame rx{};
  errno = 0;
  ssize_t n = receive(s, rx, 2000);
  if (n != static_cast<ssize_t>(CAN_MTU)) return fail("receive classic frame");
  if (rx.can_id != tx.can_id || rx.len != tx.can_dlc || std::memcmp(rx.data, tx.data, 8) != 0) {
    errno = 0;
    return fail("classic frame echo differs");
  }

  if (fd_capable) {
    canfd_frame fdtx{};
    fdtx.can_id = 0x123u;
    fdtx.len = 64;
    fdtx.flags = CANFD_BRS;
    for (int i = 0; i < 64; ++i) fdtx.data[i] = static_cast<__u8>(i * 3 + 1);
    if (write(s, &fdtx, sizeof fdtx) != static_cast<ssize_t>(sizeof fdtx)) return fail("write FD frame");
    errno = 0;
    canfd_frame fdrx{};
    n = receive(s, fdrx, 2000);
    if (n != static_cast<ssize_t>(CANFD_MTU)) return fail("receive FD frame");
    if (fdrx.can_id != fdtx.can_id || fdrx.len != fdtx.len || std::memcmp(fdrx.data, fdtx.data, 64) != 0) {
      errno = 0;
      return fail("FD frame echo differs");
    }
  }

  close(s);
  std::printf("can_echo ok (%s: classic extended frame%s)\n", ifname.c_str(),
              fd_capable ? " and 64-byte CAN FD frame" : "; MTU below CANFD_MTU, no FD frame");
  return 0;
}
