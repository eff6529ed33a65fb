#pragma once
// A CanPort decorator that writes every frame sent and received to a file in candump's log
// format, "(seconds.micros) iface id#data", which can-utils' canplayer and python-can read.
#include <cstdio>
#include <memory>
#include <string>

#include "quv/hal/can_port.hpp"

namespace quv::hal {

/// One frame as a candump log line (no newline): "(1.000000) vcan0 00040601#0003A0318F3FDFC0".
std::string candump_line(const CanFrame& f, uint64_t time_us, const std::string& iface);

/// Parses a candump log line back into a frame; false if the line is not one.
bool parse_candump_line(const std::string& line, CanFrame& f, uint64_t& time_us, std::string& iface);

class CandumpLogPort final : public CanPort {
 public:
  /// Logs traffic of `inner` to `path` with times from `clock`. ok() is false if the file
  /// cannot be opened.
  CandumpLogPort(CanPort& inner, const Clock& clock, const std::string& path, const std::string& iface);
  ~CandumpLogPort() override;
  CandumpLogPort(const CandumpLogPort&) = delete;
  CandumpLogPort& operator=(const CandumpLogPort&) = delete;
  bool ok() const { return file_ != nullptr; }

  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  CanPortStats stats() const override { return inner_.stats(); }

 private:
  void log(const CanFrame& f);
  CanPort& inner_;
  const Clock& clock_;
  std::string iface_;
  FILE* file_;
};

/// The port a program should use: `port` itself when `path` is empty, else a CandumpLogPort
/// around it, kept alive by `holder`. nullptr if the log file cannot be opened.
CanPort* with_optional_log(CanPort& port, const Clock& clock, const std::string& path, const std::string& iface,
                           std::unique_ptr<CandumpLogPort>& holder);

}  // namespace quv::hal
