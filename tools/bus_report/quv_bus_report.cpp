// quv-bus-report: frames, bits and bus load of the QUV's DroneCAN traffic, from the real
// encodings of our messages (the codec frames each one) and the rates the programs use.
//
// Bits per classic extended data frame with n data bytes: 67 + 8n without stuff bits
// (SOF 1, arbitration 32, control 6, data 8n, CRC 16, ACK 2, EOF 7, IFS 3), and at most
// floor((53 + 8n) / 4) stuff bits over the 54 + 8n bits from SOF to the CRC (worst case).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "quv/cli/cli_support.hpp"
#include "quv/dronecan/messages/esc_raw_command.hpp"
#include "quv/dronecan/messages/esc_status.hpp"
#include "quv/dronecan/messages/message_helpers.hpp"
#include "quv/dronecan/messages/node_status.hpp"
#include "quv/dronecan/messages/quv_compact_navigation_state.hpp"
#include "quv/dronecan/messages/quv_navigation_state.hpp"

using namespace quv;
using namespace quv::dronecan;

namespace {

struct Traffic {
  const char* name;
  const char* sender;
  size_t frames;
  size_t nominal_bits, worst_bits;  // for one transfer
  double per_second;                // transfers per second (filled per loop rate)
};

template <class T> Traffic measure(const T& msg, const char* name, const char* sender) {
  hal::CanFrame frames[kMaxFramesPerTransfer];
  const TxResult r = make_frames(msg, 16, 10, 0, frames, kMaxFramesPerTransfer);
  Traffic t{name, sender, r.frame_count, 0, 0, 0};
  for (size_t i = 0; i < r.frame_count; ++i) {
    const size_t n = frames[i].len;
    t.nominal_bits += 67 + 8 * n;
    t.worst_bits += 67 + 8 * n + (53 + 8 * n) / 4;
  }
  return t;
}

}  // namespace

namespace {
int run(int argc, char** argv) {
  CLI::App app{"quv-bus-report: frames, bits and bus load of the QUV's bus traffic"};
  std::vector<double> rates{100, 200, 500};
  double bitrate = 1e6, esc_status_hz = 10, nodes = 3;
  app.add_option("--rates", rates, "control (= navigation) rates, Hz")->check(cli::finite_range(0.001, 1e5))
      ->capture_default_str();
  app.add_option("--bitrate", bitrate, "bus bit rate, bit/s")->check(cli::finite_range(1000, 1e7))->capture_default_str();
  app.add_option("--esc-status-hz", esc_status_hz, "ESC Status rate per ESC, Hz")->check(cli::finite_range(0, 1e4))
      ->capture_default_str();
  std::string nav_message = "full";
  app.add_option("--nav-message", nav_message,
                 "full | compact: quv.NavigationState (8 frames) or quv.CompactNavigationState (4 frames)")
      ->check(CLI::IsMember({"full", "compact"}))
      ->capture_default_str();
  if (const int rc = cli::parse(app, argc, argv, "quv-bus-report"); rc >= 0) return rc;

  EscRawCommand cmd;
  cmd.count = 4;
  EscStatus status;
  NodeStatus heartbeat;
  const Traffic nav = nav_message == "compact"
                          ? measure(CompactNavigationState{}, "quv.CompactNavigationState", "navigation (quv-plant)")
                          : measure(NavigationState{}, "quv.NavigationState", "navigation (quv-plant)");
  std::vector<Traffic> per_step{measure(cmd, "uavcan.equipment.esc.RawCommand (4 ESCs)", "quv-fc"), nav};
  const Traffic esc = measure(status, "uavcan.equipment.esc.Status (x4 ESCs)", "ESCs (quv-plant)");
  const Traffic hb = measure(heartbeat, "uavcan.protocol.NodeStatus (x3 nodes)", "every node");

  std::printf("per transfer:\n");
  for (const Traffic& t : {per_step[0], per_step[1], esc, hb})
    std::printf("  %-44s %-24s %zu frame(s), %zu bits (%zu worst case with stuffing)\n", t.name, t.sender, t.frames,
                t.nominal_bits, t.worst_bits);
  const size_t step_frames = per_step[0].frames + per_step[1].frames;
  const size_t step_bits = per_step[0].nominal_bits + per_step[1].nominal_bits;
  const size_t step_worst = per_step[0].worst_bits + per_step[1].worst_bits;
  std::printf("per control step (one ESC command, one navigation state): %zu frames, %zu bits (%zu worst case)\n",
              step_frames, step_bits, step_worst);
  const double fixed_bits = 4 * esc_status_hz * esc.nominal_bits + nodes * hb.nominal_bits;
  const double fixed_worst = 4 * esc_status_hz * esc.worst_bits + nodes * hb.worst_bits;
  std::printf("plus per second: 4 ESC Status at %.0f Hz and 3 NodeStatus at 1 Hz: %.0f bits (%.0f worst case)\n\n",
              esc_status_hz, fixed_bits, fixed_worst);
  std::printf("| loop rate | frames/s | bits/s | bus load at %.0f kbit/s | worst case with stuffing |\n", bitrate / 1e3);
  std::printf("|---|---|---|---|---|\n");
  for (double hz : rates) {
    const double frames = hz * step_frames + 4 * esc_status_hz * esc.frames + nodes * hb.frames;
    const double bits = hz * step_bits + fixed_bits;
    const double worst = hz * step_worst + fixed_worst;
    std::printf("| %.0f Hz | %.0f | %.0f | %.1f %% | %.1f %% |\n", hz, frames, bits, 100 * bits / bitrate,
                100 * worst / bitrate);
  }
  return 0;
}
}  // namespace

// What it printed must have reached standard output (a full disk, a closed pipe: status 1).
int main(int argc, char** argv) { return quv::cli::finish(run(argc, argv), "quv-bus-report"); }
