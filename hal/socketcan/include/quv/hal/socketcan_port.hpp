#pragma once
// Linux SocketCAN backend: a raw CAN socket bound to one interface, non-blocking. Classic frames
// always; CAN FD frames when asked for and the interface's MTU allows. Error frames are received
// (all error classes) and counted, never handed to the app as data.
#include <cstdint>
#include <string>

#include "quv/hal/can_port.hpp"

namespace quv::hal {

class SocketCanPort final : public CanPort {
 public:
  /// Opens `iface`. On failure ok() is false and error() says why (no exception).
  explicit SocketCanPort(const std::string& iface, bool enable_fd = false);
  ~SocketCanPort() override;
  SocketCanPort(const SocketCanPort&) = delete;
  SocketCanPort& operator=(const SocketCanPort&) = delete;

  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }
  bool fd_enabled() const { return fd_frames_; }
  /// The socket, for poll()/select() by a host main loop.
  int native_handle() const { return fd_; }

  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  CanPortStats stats() const override { return stats_; }

 private:
  int fd_ = -1;
  bool fd_frames_ = false;
  std::string error_;
  CanPortStats stats_{};
  uint32_t kernel_drops_ = 0;  // last SO_RXQ_OVFL count seen
};

}  // namespace quv::hal
