// The Cortex-M3 cost of the fixed-point scalar (docs/fixed_point.md, "Cost on the Cortex-M3"):
// instructions of each Fixed<16> operation and of one law step (Q15.16 and Q10.21, NITSMC and
// BSC, and the float law in soft float for comparison), counted in QEMU netduino2 (STM32F205)
// where TIM2 counts executed instructions under -icount. Built and run by tools/fixed-insn-m3.sh;
// prints "name: MIN MEDIAN MAX" per line.
#include <cstdint>

#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/trajectories.hpp"
#include "quv/cortex_m/semihosting.hpp"
#include "quv/cortex_m/startup.hpp"
#include "quv/stm32/instruction_counter.hpp"

namespace {

// The STM32F205's 68 device interrupts (RM0033 table 20), none used: all go to the fault handler.
struct VectorTable {
  quv::cortex_m::CoreVectors core;
  quv_handler irq[68];
};
constexpr VectorTable make_table() {
  VectorTable t{quv::cortex_m::core_vectors(), {}};
  for (quv_handler& h : t.irq) h = quv_fault_entry;
  return t;
}

}  // namespace

__attribute__((section(".isr_vector"), used)) constexpr VectorTable g_vector_table = make_table();

namespace {

using namespace quv;
namespace sh = quv::cortex_m::semihosting;

constexpr int kSamples = 64;
uint32_t g_counts[kSamples];
// Results go to volatile sinks so that the measured work is not optimised away.
volatile int32_t g_sink_raw;
volatile float g_sink_float;
template <int F> void sink(Fixed<F> x) { g_sink_raw = x.raw(); }
void sink(float x) { g_sink_float = x; }

void print_unsigned(uint32_t v) {
  char text[12];
  int i = 11;
  text[i] = 0;
  do {
    text[--i] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  sh::write0(text + i);
}

void report(const char* name) {
  for (int i = 1; i < kSamples; ++i)  // insertion sort, for the median
    for (int j = i; j > 0 && g_counts[j - 1] > g_counts[j]; --j) {
      const uint32_t t = g_counts[j];
      g_counts[j] = g_counts[j - 1];
      g_counts[j - 1] = t;
    }
  sh::write0(name);
  sh::write0(": ");
  print_unsigned(g_counts[0]);
  sh::write0(" ");
  print_unsigned(g_counts[kSamples / 2]);
  sh::write0(" ");
  print_unsigned(g_counts[kSamples - 1]);
  sh::write0("\n");
}

template <class Op> void count_op(const char* name, Op op) {
  const stm32::InstructionCounter counter;
  for (int k = 0; k < kSamples; ++k) {
    const uint32_t start = stm32::InstructionCounter::now();
    op(k);
    g_counts[k] = counter.since(start);
  }
  report(name);
}

// Helix states 100 s in, a few cm and hundredths of a radian off the reference (as
// tests/control/test_fixed_law.cpp), and the reference itself, both made in double (not counted).
template <class T> NavState<T> helix_state(double t) {
  const TrajectoryPoint<double> r = builtin_trajectory(BuiltinTrajectory::Helix, t);
  const DesiredMotion<double> d = desired_motion(r, default_controller_config().reference);
  return {T(r.pos[0] + 0.05), T(r.pos[1] - 0.03), T(r.pos[2] + 0.02), T(d.phi_d + 0.02), T(d.theta_d - 0.01),
          T(0.01),            T(-0.02),           T(d.w_d + 0.01),    T(0.004),           T(-0.003)};
}
template <class T> TrajectoryPoint<T> helix_point(double t) {
  return convert<T>(builtin_trajectory(BuiltinTrajectory::Helix, t));
}

template <class T, class Loop> void count_law(const char* name, const typename Loop::Gains& gains) {
  const stm32::InstructionCounter counter;
  TrackingController<T, Loop> law(default_controller_config().cast<T>(), gains);
  for (int k = 0; k < kSamples; ++k) {
    const double t = 100.0 + 0.01 * k;
    const NavState<T> x = helix_state<T>(t);
    const TrajectoryPoint<T> ref = helix_point<T>(t);
    const uint32_t start = stm32::InstructionCounter::now();
    const ControlOutput<T> out = law.step(x, ref, T(0.01));
    g_counts[k] = counter.since(start);
    sink(out.U.U1);
  }
  report(name);
}

template <class T> BacksteppingGains<T> bsc_gains() {
  const BacksteppingGains<double> g = default_bsc_gains();
  return {{T(g.c[0]), T(g.c[1]), T(g.c[2])}};
}

}  // namespace

int main() {
  using Q = Fixed<16>;
  // Operands spread over [0.015, 6.1] from a volatile seed, so that nothing folds at compile time.
  static volatile int32_t seed = 12345;
  const auto arg = [](int k) { return Q::from_raw(int32_t(seed) * (k + 1) % 400000 + 1000); };
  static const sm::SignedPowerPair<Q> powers(Q(9), Q(7));
  sh::write0("fixed-insn-m3: instructions per call, min median max of 64 (Cortex-M3, QEMU netduino2)\n");
  count_op("Q15.16 *", [&](int k) { sink(arg(k) * arg(k + 3)); });
  count_op("Q15.16 /", [&](int k) { sink(arg(k) / arg(k + 3)); });
  count_op("Q15.16 sincos", [&](int k) {
    const sm::SinCos<Q> v = sm::sincos(arg(k));
    sink(v.s + v.c);
  });
  count_op("Q15.16 tan", [&](int k) { sink(sm::tan(arg(k))); });
  count_op("Q15.16 atan2", [&](int k) { sink(sm::atan2(arg(k), arg(k + 5))); });
  count_op("Q15.16 sqrt", [&](int k) { sink(sm::sqrt(arg(k))); });
  count_op("Q15.16 exp", [&](int k) { sink(sm::exp(-arg(k))); });
  count_op("Q15.16 tanh", [&](int k) { sink(sm::tanh(arg(k))); });
  count_op("Q15.16 SignedPowerPair 9/7", [&](int k) {
    const sm::RatioPowers<Q> p = powers(arg(k));
    sink(p.first + p.second);
  });
  count_op("soft float *", [&](int k) { sink(float(k + 1.5f) * float(seed)); });
  count_op("soft float /", [&](int k) { sink(float(k + 1.5f) / float(seed)); });
  count_law<Q, NitsmcInnerLoop<Q>>("law step Q15.16 NITSMC", default_nitsmc_gains().cast<Q>());
  count_law<Q, BacksteppingInnerLoop<Q>>("law step Q15.16 BSC", bsc_gains<Q>());
  count_law<Fixed<21>, NitsmcInnerLoop<Fixed<21>>>("law step Q10.21 NITSMC", default_nitsmc_gains().cast<Fixed<21>>());
  count_law<float, NitsmcInnerLoop<float>>("law step soft float NITSMC", default_nitsmc_gains().cast<float>());
  sh::exit(0);
}
