#include "quv/sim/actuated_plant.hpp"

#include <algorithm>

#include "quv/sim/rk4.hpp"

namespace quv::sim {

const char* actuator_name(ActuatorKind k) { return k == ActuatorKind::Ideal ? "ideal" : "thrusters"; }

bool parse_actuators(const std::string& name, ActuatorKind& out) {
  if (name == "ideal") out = ActuatorKind::Ideal;
  else if (name == "thrusters") out = ActuatorKind::Thrusters;
  else return false;
  return true;
}

ActuatedPlant::ActuatedPlant(const Plant& plant, ActuatorKind kind, const Wrench<double>& ideal_limit,
                             const ThrusterParams<double>& thrusters, const NavState<double>& x0,
                             double esc_command_timeout_s)
    : plant_(plant),
      kind_(kind),
      limit_(ideal_limit),
      thrusters_(thrusters, esc_command_timeout_s),
      state_(PlantState::from_nav(x0)) {}

namespace {
int side_cut(double u, double limit) { return u > limit ? +1 : (u < -limit ? -1 : 0); }
}  // namespace

SaturationSides ActuatedPlant::command_wrench(const Wrench<double>& U) {
  if (kind_ != ActuatorKind::Ideal) return {};
  ideal_ = {std::clamp(U.U1, -limit_.U1, limit_.U1), std::clamp(U.U2, -limit_.U2, limit_.U2),
            std::clamp(U.U3, -limit_.U3, limit_.U3)};
  return {side_cut(U.U1, limit_.U1), side_cut(U.U2, limit_.U2), side_cut(U.U3, limit_.U3)};
}

void ActuatedPlant::command_raw(const int16_t raw[4]) { thrusters_.command_raw(raw); }

Wrench<double> ActuatedPlant::wrench() const { return kind_ == ActuatorKind::Ideal ? ideal_ : thrusters_.wrench(); }

double ActuatedPlant::yaw_moment() const { return kind_ == ActuatorKind::Ideal ? ideal_yaw_ : thrusters_.yaw_moment(); }

void ActuatedPlant::step(double dt_s) {
  Vec6 tau = wrench_to_tau(wrench());
  // A held yaw ignores it anyway; leaving it out there keeps those runs' arithmetic as it was.
  if (!plant_.holds_yaw()) tau(5) = yaw_moment();
  if (current_.still()) {
    state_.x = rk4_step([&](const Vec12& x) { return plant_.derivative(x, tau); }, state_.x, dt_s);
  } else {
    const WaterMotion water = current_at(current_, time_s_);
    state_.x = rk4_step([&](const Vec12& x) { return plant_.derivative(x, tau, water); }, state_.x, dt_s);
  }
  time_s_ += dt_s;
  if (kind_ == ActuatorKind::Thrusters) thrusters_.step(dt_s);
}

}  // namespace quv::sim
