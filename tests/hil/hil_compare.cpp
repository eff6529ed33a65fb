// hil-compare: sets a host-in-the-loop trajectory beside the in-process one of the same scenario
// and actuator model, sample by sample (matched by time), and checks the tracking errors agree.
//
// usage: hil-compare HIL.csv INPROC.csv WHOLE_RUN_TOL_M AFTER_100S_TOL_M
// Prints the largest difference of each axis's tracking error over the whole run and after
// 100 s, and of the error-band extremes after 100 s; exit 0 if the whole-run difference is
// within WHOLE_RUN_TOL_M and the others within AFTER_100S_TOL_M, 1 if not, 2 on bad input.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "quv/sim/csv_columns.hpp"

namespace {

struct Errors {
  std::map<long, std::array<double, 3>> by_ms;  // key: t in ms
};

bool load(const char* path, Errors& out) {
  std::vector<std::vector<double>> rows;
  const std::string err =
      quv::sim::read_csv_columns(path, {"t", "xi", "eta", "zeta", "xi_d", "eta_d", "zeta_d"}, {}, rows);
  if (!err.empty()) {
    std::fprintf(stderr, "hil-compare: error: %s\n", err.c_str());
    return false;
  }
  for (const auto& r : rows) out.by_ms[std::lround(r[0] * 1000.0)] = {r[1] - r[4], r[2] - r[5], r[3] - r[6]};
  return !out.by_ms.empty();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: hil-compare HIL.csv INPROC.csv WHOLE_RUN_TOL_M AFTER_100S_TOL_M\n");
    return 2;
  }
  Errors hil, ref;
  if (!load(argv[1], hil) || !load(argv[2], ref)) return 2;
  const double tol_whole = std::atof(argv[3]), tol_steady = std::atof(argv[4]);
  std::array<double, 3> worst{0, 0, 0}, worst_steady{0, 0, 0};
  std::array<double, 3> band_h_lo{1e9, 1e9, 1e9}, band_h_hi{-1e9, -1e9, -1e9}, band_r_lo = band_h_lo, band_r_hi = band_h_hi;
  long matched = 0;
  for (const auto& [t_ms, eh] : hil.by_ms) {
    auto it = ref.by_ms.find(t_ms);
    if (it == ref.by_ms.end()) continue;
    ++matched;
    for (int i = 0; i < 3; ++i) {
      worst[i] = std::max(worst[i], std::fabs(eh[i] - it->second[i]));
      if (t_ms >= 100000) {
        worst_steady[i] = std::max(worst_steady[i], std::fabs(eh[i] - it->second[i]));
        band_h_lo[i] = std::min(band_h_lo[i], eh[i]);
        band_h_hi[i] = std::max(band_h_hi[i], eh[i]);
        band_r_lo[i] = std::min(band_r_lo[i], it->second[i]);
        band_r_hi[i] = std::max(band_r_hi[i], it->second[i]);
      }
    }
  }
  if (matched < 100 || matched < long(hil.by_ms.size()) - 1) {
    std::fprintf(stderr, "hil-compare: error: only %ld of %zu samples have a partner in time\n", matched, hil.by_ms.size());
    return 1;
  }
  const char* axis[3] = {"xi", "eta", "zeta"};
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    const double band = std::max(std::fabs(band_h_lo[i] - band_r_lo[i]), std::fabs(band_h_hi[i] - band_r_hi[i]));
    std::printf("hil-compare: %-4s largest |e_hil - e_inproc| = %.3g m (after 100 s: %.3g m), band after 100 s hil [%.4f, %.4f] inproc [%.4f, %.4f]\n",
                axis[i], worst[i], worst_steady[i], band_h_lo[i], band_h_hi[i], band_r_lo[i], band_r_hi[i]);
    ok = ok && worst[i] <= tol_whole && worst_steady[i] <= tol_steady && band <= tol_steady;
  }
  std::printf("hil-compare: %ld samples matched; tolerance %.3g m over the run, %.3g m after 100 s: %s\n", matched,
              tol_whole, tol_steady, ok ? "agree" : "DISAGREE");
  return ok ? 0 : 1;
}
