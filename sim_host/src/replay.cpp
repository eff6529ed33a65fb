#include "quv/sim/replay.hpp"

#include "quv/sim/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "quv/sim/csv_columns.hpp"
#include "quv/sim/csv_writer.hpp"
#include "quv/sim/rk4.hpp"

namespace quv::sim {

std::string read_input_csv(const std::string& path, std::vector<InputRow>& rows) {
  std::vector<std::vector<double>> table;
  if (std::string err = read_csv_columns(path, {"t", "U1", "U2", "U3"}, {}, table); !err.empty()) return err;
  if (table.size() < 2) return path + ": needs at least two rows of inputs";
  rows.clear();
  for (const auto& r : table) rows.push_back({r[0], {r[1], r[2], r[3]}});
  return "";
}

std::string parse_initial_state(const std::string& text, NavState<double>& x0) {
  const std::vector<std::string> cells = split_cells(text, ',');
  if (cells.size() != 10) return "--x0 needs 10 comma-separated numbers xi,eta,zeta,phi,theta,u,v,w,p,q";
  double v[10];
  for (int i = 0; i < 10; ++i)
    if (!parse_finite(cells[i], v[i])) return "--x0 element " + std::to_string(i + 1) + " is not a finite number";
  if (std::fabs(v[3]) >= M_PI / 2 || std::fabs(v[4]) >= M_PI / 2) return "--x0: |phi| and |theta| must be below pi/2";
  x0 = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
  return "";
}

std::vector<ReplaySample> replay_inputs(const Plant& plant, const NavState<double>& x0,
                                        const std::vector<InputRow>& rows, double dt_s) {
  std::vector<ReplaySample> out;
  PlantState state = PlantState::from_nav(x0);
  const double t0 = rows.front().t_s;
  const long n = static_cast<long>(std::floor((rows.back().t_s - t0) / dt_s + 1e-9));
  out.reserve(static_cast<size_t>(n) + 1);
  size_t row = 0;
  for (long k = 0; k <= n; ++k) {
    const double t = t0 + k * dt_s;
    while (row + 1 < rows.size() && rows[row + 1].t_s <= t + 1e-12) ++row;  // zero-order hold
    if (!physical_state(state.nav())) break;  // diverged: the samples so far are all that mean anything
    out.push_back({t, state.nav(), rows[row].U});
    if (k == n) break;
    const Vec6 tau = wrench_to_tau(rows[row].U);
    state.x = rk4_step([&](const Vec12& x) { return plant.derivative(x, tau); }, state.x, dt_s);
  }
  return out;
}

std::string write_replay_csv(const std::string& path, const std::vector<ReplaySample>& samples) {
  CsvWriter csv(path);
  if (!csv.ok()) return "cannot write " + path;
  csv.line("t,xi,eta,zeta,phi,theta,u,v,w,p,q,U1,U2,U3");
  for (const ReplaySample& s : samples) {
    const NavState<double>& n = s.nav;
    const double v[14] = {s.t_s, n.xi, n.eta, n.zeta, n.phi, n.theta, n.u, n.v, n.w, n.p, n.q, s.U.U1, s.U.U2, s.U.U3};
    char* out = csv.reserve(14 * (kMaxNumberChars + 1));
    for (int i = 0; i < 14; ++i) {
      out = put_number(out, v[i]);
      *out++ = i < 13 ? ',' : '\n';
    }
    csv.commit(out);
  }
  return csv.finish();
}

}  // namespace quv::sim
