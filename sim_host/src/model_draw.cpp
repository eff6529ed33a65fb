#include "quv/sim/model_draw.hpp"

namespace quv::sim {

using V = VehicleParams<double>;
const std::array<ModelField, kModelFieldCount> kModelFields = {{
    {"m", &V::m},           {"z_B", &V::z_B},       {"I_x", &V::I_x},       {"I_y", &V::I_y},
    {"I_z", &V::I_z},       {"X_udot", &V::X_udot}, {"Y_vdot", &V::Y_vdot}, {"Z_wdot", &V::Z_wdot},
    {"K_pdot", &V::K_pdot}, {"M_qdot", &V::M_qdot}, {"N_rdot", &V::N_rdot}, {"X_u", &V::X_u},
    {"Y_v", &V::Y_v},       {"Z_w", &V::Z_w},       {"K_p", &V::K_p},       {"M_q", &V::M_q},
    {"N_r", &V::N_r},
}};

ModelMismatch draw_model_mismatch(hal::SeededRandom& r, double spread, double weight_spread) {
  ModelMismatch mm{};
  for (double& f : mm.factor) f = 1.0 + spread * (2.0 * r.uniform() - 1.0);
  mm.weight_factor = 1.0 + weight_spread * (2.0 * r.uniform() - 1.0);
  return mm;
}

VehicleParams<double> apply_model_mismatch(const VehicleParams<double>& model, const ModelMismatch& mm) {
  VehicleParams<double> out = model;
  for (int i = 0; i < kModelFieldCount; ++i) out.*(kModelFields[i].member) *= mm.factor[i];
  out.W *= mm.weight_factor;
  return out;
}

}  // namespace quv::sim
