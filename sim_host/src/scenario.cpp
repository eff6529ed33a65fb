#include "quv/sim/scenario.hpp"

#include <cmath>

namespace quv::sim {

std::optional<ScenarioKind> parse_scenario(const std::string& name) {
  if (name == "helix") return ScenarioKind::Helix;
  if (name == "aggressive") return ScenarioKind::Aggressive;
  if (name == "depth") return ScenarioKind::Depth;
  return std::nullopt;
}

const char* scenario_name(ScenarioKind k) {
  switch (k) {
    case ScenarioKind::Helix: return "helix";
    case ScenarioKind::Aggressive: return "aggressive";
    case ScenarioKind::Depth: return "depth";
  }
  return "?";
}

namespace {

// A sin(ω t) with its two derivatives.
void sine(double A, double w, double t, double& x, double& xd, double& xdd) {
  x = A * std::sin(w * t);
  xd = A * w * std::cos(w * t);
  xdd = -A * w * w * std::sin(w * t);
}
void cosine(double A, double w, double t, double& x, double& xd, double& xdd) {
  x = A * std::cos(w * t);
  xd = -A * w * std::sin(w * t);
  xdd = -A * w * w * std::cos(w * t);
}

// A tanh(k (t - t0)) + c: derivative A k sech², second derivative -2 A k² tanh sech².
void tanh_step(double A, double k, double t0, double c, double t, double& x, double& xd, double& xdd) {
  const double th = std::tanh(k * (t - t0));
  const double sech2 = 1.0 - th * th;
  x = A * th + c;
  xd = A * k * sech2;
  xdd = -2.0 * A * k * k * th * sech2;
}

}  // namespace

TrajectoryPoint<double> desired_trajectory(ScenarioKind k, double t) {
  TrajectoryPoint<double> r{};
  switch (k) {
    case ScenarioKind::Helix:
      sine(10.0, 0.01, t, r.pos[0], r.vel[0], r.acc[0]);
      cosine(10.0, 0.01, t, r.pos[1], r.vel[1], r.acc[1]);
      r.pos[2] = 0.3 * t;
      r.vel[2] = 0.3;
      break;
    case ScenarioKind::Aggressive:
      sine(10.0, 0.02, t, r.pos[0], r.vel[0], r.acc[0]);
      cosine(8.0, 0.03, t, r.pos[1], r.vel[1], r.acc[1]);
      r.pos[2] = 0.3 * t;
      r.vel[2] = 0.3;
      break;
    case ScenarioKind::Depth: {
      // Eq. (38) with "0 <= t <= 5 s" for the OCR's "0 <= 5s" (errata E16); ξ_d = η_d = 0.
      const double k100 = 100.0;
      if (t <= 5.0) tanh_step(5.0, k100, 0.0, 0.0, t, r.pos[2], r.vel[2], r.acc[2]);
      else if (t <= 10.0) tanh_step(5.0, k100, 5.0, 5.0, t, r.pos[2], r.vel[2], r.acc[2]);
      else if (t <= 15.0) tanh_step(-15.0, k100, 10.0, 10.0, t, r.pos[2], r.vel[2], r.acc[2]);
      else tanh_step(5.0, k100, 15.0, -5.0, t, r.pos[2], r.vel[2], r.acc[2]);
      break;
    }
  }
  return r;
}

NavState<double> initial_state(ScenarioKind k) {
  NavState<double> x{};
  switch (k) {
    case ScenarioKind::Helix:
      x.eta = 8.0;
      x.theta = 0.3;
      break;
    case ScenarioKind::Aggressive:
      x.xi = 5.0;
      x.eta = 5.0;
      break;
    case ScenarioKind::Depth: break;
  }
  return x;
}

}  // namespace quv::sim
