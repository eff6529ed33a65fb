#include "quv/fw/fc_params.hpp"

#include <cmath>
#include <cstring>

namespace quv::fw {

namespace {

using dronecan::ParamNumericValue;
using dronecan::ParamValue;

FcParamSlot slot_of(float& f) { return {&f, nullptr, nullptr}; }
FcParamSlot slot_of(uint32_t& u) { return {nullptr, &u, nullptr}; }
FcParamSlot slot_of(uint8_t& u) { return {nullptr, nullptr, &u}; }
// The outer law is an enum over unsigned char: read and written as its byte (a char type may
// alias any object), within the enumerators' range below.
static_assert(sizeof(OuterLawKind) == 1, "controller.outer_law is stored as one byte");
FcParamSlot slot_of(OuterLawKind& k) { return {nullptr, nullptr, reinterpret_cast<uint8_t*>(&k)}; }
constexpr int64_t kLastOuterLaw = int64_t(sizeof kOuterLaws / sizeof kOuterLaws[0]) - 1;

constexpr FcParam real(const char* name, FcParamSlot (*slot)(FcConfig&), float lo, float hi) {
  return {name, FcParamType::kReal, slot, lo, hi, 0, 0};
}
constexpr FcParam integer(const char* name, FcParamSlot (*slot)(FcConfig&), int64_t lo, int64_t hi) {
  return {name, FcParamType::kInteger, slot, 0.0f, 0.0f, lo, hi};
}

// The bounds keep every value inside what the law and the app were designed for (positive gains,
// dissipative damping, negative added mass, a timeout at least one period): a tool can set a value
// that flies badly, never one that makes a term meaningless. Times in µs, as FcConfig keeps them.
constexpr uint32_t kMinute_us = 60000000u;
constexpr FcParam kParams[] = {
    real("controller.outer.k1", [](FcConfig& c) { return slot_of(c.controller.outer.k1); }, 0.01f, 100.0f),
    real("controller.outer.k2", [](FcConfig& c) { return slot_of(c.controller.outer.k2); }, 0.01f, 100.0f),
    real("controller.outer.k3", [](FcConfig& c) { return slot_of(c.controller.outer.k3); }, 0.01f, 100.0f),
    real("controller.outer.max_travel_speed_m_s",
         [](FcConfig& c) { return slot_of(c.controller.outer.max_travel_speed); }, 0.01f, 100.0f),
    // 0 the paper's law (eq. 24), 1 the flatness law (docs/outer_law.md): OuterLawKind's values,
    // the order quv-sim outer-laws lists them in.
    integer("controller.outer_law", [](FcConfig& c) { return slot_of(c.controller.outer_law); }, 0, kLastOuterLaw),
    real("controller.nitsmc.w.beta", [](FcConfig& c) { return slot_of(c.gains.ch[0].beta); }, 0.01f, 1000.0f),
    real("controller.nitsmc.w.h", [](FcConfig& c) { return slot_of(c.gains.ch[0].h); }, 0.0f, 1000.0f),
    real("controller.nitsmc.w.boundary", [](FcConfig& c) { return slot_of(c.gains.ch[0].boundary); }, 1e-4f, 100.0f),
    real("controller.nitsmc.p.beta", [](FcConfig& c) { return slot_of(c.gains.ch[1].beta); }, 0.01f, 1000.0f),
    real("controller.nitsmc.p.h", [](FcConfig& c) { return slot_of(c.gains.ch[1].h); }, 0.0f, 1000.0f),
    real("controller.nitsmc.p.boundary", [](FcConfig& c) { return slot_of(c.gains.ch[1].boundary); }, 1e-4f, 100.0f),
    real("controller.nitsmc.q.beta", [](FcConfig& c) { return slot_of(c.gains.ch[2].beta); }, 0.01f, 1000.0f),
    real("controller.nitsmc.q.h", [](FcConfig& c) { return slot_of(c.gains.ch[2].h); }, 0.0f, 1000.0f),
    real("controller.nitsmc.q.boundary", [](FcConfig& c) { return slot_of(c.gains.ch[2].boundary); }, 1e-4f, 100.0f),
    real("controller.filter_tau_s", [](FcConfig& c) { return slot_of(c.controller.filter_tau_s); }, 1e-3f, 10.0f),
    real("controller.max_attitude_rad", [](FcConfig& c) { return slot_of(c.controller.max_attitude); }, 0.1f, 1.55f),
    real("controller.max_tilt_rad", [](FcConfig& c) { return slot_of(c.controller.reference.max_tilt); }, 0.1f, 1.5f),
    real("controller.output_limit.U1_N", [](FcConfig& c) { return slot_of(c.controller.output_limit.U1); }, 1.0f,
         1.0e4f),
    // The controller's copy of the vehicle (the plant's own values are the simulator's business).
    real("controller.model.m", [](FcConfig& c) { return slot_of(c.controller.model.m); }, 0.1f, 1.0e4f),
    real("controller.model.W", [](FcConfig& c) { return slot_of(c.controller.model.W); }, 0.0f, 1.0e5f),
    real("controller.model.B", [](FcConfig& c) { return slot_of(c.controller.model.B); }, 0.0f, 1.0e5f),
    real("controller.model.z_B", [](FcConfig& c) { return slot_of(c.controller.model.z_B); }, -10.0f, 10.0f),
    real("controller.model.I_x", [](FcConfig& c) { return slot_of(c.controller.model.I_x); }, 1e-4f, 1.0e4f),
    real("controller.model.I_y", [](FcConfig& c) { return slot_of(c.controller.model.I_y); }, 1e-4f, 1.0e4f),
    real("controller.model.I_z", [](FcConfig& c) { return slot_of(c.controller.model.I_z); }, 1e-4f, 1.0e4f),
    real("controller.model.X_udot", [](FcConfig& c) { return slot_of(c.controller.model.X_udot); }, -1.0e4f, 0.0f),
    real("controller.model.Y_vdot", [](FcConfig& c) { return slot_of(c.controller.model.Y_vdot); }, -1.0e4f, 0.0f),
    real("controller.model.Z_wdot", [](FcConfig& c) { return slot_of(c.controller.model.Z_wdot); }, -1.0e4f, 0.0f),
    real("controller.model.K_pdot", [](FcConfig& c) { return slot_of(c.controller.model.K_pdot); }, -1.0e4f, 0.0f),
    real("controller.model.M_qdot", [](FcConfig& c) { return slot_of(c.controller.model.M_qdot); }, -1.0e4f, 0.0f),
    real("controller.model.N_rdot", [](FcConfig& c) { return slot_of(c.controller.model.N_rdot); }, -1.0e4f, 0.0f),
    real("controller.model.X_u", [](FcConfig& c) { return slot_of(c.controller.model.X_u); }, -1.0e5f, 0.0f),
    real("controller.model.Y_v", [](FcConfig& c) { return slot_of(c.controller.model.Y_v); }, -1.0e5f, 0.0f),
    real("controller.model.Z_w", [](FcConfig& c) { return slot_of(c.controller.model.Z_w); }, -1.0e5f, 0.0f),
    real("controller.model.K_p", [](FcConfig& c) { return slot_of(c.controller.model.K_p); }, -1.0e5f, 0.0f),
    real("controller.model.M_q", [](FcConfig& c) { return slot_of(c.controller.model.M_q); }, -1.0e5f, 0.0f),
    real("controller.model.N_r", [](FcConfig& c) { return slot_of(c.controller.model.N_r); }, -1.0e5f, 0.0f),
    // The app's limits and timeouts (fc_config.hpp says what each does). A zero turns a check off
    // where FcConfig says so, and only there.
    real("fc.envelope.max_abs_position_m", [](FcConfig& c) { return slot_of(c.envelope.max_abs_position_m); }, 1.0f,
         1.0e5f),
    real("fc.envelope.max_speed_m_s", [](FcConfig& c) { return slot_of(c.envelope.max_speed_m_s); }, 0.01f, 100.0f),
    real("fc.envelope.max_accel_m_s2", [](FcConfig& c) { return slot_of(c.envelope.max_accel_m_s2); }, 0.01f, 100.0f),
    integer("fc.nav_timeout_us", [](FcConfig& c) { return slot_of(c.nav_timeout_us); }, 1000, 10000000),
    integer("fc.setpoint_timeout_us", [](FcConfig& c) { return slot_of(c.setpoint_timeout_us); }, 1000, kMinute_us),
    integer("fc.setpoint_loss.surface_after_us", [](FcConfig& c) { return slot_of(c.setpoint_loss.surface_after_us); },
            0, 60ll * kMinute_us),
    real("fc.setpoint_loss.surface_zeta_m", [](FcConfig& c) { return slot_of(c.setpoint_loss.surface_zeta_m); },
         -1.0e4f, 1.0e4f),
    real("fc.setpoint_loss.below_surface_m", [](FcConfig& c) { return slot_of(c.setpoint_loss.below_surface_m); }, 0.0f,
         100.0f),
    real("fc.setpoint_loss.ascent_speed_m_s", [](FcConfig& c) { return slot_of(c.setpoint_loss.ascent_speed_m_s); },
         0.01f, 5.0f),
    integer("fc.escs.status_timeout_us", [](FcConfig& c) { return slot_of(c.escs.status_timeout_us); }, 0, 10000000),
    integer("fc.escs.max_new_errors", [](FcConfig& c) { return slot_of(c.escs.max_new_errors); }, 0, 1000000),
    integer("fc.escs.error_window_us", [](FcConfig& c) { return slot_of(c.escs.error_window_us); }, 0, kMinute_us),
    real("fc.escs.speed_tolerance", [](FcConfig& c) { return slot_of(c.escs.speed_tolerance); }, 0.01f, 10.0f),
    integer("fc.escs.speed_fault_us", [](FcConfig& c) { return slot_of(c.escs.speed_fault_us); }, 0, 10000000),
    integer("fc.peer_offline_timeout_us", [](FcConfig& c) { return slot_of(c.peer_offline_timeout_us); }, 0,
            kMinute_us),
    integer("fc.nodes.navigation", [](FcConfig& c) { return slot_of(c.nodes.navigation); }, 1, 127),
    integer("fc.nodes.escs", [](FcConfig& c) { return slot_of(c.nodes.escs); }, 1, 127),
    integer("fc.nodes.commander1", [](FcConfig& c) { return slot_of(c.nodes.commanders[0]); }, 0, 127),
    integer("fc.nodes.commander2", [](FcConfig& c) { return slot_of(c.nodes.commanders[1]); }, 0, 127),
    integer("fc.nodes.commander3", [](FcConfig& c) { return slot_of(c.nodes.commanders[2]); }, 0, 127),
    integer("fc.nodes.commander4", [](FcConfig& c) { return slot_of(c.nodes.commanders[3]); }, 0, 127),
};
constexpr size_t kCount = sizeof kParams / sizeof kParams[0];

// Reading goes through the same slot as writing; the slot is only read here.
FcParamSlot slot_to_read(const FcParam& p, const FcConfig& cfg) { return p.slot(const_cast<FcConfig&>(cfg)); }

}  // namespace

const char* fc_param_error_name(FcParamError e) {
  switch (e) {
    case FcParamError::kNone: return "none";
    case FcParamError::kWrongType: return "wrong-type";
    case FcParamError::kNotFinite: return "not-finite";
    case FcParamError::kOutOfRange: return "out-of-range";
  }
  return "?";
}

size_t fc_param_count() { return kCount; }

const FcParam* fc_param_at(size_t index) { return index < kCount ? &kParams[index] : nullptr; }

const FcParam* find_fc_param(const char* name, size_t len) {
  for (const FcParam& p : kParams)
    if (std::strlen(p.name) == len && std::memcmp(p.name, name, len) == 0) return &p;
  return nullptr;
}

ParamValue read_fc_param(const FcParam& p, const FcConfig& cfg) {
  const FcParamSlot s = slot_to_read(p, cfg);
  ParamValue v;
  if (s.real) {
    v.tag = ParamValue::Tag::kReal;
    v.real_value = *s.real;
  } else {
    v.tag = ParamValue::Tag::kInteger;
    v.integer_value = s.u32 ? int64_t(*s.u32) : int64_t(*s.u8);
  }
  return v;
}

namespace {
// A bound in the parameter's own type.
ParamNumericValue bound(FcParamType type, float real, int64_t integer) {
  ParamNumericValue v;
  if (type == FcParamType::kReal) {
    v.tag = ParamNumericValue::Tag::kReal;
    v.real_value = real;
  } else {
    v.tag = ParamNumericValue::Tag::kInteger;
    v.integer_value = integer;
  }
  return v;
}
}  // namespace

ParamNumericValue fc_param_min(const FcParam& p) { return bound(p.type, p.real_min, p.integer_min); }
ParamNumericValue fc_param_max(const FcParam& p) { return bound(p.type, p.real_max, p.integer_max); }

FcParamError write_fc_param(const FcParam& p, const ParamValue& v, FcConfig& cfg) {
  const FcParamSlot s = p.slot(cfg);
  if (p.type == FcParamType::kReal) {
    float x;
    if (v.tag == ParamValue::Tag::kReal) x = v.real_value;
    else if (v.tag == ParamValue::Tag::kInteger) x = static_cast<float>(v.integer_value);  // a tool may send 2 for 2.0
    else return FcParamError::kWrongType;
    if (!std::isfinite(x)) return FcParamError::kNotFinite;
    if (!(x >= p.real_min && x <= p.real_max)) return FcParamError::kOutOfRange;
    *s.real = x;
    return FcParamError::kNone;
  }
  // A real for an integer is refused rather than rounded: 0.5 s typed into a µs timeout is a
  // mistake to tell, not to guess at.
  if (v.tag != ParamValue::Tag::kInteger) return FcParamError::kWrongType;
  if (v.integer_value < p.integer_min || v.integer_value > p.integer_max) return FcParamError::kOutOfRange;
  if (s.u32) *s.u32 = static_cast<uint32_t>(v.integer_value);
  else *s.u8 = static_cast<uint8_t>(v.integer_value);
  return FcParamError::kNone;
}

}  // namespace quv::fw
