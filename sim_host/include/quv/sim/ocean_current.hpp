#pragma once
// A sea that moves: an irrotational current in the earth frame (ξ, η, ζ; ζ up), a constant part
// plus a slowly varying one, v_c(t) = mean + amplitude ⊙ sin(2π t / period). Off (all zero) by
// default, so the paper's runs are the still water they were. Fossen (2011, §10.3) enters it
// through the relative velocity ν_r = ν − ν_c: plant.hpp, Plant::derivative.
#include <Eigen/Core>
#include <array>

namespace quv::sim {

struct OceanCurrentParams {
  std::array<double, 3> mean_m_s{0.0, 0.0, 0.0};       // earth frame
  std::array<double, 3> amplitude_m_s{0.0, 0.0, 0.0};  // of the varying part, per axis
  double period_s = 600.0;                             // of the varying part (> 0)

  bool still() const {
    for (int i = 0; i < 3; ++i)
      if (mean_m_s[i] != 0.0 || amplitude_m_s[i] != 0.0) return false;
    return true;
  }
};

/// The water's velocity at one instant, in the earth frame, and its rate of change.
struct WaterMotion {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  bool still() const { return velocity.isZero(0.0) && acceleration.isZero(0.0); }
};

WaterMotion current_at(const OceanCurrentParams& c, double t_s);

}  // namespace quv::sim
