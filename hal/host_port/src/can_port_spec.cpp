#include <string>

#include "quv/hal/host_can_port.hpp"
#include "quv/hal/local_bus_dir.hpp"
#include "quv/hal/serial_stream.hpp"
#include "quv/slcan/slcan_format.hpp"

namespace quv::hal {

namespace {

constexpr const char* kPrefix = "slcan:";
constexpr const char* kLocalPrefix = "local:";

bool parse_unsigned(const std::string& s, std::uint32_t& v) {
  if (s.empty() || s.size() > 9) return false;
  v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + std::uint32_t(c - '0');
  }
  return true;
}

// "HOST:PORT" or "[V6]:PORT".
std::string parse_host_port(const std::string& s, CanPortSpec& out) {
  const size_t colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0) return "expected tcp:HOST:PORT, got tcp:" + s;
  std::string host = s.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  std::uint32_t port = 0;
  if (!parse_unsigned(s.substr(colon + 1), port) || port == 0 || port > 65535)
    return "TCP port '" + s.substr(colon + 1) + "' is not a number in 1..65535";
  if (host.empty()) return "expected tcp:HOST:PORT, got tcp:" + s;
  out.host = host;
  out.tcp_port = static_cast<std::uint16_t>(port);
  return "";
}

std::string parse_option(const std::string& opt, CanPortSpec& out) {
  if (opt == "noack") {
    out.wait_for_answers = false;
    return "";
  }
  if (opt.rfind("baud=", 0) == 0) {
    if (out.kind != CanPortSpec::Kind::kSlcanSerial) return "baud= applies to serial devices only";
    std::uint32_t baud = 0;
    if (!parse_unsigned(opt.substr(5), baud) || !serial_baud_supported(baud))
      return "serial baud '" + opt.substr(5) + "' is not supported (9600 .. 4000000, the standard rates)";
    out.baud = baud;
    return "";
  }
  return "unknown option '" + opt + "' (expected baud=N or noack)";
}

std::string parse_slcan(const std::string& body, CanPortSpec& out) {
  const size_t comma = body.find(',');
  std::string target = body.substr(0, comma);
  const std::string options = comma == std::string::npos ? "" : body.substr(comma + 1);

  const size_t at = target.rfind('@');
  if (at != std::string::npos) {
    const std::string rate = target.substr(at + 1);
    std::uint32_t bps = 0;
    if (!parse_unsigned(rate, bps)) return "CAN bitrate '" + rate + "' after '@' is not a number of bit/s";
    const int code = slcan::bitrate_code(bps);
    if (code < 0)
      return "CAN bitrate " + rate +
             " has no SLCAN S code (10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000)";
    out.bitrate = bps;
    out.bitrate_code = code;
    target = target.substr(0, at);
  }

  if (target.rfind("unix:", 0) == 0) {
    out.kind = CanPortSpec::Kind::kSlcanUnix;
    out.path = target.substr(5);
    if (out.path.empty()) return "expected slcan:unix:PATH, the socket path is missing";
  } else if (target.rfind("tcp:", 0) == 0) {
    out.kind = CanPortSpec::Kind::kSlcanTcp;
    if (std::string err = parse_host_port(target.substr(4), out); !err.empty()) return err;
  } else {
    out.kind = CanPortSpec::Kind::kSlcanSerial;
    out.path = target;
    if (out.path.empty()) return "the serial device is missing (e.g. slcan:/dev/ttyACM0@1000000)";
  }

  size_t start = 0;
  while (comma != std::string::npos && start <= options.size()) {
    const size_t next = options.find(',', start);
    const std::string opt = options.substr(start, next == std::string::npos ? std::string::npos : next - start);
    if (opt.empty()) return "empty option (two commas, or one at the end)";
    if (std::string err = parse_option(opt, out); !err.empty()) return err;
    if (next == std::string::npos) break;
    start = next + 1;
  }
  return "";
}

}  // namespace

std::string parse_can_port_spec(const std::string& spec, CanPortSpec& out) {
  out = CanPortSpec{};
  std::string err;
  if (spec.rfind(kPrefix, 0) == 0) {
    err = parse_slcan(spec.substr(6), out);
  } else if (spec.rfind(kLocalPrefix, 0) == 0) {
    out.kind = CanPortSpec::Kind::kLocal;
    out.iface = spec.substr(6);
    err = local_bus::check_bus_name(out.iface, local_bus::default_bus_root());
  } else if (spec.empty()) {
    err = "empty CAN port (expected an interface such as vcan0, local:NAME, or slcan:...)";
  } else {
    out.kind = CanPortSpec::Kind::kSocketCan;
    out.iface = spec;
  }
  if (err.empty()) return "";
  return spec.empty() ? err : spec + ": " + err;
}

}  // namespace quv::hal
