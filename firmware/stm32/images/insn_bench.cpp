// The instruction-count image (tools/insn-count.sh runs it in QEMU): the flight controller's full
// control step on recorded helix navigation states, and its parts, counted with TIM2 under
// -icount. One full step is what the board does every period: the navigation state received and
// decoded (eight frames of quv.NavigationState, or four of quv.CompactNavigationState: both are
// measured), the reference, the outer law, NITSMC, the allocation, and the RawCommand
// encoded and sent. Prints min / median / max per part; the last line is the full step.
#include <cstdint>
#include <cstring>

#include "quv/control/allocation.hpp"
#include "quv/cortex_m/semihosting.hpp"
#include "quv/cortex_m/startup.hpp"
#include "quv/fw/text_line.hpp"
#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/quv_arm_command.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"
#include "quv/dronecan/messages/quv_trajectory_command.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/fw/reference_source.hpp"
#include "quv/stm32/instruction_counter.hpp"

namespace {

using namespace quv;
namespace sh = quv::cortex_m::semihosting;

constexpr uint32_t kMaxStates = 1001;  // 1,000 control steps after the one that arms
constexpr uint8_t kNavNode = 20, kCommander = 100;

// One recorded state: node time and the ten NavigationState fields (tools/insn-count.sh writes them).
struct Record {
  uint64_t t_us;
  float x[10];
};
static_assert(sizeof(Record) == 48);

Record g_states[kMaxStates];

// The bus as the bench sees it: frames queued by the bench come in, frames sent are kept.
class BenchPort final : public hal::CanPort {
 public:
  // As the bxCAN driver takes a frame into a mailbox: the header and the eight classic data bytes.
  bool send(const hal::CanFrame& f) override {
    copy_classic(f, last_sent_);
    ++stats_.tx_frames;
    return true;
  }
  // As the bxCAN driver hands a frame over: the header and the eight classic data bytes.
  bool receive(hal::CanFrame& f) override {
    if (head_ == count_) return false;
    copy_classic(queue_[head_++], f);
    ++stats_.rx_frames;
    return true;
  }
  hal::CanPortStats stats() const override { return stats_; }
  void queue(const hal::CanFrame& f) {
    if (head_ == count_) head_ = count_ = 0;
    if (count_ < kCapacity) queue_[count_++] = f;
  }
  const hal::CanFrame& last_sent() const { return last_sent_; }

 private:
  static void copy_classic(const hal::CanFrame& from, hal::CanFrame& to) {
    to.id = from.id;
    to.len = from.len;
    to.extended = from.extended;
    to.rtr = from.rtr;
    to.error = from.error;
    to.fd = from.fd;
    std::memcpy(to.data, from.data, 8);
  }
  static constexpr uint32_t kCapacity = 16;
  hal::CanFrame queue_[kCapacity];
  uint32_t head_ = 0, count_ = 0;
  hal::CanFrame last_sent_{};
  hal::CanPortStats stats_{};
};

template <class T> void queue_message(BenchPort& port, const T& msg, uint8_t source, uint8_t tid, uint8_t prio) {
  uint8_t payload[T::kMaxPayloadLen];
  dronecan::MessageTransfer t;
  if (!dronecan::make_transfer(msg, prio, source, tid, payload, t)) return;
  dronecan::TransferFrames frames(t);
  hal::CanFrame f;
  while (frames.next(f)) port.queue(f);
}

dronecan::CompactNavigationState compact_nav_of(const Record& r);
[[noreturn]] void fail(const char* why);

dronecan::NavigationState nav_of(const Record& r) {
  dronecan::NavigationState m;
  m.timestamp_usec = r.t_us;
  float* const fields[10] = {&m.xi, &m.eta, &m.zeta, &m.phi, &m.theta, &m.u, &m.v, &m.w, &m.p, &m.q};
  for (int i = 0; i < 10; ++i) *fields[i] = r.x[i];
  return m;
}

dronecan::CompactNavigationState compact_nav_of(const Record& r) {
  dronecan::CompactNavigationState c;
  if (!dronecan::compact_from(nav_of(r), c)) fail("a recorded state is outside the compact message's range");
  return c;
}

// Min, median, max of n counts (sorts them).
struct Spread {
  uint32_t min, median, max;
};
Spread spread(uint32_t* v, uint32_t n) {
  for (uint32_t i = 1; i < n; ++i)  // insertion sort: n is 1000, the bench is not timed
    for (uint32_t j = i; j > 0 && v[j - 1] > v[j]; --j) {
      const uint32_t t = v[j];
      v[j] = v[j - 1];
      v[j - 1] = t;
    }
  return {v[0], v[n / 2], v[n - 1]};
}

void print(const char* name, uint32_t* v, uint32_t n) {
  const Spread s = spread(v, n);
  char text[160];
  fw::TextLine(text, sizeof text).text(name).text(": ").dec(s.min).text(" ").dec(s.median).text(" ").dec(s.max)
      .text(" instructions\n");
  sh::write0(text);
}

uint32_t g_receive[kMaxStates], g_tick[kMaxStates], g_full[kMaxStates], g_law[kMaxStates], g_alloc[kMaxStates],
    g_encode[kMaxStates], g_receive_compact[kMaxStates], g_full_compact[kMaxStates];

uint32_t load_states(const char* path) {
  const int h = sh::open_read(path);
  if (h < 0) return 0;
  const size_t got = sh::read(h, g_states, sizeof g_states);
  sh::close(h);
  return static_cast<uint32_t>(got / sizeof(Record));
}

[[noreturn]] void fail(const char* why) {
  sh::write0("insn-bench: error: ");
  sh::write0(why);
  sh::write0("\n");
  sh::exit(1);
}

// The full step as the board runs it, on every recorded state: the navigation message (the full
// one or the compact one) queued, poll() and tick() counted. Returns the RawCommand checksum.
template <class NavMessage>
uint32_t fly(fw::FcNode& node, BenchPort& port, uint32_t n, NavMessage (*message_of)(const Record&), uint32_t* receive,
             uint32_t* tick, uint32_t* full) {
  const fw::FcConfig& cfg = node.config();
  stm32::InstructionCounter counter;
  const uint64_t t0 = g_states[0].t_us;
  queue_message(port, message_of(g_states[0]), kNavNode, 0, 8);
  dronecan::TrajectoryCommand tc;
  tc.kind = dronecan::TrajectoryCommand::kKindHelix;
  queue_message(port, tc, kCommander, 0, 6);
  dronecan::ArmCommand arm;
  arm.target_node_id = cfg.nodes.flight_controller;
  arm.mode = dronecan::ArmCommand::kModeTrackBuiltin;
  queue_message(port, arm, kCommander, 0, 6);
  node.poll(t0);
  if (node.controller().mode() != fw::FlightMode::TrackBuiltin) fail("the flight controller did not arm");
  uint32_t checksum = 0;
  for (uint32_t k = 1; k < n; ++k) {
    const uint64_t t = g_states[k].t_us;
    queue_message(port, message_of(g_states[k]), kNavNode, static_cast<uint8_t>(k & 31u), 8);
    const uint32_t c0 = stm32::InstructionCounter::now();
    node.poll(t);
    const uint32_t c1 = stm32::InstructionCounter::now();
    node.tick(t);
    full[k - 1] = counter.since(c0);
    receive[k - 1] = c1 - c0 > counter.overhead() ? c1 - c0 - counter.overhead() : 0;
    if (tick != nullptr) tick[k - 1] = counter.since(c1);
    for (uint8_t i = 0; i < port.last_sent().len; ++i) checksum = checksum * 31u + port.last_sent().data[i];
  }
  if (node.controller().counters().control_steps != n - 1) fail("not every state gave a control step");
  return checksum;
}

}  // namespace

int main() {
  const uint32_t n = load_states("states.bin");
  if (n < 10) fail("cannot read states.bin (48-byte records) in QEMU's working directory");
  stm32::InstructionCounter counter;
  // The full step, as the board runs it: with quv.NavigationState, and with the compact message.
  static BenchPort port, compact_port;
  const fw::FcConfig cfg = fw::default_fc_config();
  static fw::FcNode node(port, cfg), compact_node(compact_port, cfg);
  const uint32_t checksum = fly(node, port, n, nav_of, g_receive, g_tick, g_full);
  const uint32_t compact_checksum = fly(compact_node, compact_port, n, compact_nav_of, g_receive_compact, nullptr,
                                        g_full_compact);
  const uint64_t t0 = g_states[0].t_us;

  // The parts on their own, on the same states: the law, the allocation, the encoding.
  // In the app's arithmetic (float, or Q15.16 in the -fixed image), as the flight controller runs them.
  fw::FlightController::Law law(cfg.controller, cfg.gains);
  const fw::FlightController::Allocation allocation(cfg.thrusters);
  const fw::BuiltinRun run = fw::make_builtin_run(BuiltinTrajectory::Helix, t0, 1.0f, 1.0f);
  static BenchPort sink;
  static hal::DronecanNode tx(sink, cfg.nodes.flight_controller);
  for (uint32_t k = 1; k < n; ++k) {
    const Record& r = g_states[k];
    const NavState<float> x{r.x[0], r.x[1], r.x[2], r.x[3], r.x[4], r.x[5], r.x[6], r.x[7], r.x[8], r.x[9]};
    const TrajectoryPoint<float> ref = fw::builtin_point(run, r.t_us);
    uint32_t c = stm32::InstructionCounter::now();
#if QUV_FC_LAW_FIXED
    const ControlCommand<float> out = law.step_command(x, ref, 0.01f);  // as the flight controller steps it
#else
    const ControlOutput<float> out = law.step(x, ref, 0.01f);
#endif
    g_law[k - 1] = counter.since(c);
    c = stm32::InstructionCounter::now();
    AllocationResult<float> a;
    if constexpr (std::is_same<fw::LawArithmetic, fw::Scalar>::value) a = allocate(out.U, cfg.thrusters);
    else a = allocation(out.U);
    g_alloc[k - 1] = counter.since(c);
    law.report_saturation(a.limited);
    dronecan::EscRawCommand cmd;
    cmd.count = 4;
    for (int i = 0; i < 4; ++i) cmd.cmd[i] = omega_to_raw(cfg.thrusters, a.omega[i]);
    c = stm32::InstructionCounter::now();
    tx.publish(cmd, fw::kPrioEscCommand);
    g_encode[k - 1] = counter.since(c);
  }

  const uint32_t steps = n - 1;
  char text[160];
  fw::TextLine(text, sizeof text).text("insn-bench: ").dec(steps).text(" helix steps, counter overhead ")
      .dec(counter.overhead()).text(" instructions (subtracted), RawCommand checksums ").hex(checksum).text(" ").hex(compact_checksum)
      .text(" (full, compact navigation)\n");
  sh::write0(text);
  print("receive (8 NavigationState frames, decode)", g_receive, steps);
  print("receive (4 CompactNavigationState frames, decode)", g_receive_compact, steps);
  print("law (reference, outer law, NITSMC)", g_law, steps);
  print("allocation", g_alloc, steps);
  print("encode (RawCommand, one frame)", g_encode, steps);
  print("tick (step and send)", g_tick, steps);
  fw::TextLine(text, sizeof text).text("stack: ").dec(uint32_t(cortex_m::stack_high_water_bytes())).text(" of ")
      .dec(uint32_t(cortex_m::stack_size_bytes())).text(" bytes used\n");
  sh::write0(text);
  print("full step with NavigationState (8 frames)", g_full, steps);
  print("full step", g_full_compact, steps);
  sh::exit(0);
}
