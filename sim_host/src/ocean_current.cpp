#include "quv/sim/ocean_current.hpp"

#include <cmath>

namespace quv::sim {

WaterMotion current_at(const OceanCurrentParams& c, double t_s) {
  const double w = 2.0 * M_PI / c.period_s;
  const double s = std::sin(w * t_s), co = std::cos(w * t_s);
  WaterMotion m;
  for (int i = 0; i < 3; ++i) {
    m.velocity(i) = c.mean_m_s[i] + c.amplitude_m_s[i] * s;
    m.acceleration(i) = c.amplitude_m_s[i] * w * co;
  }
  return m;
}

}  // namespace quv::sim
