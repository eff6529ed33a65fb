#pragma once
// A CAN bus between the processes of one host, without kernel CAN or any network address: every
// port that opens the same NAME is on one bus. Each port listens on a Unix seqpacket socket in the
// bus folder and connects to every other port's socket there; a frame sent goes to every other
// port (not back to its sender, as SocketCAN without recv_own_msgs). Nothing blocks: a peer
// whose queue is full loses the frame (counted by the sender, and by the receiver as an
// overrun), the socket file of a dead process is removed. hal/local_bus/README.md has the why.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "quv/hal/can_port.hpp"

namespace quv::hal {

struct LocalBusCounters {
  uint64_t peer_full = 0;         // frames a peer did not get: its queue was full
  uint64_t stale_removed = 0;     // socket files of dead processes removed
  uint64_t peers_gone = 0;        // connections a peer closed or lost (it exited or died)
  uint64_t bad_packets = 0;       // received packets not in the format (dropped)
  uint64_t connect_failures = 0;  // peers that could not be connected to (retried on the next send)
};

struct LocalBusOptions {
  std::string root;                // the folder of all buses; empty: local_bus::default_bus_root()
  int send_buffer_bytes = 1 << 20;  // per peer; the kernel caps it at net.core.wmem_max
};

class LocalBusPort final : public CanPort {
 public:
  /// Joins bus `name`. On failure ok() is false and error() says why in one line.
  explicit LocalBusPort(const std::string& name, const LocalBusOptions& options = {});
  ~LocalBusPort() override;
  LocalBusPort(const LocalBusPort&) = delete;
  LocalBusPort& operator=(const LocalBusPort&) = delete;

  bool ok() const { return epoll_fd_ >= 0; }
  const std::string& error() const { return error_; }
  /// Readable when a frame (or a new peer) is waiting: an epoll descriptor, for poll()/select().
  int native_handle() const { return epoll_fd_; }
  /// The bus folder, and this port's socket in it.
  const std::string& bus_dir() const { return bus_dir_; }
  const std::string& socket_path() const { return socket_path_; }
  /// The peers a frame sent now would go to (after taking note of who joined or left).
  size_t peer_count();

  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  CanPortStats stats() const override { return stats_; }
  const LocalBusCounters& counters() const { return counters_; }

 private:
  struct Outbound {
    int fd = -1;
    uint32_t seq = 0;  // of the next packet; a packet lost to a full queue still uses its number
  };
  struct Inbound {
    int fd = -1;
    uint32_t expected_seq = 0;
  };

  std::string open(const std::string& name, const LocalBusOptions& options);
  std::string bind_and_listen(int& err);
  void note_changes();
  void rescan();
  void connect_peer(const std::string& file);
  void drop_peer(std::map<std::string, Outbound>::iterator it);
  void accept_pending();
  void close_all();

  int epoll_fd_ = -1, listen_fd_ = -1, inotify_fd_ = -1;
  int send_buffer_bytes_ = 0;
  bool rescan_needed_ = false;
  std::string error_, bus_dir_, socket_file_, socket_path_;
  std::map<std::string, Outbound> peers_;  // by socket file name
  std::vector<Inbound> inbound_;
  size_t next_inbound_ = 0;  // where receive() starts, so no sender starves the others
  CanPortStats stats_{};
  LocalBusCounters counters_{};
};

}  // namespace quv::hal
