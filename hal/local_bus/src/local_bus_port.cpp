#include "quv/hal/local_bus_port.hpp"

#include <dirent.h>
#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/inotify.h>
#include <sys/random.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <set>

#include "quv/hal/local_bus_dir.hpp"
#include "quv/hal/local_bus_wire.hpp"

namespace quv::hal {

namespace {

constexpr int kOpenAttempts = 5;  // the bus folder can vanish under us when its last port leaves
constexpr int kListenBacklog = 128;
constexpr uint32_t kWatchMask = IN_CREATE | IN_MOVED_TO | IN_DELETE | IN_MOVED_FROM | IN_DELETE_SELF | IN_ONLYDIR;

std::string errno_text(const std::string& what) { return what + ": " + strerror(errno); }

bool make_address(const std::string& path, sockaddr_un& addr) {
  addr = sockaddr_un{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path) return false;
  memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return true;
}

bool is_peer_file(const char* name) {
  const size_t n = strlen(name);
  return name[0] != '.' && n > 5 && strcmp(name + n - 5, ".sock") == 0;
}

// Unique among the ports of this host: the pid, a count within the process, and 32 random
// bits, so a new process that got a dead one's pid never meets its stale files.
std::string new_socket_file_base() {
  static std::atomic<unsigned> count{0};
  uint32_t r = 0;
  if (getrandom(&r, sizeof r, GRND_NONBLOCK) != ssize_t(sizeof r)) {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    r = uint32_t(ts.tv_nsec) ^ uint32_t(ts.tv_sec * 2654435761u);
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%ld-%u-%08x", long(getpid()), count++, unsigned(r));
  return buf;
}

}  // namespace

LocalBusPort::LocalBusPort(const std::string& name, const LocalBusOptions& options) {
  error_ = open(name, options);
  if (!error_.empty()) close_all();
}

LocalBusPort::~LocalBusPort() { close_all(); }

std::string LocalBusPort::open(const std::string& name, const LocalBusOptions& options) {
  const std::string root = options.root.empty() ? local_bus::default_bus_root() : options.root;
  if (std::string err = local_bus::check_bus_name(name, root); !err.empty()) return err;
  if (std::string err = local_bus::make_private_root(root); !err.empty()) return err;
  send_buffer_bytes_ = options.send_buffer_bytes;
  bus_dir_ = root + "/" + name;
  inotify_fd_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (inotify_fd_ < 0) return errno_text("inotify_init1");
  // The watch before our own socket and before the first scan: a port that appears after the
  // scan began is then always seen, by the scan or by its event (two processes starting at once).
  std::string last;
  for (int attempt = 0; attempt < kOpenAttempts; ++attempt) {
    if (mkdir(bus_dir_.c_str(), 0700) != 0 && errno != EEXIST) return errno_text("cannot create " + bus_dir_);
    if (inotify_add_watch(inotify_fd_, bus_dir_.c_str(), kWatchMask) < 0) {
      if (errno == ENOENT) continue;  // removed by the last port leaving: create it again
      return errno_text("cannot watch " + bus_dir_);
    }
    int err = 0;
    last = bind_and_listen(err);
    if (last.empty()) break;
    if (err != ENOENT) return last;
  }
  if (!last.empty()) return last;
  if (listen_fd_ < 0) return "the bus folder " + bus_dir_ + " kept vanishing while this port joined";
  epoll_fd_ = epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) return errno_text("epoll_create1");
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = listen_fd_;
  if (epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, listen_fd_, &ev) != 0) return errno_text("epoll_ctl");
  rescan();
  return "";
}

// Binds under a hidden name, listens, and only then renames the socket to its public name: a
// socket file that refuses a connection is therefore always a dead port's, never one that is
// still starting, and can be removed.
std::string LocalBusPort::bind_and_listen(int& err) {
  const std::string base = new_socket_file_base();
  const std::string temp = bus_dir_ + "/." + base + ".new";
  socket_file_ = base + ".sock";
  socket_path_ = bus_dir_ + "/" + socket_file_;
  sockaddr_un addr{};
  err = ENAMETOOLONG;
  if (!make_address(temp, addr)) return "the socket path " + temp + " is too long";
  const int s = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  err = errno;
  if (s < 0) return errno_text("socket(AF_UNIX, SOCK_SEQPACKET)");
  if (bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    err = errno;
    std::string text = errno_text("cannot bind " + temp);
    close(s);
    return text;
  }
  if (listen(s, kListenBacklog) != 0 || rename(temp.c_str(), socket_path_.c_str()) != 0) {
    err = errno;
    std::string text = errno_text("cannot publish " + socket_path_);
    unlink(temp.c_str());
    close(s);
    return text;
  }
  err = 0;
  listen_fd_ = s;
  return "";
}

void LocalBusPort::close_all() {
  for (auto& [file, p] : peers_) close(p.fd);
  peers_.clear();
  for (const Inbound& in : inbound_) close(in.fd);
  inbound_.clear();
  if (listen_fd_ >= 0) {
    close(listen_fd_);
    unlink(socket_path_.c_str());
    rmdir(bus_dir_.c_str());  // fails while other ports are on the bus, which is what we want
  }
  if (epoll_fd_ >= 0) close(epoll_fd_);
  if (inotify_fd_ >= 0) close(inotify_fd_);
  listen_fd_ = epoll_fd_ = inotify_fd_ = -1;
}

void LocalBusPort::note_changes() {
  alignas(inotify_event) char buf[4096];
  for (;;) {
    const ssize_t n = read(inotify_fd_, buf, sizeof buf);
    if (n <= 0) return;
    rescan_needed_ = true;
    for (ssize_t off = 0; off < n;) {
      const auto* ev = reinterpret_cast<const inotify_event*>(buf + off);
      // The folder we watched was removed before our socket went into a new one of the same
      // name: watch the one we are in.
      if (ev->mask & (IN_IGNORED | IN_DELETE_SELF)) inotify_add_watch(inotify_fd_, bus_dir_.c_str(), kWatchMask);
      off += ssize_t(sizeof(inotify_event) + ev->len);
    }
  }
}

void LocalBusPort::rescan() {
  rescan_needed_ = false;
  std::set<std::string> files;
  if (DIR* d = opendir(bus_dir_.c_str())) {
    while (const dirent* e = readdir(d)) {
      if (is_peer_file(e->d_name) && socket_file_ != e->d_name) files.insert(e->d_name);
    }
    closedir(d);
  }
  for (auto it = peers_.begin(); it != peers_.end();) {
    auto next = std::next(it);
    if (!files.count(it->first)) drop_peer(it);  // it left (its file is gone)
    it = next;
  }
  for (const std::string& f : files) {
    if (!peers_.count(f)) connect_peer(f);
  }
}

void LocalBusPort::connect_peer(const std::string& file) {
  const std::string path = bus_dir_ + "/" + file;
  sockaddr_un addr{};
  if (!make_address(path, addr)) return;
  const int s = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (s < 0) {
    ++counters_.connect_failures;
    return;
  }
  // The kernel charges a packet to its sender until the receiver reads it: this is the queue a
  // slow peer can fill before it loses frames.
  setsockopt(s, SOL_SOCKET, SO_SNDBUF, &send_buffer_bytes_, sizeof send_buffer_bytes_);
  if (connect(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    peers_[file] = Outbound{s, 0};
    return;
  }
  const int e = errno;
  close(s);
  if (e == ECONNREFUSED) {
    // Nobody listens: a port that died without removing its file (a port only publishes its
    // file once it listens).
    if (unlink(path.c_str()) == 0) ++counters_.stale_removed;
  } else if (e == EAGAIN) {
    ++counters_.connect_failures;  // its backlog is full: try again with the next frame
    rescan_needed_ = true;
  } else if (e != ENOENT) {
    ++counters_.connect_failures;
  }
}

void LocalBusPort::drop_peer(std::map<std::string, Outbound>::iterator it) {
  close(it->second.fd);
  peers_.erase(it);
}

size_t LocalBusPort::peer_count() {
  if (!ok()) return 0;
  note_changes();
  if (rescan_needed_) rescan();
  return peers_.size();
}

bool LocalBusPort::send(const CanFrame& f) {
  // As SocketCanPort: error frames are the controller's to report, never sent.
  if (!ok() || f.error || f.len > (f.fd ? 64 : 8)) {
    ++stats_.tx_dropped;
    return false;
  }
  note_changes();
  if (rescan_needed_) rescan();
  CanFrame out = f;
  out.id &= f.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
  uint8_t buf[local_bus::kMaxPacketBytes];
  for (auto it = peers_.begin(); it != peers_.end();) {
    auto next = std::next(it);
    const size_t n = local_bus::encode(out, it->second.seq++, buf);
    if (::send(it->second.fd, buf, n, MSG_DONTWAIT | MSG_NOSIGNAL) != ssize_t(n)) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
        ++counters_.peer_full;  // lost for this peer only; its receiver sees the gap in seq
      } else {
        ++counters_.peers_gone;  // EPIPE, ECONNRESET: it died; the next scan removes its file
        drop_peer(it);
        rescan_needed_ = true;
      }
    }
    it = next;
  }
  ++stats_.tx_frames;
  return true;
}

void LocalBusPort::accept_pending() {
  for (;;) {
    const int c = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c < 0) return;
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.fd = c;
    epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, c, &ev);
    inbound_.push_back(Inbound{c, 0});
  }
}

bool LocalBusPort::receive(CanFrame& f) {
  if (!ok()) return false;
  accept_pending();
  bool closed_any = false, got = false;
  uint8_t buf[local_bus::kMaxPacketBytes + 1];
  const size_t count = inbound_.size();
  for (size_t k = 0; k < count && !got; ++k) {
    const size_t i = (next_inbound_ + k) % count;
    Inbound& in = inbound_[i];
    while (!got) {
      // MSG_TRUNC: the packet's real length, so an oversized one is told from a frame.
      const ssize_t n = recv(in.fd, buf, sizeof buf, MSG_DONTWAIT | MSG_TRUNC);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      if (n <= 0) {  // the peer left (or an empty packet, which no port sends)
        close(in.fd);
        in.fd = -1;
        closed_any = true;
        break;
      }
      CanFrame frame;
      uint32_t seq = 0;
      if (local_bus::decode(buf, size_t(n), frame, seq) != local_bus::Decode::kOk) {
        ++counters_.bad_packets;
        continue;
      }
      const uint32_t gap = seq - in.expected_seq;
      if (gap >= 0x80000000u) ++counters_.bad_packets;  // behind: no port sends that
      else stats_.rx_overruns += gap;                    // lost to our full queue
      in.expected_seq = seq + 1;
      if (frame.error) {
        ++stats_.error_frames;
        // As SocketCanPort: only a controller RX overflow means frames were lost.
        if ((frame.id & CAN_ERR_CRTL) && frame.len > 1 && (frame.data[1] & CAN_ERR_CRTL_RX_OVERFLOW))
          ++stats_.rx_overruns;
        continue;
      }
      f = frame;
      ++stats_.rx_frames;
      next_inbound_ = i + 1;
      got = true;
    }
  }
  if (closed_any) {
    std::vector<Inbound> open;
    for (const Inbound& in : inbound_)
      if (in.fd >= 0) open.push_back(in);
    inbound_.swap(open);
  }
  if (!inbound_.empty()) next_inbound_ %= inbound_.size();
  else next_inbound_ = 0;
  return got;
}

}  // namespace quv::hal
