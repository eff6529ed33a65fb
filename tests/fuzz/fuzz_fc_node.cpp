// The flight-controller node (firmware/app FcNode) as the bus sees it. The input is a list of
// operations: raw frames (anything a driver can hand up), whole messages of every type it takes
// (navigation state, setpoint, trajectory command, arm command, ESC status, NodeStatus) and its
// two services, built by the project's encoders from fuzz bytes so their CRCs are right, from the
// node that should send them or from any other; polls, control periods (of any length, so every
// timeout and failsafe is reached), the lockstep schedule (step_on_navigation), keep_alive,
// report_overrun and at the end a shutdown.
//
// Asserted on every uavcan.equipment.esc.RawCommand the node sends: a single-frame transfer that
// decodes to exactly four values, each within +-8191, the values the step produced, all four
// zero unless the node is armed (hold, track-setpoint or track-builtin after that step); exactly
// one per control period and none outside one.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <vector>

#include "fuzz_bytes.hpp"
#include "fuzz_check.hpp"
#include "fuzz_frames.hpp"
#include "quv/dronecan/can_id.hpp"
#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/dronecan/messages/quv_trajectory_setpoint.hpp"
#include "quv/dronecan/services/get_node_info.hpp"
#include "quv/dronecan/services/param_execute_opcode.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/dronecan/services/restart_node.hpp"
#include "quv/dronecan/services/service_helpers.hpp"
#include "quv/fw/fc_config.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/fw/fc_params.hpp"
#include "quv/hal/can_port.hpp"

namespace {

using namespace quv;
using namespace quv::dronecan;
using quv::fuzz::FuzzBytes;
using quv::fuzz::raw_frame;
using quv::hal::CanFrame;

// The FC's side of the bus: what arrives is queued (at most a controller's FIFO and a driver's
// queue: beyond, dropped as an overrun), what it sends is kept for the checks.
class FuzzPort final : public hal::CanPort {
 public:
  static constexpr std::size_t kQueue = 256;
  bool send(const CanFrame& f) override {
    sent.push_back(f);
    ++stats_.tx_frames;
    return true;
  }
  bool receive(CanFrame& f) override {
    if (inbound_.empty()) return false;
    f = inbound_.front();
    inbound_.pop_front();
    ++stats_.rx_frames;
    return true;
  }
  hal::CanPortStats stats() const override { return stats_; }
  void arrive(const CanFrame& f) {
    if (inbound_.size() < kQueue) inbound_.push_back(f);
    else ++stats_.rx_overruns;
  }
  std::vector<CanFrame> sent;

 private:
  std::deque<CanFrame> inbound_;
  hal::CanPortStats stats_{};
};

struct Rig {
  fw::FcConfig cfg = fw::default_fc_config();
  FuzzPort port;
  fw::FcNode fc{port, cfg};
  std::uint64_t t_us = 0, wall_us = 0;
  std::uint8_t tids[8][128] = {};  // per message kind and source
};

// How far the corpus gets: with QUV_FUZZ_MODES set, the RawCommands sent per flight mode are
// printed at exit (`QUV_FUZZ_MODES=1 build/fuzz/bin/fuzz_fc_node -runs=0 CORPUS`).
struct ModeTally {
  std::uint64_t per_mode[8] = {};
  std::uint64_t live = 0;  // not all four zero
  ~ModeTally() {
    if (!std::getenv("QUV_FUZZ_MODES")) return;
    std::fprintf(stderr, "RawCommands by mode:");
    for (int m = 0; m <= 6; ++m)
      std::fprintf(stderr, " %s %llu", fw::flight_mode_name(fw::FlightMode(m)),
                   static_cast<unsigned long long>(per_mode[m]));
    std::fprintf(stderr, "; not all zero %llu\n", static_cast<unsigned long long>(live));
  }
} g_tally;

bool armed(fw::FlightMode m) {
  return m == fw::FlightMode::Hold || m == fw::FlightMode::TrackSetpoint || m == fw::FlightMode::TrackBuiltin;
}

// What the FC sent since the last look; `periods` control periods ran in between.
void check_sent(Rig& rig, int periods, const char* what) {
  int raw_commands = 0;
  for (const CanFrame& f : rig.port.sent) {
    const CanIdFields id = parse_can_id(f.id);
    if (id.kind != TransferKind::kMessage || id.data_type_id != EscRawCommand::kDataTypeId) continue;
    ++raw_commands;
    QUV_FUZZ_CHECK(f.extended && !f.rtr && !f.error && !f.fd && f.len >= 1 && f.len <= 8, "a malformed RawCommand frame");
    QUV_FUZZ_CHECK(id.source_node_id == rig.cfg.nodes.flight_controller, "a RawCommand from node %u", id.source_node_id);
    const std::uint8_t tail = f.data[f.len - 1];
    QUV_FUZZ_CHECK((tail & (kTailStartBit | kTailEndBit)) == (kTailStartBit | kTailEndBit),
                   "a RawCommand that is not a single-frame transfer (tail 0x%02X)", tail);
    EscRawCommand cmd;
    QUV_FUZZ_CHECK(decode(f.data, f.len - 1u, cmd), "a RawCommand that does not decode");
    QUV_FUZZ_CHECK(cmd.count == 4, "a RawCommand of %u values", cmd.count);
    const fw::StepOutput& out = rig.fc.controller().last_output();
    const fw::FlightMode mode = rig.fc.controller().mode();
    ++g_tally.per_mode[static_cast<int>(mode) & 7];
    if (cmd.cmd[0] || cmd.cmd[1] || cmd.cmd[2] || cmd.cmd[3]) ++g_tally.live;
    for (int i = 0; i < 4; ++i) {
      QUV_FUZZ_CHECK(cmd.cmd[i] >= -8191 && cmd.cmd[i] <= 8191, "RawCommand[%d] = %d", i, cmd.cmd[i]);
      QUV_FUZZ_CHECK(armed(mode) || cmd.cmd[i] == 0, "RawCommand[%d] = %d in mode %s", i, cmd.cmd[i],
                     fw::flight_mode_name(mode));
      QUV_FUZZ_CHECK(cmd.cmd[i] == out.raw[i], "RawCommand[%d] = %d on the bus, %d from the step", i, cmd.cmd[i],
                     out.raw[i]);
    }
  }
  QUV_FUZZ_CHECK(raw_commands == periods, "%d RawCommands in %s (%d periods)", raw_commands, what, periods);
  rig.port.sent.clear();
}

void arrive_all(Rig& rig, const CanFrame* f, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) rig.port.arrive(f[i]);
}

// The node a message of this kind comes from: mostly the one the FC listens to, else any.
std::uint8_t source(FuzzBytes& in, std::uint8_t usual) {
  const std::uint8_t s = in.u8();
  return s < 0xC0u ? usual : static_cast<std::uint8_t>(1 + s % 127);
}

template <class T> void send_message(Rig& rig, FuzzBytes& in, const T& msg, int kind, std::uint8_t usual_source) {
  const std::uint8_t src = source(in, usual_source);
  std::uint8_t& tid = rig.tids[kind][src];
  if (in.u8() >= 0xF8u) tid = in.u8();  // now and then a repeat or a jump of the transfer ID
  CanFrame frames[kMaxFramesPerTransfer];
  const TxResult r = make_frames(msg, static_cast<std::uint8_t>(in.u8() & 31u), src, tid & 31u, frames,
                                 kMaxFramesPerTransfer);
  tid = static_cast<std::uint8_t>((tid + 1u) & 31u);
  if (r.ok()) arrive_all(rig, frames, r.frame_count);
}

std::uint64_t stamp(Rig& rig, FuzzBytes& in) {
  const std::uint8_t sel = in.u8();
  if (sel >= 0xF8u) return in.u64();  // any time at all, INT64_MAX and UINT64_MAX among them
  const std::int64_t back = static_cast<std::int8_t>(in.u8()) * 1000;  // ms around now
  return back < 0 && rig.t_us < std::uint64_t(-back) ? 0 : rig.t_us + back;
}

void nav(Rig& rig, FuzzBytes& in) {
  NavigationState m;
  m.timestamp_usec = stamp(rig, in);
  m.xi = in.value(0.5f), m.eta = in.value(0.5f), m.zeta = in.value(0.1f);
  m.phi = in.value(0.02f), m.theta = in.value(0.02f);
  m.u = in.value(0.02f), m.v = in.value(0.02f), m.w = in.value(0.02f);
  m.p = in.value(0.02f), m.q = in.value(0.02f);
  send_message(rig, in, m, 0, rig.cfg.nodes.navigation);
}

void setpoint(Rig& rig, FuzzBytes& in) {
  TrajectorySetpoint m;
  m.timestamp_usec = stamp(rig, in);
  for (int i = 0; i < 3; ++i) m.position[i] = in.value(1.0f);
  for (int i = 0; i < 3; ++i) m.velocity[i] = in.value(0.02f);
  for (int i = 0; i < 3; ++i) m.acceleration[i] = in.value(0.01f);
  send_message(rig, in, m, 1, rig.cfg.nodes.commanders[0]);
}

void trajectory(Rig& rig, FuzzBytes& in) {
  TrajectoryCommand m;
  m.kind = in.u8() % 4;
  m.start_offset_s = in.value(1.0f);
  m.amplitude_scale = in.value(1.0f / 64);
  m.frequency_scale = in.value(1.0f / 64);
  send_message(rig, in, m, 2, rig.cfg.nodes.commanders[0]);
}

void arm(Rig& rig, FuzzBytes& in) {
  ArmCommand m;
  m.mode = in.u8();
  if (m.mode < 0xF0u) m.mode %= 4;
  m.target_node_id = in.u8() < 0xF0u ? rig.cfg.nodes.flight_controller : in.u8() % 128;
  send_message(rig, in, m, 3, rig.cfg.nodes.commanders[0]);
}

void esc_status(Rig& rig, FuzzBytes& in) {
  EscStatus m;
  m.esc_index = in.u8() % 6;
  m.rpm = static_cast<std::int32_t>(in.u32() % 262144u) - 131072;
  m.error_count = in.u8() < 0xF0u ? in.u8() : in.u32();
  m.voltage = in.value(0.25f);
  m.current = in.value(0.25f);
  m.temperature = in.value(4.0f);
  m.power_rating_pct = in.u8();
  send_message(rig, in, m, 4, rig.cfg.nodes.escs);
}

void node_status(Rig& rig, FuzzBytes& in) {
  NodeStatus m;
  m.uptime_sec = in.u8() < 0xF0u ? static_cast<std::uint32_t>(rig.t_us / 1000000) : in.u32();
  m.health = in.u8() & 3u;
  m.mode = in.u8() & 7u;
  m.vendor_specific_status_code = in.u16();
  const std::uint8_t usual = in.flag() ? rig.cfg.nodes.navigation : rig.cfg.nodes.commanders[0];
  send_message(rig, in, m, 5, usual);
}

void service_request(Rig& rig, FuzzBytes& in) {
  const std::uint8_t client = static_cast<std::uint8_t>(1 + in.u8() % 127);
  const std::uint8_t server = in.u8() < 0xF0u ? rig.cfg.nodes.flight_controller : static_cast<std::uint8_t>(1 + in.u8() % 127);
  const std::uint8_t prio = in.u8() & 31u, tid = in.u8() & 31u;
  CanFrame frames[kMaxFramesPerTransfer];
  TxResult r;
  const std::uint8_t kind = in.u8() & 3u;
  if (kind == 0) {
    r = make_service_frames(GetNodeInfoRequest{}, prio, client, server, tid, frames, kMaxFramesPerTransfer);
  } else if (kind == 1) {
    RestartNodeRequest q;
    if (in.flag()) q.magic_number = in.u64();
    r = make_service_frames(q, prio, client, server, tid, frames, kMaxFramesPerTransfer);
  } else if (kind == 2) {
    // A parameter read, listed or set by a tool: any of the table's names (or an index), any value
    // of any type; a set the flight controller takes changes the flight that follows.
    ParamGetSetRequest q;
    q.index = in.u16() & 0x1FFFu;
    if (in.flag()) {
      const quv::fw::FcParam* p = quv::fw::fc_param_at(in.u8() % quv::fw::fc_param_count());
      q.name_len = 0;
      while (p->name[q.name_len] != '\0') {
        q.name[q.name_len] = p->name[q.name_len];
        ++q.name_len;
      }
    }
    switch (in.u8() & 3u) {
      case 0: break;  // a read
      case 1: q.value.tag = ParamValue::Tag::kReal; q.value.real_value = in.flag() ? in.raw_float() : in.value(1.0f); break;
      case 2: q.value.tag = ParamValue::Tag::kInteger; q.value.integer_value = in.flag() ? std::int64_t(in.u64()) : in.u8(); break;
      default: q.value.tag = ParamValue::Tag::kBoolean; q.value.boolean_value = in.u8(); break;
    }
    r = make_service_frames(q, prio, client, server, tid, frames, kMaxFramesPerTransfer);
  } else {
    ParamExecuteOpcodeRequest q;
    q.opcode = in.u8() & 3u;
    r = make_service_frames(q, prio, client, server, tid, frames, kMaxFramesPerTransfer);
  }
  if (r.ok()) arrive_all(rig, frames, r.frame_count);
}

// Control periods mostly of the loop's 10 ms, now and then longer, up to 16 s (timeouts, the
// 30 s surfacing after a few of them).
std::uint64_t period(FuzzBytes& in) {
  const std::uint8_t sel = in.u8();
  if (sel < 0xE0u) return 10000;
  if (sel < 0xF8u) return 1000u * in.u8();
  return in.u16() * 250u;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzBytes in(data, size);
  Rig rig;
  for (int ops = 0; !in.empty() && ops < 4000; ++ops) {
    switch (in.u8() % 16) {
      case 0: rig.port.arrive(raw_frame(in)); break;
      case 1:
      case 2: nav(rig, in); break;
      case 3: setpoint(rig, in); break;
      case 4: trajectory(rig, in); break;
      case 5: arm(rig, in); break;
      case 6: esc_status(rig, in); break;
      case 7: node_status(rig, in); break;
      case 8: service_request(rig, in); break;
      case 9:
        rig.fc.poll(rig.t_us);
        check_sent(rig, 0, "poll");
        break;
      case 10: {  // lockstep: node time becomes the accepted navigation state's
        const bool stepped = fw::step_on_navigation(rig.fc, rig.t_us);
        check_sent(rig, stepped ? 1 : 0, "step_on_navigation");
        break;
      }
      case 11:
        rig.wall_us += 1000u * in.u16();
        rig.fc.keep_alive(rig.wall_us);
        check_sent(rig, 0, "keep_alive");
        break;
      case 12: rig.fc.report_overrun(); break;
      default:  // one period of the board's loop: take what arrived, then step
        rig.t_us += period(in);
        rig.fc.poll(rig.t_us);
        rig.fc.tick(rig.t_us);
        check_sent(rig, 1, "a control period");
    }
  }
  rig.fc.shutdown(rig.t_us);
  check_sent(rig, 1, "shutdown");
  QUV_FUZZ_CHECK(!armed(rig.fc.controller().mode()), "still %s after shutdown",
                 fw::flight_mode_name(rig.fc.controller().mode()));
  return 0;
}
