#include "quv/hal/host_can_port.hpp"

#include <memory>
#include <string>

#include "quv/hal/local_bus_port.hpp"
#include "quv/hal/posix_time.hpp"
#include "quv/hal/serial_stream.hpp"
#include "quv/hal/slcan_port.hpp"
#include "quv/hal/socket_streams.hpp"
#include "quv/hal/socketcan_port.hpp"

namespace quv::hal {

namespace {

class SocketCanHostPort final : public HostCanPort {
 public:
  explicit SocketCanHostPort(const std::string& iface) : port_(iface), name_(iface) {}
  bool send(const CanFrame& frame) override { return port_.send(frame); }
  bool receive(CanFrame& frame) override { return port_.receive(frame); }
  CanPortStats stats() const override { return port_.stats(); }
  bool ok() const override { return port_.ok(); }
  const std::string& error() const override { return port_.error(); }
  int native_handle() const override { return port_.native_handle(); }
  const std::string& name() const override { return name_; }
  std::string link_counters() const override { return ""; }

 private:
  SocketCanPort port_;
  std::string name_;
};

class LocalBusHostPort final : public HostCanPort {
 public:
  LocalBusHostPort(const std::string& spec_text, const std::string& name)
      : port_(name), name_(name), error_(port_.ok() ? "" : spec_text + ": " + port_.error()) {}
  bool send(const CanFrame& frame) override { return port_.send(frame); }
  bool receive(CanFrame& frame) override { return port_.receive(frame); }
  CanPortStats stats() const override { return port_.stats(); }
  bool ok() const override { return port_.ok(); }
  const std::string& error() const override { return error_; }
  int native_handle() const override { return port_.native_handle(); }
  const std::string& name() const override { return name_; }
  std::string link_counters() const override {
    std::string out;
    auto add = [&out](const char* key, uint64_t v) {
      if (v) out += std::string(" ") + key + "=" + std::to_string(v);
    };
    const LocalBusCounters& c = port_.counters();
    add("local_peer_full", c.peer_full);
    add("local_stale_removed", c.stale_removed);
    add("local_peers_gone", c.peers_gone);
    add("local_bad_packets", c.bad_packets);
    add("local_connect_failures", c.connect_failures);
    return out;
  }

 private:
  LocalBusPort port_;
  std::string name_;
  std::string error_;
};

// The host side of the open handshake: one command at a time, each answer awaited, so a bell
// can be told apart from an acknowledgement and put on the right command.
class OpenHandshake {
 public:
  OpenHandshake(SlcanPort& port, int fd, const SlcanOpenTiming& timing) : port_(port), fd_(fd), timing_(timing) {}

  // "" when the adapter acknowledged S and O; else what went wrong in the last attempt.
  std::string run(int bitrate_code) {
    std::string last;
    for (int attempt = 0; attempt < timing_.attempts; ++attempt) {
      if (attempt > 0) {
        port_.send_command(slcan::Command::kClose);  // harmless, and it ends a half-received line
        discard_for(timing_.settle_ms);
      }
      const std::string s_name = "S" + std::to_string(bitrate_code);
      if (Answer a = ask(slcan::Command::kClose, 0); a == Answer::kNone) {
        last = "no answer to C";
      } else if (a = ask(slcan::Command::kBitrate, std::uint32_t(bitrate_code)); a != Answer::kAck) {
        last = a == Answer::kBell ? "the adapter refused " + s_name + " (answered with a bell)" : "no answer to " + s_name;
      } else if (a = ask(slcan::Command::kOpen, 0); a != Answer::kAck) {
        last = a == Answer::kBell ? "the adapter refused O (answered with a bell)" : "no answer to O";
      } else {
        return "";
      }
    }
    return last + " after " + std::to_string(timing_.attempts) + " attempts (is the adapter there, at the right baud?)";
  }

 private:
  enum class Answer { kNone, kAck, kBell };

  Answer ask(slcan::Command command, std::uint32_t argument) {
    const std::uint32_t acks = port_.parser_stats().acks, bells = port_.parser_stats().bells;
    if (!port_.send_command(command, argument)) return Answer::kNone;
    const uint64_t deadline = clock_.now_us() + uint64_t(timing_.answer_timeout_ms) * 1000;
    for (;;) {
      drain();
      if (port_.parser_stats().bells != bells) return Answer::kBell;
      if (port_.parser_stats().acks != acks) return Answer::kAck;
      const uint64_t now = clock_.now_us();
      if (now >= deadline) return Answer::kNone;
      wait_readable(fd_, int((deadline - now + 999) / 1000));
    }
  }

  void discard_for(int ms) {
    const uint64_t until = clock_.now_us() + uint64_t(ms) * 1000;
    for (uint64_t now = clock_.now_us(); now < until; now = clock_.now_us()) {
      wait_readable(fd_, int((until - now + 999) / 1000));
      drain();
    }
  }

  void drain() {
    CanFrame f;
    while (port_.receive(f)) {
    }
  }

  SlcanPort& port_;
  int fd_;
  SlcanOpenTiming timing_;
  MonotonicClock clock_;
};

class SlcanHostPort final : public HostCanPort {
 public:
  SlcanHostPort(const std::string& spec_text, const CanPortSpec& spec, std::unique_ptr<FdByteStream> stream,
                const SlcanOpenTiming& timing)
      : stream_(std::move(stream)), port_(*stream_, SlcanPortConfig{}), name_("slcan0") {
    if (!stream_->ok()) {
      error_ = spec_text + ": " + stream_->error();
      return;
    }
    if (!spec.wait_for_answers) {
      const bool written = port_.send_command(slcan::Command::kClose) &&
                           port_.send_command(slcan::Command::kBitrate, std::uint32_t(spec.bitrate_code)) &&
                           port_.send_command(slcan::Command::kOpen) && port_.flush();
      if (!written) error_ = spec_text + ": the open sequence could not be written";
    } else if (std::string err = OpenHandshake(port_, stream_->native_handle(), timing).run(spec.bitrate_code);
               !err.empty()) {
      error_ = spec_text + ": " + err;
    }
    opened_ = error_.empty();
  }
  ~SlcanHostPort() override {
    if (opened_ && stream_->ok() && port_.send_command(slcan::Command::kClose)) port_.flush();
  }

  bool send(const CanFrame& frame) override { return port_.send(frame); }
  bool receive(CanFrame& frame) override { return port_.receive(frame); }
  CanPortStats stats() const override { return port_.stats(); }
  bool ok() const override { return error_.empty() && stream_->ok(); }
  const std::string& error() const override { return error_.empty() ? stream_->error() : error_; }
  int native_handle() const override { return stream_->native_handle(); }
  const std::string& name() const override { return name_; }

  std::string link_counters() const override {
    std::string out;
    auto add = [&out](const char* key, uint64_t v) {
      if (v) out += std::string(" ") + key + "=" + std::to_string(v);
    };
    const slcan::ParserStats& p = port_.parser_stats();
    add("slcan_acks", p.acks);
    add("slcan_tx_acks", p.tx_acks);
    add("slcan_bells", p.bells);
    add("slcan_replies", p.replies);
    for (size_t i = 0; i < slcan::kRejectCount; ++i)
      add(("slcan_" + std::string(slcan::reject_name(static_cast<slcan::Reject>(i)))).c_str(), p.rejected[i]);
    add("slcan_unexpected", port_.counters().unexpected);
    add("slcan_partial_writes", port_.counters().partial_writes);
    add("slcan_output_dropped", port_.counters().output_dropped);
    return out;
  }

 private:
  std::unique_ptr<FdByteStream> stream_;
  SlcanPort port_;
  std::string name_;
  std::string error_;
  bool opened_ = false;
};

// A port that never opened, carrying the reason.
class FailedPort final : public HostCanPort {
 public:
  explicit FailedPort(std::string error) : error_(std::move(error)) {}
  bool send(const CanFrame&) override { return false; }
  bool receive(CanFrame&) override { return false; }
  CanPortStats stats() const override { return {}; }
  bool ok() const override { return false; }
  const std::string& error() const override { return error_; }
  int native_handle() const override { return -1; }
  const std::string& name() const override { return name_; }
  std::string link_counters() const override { return ""; }

 private:
  std::string error_;
  std::string name_;
};

}  // namespace

std::unique_ptr<HostCanPort> open_can_port(const std::string& spec_text, const SlcanOpenTiming& timing) {
  CanPortSpec spec;
  if (std::string err = parse_can_port_spec(spec_text, spec); !err.empty()) return std::make_unique<FailedPort>(err);
  std::unique_ptr<FdByteStream> stream;
  switch (spec.kind) {
    case CanPortSpec::Kind::kSocketCan: return std::make_unique<SocketCanHostPort>(spec.iface);
    case CanPortSpec::Kind::kLocal: return std::make_unique<LocalBusHostPort>(spec_text, spec.iface);
    case CanPortSpec::Kind::kSlcanSerial: stream = std::make_unique<SerialStream>(spec.path, spec.baud); break;
    case CanPortSpec::Kind::kSlcanUnix: stream = std::make_unique<UnixSocketStream>(spec.path); break;
    case CanPortSpec::Kind::kSlcanTcp: stream = std::make_unique<TcpStream>(spec.host, spec.tcp_port); break;
  }
  return std::make_unique<SlcanHostPort>(spec_text, spec, std::move(stream), timing);
}

}  // namespace quv::hal
