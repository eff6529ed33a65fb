// The SLCAN line parser (hal/slcan LineParser) fed any byte stream. Asserted: each event is
// counted once in the stats, a line interrupted only beside a bell; every frame it reads is a
// classic frame (ID within 11 or 29 bits, length <= 8, not FD, not an error frame), and the
// formatter writes it as a line that a fresh parser reads back as the same frame (with the same
// timestamp); every command the formatter can write reads back as the same command and argument.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "quv/slcan/slcan_format.hpp"
#include "quv/slcan/slcan_parser.hpp"

namespace {

using namespace quv::slcan;
using quv::hal::CanFrame;

// Every event but one kind is one count: a line cut short by a bell gives the bell's event only,
// its loss is counted as kInterrupted beside it (slcan_parser.hpp).
std::uint32_t counted(const ParserStats& s) {
  return s.frames + s.commands + s.replies + s.acks + s.tx_acks + s.bells + s.total_rejected() -
         s.count(Reject::kInterrupted);
}

// Feeds a whole line to a fresh parser; the event at its last byte.
Event reparse(const char* line, std::size_t n) {
  LineParser p;
  Event last;
  for (std::size_t i = 0; i < n; ++i) last = p.feed(static_cast<std::uint8_t>(line[i]));
  return last;
}

void check_frame(const Event& e) {
  const CanFrame& f = e.frame;
  QUV_FUZZ_CHECK(!f.fd && !f.error && f.len <= 8, "frame fd %d error %d len %u", f.fd, f.error, f.len);
  QUV_FUZZ_CHECK(f.extended ? f.id <= CanFrame::kExtendedIdMask : f.id <= 0x7FFu, "ID 0x%X", f.id);
  char line[kMaxFrameLineLength + 1];
  const std::size_t n = e.has_timestamp ? format_frame_with_timestamp(f, e.timestamp_ms, line, sizeof line)
                                        : format_frame(f, line, sizeof line);
  QUV_FUZZ_CHECK(n > 0, "a frame read from a line has no line");
  const Event back = reparse(line, n);
  QUV_FUZZ_CHECK(back.kind == EventKind::kFrame, "its own line is not a frame: %.*s", int(n - 1), line);
  const CanFrame& g = back.frame;
  QUV_FUZZ_CHECK(g.id == f.id && g.len == f.len && g.extended == f.extended && g.rtr == f.rtr &&
                     (f.rtr || std::memcmp(g.data, f.data, f.len) == 0),
                 "the frame changed through its own line: %.*s", int(n - 1), line);
  QUV_FUZZ_CHECK(back.has_timestamp == e.has_timestamp && (!e.has_timestamp || back.timestamp_ms == e.timestamp_ms),
                 "the timestamp changed through its own line: %.*s", int(n - 1), line);
}

void check_command(const Event& e) {
  char line[32];
  const std::size_t n = format_command(e.command, e.argument, line, sizeof line);
  if (n == 0) return;  // e.g. s with 6 or 8 digits: the formatter writes 4
  const Event back = reparse(line, n);
  QUV_FUZZ_CHECK(back.kind == EventKind::kCommand && back.command == e.command && back.argument == e.argument,
                 "command %u argument %u read back as %u/%u from %.*s", unsigned(e.command), e.argument,
                 unsigned(back.command), back.argument, int(n - 1), line);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  LineParser parser;
  std::uint32_t events = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint32_t interrupted = parser.stats().count(Reject::kInterrupted);
    const Event& e = parser.feed(data[i]);
    if (parser.stats().count(Reject::kInterrupted) != interrupted)
      QUV_FUZZ_CHECK(e.kind == EventKind::kBell, "a line counted as interrupted without a bell");
    if (e.kind != EventKind::kNone) ++events;
    if (e.kind == EventKind::kFrame) check_frame(e);
    if (e.kind == EventKind::kCommand) check_command(e);
    if (e.kind == EventKind::kRejected) QUV_FUZZ_CHECK(e.reason < Reject::kCount, "rejected without a reason");
    QUV_FUZZ_CHECK(counted(parser.stats()) == events, "%u events, %u counted", events, counted(parser.stats()));
  }
  return 0;
}
