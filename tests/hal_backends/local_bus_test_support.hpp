#pragma once
// What the local bus tests share: a throwaway folder for the buses, and a bounded wait for a
// frame (the bound is a hang guard, never the thing a test asserts).
#include <poll.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "quv/hal/local_bus_port.hpp"

namespace quv::hal::testing {

class TempRoot {
 public:
  TempRoot() {
    char pattern[] = "/tmp/quv-local-bus-test.XXXXXX";
    top_ = mkdtemp(pattern) ? pattern : "";
    root_ = top_ + "/buses";
  }
  ~TempRoot() {
    std::error_code ec;
    std::filesystem::remove_all(top_, ec);
  }
  const std::string& top() const { return top_; }
  /// The folder of all buses (LocalBusOptions::root); it does not exist until a port opens.
  const std::string& root() const { return root_; }
  LocalBusOptions options() const { return LocalBusOptions{root_}; }

 private:
  std::string top_, root_;
};

/// Receives one frame, waiting on the port's descriptor for up to `ms` milliseconds in all.
inline bool receive_within(LocalBusPort& port, CanFrame& f, int ms = 5000) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  for (;;) {
    if (port.receive(f)) return true;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{port.native_handle(), POLLIN, 0};
    poll(&p, 1, int(left.count()));
  }
}

}  // namespace quv::hal::testing
