#include "quv/hal/candump_log.hpp"

#include <cinttypes>
#include <cstdlib>
#include <cstring>

namespace quv::hal {

std::string candump_line(const CanFrame& f, uint64_t t_us, const std::string& iface) {
  char buf[256];
  int n = std::snprintf(buf, sizeof buf, "(%" PRIu64 ".%06" PRIu64 ") %s ", t_us / 1000000, t_us % 1000000,
                        iface.c_str());
  n += f.extended ? std::snprintf(buf + n, sizeof buf - n, "%08" PRIX32, f.id & CanFrame::kExtendedIdMask)
                  : std::snprintf(buf + n, sizeof buf - n, "%03" PRIX32, f.id & 0x7FFu);
  if (f.fd) {
    n += std::snprintf(buf + n, sizeof buf - n, "##0");  // FD: "##" and the flags nibble (no BRS/ESI)
  } else {
    buf[n++] = '#';
    if (f.rtr) buf[n++] = 'R';
  }
  for (int i = 0; i < f.len && n < static_cast<int>(sizeof buf) - 3; ++i) n += std::snprintf(buf + n, 3, "%02X", f.data[i]);
  return std::string(buf, n);
}

bool parse_candump_line(const std::string& line, CanFrame& f, uint64_t& t_us, std::string& iface) {
  unsigned long long sec = 0, usec = 0;
  char name[32] = {0}, rest[200] = {0};
  if (std::sscanf(line.c_str(), "(%llu.%6llu) %31s %199s", &sec, &usec, name, rest) != 4) return false;
  t_us = sec * 1000000ull + usec;
  iface = name;
  const char* hash = std::strchr(rest, '#');
  if (!hash) return false;
  f = CanFrame{};
  const size_t id_len = static_cast<size_t>(hash - rest);
  if (id_len != 3 && id_len != 8) return false;
  f.extended = id_len == 8;
  f.id = static_cast<uint32_t>(std::strtoul(std::string(rest, id_len).c_str(), nullptr, 16));
  const char* data = hash + 1;
  if (*data == '#') {
    f.fd = true;
    data += 2;  // skip '#' and the flags nibble
  } else if (*data == 'R') {
    f.rtr = true;
    return true;
  }
  const size_t hex = std::strlen(data);
  if (hex % 2 != 0 || hex / 2 > (f.fd ? 64u : 8u)) return false;
  for (size_t i = 0; i < hex / 2; ++i) {
    char byte[3] = {data[2 * i], data[2 * i + 1], 0};
    char* end = nullptr;
    f.data[i] = static_cast<uint8_t>(std::strtoul(byte, &end, 16));
    if (end != byte + 2) return false;
  }
  f.len = static_cast<uint8_t>(hex / 2);
  return true;
}

CandumpLogPort::CandumpLogPort(CanPort& inner, const Clock& clock, const std::string& path, const std::string& iface)
    : inner_(inner), clock_(clock), iface_(iface), file_(std::fopen(path.c_str(), "w")) {}

CandumpLogPort::~CandumpLogPort() {
  if (file_) std::fclose(file_);
}

void CandumpLogPort::log(const CanFrame& f) {
  if (!file_) return;
  const std::string line = candump_line(f, clock_.now_us(), iface_);
  std::fprintf(file_, "%s\n", line.c_str());
}

bool CandumpLogPort::send(const CanFrame& frame) {
  const bool sent = inner_.send(frame);
  if (sent) log(frame);
  return sent;
}

bool CandumpLogPort::receive(CanFrame& frame) {
  if (!inner_.receive(frame)) return false;
  log(frame);
  return true;
}

}  // namespace quv::hal
