// quv-can-hub: a CAN bus for host programs where the kernel has no SocketCAN (no vcan): a Unix
// socket that any number of quv-fc, quv-plant and quv-cmd join with --can slcan:unix:PATH, and
// upstream SLCAN links it joins itself (--connect), such as the flight-controller image in QEMU
// on its serial socket. Every frame one member sends reaches all the others.
//
//   quv-can-hub --listen /tmp/quv-bus.sock [--connect slcan:unix:/tmp/qemu-uart.sock] [--log FILE]
#include <CLI/CLI.hpp>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "can_hub.hpp"
#include "quv/cli/cli_support.hpp"
#include "quv/hal/candump_log.hpp"
#include "quv/hal/fd_stream.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"
#include "quv/hal/slcan_port.hpp"

using namespace quv;

namespace {

int fail(const std::string& msg) {
  std::fprintf(stderr, "quv-can-hub: error: %s\n", msg.c_str());
  return 1;
}

int listen_on(const std::string& path, std::string& why) {
  sockaddr_un addr{};
  if (path.size() >= sizeof addr.sun_path) {
    why = "socket path too long: " + path;
    return -1;
  }
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    why = std::string("socket: ") + std::strerror(errno);
    return -1;
  }
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  unlink(path.c_str());  // a stale socket of an earlier run
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || listen(fd, 16) != 0) {
    why = path + ": " + std::strerror(errno);
    close(fd);
    return -1;
  }
  return fd;
}

// A program that joined through the socket: the hub is its adapter (SLCAN Device role).
struct Member {
  explicit Member(int fd) : stream(fd), port(stream, device_config()) {}
  static hal::SlcanPortConfig device_config() {
    hal::SlcanPortConfig c;
    c.role = hal::SlcanRole::kDevice;
    c.bus_bitrate_code = 8;
    return c;
  }
  hal::FdByteStream stream;
  hal::SlcanPort port;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quv-can-hub: a CAN bus on a Unix socket for host programs and QEMU images (SLCAN)"};
  std::string listen_path, log_path;
  std::vector<std::string> upstream_specs;
  app.add_option("--listen", listen_path, "Unix socket the members join with --can slcan:unix:PATH")->required();
  app.add_option("--connect", upstream_specs, "an SLCAN link the hub joins itself, e.g. slcan:unix:/tmp/qemu.sock");
  app.add_option("--log", log_path, "write every frame on the bus to FILE in candump log format");
  if (const int rc = cli::parse(app, argc, argv, "quv-can-hub"); rc >= 0) return rc;

  std::string why;
  const int listen_fd = listen_on(listen_path, why);
  if (listen_fd < 0) return fail(why);

  tools::CanHub hub;
  std::vector<std::unique_ptr<hal::HostCanPort>> upstream;
  for (const std::string& spec : upstream_specs) {
    upstream.push_back(hal::open_can_port(spec));
    if (!upstream.back()->ok()) return fail(upstream.back()->error());
    hub.attach(*upstream.back());
  }
  // The log sees the bus from one more member's place: everything anyone sends.
  const hal::RealTimeClock log_clock;  // as candump -l: lines up with other tools' logs
  std::unique_ptr<hal::CandumpLogPort> log;
  struct NullPort final : hal::CanPort {
    bool send(const hal::CanFrame&) override { return true; }
    bool receive(hal::CanFrame&) override { return false; }
    hal::CanPortStats stats() const override { return {}; }
  } listener;
  if (!log_path.empty()) {
    log = std::make_unique<hal::CandumpLogPort>(listener, log_clock, log_path, "hub0");
    if (!log->ok()) return fail("cannot write log " + log_path);
    hub.attach(*log);
  }

  std::vector<std::unique_ptr<Member>> members;
  hal::install_stop_handlers();
  while (!hal::stop_requested()) {
    std::vector<pollfd> fds{{listen_fd, POLLIN, 0}};
    for (const auto& u : upstream) fds.push_back({u->native_handle(), POLLIN, 0});
    for (const auto& m : members) fds.push_back({m->stream.native_handle(), POLLIN, 0});
    if (poll(fds.data(), fds.size(), 200) < 0 && errno != EINTR) return fail(std::string("poll: ") + std::strerror(errno));
    if (fds[0].revents & POLLIN) {
      const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd >= 0) {
        members.push_back(std::make_unique<Member>(fd));
        hub.attach(members.back()->port);
      }
    }
    hub.pump();
    // A member that went away leaves the bus; an upstream link that went away ends the hub.
    for (auto it = members.begin(); it != members.end();) {
      if ((*it)->stream.ok()) {
        ++it;
        continue;
      }
      hub.detach((*it)->port);
      it = members.erase(it);
    }
    for (const auto& u : upstream)
      if (!u->ok()) return fail(u->error());
  }
  const tools::HubCounters& c = hub.counters();
  std::fprintf(stderr, "quv-can-hub: frames in=%llu out=%llu refused=%llu\n", (unsigned long long)c.frames_in,
               (unsigned long long)c.frames_out, (unsigned long long)c.frames_refused);
  close(listen_fd);
  unlink(listen_path.c_str());
  return 0;
}
