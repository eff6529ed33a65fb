// quv-can-flood: a misbehaving node, for fault tests on a real bus (tests/hil/hil_faults.sh): it
// sends lowest-priority single frames of a data type nobody uses, at a set rate, for a while.
// On CAN the flight's frames win arbitration against them; what is tested is that the receivers
// drop them cheaply and lose nothing they need.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "quv/cli/cli_support.hpp"
#include "quv/dronecan/can_id.hpp"
#include "quv/hal/host_can_port.hpp"
#include "quv/hal/posix_time.hpp"

using namespace quv;

int main(int argc, char** argv) {
  CLI::App app{"quv-can-flood: floods the bus with lowest-priority frames of an unused type (fault injection)"};
  std::string iface;
  double rate = 5000.0, duration_s = 10.0;
  int node_id = 77, data_type_id = 1999;
  app.add_option("--can", iface, hal::kCanPortSpecHelp)->required()->check(hal::can_port_spec_problem);
  app.add_option("--rate", rate, "frames per second")->check(cli::finite_range(1, 1e6))->capture_default_str();
  app.add_option("--duration", duration_s, "how long, s")->check(cli::positive_finite())->capture_default_str();
  app.add_option("--node-id", node_id, "source node ID of the frames")->check(CLI::Range(1, 127))->capture_default_str();
  app.add_option("--data-type", data_type_id, "message data type ID of the frames")->check(CLI::Range(0, 65535))
      ->capture_default_str();
  if (const int rc = cli::parse(app, argc, argv, "quv-can-flood"); rc >= 0) return rc;
  const std::unique_ptr<hal::HostCanPort> can = hal::open_can_port(iface);
  if (!can->ok()) {
    std::fprintf(stderr, "quv-can-flood: error: %s\n", can->error().c_str());
    return 1;
  }
  hal::MonotonicClock clock;
  const uint64_t start = clock.now_us(), end = start + uint64_t(duration_s * 1e6);
  const double period_us = 1e6 / rate;
  uint64_t sent = 0, refused = 0;
  hal::CanFrame f;
  f.id = dronecan::make_message_can_id(dronecan::kPriorityLowest, uint16_t(data_type_id), uint8_t(node_id));
  f.len = 8;
  for (uint64_t k = 0;; ++k) {
    const uint64_t at = start + uint64_t(double(k) * period_us);
    if (at >= end) break;
    hal::sleep_until_us(at);
    for (int b = 0; b < 7; ++b) f.data[b] = uint8_t(k >> (8 * (b % 4)));
    f.data[7] = uint8_t(0xC0u | (k & 31u));  // a single-frame transfer
    if (can->send(f)) ++sent;
    else ++refused;
  }
  std::fprintf(stderr, "quv-can-flood: sent %llu frames, %llu refused by the port\n", (unsigned long long)sent,
               (unsigned long long)refused);
  return 0;
}
