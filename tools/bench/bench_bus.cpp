// Bus figures: encoding and decoding one ESC command, and one lockstep step of the flight
// controller and the plant node over the in-process loopback bus (codec, app and plant node,
// without a kernel).
#include <benchmark/benchmark.h>

#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "loopback_rig.hpp"

namespace {

using namespace quv;
using namespace quv::dronecan;

// Struct -> the single classic frame of a 4-ESC RawCommand.
void BM_EncodeEscRawCommand(benchmark::State& state) {
  EscRawCommand cmd;
  cmd.count = 4;
  hal::CanFrame frame;
  int16_t k = 0;
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) cmd.cmd[i] = int16_t(k + 1000 * i);
    k = int16_t((k + 37) % 4096);
    const TxResult r = make_frames(cmd, 4, 10, uint8_t(k & 31), &frame, 1);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(frame);
  }
}
BENCHMARK(BM_EncodeEscRawCommand);

// That frame -> receiver state machine -> struct.
void BM_DecodeEscRawCommand(benchmark::State& state) {
  Receiver rx;
  rx.register_type(registration_of<EscRawCommand>());
  EscRawCommand cmd;
  cmd.count = 4;
  hal::CanFrame frames[32];
  for (int i = 0; i < 32; ++i) {
    cmd.cmd[0] = int16_t(100 * i);
    make_frames(cmd, 4, 10, uint8_t(i), &frames[i], 1);
  }
  RxTransfer t;
  uint64_t now = 0;
  int i = 0;
  for (auto _ : state) {
    now += 10000;
    rx.on_frame(frames[i], now, t);
    EscRawCommand out;
    benchmark::DoNotOptimize(decode_transfer(t, out));
    benchmark::DoNotOptimize(out);
    i = (i + 1) & 31;
  }
}
BENCHMARK(BM_DecodeEscRawCommand);

// One 10 ms lockstep step: the plant publishes its navigation state, the flight controller
// takes it, runs the law and the allocation and answers, the plant applies the answer and
// integrates ten 1 ms steps. Items are lockstep steps.
void BM_LoopbackLockstepStep(benchmark::State& state) {
  quv::testing::LoopbackRig rig(sim::ScenarioKind::Helix);
  uint64_t t_us = 0;
  for (auto _ : state) {
    rig.exchange(t_us);
    rig.advance();
    t_us += quv::testing::LoopbackRig::kNavPeriodUs;
  }
  state.SetItemsProcessed(state.iterations());
  if (rig.fc().controller().mode() != fw::FlightMode::TrackBuiltin) state.SkipWithError("the flight controller left its mode");
}
BENCHMARK(BM_LoopbackLockstepStep)->Iterations(20000);

}  // namespace
