#pragma once
// Open-loop replay: the plant driven by a recorded U1..U3 sequence (zero-order hold between rows),
// for system identification and for checking our plant against other implementations.
#include <string>
#include <vector>

#include "quv/control/state.hpp"
#include "quv/sim/plant.hpp"

namespace quv::sim {

struct InputRow {
  double t_s;
  Wrench<double> U;
};

/// Reads a CSV whose header names at least t, U1, U2, U3 (any order, other columns ignored).
/// Rows must be finite with t strictly increasing. Returns "" or the problem with its line number.
std::string read_input_csv(const std::string& path, std::vector<InputRow>& rows);

/// Parses "xi,eta,zeta,phi,theta,u,v,w,p,q" (10 finite numbers). Returns "" or the problem.
std::string parse_initial_state(const std::string& text, NavState<double>& x0);

struct ReplaySample {
  double t_s;
  NavState<double> nav;
  Wrench<double> U;
};

/// Integrates from the first row's time to the last's at step dt_s (RK4, yaw held). Stops early,
/// before the first state that is not physical_state() (a diverged run: absurd inputs).
std::vector<ReplaySample> replay_inputs(const Plant& plant, const NavState<double>& x0,
                                        const std::vector<InputRow>& rows, double dt_s);

std::string write_replay_csv(const std::string& path, const std::vector<ReplaySample>& samples);

}  // namespace quv::sim
