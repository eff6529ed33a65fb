#pragma once
// The thrust allocation in the law's scalar, on a wrench given in double (quv-sim --scalar with
// --actuators thrusters), as scalar_bridge.hpp does for the law.
//
// In SI units the allocation's numbers do not fit a 32-bit fixed-point format: Ω² reaches 166,796
// (rad/s)², beyond Q15.16's 32,768, while C_T = 3.9·10⁻⁴ is 26 LSB (4 % resolution) and C_Q rounds
// to 0. In units of the top speed, ω̂ = Ω/Ω_max ∈ [−1, 1], the same equations hold with
//   C_T → C_T Ω_max² (the largest thrust, 65.7 N forward, 49.5 N reverse),
//   C_Q → C_Q Ω_max² (the largest reaction torque, 1.10 N m), Ω_max → 1,
// and every quantity of allocation.hpp is then a thrust in N, a moment in N m or a level
// x = ω̂|ω̂| ∈ [−1, 1]. This is a change of units only: allocation.hpp is the same template for
// every scalar. In double the allocation runs in SI units as it always has.
#include <type_traits>

#include "quv/control/allocation.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/control/yaw_allocation.hpp"

namespace quv {

/// The same thrusters with speeds in units of omega_max (omega_max becomes 1).
template <class T> ThrusterParams<T> in_top_speed_units(const ThrusterParams<T>& p) {
  ThrusterParams<T> n = p;
  const T w2 = p.omega_max * p.omega_max;
  n.C_T_fwd = p.C_T_fwd * w2;
  n.C_T_rev = p.C_T_rev * w2;
  n.C_Q = p.C_Q * w2;
  n.omega_max = T(1);
  return n;
}

template <class Inside, class Outside = double> class AllocationIn {
 public:
  explicit AllocationIn(const ThrusterParams<Outside>& p) : si_(p), scaled_(scaled_of(p)) {}

  /// The wrench alone: allocate() (zero yaw).
  AllocationResult<Outside> operator()(const Wrench<Outside>& demand) const {
    if constexpr (std::is_same<Inside, Outside>::value) {
      return allocate(demand, si_);
    } else {
      return back(allocate(convert<Inside>(demand), scaled_));
    }
  }

  /// The wrench and a yaw moment N_d, N m (yaw_allocation.hpp; N_d = 0 is allocate() itself). A
  /// moment keeps its units: N = C_Q Ω² = (C_Q Ω_max²) ω̂².
  AllocationResult<Outside> operator()(const Wrench<Outside>& demand, Outside N_d) const {
    if constexpr (std::is_same<Inside, Outside>::value) {
      return allocate(demand, N_d, si_);
    } else {
      return back(allocate(convert<Inside>(demand), Inside(N_d), scaled_));
    }
  }

  /// The thrusters in the units the allocation computes in: top-speed units, or SI units when
  /// Inside is the outer scalar.
  const ThrusterParams<Inside>& scaled() const { return scaled_; }

 private:
  // Not needed when the allocation runs in the outer scalar (in SI units): si_ itself.
  static ThrusterParams<Inside> scaled_of(const ThrusterParams<Outside>& p) {
    if constexpr (std::is_same<Inside, Outside>::value) return p;
    else return in_top_speed_units(p).template cast<Inside>();
  }

  AllocationResult<Outside> back(const AllocationResult<Inside>& a) const {
    AllocationResult<Outside> r;
    bool saturated = false;
    for (int i = 0; i < 4; ++i) {
      r.omega[i] = Outside(a.omega[i]) * si_.omega_max;
      r.thrust[i] = Outside(a.thrust[i]);
      saturated = saturated || sm::saturated(a.omega[i]);
    }
    r.achieved = convert<Outside>(a.achieved);
    r.yaw_Nm = Outside(a.yaw_Nm);
    r.moment_scale = Outside(a.moment_scale);
    r.U1_min = Outside(a.U1_min);
    r.U1_max = Outside(a.U1_max);
    r.limited = a.limited;
    r.flags = a.flags | (saturated ? unsigned(kAllocScalarSaturated) : 0u);
    return r;
  }

  ThrusterParams<Outside> si_;
  ThrusterParams<Inside> scaled_;
};

}  // namespace quv
