#include "quv/fw/boot_report.hpp"

#include "quv/fw/text_line.hpp"

namespace quv::fw {

const char* reset_cause_name(ResetCause c) {
  switch (c) {
    case ResetCause::kUnknown: return "unknown";
    case ResetCause::kPowerOn: return "power-on";
    case ResetCause::kResetPin: return "reset pin";
    case ResetCause::kSoftware: return "software";
    case ResetCause::kWatchdog: return "watchdog";
    case ResetCause::kFault: return "fault";
  }
  return "?";
}

size_t describe(const BootReport& r, char* out, size_t capacity) {
  TextLine line(out, capacity);
  line.text("reset: ").text(reset_cause_name(r.cause));
  if (r.cause == ResetCause::kFault) {
    line.text(" ").text(r.fault.reason);
    if (r.fault.exception != 0) line.text(" ").dec(r.fault.exception).text(" pc ").hex(r.fault.pc);
    line.text(" lr ").hex(r.fault.lr);
    if (r.fault.exception != 0) line.text(" cfsr ").hex(r.fault.cfsr);
    line.text(" (").dec(r.fault_resets).text(" since power-on)");
  }
  if (r.clock_degraded) line.text("; no crystal/PLL: internal clock");
  return line.length();
}

}  // namespace quv::fw
