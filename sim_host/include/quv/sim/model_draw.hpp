#pragma once
// A wrong model for the controller, drawn: every parameter of its vehicle copy (mass, inertia,
// added mass, damping, z_B) scaled by a factor in [1 - spread, 1 + spread], and its weight by one
// in [1 - weight_spread, 1 + weight_spread] (B - W is what the depth channel must hold, so it gets
// a range of its own). hal::SeededRandom, so a seed gives the same model on every platform.
// Shared by quv-sim campaign and tests/closed_loop/test_robust_defaults.cpp.
#include <array>

#include "quv/control/vehicle_params.hpp"
#include "quv/hal/seeded_random.hpp"

namespace quv::sim {

struct ModelField {
  const char* name;  // as in the parameter file
  double VehicleParams<double>::*member;
};
inline constexpr int kModelFieldCount = 17;
/// The fields a mismatch scales, in the order they are drawn (W excepted: weight_factor).
extern const std::array<ModelField, kModelFieldCount> kModelFields;

struct ModelMismatch {
  std::array<double, kModelFieldCount> factor;  // per kModelFields entry
  double weight_factor;
};

/// kModelFieldCount + 1 draws from r, always.
ModelMismatch draw_model_mismatch(hal::SeededRandom& r, double spread, double weight_spread);

/// `model` with each field scaled by its factor.
VehicleParams<double> apply_model_mismatch(const VehicleParams<double>& model, const ModelMismatch& mm);

}  // namespace quv::sim
