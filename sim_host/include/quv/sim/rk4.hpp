#pragma once
// Classic fixed-step fourth-order Runge-Kutta for an autonomous-in-input system ẋ = f(x).

namespace quv::sim {

template <class State, class F> State rk4_step(const F& f, const State& x, double dt_s) {
  const State k1 = f(x);
  const State k2 = f(State(x + 0.5 * dt_s * k1));
  const State k3 = f(State(x + 0.5 * dt_s * k2));
  const State k4 = f(State(x + dt_s * k3));
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace quv::sim
