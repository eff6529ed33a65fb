// The parameter table (fc_params.hpp): every name fits a set request the flight controller's
// receiver takes, every default is within its bounds, each parameter reads and writes its own
// field and no other, and a value of the wrong type, not finite or out of range leaves the
// configuration as it was. The expected defaults are tools/params/defaults.json's and
// fc_config.hpp's, copied here by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "quv/dronecan/config.hpp"
#include "quv/dronecan/services/param_get_set.hpp"
#include "quv/fw/fc_params.hpp"

namespace quv::fw {
namespace {

using dronecan::ParamValue;

const FcParam& param(const char* name) {
  const FcParam* p = find_fc_param(name, std::strlen(name));
  if (!p) throw std::runtime_error(std::string("no parameter ") + name);
  return *p;
}

ParamValue real_value(float x) {
  ParamValue v;
  v.tag = ParamValue::Tag::kReal;
  v.real_value = x;
  return v;
}
ParamValue integer_value(int64_t x) {
  ParamValue v;
  v.tag = ParamValue::Tag::kInteger;
  v.integer_value = x;
  return v;
}

// Every parameter's value, as a tool would list them: what "the configuration is unchanged" means.
std::vector<ParamValue> all_values(const FcConfig& c) {
  std::vector<ParamValue> v;
  for (size_t i = 0; i < fc_param_count(); ++i) v.push_back(read_fc_param(*fc_param_at(i), c));
  return v;
}
bool same(const ParamValue& a, const ParamValue& b) {
  if (a.tag != b.tag) return false;
  return a.tag == ParamValue::Tag::kReal ? std::memcmp(&a.real_value, &b.real_value, sizeof(float)) == 0
                                         : a.integer_value == b.integer_value;
}
double as_double(const ParamValue& v) {
  return v.tag == ParamValue::Tag::kReal ? double(v.real_value) : double(v.integer_value);
}

TEST(FcParams, NamesAreUniqueAndFitTheFlightControllersReceiver) {
  std::set<std::string> names;
  ASSERT_GT(fc_param_count(), 40u);
  for (size_t i = 0; i < fc_param_count(); ++i) {
    const FcParam& p = *fc_param_at(i);
    EXPECT_TRUE(names.insert(p.name).second) << "twice: " << p.name;
    EXPECT_LE(std::strlen(p.name), kMaxFcParamNameLen) << p.name;
    // The longest request for it: a set with an int64 value. The codec says how long it is.
    dronecan::ParamGetSetRequest q;
    q.value = integer_value(INT64_MAX);
    q.name_len = uint8_t(std::strlen(p.name));
    std::memcpy(q.name, p.name, q.name_len);
    uint8_t buf[dronecan::ParamGetSetRequest::kMaxPayloadLen];
    size_t len = 0;
    ASSERT_TRUE(dronecan::encode(q, buf, sizeof buf, len));
    EXPECT_LE(len, dronecan::kMaxPayloadBytes) << p.name;
  }
  EXPECT_EQ(fc_param_at(fc_param_count()), nullptr);
  EXPECT_EQ(fc_param_at(8191), nullptr);
}

TEST(FcParams, FoundByTheirExactNameOnly) {
  EXPECT_NE(find_fc_param("controller.outer.k1", 19), nullptr);
  EXPECT_EQ(find_fc_param("controller.outer.k", 18), nullptr) << "a prefix";
  EXPECT_EQ(find_fc_param("controller.outer.k1x", 20), nullptr);
  EXPECT_EQ(find_fc_param("CONTROLLER.OUTER.K1", 19), nullptr) << "names are case-sensitive, as DroneCAN's";
  EXPECT_EQ(find_fc_param("", 0), nullptr);
  EXPECT_EQ(find_fc_param("controller.outer.k1", 10), nullptr) << "the length counts, not a terminator";
}

TEST(FcParams, DefaultsAreTheBuildsAndWithinTheirBounds) {
  const FcConfig c = default_fc_config();
  struct Expected {
    const char* name;
    double value;
  };
  // tools/params/defaults.json and fc_config.hpp.
  const Expected expected[] = {
      {"controller.outer.k1", 4.0},           {"controller.outer.k2", 3.0},
      {"controller.outer.k3", 3.5},           {"controller.outer.max_travel_speed_m_s", 2.75},
      {"controller.nitsmc.w.beta", 10.0},     {"controller.nitsmc.p.beta", 30.0},
      {"controller.nitsmc.q.beta", 10.0},     {"controller.nitsmc.p.h", 3.0},
      {"controller.nitsmc.q.boundary", 0.1f}, {"controller.filter_tau_s", 0.05f},
      {"controller.max_attitude_rad", 1.5},   {"controller.max_tilt_rad", 1.4f},
      {"controller.output_limit.U1_N", 250.0}, {"controller.model.m", 30.48f},
      {"controller.model.W", 299.0088f},      {"controller.model.K_p", -19.54f},
      {"controller.model.Z_wdot", -35.5},     {"fc.nav_timeout_us", 100000},
      {"fc.setpoint_timeout_us", 500000},     {"fc.setpoint_loss.surface_after_us", 30000000},
      {"fc.escs.status_timeout_us", 500000},  {"fc.escs.max_new_errors", 10},
      {"fc.peer_offline_timeout_us", 3000000}, {"fc.nodes.navigation", 20},
      {"fc.nodes.escs", 20},                  {"fc.nodes.commander1", 100},
      {"fc.nodes.commander2", 0},             {"fc.envelope.max_speed_m_s", 2.75},
      {"controller.outer_law", 0},
  };
  for (const Expected& e : expected) EXPECT_EQ(as_double(read_fc_param(param(e.name), c)), e.value) << e.name;
  for (size_t i = 0; i < fc_param_count(); ++i) {
    const FcParam& p = *fc_param_at(i);
    const ParamValue v = read_fc_param(p, c);
    if (p.type == FcParamType::kReal) {
      EXPECT_EQ(v.tag, ParamValue::Tag::kReal) << p.name;
      EXPECT_LT(p.real_min, p.real_max) << p.name;
      EXPECT_GE(v.real_value, p.real_min) << p.name;
      EXPECT_LE(v.real_value, p.real_max) << p.name;
    } else {
      EXPECT_EQ(v.tag, ParamValue::Tag::kInteger) << p.name;
      EXPECT_LT(p.integer_min, p.integer_max) << p.name;
      EXPECT_GE(v.integer_value, p.integer_min) << p.name;
      EXPECT_LE(v.integer_value, p.integer_max) << p.name;
    }
  }
}

// Each parameter set to both of its bounds in turn: it reads back exactly, and no other parameter
// moved (two names on one field, or one name on the wrong field, fail here).
TEST(FcParams, EachWritesItsOwnFieldAndNoOther) {
  for (size_t i = 0; i < fc_param_count(); ++i) {
    const FcParam& p = *fc_param_at(i);
    for (int end = 0; end < 2; ++end) {
      FcConfig c = default_fc_config();
      const std::vector<ParamValue> before = all_values(c);
      const ParamValue v = p.type == FcParamType::kReal ? real_value(end ? p.real_max : p.real_min)
                                                        : integer_value(end ? p.integer_max : p.integer_min);
      ASSERT_EQ(write_fc_param(p, v, c), FcParamError::kNone) << p.name;
      const std::vector<ParamValue> after = all_values(c);
      for (size_t j = 0; j < after.size(); ++j) {
        if (j == i) {
          EXPECT_TRUE(same(after[j], v)) << p.name << " reads back what was written";
        } else {
          EXPECT_TRUE(same(after[j], before[j])) << "writing " << p.name << " moved " << fc_param_at(j)->name;
        }
      }
    }
  }
}

TEST(FcParams, LandInTheFieldsTheirNamesSay) {
  FcConfig c = default_fc_config();
  ASSERT_EQ(write_fc_param(param("controller.nitsmc.q.beta"), real_value(12.5f), c), FcParamError::kNone);
  EXPECT_EQ(c.gains.ch[2].beta, 12.5f) << "w, p, q are channels 0, 1, 2";
  ASSERT_EQ(write_fc_param(param("controller.nitsmc.w.h"), real_value(7.0f), c), FcParamError::kNone);
  EXPECT_EQ(c.gains.ch[0].h, 7.0f);
  ASSERT_EQ(write_fc_param(param("controller.max_tilt_rad"), real_value(1.2f), c), FcParamError::kNone);
  EXPECT_EQ(c.controller.reference.max_tilt, 1.2f);
  ASSERT_EQ(write_fc_param(param("fc.nodes.commander2"), integer_value(101), c), FcParamError::kNone);
  EXPECT_EQ(c.nodes.commanders[1], 101);
  EXPECT_TRUE(c.nodes.is_commander(101));
  ASSERT_EQ(write_fc_param(param("fc.setpoint_loss.surface_after_us"), integer_value(3600000000ll), c),
            FcParamError::kNone);
  EXPECT_EQ(c.setpoint_loss.surface_after_us, 3600000000u) << "an hour fits the uint32 field";
  ASSERT_EQ(write_fc_param(param("controller.output_limit.U1_N"), real_value(120.0f), c), FcParamError::kNone);
  EXPECT_EQ(c.controller.output_limit.U1, 120.0f);
}

// The outer law by number: OuterLawKind's values, the paper's first; no other number, and no real.
TEST(FcParams, OuterLawIsAnIntegerNamingALaw) {
  FcConfig c = default_fc_config();
  const FcParam& p = param("controller.outer_law");
  EXPECT_EQ(p.type, FcParamType::kInteger);
  EXPECT_EQ(c.controller.outer_law, OuterLawKind::Paper);
  ASSERT_EQ(write_fc_param(p, integer_value(1), c), FcParamError::kNone);
  EXPECT_EQ(c.controller.outer_law, OuterLawKind::Flatness);
  EXPECT_EQ(read_fc_param(p, c).integer_value, 1);
  EXPECT_EQ(fc_param_max(p).integer_value, int64_t(sizeof kOuterLaws / sizeof kOuterLaws[0]) - 1);
  EXPECT_EQ(write_fc_param(p, integer_value(2), c), FcParamError::kOutOfRange);
  EXPECT_EQ(write_fc_param(p, integer_value(-1), c), FcParamError::kOutOfRange);
  EXPECT_EQ(write_fc_param(p, real_value(0.0f), c), FcParamError::kWrongType);
  EXPECT_EQ(c.controller.outer_law, OuterLawKind::Flatness) << "a refused value changes nothing";
  ASSERT_EQ(write_fc_param(p, integer_value(0), c), FcParamError::kNone);
  EXPECT_EQ(c.controller.outer_law, OuterLawKind::Paper);
}

TEST(FcParams, AnIntegerIsTakenForARealNotTheOtherWayRound) {
  FcConfig c = default_fc_config();
  EXPECT_EQ(write_fc_param(param("controller.outer.k1"), integer_value(2), c), FcParamError::kNone);
  EXPECT_EQ(c.controller.outer.k1, 2.0f);
  EXPECT_EQ(write_fc_param(param("fc.nav_timeout_us"), real_value(200000.0f), c), FcParamError::kWrongType);
  EXPECT_EQ(c.nav_timeout_us, 100000u);
}

TEST(FcParams, BadValuesLeaveTheConfigurationAsItWas) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  ParamValue empty, boolean, text;
  boolean.tag = ParamValue::Tag::kBoolean;
  boolean.boolean_value = 1;
  text.tag = ParamValue::Tag::kString;
  text.string_len = 1;
  text.string_value[0] = '4';
  struct Case {
    const char* name;
    ParamValue value;
    FcParamError error;
  };
  const Case cases[] = {
      {"controller.outer.k1", real_value(nan), FcParamError::kNotFinite},
      {"controller.outer.k1", real_value(inf), FcParamError::kNotFinite},
      {"controller.outer.k1", real_value(-inf), FcParamError::kNotFinite},
      {"controller.outer.k1", real_value(0.0f), FcParamError::kOutOfRange},
      {"controller.outer.k1", real_value(-4.0f), FcParamError::kOutOfRange},
      {"controller.outer.k1", real_value(100.001f), FcParamError::kOutOfRange},
      {"controller.outer.k1", integer_value(INT64_MAX), FcParamError::kOutOfRange},
      {"controller.outer.k1", empty, FcParamError::kWrongType},
      {"controller.outer.k1", boolean, FcParamError::kWrongType},
      {"controller.outer.k1", text, FcParamError::kWrongType},
      {"controller.model.K_p", real_value(19.54f), FcParamError::kOutOfRange},  // damping that feeds energy in
      {"controller.model.m", real_value(0.0f), FcParamError::kOutOfRange},
      {"fc.nav_timeout_us", integer_value(0), FcParamError::kOutOfRange},  // would make every state stale
      {"fc.nav_timeout_us", integer_value(-1), FcParamError::kOutOfRange},
      {"fc.nodes.navigation", integer_value(0), FcParamError::kOutOfRange},
      {"fc.nodes.navigation", integer_value(128), FcParamError::kOutOfRange},
      {"fc.nodes.navigation", integer_value(256 + 20), FcParamError::kOutOfRange},  // not truncated to 20
      {"fc.nodes.commander1", integer_value(-1), FcParamError::kOutOfRange},
      {"fc.setpoint_loss.surface_after_us", integer_value(int64_t(1) << 32), FcParamError::kOutOfRange},
      {"fc.escs.max_new_errors", boolean, FcParamError::kWrongType},
  };
  for (const Case& k : cases) {
    FcConfig c = default_fc_config();
    const std::vector<ParamValue> before = all_values(c);
    EXPECT_EQ(write_fc_param(param(k.name), k.value, c), k.error) << k.name;
    const std::vector<ParamValue> after = all_values(c);
    for (size_t j = 0; j < after.size(); ++j) EXPECT_TRUE(same(after[j], before[j])) << k.name;
  }
  EXPECT_STREQ(fc_param_error_name(FcParamError::kOutOfRange), "out-of-range");
  EXPECT_STREQ(fc_param_error_name(FcParamError::kWrongType), "wrong-type");
  EXPECT_STREQ(fc_param_error_name(FcParamError::kNotFinite), "not-finite");
  EXPECT_STREQ(fc_param_error_name(FcParamError::kNone), "none");
}

TEST(FcParams, BoundsAreReportedInTheParametersType) {
  const dronecan::ParamNumericValue lo = fc_param_min(param("controller.outer.k2"));
  const dronecan::ParamNumericValue hi = fc_param_max(param("controller.outer.k2"));
  EXPECT_EQ(lo.tag, dronecan::ParamNumericValue::Tag::kReal);
  EXPECT_EQ(lo.real_value, 0.01f);
  EXPECT_EQ(hi.real_value, 100.0f);
  const dronecan::ParamNumericValue nlo = fc_param_min(param("fc.nodes.escs"));
  const dronecan::ParamNumericValue nhi = fc_param_max(param("fc.nodes.escs"));
  EXPECT_EQ(nlo.tag, dronecan::ParamNumericValue::Tag::kInteger);
  EXPECT_EQ(nlo.integer_value, 1);
  EXPECT_EQ(nhi.integer_value, 127);
}

}  // namespace
}  // namespace quv::fw
