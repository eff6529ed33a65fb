#include "quv/hal/candump_log.hpp"

#include <cinttypes>
#include <cstdio>

namespace quv::hal {

namespace {

constexpr uint32_t kErrorFlag = 0x20000000u;  // CAN_ERR_FLAG, as candump -l writes it in the ID

void append_hex(std::string& out, uint32_t v, int digits) {
  static const char* const kHex = "0123456789ABCDEF";
  for (int i = digits - 1; i >= 0; --i) out += kHex[(v >> (4 * i)) & 0xFu];
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Exactly `s` as hexadecimal digits (no sign, no prefix), into v; false otherwise.
bool parse_hex(const std::string& s, uint32_t& v) {
  if (s.empty() || s.size() > 8) return false;
  v = 0;
  for (char c : s) {
    const int d = hex_value(c);
    if (d < 0) return false;
    v = (v << 4) | uint32_t(d);
  }
  return true;
}

bool parse_decimal(const std::string& s, uint64_t& v) {
  if (s.empty() || s.size() > 19) return false;
  v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + uint64_t(c - '0');
  }
  return true;
}

}  // namespace

// The format of can-utils' candump -l (lib.c sprint_canframe): "(sec.usec) iface ID#DATA", ID in
// 3 hex digits (11-bit) or 8 (29-bit), RTR as "#R" and the length digit when not zero, CAN FD as
// "##" and one flags digit before the data.
std::string candump_line(const CanFrame& f, uint64_t t_us, const std::string& iface) {
  char stamp[48];
  std::snprintf(stamp, sizeof stamp, "(%" PRIu64 ".%06" PRIu64 ") ", t_us / 1000000, t_us % 1000000);
  std::string out = stamp;
  out += iface;
  out += ' ';
  // An error frame keeps CAN_ERR_FLAG in its 8-digit ID, as candump -l writes it, so that it
  // reads back as an error frame and not as a data frame.
  if (f.error) append_hex(out, (f.id & CanFrame::kExtendedIdMask) | kErrorFlag, 8);
  else if (f.extended) append_hex(out, f.id & CanFrame::kExtendedIdMask, 8);
  else append_hex(out, f.id & 0x7FFu, 3);
  const int max_len = f.fd ? 64 : 8;
  const int len = f.len > max_len ? max_len : f.len;
  if (f.fd) {
    out += "##0";
  } else if (f.rtr) {
    out += "#R";
    if (len > 0) append_hex(out, uint32_t(len), 1);
    return out;
  } else {
    out += '#';
  }
  for (int i = 0; i < len; ++i) append_hex(out, f.data[i], 2);
  return out;
}

bool parse_candump_line(const std::string& line, CanFrame& f, uint64_t& t_us, std::string& iface) {
  // "(sec.usec)" with exactly six digits of microseconds, as candump writes it.
  if (line.size() < 4 || line[0] != '(') return false;
  const size_t close = line.find(") ");
  const size_t dot = line.find('.');
  if (close == std::string::npos || dot == std::string::npos || dot > close || close - dot - 1 != 6) return false;
  uint64_t sec = 0, usec = 0;
  if (!parse_decimal(line.substr(1, dot - 1), sec) || !parse_decimal(line.substr(dot + 1, 6), usec)) return false;
  if (sec > (UINT64_MAX - usec) / 1000000u) return false;  // beyond 584,542 years of µs: not a time
  const size_t name_end = line.find(' ', close + 2);
  if (name_end == std::string::npos || name_end == close + 2) return false;
  const std::string name = line.substr(close + 2, name_end - close - 2);
  // The frame field ends at a space (candump -l may append a direction flag, " T" or " R") or
  // at the end of the line (a trailing CR/LF is tolerated).
  std::string frame = line.substr(name_end + 1);
  frame = frame.substr(0, frame.find_first_of(" \r\n"));
  const size_t hash = frame.find('#');
  if (hash == std::string::npos || (hash != 3 && hash != 8)) return false;

  CanFrame g{};
  uint32_t id = 0;
  if (!parse_hex(frame.substr(0, hash), id)) return false;
  g.extended = hash == 8;
  if (g.extended) {
    if (id & ~(CanFrame::kExtendedIdMask | kErrorFlag)) return false;  // more than 29 bits and the flag
    g.error = (id & kErrorFlag) != 0;
    id &= CanFrame::kExtendedIdMask;
  } else if (id > 0x7FFu) {
    return false;
  }
  g.id = id;
  std::string data = frame.substr(hash + 1);
  if (!data.empty() && data[0] == '#') {  // CAN FD: one flags digit, then the data
    if (data.size() < 2 || hex_value(data[1]) < 0) return false;
    g.fd = true;
    data = data.substr(2);
  } else if (!data.empty() && data[0] == 'R') {  // RTR: no data, an optional length digit
    g.rtr = true;
    if (data.size() > 2) return false;
    if (data.size() == 2) {
      const int n = hex_value(data[1]);
      if (n < 0 || n > 8) return false;
      g.len = uint8_t(n);
    }
    f = g;
    t_us = sec * 1000000ull + usec;
    iface = name;
    return true;
  }
  if (data.size() % 2 != 0 || data.size() / 2 > (g.fd ? 64u : 8u)) return false;
  for (size_t i = 0; i < data.size() / 2; ++i) {
    const int hi = hex_value(data[2 * i]), lo = hex_value(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    g.data[i] = uint8_t(hi * 16 + lo);
  }
  g.len = uint8_t(data.size() / 2);
  f = g;
  t_us = sec * 1000000ull + usec;
  iface = name;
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

CanPort* with_optional_log(CanPort& port, const Clock& clock, const std::string& path, const std::string& iface,
                           std::unique_ptr<CandumpLogPort>& holder) {
  if (path.empty()) return &port;
  holder = std::make_unique<CandumpLogPort>(port, clock, path, iface);
  return holder->ok() ? holder.get() : nullptr;
}

}  // namespace quv::hal
