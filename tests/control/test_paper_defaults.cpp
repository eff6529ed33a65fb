// The shipped defaults (tools/params/defaults.json, compiled in through quv/params/defaults.hpp)
// are what the docs say they are: the paper's Table 2 vehicle for the plant and the controller's
// model, the T200 set derived from its published figures, and the gains of docs/control.md.
#include <gtest/gtest.h>

#include <cmath>

#include "quv/control/paper_defaults.hpp"

namespace {

void expect_same_vehicle(const quv::VehicleParams<double>& a, const quv::VehicleParams<double>& b) {
  const double* x = &a.m;
  const double* y = &b.m;
  for (int i = 0; i < 19; ++i) EXPECT_EQ(x[i], y[i]) << "field " << i;
  static_assert(sizeof(quv::VehicleParams<double>) == 19 * sizeof(double));
}

TEST(PaperDefaults, PlantAndModelAreTable2) {
  expect_same_vehicle(quv::default_plant(), quv::paper_vehicle());
  expect_same_vehicle(quv::default_controller_config().model, quv::paper_vehicle());
}

TEST(PaperDefaults, ThrustersAreTheT200Derivation) {
  const quv::ThrusterParams<double> d = quv::default_thrusters(), t = quv::t200_thrusters();
  EXPECT_DOUBLE_EQ(d.C_T_fwd, t.C_T_fwd);
  EXPECT_DOUBLE_EQ(d.C_T_rev, t.C_T_rev);
  EXPECT_DOUBLE_EQ(d.C_Q, t.C_Q);
  EXPECT_EQ(d.b, t.b);
  EXPECT_DOUBLE_EQ(d.omega_max, t.omega_max);
  EXPECT_EQ(d.tau_m, t.tau_m);
  EXPECT_EQ(d.raw_max, t.raw_max);
}

// docs/control.md: k = (4, 3, 3.5), |alpha_w| <= 2.75 m/s, a/b = 9/7, beta 10 (30 for roll), h 3,
// boundary 0.1, tau 0.05 s, |U1| <= 250 N, BSC c = 5 (25 for roll); the attitude limit 1.5 rad and
// the tilt limit 1.4 rad.
TEST(PaperDefaults, GainsAndLimitsAreTheDocumentedOnes) {
  const quv::ControllerConfig<double> c = quv::default_controller_config();
  EXPECT_EQ(c.outer.k1, 4.0);
  EXPECT_EQ(c.outer.k2, 3.0);
  EXPECT_EQ(c.outer.k3, 3.5);
  EXPECT_EQ(c.outer.max_travel_speed, 2.75);
  EXPECT_EQ(c.filter_tau_s, 0.05);
  EXPECT_EQ(c.output_limit.U1, 250.0);
  EXPECT_TRUE(std::isinf(c.output_limit.U2) && std::isinf(c.output_limit.U3));
  EXPECT_EQ(c.max_attitude, 1.5);
  EXPECT_EQ(c.reference.max_tilt, 1.4);
  // The paper's outer law by default; the flatness law's gains those of docs/outer_law.md.
  EXPECT_EQ(c.outer_law, quv::OuterLawKind::Paper);
  EXPECT_EQ(c.flatness.k_pos, 0.08);
  EXPECT_EQ(c.flatness.k_vel, 0.5);
  EXPECT_EQ(c.flatness.observer_rate, 1.5);
  EXPECT_EQ(c.flatness.max_current, 1.0);
  EXPECT_EQ(c.flatness.max_current_rate, 0.03);
  EXPECT_EQ(c.flatness.max_offset, 0.15);
  EXPECT_EQ(c.flatness.max_tilt, 1.1);
  EXPECT_EQ(c.flatness.error_tau, 0.3);
  EXPECT_EQ(c.flatness.max_axis_correction, 0.3);
  const double beta[3] = {10.0, 30.0, 10.0}, bsc[3] = {5.0, 25.0, 5.0};  // w, p, q
  for (int i = 0; i < 3; ++i) {
    const auto& g = quv::default_nitsmc_gains().ch[i];
    EXPECT_EQ(g.a, 9.0);
    EXPECT_EQ(g.b, 7.0);
    EXPECT_EQ(g.beta, beta[i]) << i;
    EXPECT_EQ(g.h, 3.0);
    EXPECT_EQ(g.boundary, 0.1);
    EXPECT_EQ(quv::default_bsc_gains().c[i], bsc[i]) << i;
  }
  EXPECT_EQ(quv::kDefaultThrustLimit_N, 250.0);
}

}  // namespace
