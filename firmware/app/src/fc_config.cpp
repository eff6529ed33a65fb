#include "quv/fw/fc_config.hpp"

#include "quv/control/paper_defaults.hpp"

namespace quv::fw {

namespace {
// Made by the compiler: the double defaults become float here, not in the image at boot (where a
// conversion is a soft-double call).
constexpr FcConfig make_default() {
  FcConfig c{};
  constexpr ControllerConfig<double> law = default_controller_config();
  c.controller = law.cast<Scalar>();
  c.gains = default_nitsmc_gains().cast<Scalar>();
  c.thrusters = default_thrusters().cast<Scalar>();
  c.envelope.max_speed_m_s = Scalar(law.outer.max_travel_speed);
  return c;
}
constexpr FcConfig kDefault = make_default();
}  // namespace

FcConfig default_fc_config() { return kDefault; }
const FcConfig& fc_config_defaults() { return kDefault; }

}  // namespace quv::fw
