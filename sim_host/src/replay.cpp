#include "quv/sim/replay.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "quv/sim/rk4.hpp"

namespace quv::sim {

namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

// A whole cell as a finite number, or false.
bool parse_number(const std::string& cell, double& out) {
  if (cell.empty()) return false;
  char* end = nullptr;
  out = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && std::isfinite(out);
}

}  // namespace

std::string read_input_csv(const std::string& path, std::vector<InputRow>& rows) {
  std::ifstream in(path);
  if (!in) return "cannot open input file " + path;
  std::string line;
  if (!std::getline(in, line)) return path + " is empty (expected a header with t,U1,U2,U3)";
  const std::vector<std::string> header = split(line, ',');
  int col[4] = {-1, -1, -1, -1};
  const char* names[4] = {"t", "U1", "U2", "U3"};
  for (size_t i = 0; i < header.size(); ++i)
    for (int k = 0; k < 4; ++k)
      if (header[i] == names[k]) col[k] = static_cast<int>(i);
  for (int k = 0; k < 4; ++k)
    if (col[k] < 0) return path + ": header has no column " + names[k] + " (expected t,U1,U2,U3)";

  rows.clear();
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split(line, ',');
    double v[4];
    for (int k = 0; k < 4; ++k) {
      if (static_cast<size_t>(col[k]) >= cells.size() || !parse_number(cells[col[k]], v[k])) {
        std::ostringstream s;
        s << path << " line " << line_no << ": column " << names[k] << " is not a finite number";
        return s.str();
      }
    }
    if (!rows.empty() && !(v[0] > rows.back().t_s)) {
      std::ostringstream s;
      s << path << " line " << line_no << ": t = " << v[0] << " does not increase";
      return s.str();
    }
    rows.push_back({v[0], {v[1], v[2], v[3]}});
  }
  if (rows.size() < 2) return path + ": needs at least two rows of inputs";
  return "";
}

std::string parse_initial_state(const std::string& text, NavState<double>& x0) {
  const std::vector<std::string> cells = split(text, ',');
  if (cells.size() != 10) return "--x0 needs 10 comma-separated numbers xi,eta,zeta,phi,theta,u,v,w,p,q";
  double v[10];
  for (int i = 0; i < 10; ++i)
    if (!parse_number(cells[i], v[i])) return "--x0 element " + std::to_string(i + 1) + " is not a finite number";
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
    out.push_back({t, state.nav(), rows[row].U});
    if (k == n) break;
    const Vec6 tau = wrench_to_tau(rows[row].U);
    state.x = rk4_step([&](const Vec12& x) { return plant.derivative(x, tau); }, state.x, dt_s);
  }
  return out;
}

std::string write_replay_csv(const std::string& path, const std::vector<ReplaySample>& samples) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return "cannot write " + path;
  std::fprintf(f, "t,xi,eta,zeta,phi,theta,u,v,w,p,q,U1,U2,U3\n");
  for (const ReplaySample& s : samples) {
    const NavState<double>& n = s.nav;
    std::fprintf(f, "%.6f,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", s.t_s,
                 n.xi, n.eta, n.zeta, n.phi, n.theta, n.u, n.v, n.w, n.p, n.q, s.U.U1, s.U.U2, s.U.U3);
  }
  const bool ok = std::ferror(f) == 0;
  return (std::fclose(f) == 0 && ok) ? "" : "error while writing " + path;
}

}  // namespace quv::sim
