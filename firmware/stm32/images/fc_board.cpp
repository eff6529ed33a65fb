// The flight controller on an STM32F405 board: the app of firmware/app on CAN1 (bxCAN, PB8 RX /
// PB9 TX, 1 Mbit/s), the control loop in TIM3's interrupt at the app's rate, node time from TIM5,
// the independent watchdog fed by each completed control step, and a fault stopping the CAN output
// before the reset that the next boot reports (boot_report.hpp). GetNodeInfo reports the chip's
// 96-bit unique ID; an accepted RestartNode resets the chip once its answer and a zero ESC
// command are out. Wiring and bench check: README, "Flashing a board".
#include "quv/cortex_m/fault.hpp"
#include "quv/cortex_m/system_control.hpp"
#include "quv/fw/fc_node.hpp"
#include "quv/fw/unique_id.hpp"
#include "quv/hal/bxcan/bxcan.hpp"
#include "quv/hal/bxcan/mmio_io.hpp"
#include "quv/stm32/board_boot.hpp"
#include "quv/stm32/clock_tree.hpp"
#include "quv/stm32/gpio.hpp"
#include "quv/stm32/microsecond_clock.hpp"
#include "quv/stm32/rcc.hpp"
#include "quv/stm32/tim.hpp"
#include "quv/stm32/watchdog.hpp"

namespace {

using namespace quv;
using Can = hal::bxcan::BxCan<hal::bxcan::Can1Io>;

constexpr uint32_t kCrystalHz = 8'000'000;
// Interrupt priorities (0 highest): frames are taken off the controller before anything else, so
// its 3-deep FIFOs never overrun while a control step runs; the step is the lowest.
constexpr uint8_t kPrioCanRx = 1, kPrioCanTxAndStatus = 2, kPrioControlLoop = 6;
// CAN1's interrupts (RM0090 table 61).
constexpr unsigned kCan1TxIrq = 19, kCan1Rx0Irq = 20, kCan1Rx1Irq = 21, kCan1SceIrq = 22;
// The message types the flight controller takes (docs/bus.md).
constexpr uint16_t kReceivedTypes[] = {20653, 20654, 20650, 20651, 20652, 1034, 341};

stm32::MicrosecondClock g_clock;
Can* g_can = nullptr;
fw::FcNode* g_node = nullptr;
stm32::Watchdog g_watchdog;
// After an accepted RestartNode: the time to reset at (0: none asked).
uint64_t g_reset_at_us = 0;
// Two periods for the response's frames and the zero command to leave (a handful of frames at
// 1 Mbit/s take well under a millisecond; the mailboxes drop what is one period old).
constexpr uint64_t kResetDelayUs = 20000;

// The 96-bit unique device ID (RM0090 §39.1), read once at boot.
constexpr uintptr_t kUidAddress = 0x1FFF7A10u;
void read_unique_id(uint8_t (&out)[fw::kUniqueIdLen]) {
  const volatile uint32_t* uid = reinterpret_cast<const volatile uint32_t*>(kUidAddress);
  const uint32_t words[3] = {uid[0], uid[1], uid[2]};
  fw::unique_id_from_mcu_uid(words, out);
}

// Runs in the fault handler: stop transmitting at once (abort every mailbox, then the
// initialization request takes the controller off the bus), so the ESCs' command timeout stops
// the thrusters. Registers only: the driver's state is not to be trusted here.
void stop_can_output() {
  using namespace hal::bxcan::regs;
  hal::bxcan::Can1Io::write(kTsr, tsr::abrq(0) | tsr::abrq(1) | tsr::abrq(2));
  hal::bxcan::Can1Io::write(kMcr, hal::bxcan::Can1Io::read(kMcr) | mcr::kInrq);
}

void start_control_timer(uint32_t timer_clock_hz, uint32_t period_us) {
  stm32::TimRegisters& t = stm32::tim3();
  t.CR1 = 0;
  t.PSC = timer_clock_hz / 1'000'000 - 1;  // 1 MHz
  t.ARR = period_us - 1;
  t.EGR = stm32::tim_bits::kUg;
  t.SR = 0;
  t.DIER = stm32::tim_bits::kUie;
  t.CR1 = stm32::tim_bits::kCen | stm32::tim_bits::kUrs;
}

}  // namespace

extern "C" void CAN1_TX_IRQHandler() { g_can->on_tx_interrupt(); }
extern "C" void CAN1_RX0_IRQHandler() { g_can->on_rx_fifo0_interrupt(); }
extern "C" void CAN1_RX1_IRQHandler() { g_can->on_rx_fifo1_interrupt(); }
extern "C" void CAN1_SCE_IRQHandler() { g_can->on_status_change_interrupt(); }

// One control period: what arrived, the step, the ESC command out, and only then the watchdog.
extern "C" void TIM3_IRQHandler() {
  stm32::tim3().SR = ~stm32::tim_bits::kUif;
  const uint64_t now = g_clock.now_us();
  g_can->poll();
  g_node->poll(now);
  if (g_node->restart_requested() && g_reset_at_us == 0) {
    g_node->shutdown(now);  // disarmed already (RestartNode is refused armed): a zero command out now
    g_reset_at_us = now + kResetDelayUs;
  } else {
    g_node->tick(now);
  }
  if (g_reset_at_us != 0 && now >= g_reset_at_us) cortex_m::system_reset();  // a software reset: a normal boot
  g_watchdog.feed();
  // The next period began while this one ran: it is lost, not run late back to back.
  if (stm32::tim3().SR & stm32::tim_bits::kUif) {
    stm32::tim3().SR = ~stm32::tim_bits::kUif;
    g_node->report_overrun();
  }
}

int main() {
  stm32::ClockTree clocks;
  const bool crystal = stm32::start_clocks_168mhz(kCrystalHz, clocks);
  using namespace stm32::rcc_bits;
  stm32::rcc().AHB1ENR = stm32::rcc().AHB1ENR | kGpioBEn;
  stm32::rcc().APB1ENR = stm32::rcc().APB1ENR | kCan1En | kTim3En | kTim5En;
  stm32::set_alternate_function(stm32::gpio_b(), 8, 9, /*pull_up=*/true);  // CAN1_RX
  stm32::set_alternate_function(stm32::gpio_b(), 9, 9, /*pull_up=*/false);  // CAN1_TX
  g_clock.start(clocks.apb1_timer_hz);

  const fw::FcConfig cfg = fw::default_fc_config();
  static Can can(hal::bxcan::Can1Io{}, g_clock);
  g_can = &can;
  hal::bxcan::BxCanConfig cc;
  cc.apb1_clock_hz = clocks.apb1_hz;
  cc.tx_timeout_us = cfg.loop_period_us;  // an ESC command one period old is superseded
  cc.filters.message_type_ids = kReceivedTypes;
  cc.filters.message_type_id_count = sizeof kReceivedTypes / sizeof kReceivedTypes[0];
  cc.filters.service_node_id = cfg.nodes.flight_controller;
  // Leaving initialization waits for 11 recessive bits: a bus held dominant (no transceiver
  // power) makes it time out. Try again until it works; nothing can fly without the bus.
  while (can.init(cc) != hal::bxcan::InitResult::kOk) {
    for (volatile uint32_t i = 0; i < 1'000'000; ++i) {
    }
  }
  cortex_m::set_stop_outputs_hook(stop_can_output);

  static fw::FcNode node(can, cfg);
  g_node = &node;
  node.set_boot_report(stm32::board_boot_report(crystal));
  uint8_t uid[fw::kUniqueIdLen];
  read_unique_id(uid);
  node.set_unique_id(uid);

  cortex_m::enable_irq(kCan1Rx0Irq, kPrioCanRx);
  cortex_m::enable_irq(kCan1Rx1Irq, kPrioCanRx);
  cortex_m::enable_irq(kCan1TxIrq, kPrioCanTxAndStatus);
  cortex_m::enable_irq(kCan1SceIrq, kPrioCanTxAndStatus);
  // Five periods without a completed step (50 ms at 100 Hz; 20 ms at least) reset the chip.
  const uint32_t period_ms = cfg.loop_period_us / 1000;
  g_watchdog.start(5 * period_ms > 20 ? 5 * period_ms : 20);
  start_control_timer(clocks.apb1_timer_hz, cfg.loop_period_us);
  cortex_m::enable_irq(stm32::kTim3Irq, kPrioControlLoop);
  for (;;) cortex_m::wait_for_interrupt();
}
