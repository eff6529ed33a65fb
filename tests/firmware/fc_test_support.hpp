#pragma once
// Shared helpers of the flight-controller tests: message builders, bit-for-bit comparison of step
// outputs, decoders of what the FC puts on the bus written from the facts file (§1.6, §1.1) rather
// than taken from the codec, and a test rig: FcNode on a LoopbackBus with a port for hand-made
// frames and a port that watches everything the FC sends.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/log_message.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"
#include "quv/dronecan/receive.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/dronecan/services/service_helpers.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/fw/flight_controller.hpp"
#include "quv/hal/loopback_bus.hpp"

namespace quv::fwtest {

// Node IDs of the default configuration (fc_config.hpp, docs/bus.md).
inline constexpr uint8_t kFcNode = 10;
inline constexpr uint8_t kNavNode = 20;
inline constexpr uint8_t kCommander = 100;
inline constexpr uint8_t kStranger = 55;  // on the bus, but neither navigation nor commander
inline constexpr uint8_t kTool = 125;     // a DroneCAN tool asking for services (neither either)

inline constexpr uint32_t kNavTimeoutUs = 100000;       // docs/bus.md: "received within 100 ms"
inline constexpr uint32_t kSetpointTimeoutUs = 500000;  // docs/bus.md: "stop for 500 ms"
inline constexpr uint64_t kPeriodUs = 10000;            // 100 Hz loop

inline const float kNaN = std::numeric_limits<float>::quiet_NaN();
inline const float kInf = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------------------
// Messages

inline dronecan::NavigationState nav_msg(uint64_t stamp_us, float xi = 0.0f, float eta = 0.0f, float zeta = -2.0f) {
  dronecan::NavigationState m;
  m.timestamp_usec = stamp_us;
  m.xi = xi;
  m.eta = eta;
  m.zeta = zeta;
  return m;
}

/// A navigation state that is away from rest in every field (within the attitude limit).
inline dronecan::NavigationState moving_nav(uint64_t stamp_us, float k = 1.0f) {
  dronecan::NavigationState m = nav_msg(stamp_us, 0.3f * k, -0.2f * k, -2.0f + 0.25f * k);
  m.phi = 0.05f * k;
  m.theta = -0.04f * k;
  m.u = 0.1f * k;
  m.v = -0.05f * k;
  m.w = 0.08f * k;
  m.p = 0.02f * k;
  m.q = -0.03f * k;
  return m;
}

/// Pointers to the 10 float fields of a NavigationState, in DSDL order.
inline float* nav_field(dronecan::NavigationState& m, int i) {
  float* const f[10] = {&m.xi, &m.eta, &m.zeta, &m.phi, &m.theta, &m.u, &m.v, &m.w, &m.p, &m.q};
  return f[i];
}
inline const char* nav_field_name(int i) {
  static const char* const n[10] = {"xi", "eta", "zeta", "phi", "theta", "u", "v", "w", "p", "q"};
  return n[i];
}

inline dronecan::TrajectorySetpoint setpoint_msg(float x, float y, float z, float vx = 0, float vy = 0, float vz = 0,
                                                 float ax = 0, float ay = 0, float az = 0) {
  dronecan::TrajectorySetpoint s;
  s.position[0] = x, s.position[1] = y, s.position[2] = z;
  s.velocity[0] = vx, s.velocity[1] = vy, s.velocity[2] = vz;
  s.acceleration[0] = ax, s.acceleration[1] = ay, s.acceleration[2] = az;
  return s;
}

/// The i-th of the 9 float fields of a setpoint (position, velocity, acceleration).
inline float* setpoint_field(dronecan::TrajectorySetpoint& s, int i) {
  return i < 3 ? &s.position[i] : (i < 6 ? &s.velocity[i - 3] : &s.acceleration[i - 6]);
}

inline dronecan::ArmCommand arm_msg(uint8_t mode, uint8_t target = kFcNode) {
  dronecan::ArmCommand a;
  a.target_node_id = target;
  a.mode = mode;
  return a;
}

inline dronecan::TrajectoryCommand traj_msg(uint8_t kind = dronecan::TrajectoryCommand::kKindHelix, float offset_s = 0,
                                            float amplitude = 1, float frequency = 1) {
  dronecan::TrajectoryCommand c;
  c.kind = kind;
  c.start_offset_s = offset_s;
  c.amplitude_scale = amplitude;
  c.frequency_scale = frequency;
  return c;
}

inline bool is_armed_mode(fw::FlightMode m) {
  return m == fw::FlightMode::Hold || m == fw::FlightMode::TrackSetpoint || m == fw::FlightMode::TrackBuiltin;
}

// ---------------------------------------------------------------------------------------------
// Step outputs, bit for bit

inline uint32_t bits_of(float f) {
  uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

inline ::testing::AssertionResult same_bits(const fw::StepOutput& a, const fw::StepOutput& b) {
  std::string why;
  for (int i = 0; i < 4; ++i)
    if (a.raw[i] != b.raw[i]) why += " raw[" + std::to_string(i) + "] " + std::to_string(a.raw[i]) + " vs " + std::to_string(b.raw[i]);
  if (a.controller_ran != b.controller_ran) why += " controller_ran";
  if (a.control_flags != b.control_flags) why += " control_flags";
  if (a.alloc_flags != b.alloc_flags) why += " alloc_flags";
  const float fa[6] = {a.demand.U1, a.demand.U2, a.demand.U3, a.achieved.U1, a.achieved.U2, a.achieved.U3};
  const float fb[6] = {b.demand.U1, b.demand.U2, b.demand.U3, b.achieved.U1, b.achieved.U2, b.achieved.U3};
  for (int i = 0; i < 6; ++i)
    if (bits_of(fa[i]) != bits_of(fb[i]))
      why += " wrench[" + std::to_string(i) + "] " + std::to_string(fa[i]) + " vs " + std::to_string(fb[i]);
  if (why.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "step outputs differ:" << why;
}

inline bool all_zero(const int16_t raw[4]) { return raw[0] == 0 && raw[1] == 0 && raw[2] == 0 && raw[3] == 0; }

inline bool output_finite(const fw::StepOutput& o) {
  const float f[6] = {o.demand.U1, o.demand.U2, o.demand.U3, o.achieved.U1, o.achieved.U2, o.achieved.U3};
  for (float x : f)
    if (!std::isfinite(x)) return false;
  return true;
}

inline bool same_counters(const fw::FcCounters& a, const fw::FcCounters& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// ---------------------------------------------------------------------------------------------
// Decoders of the FC's output, from the facts file, independent of the codec

/// Reads a bit stream MSB-first per byte (facts §1.6 rule 4).
class StreamReader {
 public:
  StreamReader(const uint8_t* p, size_t len) : p_(p), bits_(len * 8) {}
  uint32_t read(unsigned n) {  // n <= 8: one chunk, MSB first
    uint32_t v = 0;
    for (unsigned i = 0; i < n; ++i, ++pos_) v = (v << 1) | ((p_[pos_ / 8] >> (7 - pos_ % 8)) & 1u);
    return v;
  }
  /// An N-bit little-endian scalar: 8-bit chunks, low first; the last chunk holds the N mod 8 MSBs.
  uint64_t scalar(unsigned n) {
    uint64_t v = 0;
    for (unsigned k = 0; 8 * k < n; ++k) {
      const unsigned w = n - 8 * k >= 8 ? 8 : n - 8 * k;
      v |= uint64_t(read(w)) << (8 * k);
    }
    return v;
  }
  size_t left() const { return bits_ - pos_; }

 private:
  const uint8_t* p_;
  size_t bits_, pos_ = 0;
};

/// RawCommand with TAO: int14 elements back to back, count = floor(8 len / 14) (facts §1.6).
inline int decode_raw_command_ref(const uint8_t* payload, size_t len, int16_t* out, int max) {
  StreamReader r(payload, len);
  int n = 0;
  while (r.left() >= 14 && n < max) {
    uint32_t v = uint32_t(r.scalar(14));
    out[n++] = int16_t((v & 0x2000u) ? int32_t(v) - 0x4000 : int32_t(v));
  }
  return n;
}

struct StatusFields {
  uint32_t uptime_sec = 0;
  uint8_t health = 0, mode = 0, sub_mode = 0;
  uint16_t vssc = 0;
};

/// NodeStatus: uint32 uptime (LE), then byte 4 = hh mmm sss, then uint16 LE (facts §1.6, §1.7).
inline bool decode_node_status_ref(const uint8_t* p, size_t len, StatusFields& s) {
  if (len != 7) return false;
  s.uptime_sec = uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
  s.health = uint8_t(p[4] >> 6);
  s.mode = uint8_t((p[4] >> 3) & 7u);
  s.sub_mode = uint8_t(p[4] & 7u);
  s.vssc = uint16_t(p[5] | p[6] << 8);
  return true;
}

// ---------------------------------------------------------------------------------------------
// A port that also takes frames no bus can carry (error frames reported by the controller, a
// length beyond 8), handed to the FC before what the loopback bus delivered.

class InjectPort final : public hal::CanPort {
 public:
  explicit InjectPort(hal::LoopbackPort& inner) : inner_(inner) {}
  void inject(const hal::CanFrame& f) { injected_.push_back(f); }
  bool send(const hal::CanFrame& f) override { return inner_.send(f); }
  bool receive(hal::CanFrame& f) override {
    bool got = false;
    if (!injected_.empty()) {
      f = injected_.front();
      injected_.pop_front();
      ++injected_rx_;
      got = true;
    } else {
      got = inner_.receive(f);
    }
    if (got) received_.push_back(f);
    return got;
  }
  hal::CanPortStats stats() const override {
    hal::CanPortStats s = inner_.stats();
    s.rx_frames += injected_rx_;
    return s;
  }
  /// Every frame the FC took since the last call, in order.
  std::vector<hal::CanFrame> take_received() { return std::exchange(received_, {}); }

 private:
  hal::LoopbackPort& inner_;
  std::deque<hal::CanFrame> injected_;
  std::vector<hal::CanFrame> received_;
  uint64_t injected_rx_ = 0;
};

// ---------------------------------------------------------------------------------------------
// The rig

struct RawRecord {
  uint64_t t_us;
  int16_t raw[4];
};
struct StatusRecord {
  uint64_t t_us;
  StatusFields s;
  fw::FlightMode mode_at_tick;
  fw::StepOutput out;  // the tick's step output
};

class Rig {
 public:
  explicit Rig(const fw::FcConfig& cfg = fw::default_fc_config())
      : fc_lb_(bus_.attach()), tx_(bus_.attach()), spy_(bus_.attach()), fc_port_(fc_lb_), fc_(fc_port_, cfg) {}
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  // --- input
  bool send_frame(const hal::CanFrame& f) { return tx_.send(f); }
  void inject(const hal::CanFrame& f) { fc_port_.inject(f); }
  uint8_t take_tid(uint16_t dtid, uint8_t src) {
    uint8_t& t = tids_[{dtid, src}];
    const uint8_t id = t;
    t = uint8_t((t + 1) & 31u);
    return id;
  }
  template <class T> std::vector<hal::CanFrame> frames(const T& msg, uint8_t src, uint8_t prio = 16) {
    return frames_with_tid(msg, src, take_tid(T::kDataTypeId, src), prio);
  }
  template <class T>
  static std::vector<hal::CanFrame> frames_with_tid(const T& msg, uint8_t src, uint8_t tid, uint8_t prio = 16) {
    hal::CanFrame f[dronecan::kMaxFramesPerTransfer];
    const dronecan::TxResult r = dronecan::make_frames(msg, prio, src, tid, f, dronecan::kMaxFramesPerTransfer);
    EXPECT_TRUE(r.ok());
    return std::vector<hal::CanFrame>(f, f + r.frame_count);
  }
  template <class T> void send(const T& msg, uint8_t src) {
    for (const hal::CanFrame& f : frames(msg, src)) EXPECT_TRUE(send_frame(f));
  }
  void send_all(const std::vector<hal::CanFrame>& fs) {
    for (const hal::CanFrame& f : fs) EXPECT_TRUE(send_frame(f));
  }

  /// A service request from `src` (kTool: its responses are collected) to `server`, with the next
  /// transfer ID of (service, src); returns that ID.
  template <class T> uint8_t request(const T& q, uint8_t src = kTool, uint8_t prio = 20, uint8_t server = kFcNode) {
    uint8_t& next = request_tids_[{T::kDataTypeId, src}];
    const uint8_t tid = next;
    next = uint8_t((next + 1) & 31u);
    hal::CanFrame f[dronecan::kMaxFramesPerTransfer + 1];  // one more: a request too long for the FC
    const dronecan::TxResult r = dronecan::make_service_frames(q, prio, src, server, tid, f, std::size(f));
    EXPECT_TRUE(r.ok());
    for (size_t i = 0; i < r.frame_count; ++i) EXPECT_TRUE(send_frame(f[i]));
    return tid;
  }
  /// Takes what the FC sent since the last tick or collect (poll sends only service responses:
  /// any message is a failure) into `responses`.
  void collect_responses() {
    hal::CanFrame f;
    while (spy_.receive(f)) {
      const dronecan::CanIdFields id = dronecan::parse_can_id(f.id);
      if (id.source_node_id != kFcNode) continue;  // hand-made
      if (id.kind == dronecan::TransferKind::kServiceResponse) take_response_frame(f);
      else ADD_FAILURE() << "the FC sent a " << (id.kind == dronecan::TransferKind::kMessage ? "message" : "request")
                         << " of type " << id.data_type_id << " outside a tick";
    }
  }

  int poll(uint64_t t_us) { return fc_.poll(t_us); }
  /// The board's report that the period just run took too long.
  void report_overrun() { fc_.report_overrun(); }

  /// One control period; checks and records what the FC put on the bus in it.
  fw::StepOutput tick(uint64_t t_us) { return record(t_us, fc_.tick(t_us)); }
  /// The FC's program stopping at t; checked and recorded as a tick.
  fw::StepOutput shutdown(uint64_t t_us) { return record(t_us, fc_.shutdown(t_us)); }

  /// keep_alive at wall_us (between periods: no RawCommand); what it sent is recorded at wall_us.
  void keep_alive(uint64_t wall_us) {
    fc_.keep_alive(wall_us);
    record(wall_us, fc_.controller().last_output(), 0);
  }

  /// Checks and records what the FC put on the bus in the period that gave `out`.
  fw::StepOutput record(uint64_t t_us, const fw::StepOutput& out, int expected_raw_frames = 1) {
    int raw_frames = 0;
    hal::CanFrame f;
    while (spy_.receive(f)) {
      const dronecan::CanIdFields id = dronecan::parse_can_id(f.id);
      if (id.source_node_id != kFcNode) continue;  // hand-made
      if (id.kind == dronecan::TransferKind::kServiceResponse) {
        take_response_frame(f);
        continue;
      }
      if (id.kind != dronecan::TransferKind::kMessage) {
        ADD_FAILURE() << "the FC sent a service request, type " << id.data_type_id;
        continue;
      }
      if (!f.extended || f.rtr || f.error || f.fd || f.len < 1 || f.len > 8) {
        ADD_FAILURE() << "malformed frame from the FC at t=" << t_us;
        continue;
      }
      if (id.data_type_id == dronecan::LogMessage::kDataTypeId) {
        take_log_frame(f, t_us);
        continue;
      }
      const uint8_t tail = f.data[f.len - 1];
      const size_t n = f.len - 1u;
      if ((tail & 0xE0u) != 0xC0u) {
        ADD_FAILURE() << "the FC sent a frame that is not a single-frame transfer, tail " << int(tail);
        continue;
      }
      if (id.data_type_id == dronecan::EscRawCommand::kDataTypeId) {
        ++raw_frames;
        EXPECT_EQ(id.priority, fw::kPrioEscCommand);
        EXPECT_EQ(tail & 31u, raw_tid_) << "RawCommand transfer IDs count up mod 32";
        raw_tid_ = uint8_t((raw_tid_ + 1) & 31u);
        int16_t ref[20];
        const int count = decode_raw_command_ref(f.data, n, ref, 20);
        dronecan::EscRawCommand codec;
        const bool ok = dronecan::decode(f.data, n, codec);
        EXPECT_TRUE(ok) << "RawCommand does not decode at t=" << t_us;
        EXPECT_EQ(count, 4) << "RawCommand element count at t=" << t_us;
        EXPECT_EQ(codec.count, 4);
        RawRecord rec{t_us, {0, 0, 0, 0}};
        for (int i = 0; i < 4 && i < count; ++i) {
          EXPECT_GE(ref[i], -8191) << "t=" << t_us;
          EXPECT_LE(ref[i], 8191) << "t=" << t_us;
          EXPECT_EQ(ref[i], codec.cmd[i]);
          EXPECT_EQ(ref[i], out.raw[i]) << "the bus carries what the step produced, t=" << t_us;
          rec.raw[i] = ref[i];
        }
        raw.push_back(rec);
      } else if (id.data_type_id == dronecan::NodeStatus::kDataTypeId) {
        EXPECT_EQ(id.priority, fw::kPrioNodeStatus);
        StatusRecord rec{t_us, {}, fc_.controller().mode(), out};
        EXPECT_TRUE(decode_node_status_ref(f.data, n, rec.s)) << "NodeStatus length " << n;
        status.push_back(rec);
      } else {
        ADD_FAILURE() << "the FC sent data type " << id.data_type_id;
      }
    }
    EXPECT_EQ(raw_frames, expected_raw_frames) << "one RawCommand per tick, none between, t=" << t_us;
    EXPECT_EQ(spy_.stats().rx_overruns, 0u) << "the test lost frames it watches";
    return out;
  }

  /// Nav from the navigation node, polled, at t.
  void nav(uint64_t t_us, const dronecan::NavigationState& m) {
    send(m, kNavNode);
    poll(t_us);
  }
  /// Nav at rest stamped t, polled at t, then a tick.
  fw::StepOutput nav_tick(uint64_t t_us, const dronecan::NavigationState& m) {
    nav(t_us, m);
    return tick(t_us);
  }

  const fw::FcNode& fc() const { return fc_; }
  fw::FcNode& fc_mut() { return fc_; }
  const fw::FlightController& ctl() const { return fc_.controller(); }
  const dronecan::RxStats& rx() const { return fc_.node().rx_stats(); }
  InjectPort& fc_port() { return fc_port_; }
  hal::LoopbackPort& fc_loopback() { return fc_lb_; }
  std::vector<hal::CanFrame> take_received() { return fc_port_.take_received(); }

  std::vector<RawRecord> raw;
  std::vector<StatusRecord> status;
  struct LogRecord {
    uint64_t t_us;
    uint8_t level;
    std::string text;
  };
  std::vector<LogRecord> logs;
  /// The FC's service responses to kTool, complete and CRC-checked (by the codec's receiver, large
  /// enough for GetNodeInfo), in order; and every frame of them as sent.
  std::vector<dronecan::LargeRxTransfer> responses;
  std::vector<hal::CanFrame> response_frames;
  /// The response receiver's reasons, for a test that expects none.
  const dronecan::RxStats& response_rx() const { return response_rx_.stats(); }

 private:
  static dronecan::LargeReceiver make_response_receiver() {
    dronecan::LargeReceiver rx(kTool);
    EXPECT_TRUE(rx.register_type(dronecan::registration_of<dronecan::GetNodeInfoResponse, dronecan::LargeReceiver>()));
    EXPECT_TRUE(rx.register_type(dronecan::registration_of<dronecan::RestartNodeResponse, dronecan::LargeReceiver>()));
    EXPECT_TRUE(rx.register_type(dronecan::registration_of<dronecan::ParamGetSetResponse, dronecan::LargeReceiver>()));
    EXPECT_TRUE(
        rx.register_type(dronecan::registration_of<dronecan::ParamExecuteOpcodeResponse, dronecan::LargeReceiver>()));
    return rx;
  }
  void take_response_frame(const hal::CanFrame& f) {
    response_frames.push_back(f);
    dronecan::LargeRxTransfer t;
    const dronecan::RxResult r = response_rx_.on_frame(f, 0, t);
    if (r.status == dronecan::RxStatus::kTransferComplete) responses.push_back(t);
    else if (r.status == dronecan::RxStatus::kRejected && r.reason != dronecan::RxReject::kServiceNotForUs)
      ADD_FAILURE() << "a response frame rejected: " << dronecan::rx_reject_name(r.reason);
  }
  dronecan::LargeReceiver response_rx_ = make_response_receiver();
  std::map<std::pair<uint16_t, uint8_t>, uint8_t> request_tids_;

  hal::LoopbackBus bus_;
  hal::LoopbackPort& fc_lb_;
  hal::LoopbackPort& tx_;
  hal::LoopbackPort& spy_;
  InjectPort fc_port_;
  fw::FcNode fc_;
  std::map<std::pair<uint16_t, uint8_t>, uint8_t> tids_;
  uint8_t raw_tid_ = 0;
  // LogMessages are multi-frame (up to 122 bytes, more than the receiver buffers): put together
  // here from the tail bits, the transfer CRC checked against the codec's definition.
  void take_log_frame(const hal::CanFrame& f, uint64_t t_us) {
    const uint8_t tail = f.data[f.len - 1];
    const bool start = (tail & 0x80u) != 0, end = (tail & 0x40u) != 0;
    if (start) log_stream_.clear();
    log_stream_.insert(log_stream_.end(), f.data, f.data + f.len - 1);
    if (!end) return;
    size_t skip = 0;
    if (!start) {  // multi-frame: the stream begins with the CRC, low byte first
      ASSERT_GE(log_stream_.size(), 2u);
      const uint16_t crc = uint16_t(log_stream_[0] | (log_stream_[1] << 8));
      EXPECT_EQ(crc, dronecan::transfer_crc(dronecan::LogMessage::kSignature, log_stream_.data() + 2,
                                            log_stream_.size() - 2))
          << "LogMessage CRC at t=" << t_us;
      skip = 2;
    }
    dronecan::LogMessage m;
    EXPECT_TRUE(dronecan::decode(log_stream_.data() + skip, log_stream_.size() - skip, m)) << "LogMessage at t=" << t_us;
    logs.push_back({t_us, m.level, std::string(m.text, m.text_len)});
  }
  std::vector<uint8_t> log_stream_;
};

}  // namespace quv::fwtest
