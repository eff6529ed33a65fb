// The candump log parser (hal/candump parse_candump_line) on any text, line by line. Asserted for
// every line it takes: the frame is one a CAN controller can carry (11-bit ID <= 0x7FF or 29-bit,
// classic length <= 8, CAN FD <= 64, a remote frame without data), and candump_line() of it
// gives a line that parses back to the same frame, time and interface, and that is written the
// same way again (the writer's output is its own fixed point).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_check.hpp"
#include "quv/hal/candump_log.hpp"

namespace {

using quv::hal::CanFrame;

bool same_frame(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.extended == b.extended && a.rtr == b.rtr && a.error == b.error &&
         a.fd == b.fd && (a.rtr || std::memcmp(a.data, b.data, a.len) == 0);
}

void check_line(const std::string& line) {
  CanFrame f;
  std::uint64_t t_us = 0;
  std::string iface;
  if (!quv::hal::parse_candump_line(line, f, t_us, iface)) return;
  QUV_FUZZ_CHECK(f.extended ? f.id <= CanFrame::kExtendedIdMask : f.id <= 0x7FFu, "ID 0x%X", f.id);
  QUV_FUZZ_CHECK(f.len <= (f.fd ? 64 : 8), "length %u", f.len);
  QUV_FUZZ_CHECK(!iface.empty(), "an empty interface name");
  const std::string written = quv::hal::candump_line(f, t_us, iface);
  CanFrame g;
  std::uint64_t t2 = 0;
  std::string iface2;
  QUV_FUZZ_CHECK(quv::hal::parse_candump_line(written, g, t2, iface2), "its own line does not parse: %s",
                 written.c_str());
  QUV_FUZZ_CHECK(same_frame(f, g), "the frame changed through its own line: %s", written.c_str());
  QUV_FUZZ_CHECK(t2 == t_us, "time %llu became %llu", static_cast<unsigned long long>(t_us),
                 static_cast<unsigned long long>(t2));
  QUV_FUZZ_CHECK(iface2 == iface, "interface %s became %s", iface.c_str(), iface2.c_str());
  QUV_FUZZ_CHECK(quv::hal::candump_line(g, t2, iface2) == written, "written twice, two lines: %s", written.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    check_line(text.substr(start, end - start));
    start = end + 1;
  }
  return 0;
}
