#pragma once
// One --can argument for every host program: a SocketCAN interface, a local bus between the
// processes of this host, or an SLCAN adapter on a serial device, a Unix socket or TCP. The
// syntax (hal/slcan/README.md, hal/local_bus/README.md):
//
//   vcan0, can0, ...                       SocketCAN (anything without a local: or slcan: prefix)
//   local:NAME                             the local bus NAME (A-Z a-z 0-9 . _ -), no kernel CAN
//   slcan:/dev/ttyACM0[@BITRATE][,OPTION]  a serial device
//   slcan:unix:/path/to.sock[@BITRATE]     a Unix-domain stream socket (an emulated UART)
//   slcan:tcp:HOST:PORT[@BITRATE]          TCP (HOST a name, an IPv4 address or [IPv6])
//   BITRATE   CAN bit/s selecting the S code: 10000 20000 50000 100000 125000 250000 500000
//             800000 1000000 (default 1000000, the project's bus)
//   OPTION    baud=N  the serial line's baud (serial devices only; default 115200, which
//                     USB CDC adapters ignore)
//             noack   the adapter does not answer commands (the original CANable firmware):
//                     send the open sequence once and do not wait for answers
//
// Opening an SLCAN port sends C, S<code>, O one command at a time and waits for each answer
// (\r; C may also get \a, from an adapter that was closed). A missing answer, or a bell to S or
// O, restarts the sequence, up to SlcanOpenTiming::attempts times: an emulated UART can lose what
// was sent before the other side was listening. Frames that arrive meanwhile are dropped.
// Closing the port sends C.
#include <cstdint>
#include <memory>
#include <string>

#include "quv/hal/can_port.hpp"

namespace quv::hal {

/// The --can help text of quv-fc, quv-plant and quv-cmd.
inline constexpr const char* kCanPortSpecHelp =
    "CAN port: a SocketCAN interface (vcan0, can0), a bus between the processes of this host: local:NAME, "
    "or an SLCAN adapter: "
    "slcan:/dev/ttyACM0[@BITRATE][,baud=N][,noack], slcan:unix:PATH[@BITRATE], slcan:tcp:HOST:PORT[@BITRATE] "
    "(BITRATE in bit/s, default 1000000; see hal/slcan/README.md, hal/local_bus/README.md)";

/// A CanPort a host program can poll() on, and that says whether it opened.
class HostCanPort : public CanPort {
 public:
  virtual bool ok() const = 0;
  /// Why the port did not open, or stopped working (one line).
  virtual const std::string& error() const = 0;
  /// The descriptor to wait on for received frames.
  virtual int native_handle() const = 0;
  /// The interface name for logs: the SocketCAN interface, the local bus's NAME, or "slcan0"
  /// (what slcand would call it).
  virtual const std::string& name() const = 0;
  /// The link's own counters that are not zero, as " name=value" pairs (SLCAN acks, bells,
  /// rejected lines by reason; the local bus's losses and stale peers); empty for SocketCAN.
  virtual std::string link_counters() const = 0;
};

struct CanPortSpec {
  enum class Kind { kSocketCan, kSlcanSerial, kSlcanUnix, kSlcanTcp, kLocal };
  Kind kind = Kind::kSocketCan;
  std::string iface;             // kSocketCan; kLocal: the bus NAME
  std::string path;              // kSlcanSerial: the device; kSlcanUnix: the socket
  std::string host;              // kSlcanTcp
  std::uint16_t tcp_port = 0;    // kSlcanTcp
  std::uint32_t bitrate = 1000000;
  int bitrate_code = 8;          // the S code for bitrate
  std::uint32_t baud = 115200;   // kSlcanSerial
  bool wait_for_answers = true;  // false with "noack"
};

/// Parses a --can argument. Returns "" on success, else one line naming the problem.
std::string parse_can_port_spec(const std::string& spec, CanPortSpec& out);
/// The same check alone, for a command line's validator: a --can that does not parse is bad
/// usage (exit status 2), one that parses but does not open is a failure (1).
inline std::string can_port_spec_problem(const std::string& spec) {
  CanPortSpec ignored;
  return parse_can_port_spec(spec, ignored);
}

struct SlcanOpenTiming {
  int attempts = 5;             // open sequences tried before giving up
  int answer_timeout_ms = 250;  // for each command's answer
  int settle_ms = 30;           // between attempts: late answers and half lines die out
};

/// Opens the port a --can argument names. Never null: check ok(), and error() on failure (it
/// starts with the spec).
std::unique_ptr<HostCanPort> open_can_port(const std::string& spec, const SlcanOpenTiming& timing = {});

}  // namespace quv::hal
