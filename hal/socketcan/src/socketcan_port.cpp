#include "quv/hal/socketcan_port.hpp"

#include <errno.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

namespace quv::hal {

namespace {
std::string errno_text(const char* what) { return std::string(what) + ": " + strerror(errno); }
}  // namespace

SocketCanPort::SocketCanPort(const std::string& iface, bool enable_fd) {
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    error_ = "invalid CAN interface name '" + iface + "'";
    return;
  }
  const int s = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) {
    error_ = errno_text("socket(PF_CAN)") + (errno == EAFNOSUPPORT ? " (this kernel has no CAN support)" : "");
    return;
  }
  ifreq ifr{};
  strncpy(ifr.ifr_name, iface.c_str(), IFNAMSIZ - 1);
  if (ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
    error_ = errno_text(("CAN interface " + iface).c_str());
    close(s);
    return;
  }
  const int ifindex = ifr.ifr_ifindex;  // ifr is reused below; its fields share a union
  const can_err_mask_t all_errors = CAN_ERR_MASK;
  setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all_errors, sizeof all_errors);
  // The kernel counts frames dropped because our receive buffer was full; ask it to tell us.
  const int on = 1;
  setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  if (enable_fd) {
    // Only where the interface carries FD frames (MTU 72); otherwise stay on classic frames.
    if (ioctl(s, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == CANFD_MTU) {
      fd_frames_ = setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) == 0;
    }
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    error_ = errno_text(("bind to " + iface).c_str());
    close(s);
    return;
  }
  fd_ = s;
}

SocketCanPort::~SocketCanPort() {
  if (fd_ >= 0) close(fd_);
}

bool SocketCanPort::send(const CanFrame& f) {
  if (fd_ < 0 || f.error || f.len > (f.fd ? 64 : 8) || (f.fd && !fd_frames_)) {
    ++stats_.tx_dropped;
    return false;
  }
  canfd_frame out{};
  out.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  if (f.rtr) out.can_id |= CAN_RTR_FLAG;
  out.len = f.len;
  memcpy(out.data, f.data, f.len);
  const size_t size = f.fd ? CANFD_MTU : CAN_MTU;
  const ssize_t n = write(fd_, &out, size);
  if (n != static_cast<ssize_t>(size)) {
    ++stats_.tx_dropped;  // EAGAIN (queue full), ENOBUFS, ENETDOWN: the frame is not sent
    return false;
  }
  ++stats_.tx_frames;
  return true;
}

bool SocketCanPort::receive(CanFrame& f) {
  if (fd_ < 0) return false;
  for (;;) {
    canfd_frame in{};
    iovec iov{&in, sizeof in};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = recvmsg(fd_, &msg, 0);
    if (n < 0) return false;  // EAGAIN: nothing pending
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t dropped = 0;  // the kernel's running count for this socket
        memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
        stats_.rx_overruns += uint32_t(dropped - kernel_drops_);
        kernel_drops_ = dropped;
      }
    }
    if (n != CAN_MTU && n != CANFD_MTU) continue;
    if (in.can_id & CAN_ERR_FLAG) {
      ++stats_.error_frames;
      // Only a controller RX overflow means frames were lost (linux/can/error.h, data[1]).
      if ((in.can_id & CAN_ERR_CRTL) && (in.data[1] & (CAN_ERR_CRTL_RX_OVERFLOW))) ++stats_.rx_overruns;
      continue;
    }
    f = CanFrame{};
    f.extended = (in.can_id & CAN_EFF_FLAG) != 0;
    f.rtr = (in.can_id & CAN_RTR_FLAG) != 0;
    f.id = in.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    f.fd = n == CANFD_MTU;
    f.len = in.len > (f.fd ? 64 : 8) ? (f.fd ? 64 : 8) : in.len;
    memcpy(f.data, in.data, f.len);
    ++stats_.rx_frames;
    return true;
  }
}

}  // namespace quv::hal
