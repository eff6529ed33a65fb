#include "quv/fw/failsafe_cause.hpp"

#include "quv/fw/text_line.hpp"

namespace quv::fw {

size_t describe_failsafe(const FailsafeCause& c, uint32_t error_window_us, uint32_t speed_fault_us, char* out,
                         size_t capacity) {
  TextLine line(out, capacity);
  line.text("failsafe: ");
  const uint32_t ms = c.detail / 1000u;
  switch (c.kind) {
    case FailsafeKind::kNone: line.text("none"); break;
    case FailsafeKind::kNavStale: line.text("no navigation state for ").dec(ms).text(" ms"); break;
    case FailsafeKind::kNavImplausible:
      line.text("no valid navigation state for ").dec(ms).text(" ms (implausible or non-finite)");
      break;
    case FailsafeKind::kAttitude:
      line.text("attitude beyond the model's validity (|phi| or |theta| ").dec(c.detail).text(" mrad)");
      break;
    case FailsafeKind::kNavNodeOffline:
      line.text("navigation node ").dec(c.index).text(" offline (no NodeStatus for ").dec(ms).text(" ms)");
      break;
    case FailsafeKind::kEscSilent:
      line.text("ESC ").dec(c.index).text(" (M").dec(c.index + 1u).text(") silent for ").dec(ms).text(" ms");
      break;
    case FailsafeKind::kEscErrors:
      line.text("ESC ").dec(c.index).text(" (M").dec(c.index + 1u).text(") errors: ").dec(c.detail);
      line.text(" new within ").dec(error_window_us / 1000u).text(" ms");
      break;
    case FailsafeKind::kEscSpeed:
      line.text("ESC ").dec(c.index).text(" (M").dec(c.index + 1u).text(") speed: ").dec(c.detail);
      line.text(" rpm from its command for over ").dec(speed_fault_us / 1000u).text(" ms");
      break;
    case FailsafeKind::kEscNodeOffline:
      line.text("ESC node ").dec(c.index).text(" offline (no NodeStatus for ").dec(ms).text(" ms)");
      break;
  }
  return line.length();
}

}  // namespace quv::fw
