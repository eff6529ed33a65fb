#include "quv/fw/fc_config.hpp"

#include "quv/control/paper_defaults.hpp"

namespace quv::fw {

FcConfig default_fc_config() {
  FcConfig c;
  const ControllerConfig<double> law = default_controller_config();
  c.controller = law.cast<Scalar>();
  c.gains = default_nitsmc_gains().cast<Scalar>();
  c.thrusters = t200_thrusters().cast<Scalar>();
  c.envelope.max_speed_m_s = Scalar(law.outer.max_travel_speed);
  return c;
}

}  // namespace quv::fw
