// quv-fixed-replay: flies each paper scenario closed loop with the double law, then steps the double
// law and the law in Q15.16 (the fixed format quv-sim --scalar fixed flies), Q10.21 and float on the
// recorded states side by side. Prints the largest magnitudes the double law's quantities reach
// (docs/fixed_point.md's range table) and, per scalar, how far its U is from the double U (issue
// 7's per-step accuracy), and how many steps it rejected, saturated in, or had its reference bounded.
//
//   build/host/bin/quv-fixed-replay            (about 2 s)
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/scalar_bridge.hpp"
#include "quv/sim/simulation.hpp"

namespace {

using namespace quv;

struct Peak {
  const char* name;
  double value = 0;
  void see(double v) { value = std::max(value, std::fabs(v)); }
};

// One scalar's law beside the double one over a recorded run, both through ScalarBridge (positions
// relative to the reference's, the reference bounded to the scalar's range: what quv-sim --scalar
// flies). Prints how far its U is from double's, in % of the largest |U| of the double law after
// 1 s (the start's transient is limited in both), and its saturated, bounded and rejected steps.
template <class S, template <class> class Loop>
void compare(const sim::RunResult& run, const sim::SimParams& sp, const typename Loop<double>::Gains& g,
             double dt_s, const char* label, const char* loop) {
  ScalarBridge<double, Loop> law_d(sp.controller, g);
  ScalarBridge<S, Loop> law_s(sp.controller, g);
  double worst[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, range[3] = {0, 0, 0};
  long n = 0, rejected = 0;
  for (const sim::Sample& smp : run.samples) {
    const ControlOutput<double> d = law_d.step(smp.nav, smp.ref, dt_s);
    const ControlOutput<double> q = law_s.step(smp.nav, smp.ref, dt_s);
    if (!q.ok()) ++rejected;
    if (smp.t_s < 1.0) continue;
    const double a[3] = {d.U.U1, d.U.U2, d.U.U3};
    const double b[3] = {q.U.U1, q.U.U2, q.U.U3};
    for (int i = 0; i < 3; ++i) {
      const double e = std::fabs(a[i] - b[i]);
      worst[i] = std::max(worst[i], e);
      sum2[i] += e * e;
      range[i] = std::max(range[i], std::fabs(a[i]));
    }
    ++n;
  }
  std::printf("  %-7s %-6s rejected %ld, saturated %u, bounded %u;", label, loop, rejected,
              law_s.saturated_steps(), law_s.bounded_steps());
  for (int i = 0; i < 3; ++i) {
    const double rms = n ? std::sqrt(sum2[i] / n) : 0.0;
    std::printf("  U%d max %.3g rms %.3g (%.3f %% / %.3f %% of %.3g)", i + 1, worst[i], rms,
                range[i] > 0 ? 100 * worst[i] / range[i] : 0.0, range[i] > 0 ? 100 * rms / range[i] : 0.0, range[i]);
  }
  std::printf("\n");
}

template <template <class> class Loop>
void compare_all(const sim::RunResult& run, const sim::SimParams& sp, const typename Loop<double>::Gains& g, double dt_s,
                 const char* loop) {
  compare<LawFixed, Loop>(run, sp, g, dt_s, "Q15.16", loop);
  compare<Fixed<21>, Loop>(run, sp, g, dt_s, "Q10.21", loop);
  compare<float, Loop>(run, sp, g, dt_s, "float", loop);
}

// The double law's quantities over a recorded run (NITSMC: it has the integrals).
void print_ranges(const sim::RunResult& run, const sim::SimParams& sp, double dt_s) {
  TrackingController<double, NitsmcInnerLoop<double>> law(sp.controller, sp.nitsmc);
  Peak pos{"position"}, ang{"phi, theta"}, vel{"u, v, w"}, rate{"p, q"}, rv{"ref velocity"}, ra{"ref acceleration"},
      rho2{"rho^2 = xi'^2 + zeta'^2"}, err{"body position error"}, aerr{"attitude error"}, aw{"alpha_w"},
      apq{"alpha_p, alpha_q"}, ad{"alpha_dot"}, e1{"e1 (NITSMC integral)"}, e1step{"e2 dt (one step of e1)"},
      e2{"e2"}, pqd{"p_d, q_d"}, u1{"U1 demand"}, u23{"U2, U3 demand"};
  double steady_sum2 = 0;  // e2 dt after 100 s: the size of e1's steps once the errors are small
  long steady_n = 0;
  for (const sim::Sample& s : run.samples) {
    const ControlOutput<double> o = law.step(s.nav, s.ref, dt_s);
    for (double v : {s.nav.xi, s.nav.eta, s.nav.zeta}) pos.see(v);
    for (double v : {s.nav.phi, s.nav.theta}) ang.see(v);
    for (double v : {s.nav.u, s.nav.v, s.nav.w}) vel.see(v);
    for (double v : {s.nav.p, s.nav.q}) rate.see(v);
    for (int i = 0; i < 3; ++i) {
      rv.see(s.ref.vel[i]);
      ra.see(s.ref.acc[i]);
      ad.see(o.alpha_dot[i]);
      e1.see(law.inner().integral(i));
    }
    rho2.see(s.ref.vel[0] * s.ref.vel[0] + s.ref.vel[2] * s.ref.vel[2]);
    for (double v : {o.error.xi_b, o.error.eta_b, o.error.zeta_b}) err.see(v);
    for (double v : {o.error.phi_e, o.error.theta_e}) aerr.see(v);
    aw.see(o.alpha.alpha_w);
    for (double v : {o.alpha.alpha_p, o.alpha.alpha_q}) apq.see(v);
    for (double v : {s.nav.w - o.alpha.alpha_w, s.nav.p - o.alpha.alpha_p, s.nav.q - o.alpha.alpha_q}) {
      e2.see(v);
      e1step.see(v * dt_s);
      if (s.t_s >= 100.0) {
        steady_sum2 += v * dt_s * v * dt_s;
        ++steady_n;
      }
    }
    for (double v : {o.desired.p_d, o.desired.q_d}) pqd.see(v);
    u1.see(o.U_demand.U1);
    for (double v : {o.U_demand.U2, o.U_demand.U3}) u23.see(v);
  }
  for (const Peak* p : {&pos, &ang, &vel, &rate, &rv, &ra, &rho2, &err, &aerr, &aw, &apq, &ad, &e1, &e1step, &e2, &pqd, &u1, &u23})
    std::printf("  %-28s %.4g\n", p->name, p->value);
  if (steady_n > 0) std::printf("  %-28s %.4g\n", "e2 dt, RMS after 100 s", std::sqrt(steady_sum2 / steady_n));
}

}  // namespace

int main() {
  const struct {
    sim::ScenarioKind kind;
    const char* name;
    double duration_s;
  } scenarios[] = {{sim::ScenarioKind::Helix, "helix", 800.0},
                   {sim::ScenarioKind::Aggressive, "aggressive", 800.0},
                   {sim::ScenarioKind::Depth, "depth", 20.0}};
  const sim::SimParams sp;
  for (const auto& sc : scenarios) {
    for (sim::ControllerKind kind : {sim::ControllerKind::Nitsmc, sim::ControllerKind::Bsc}) {
      sim::RunConfig rc;
      rc.scenario = sc.kind;
      rc.controller = kind;
      rc.duration_s = sc.duration_s;
      rc.dt_s = 0.01;
      const double dt_s = 1.0 / rc.control_hz;
      const sim::RunResult run = sim::run_closed_loop(rc, sp);
      std::printf("%s, %s (%zu control steps, double closed loop)\n", sc.name, sim::controller_name(kind), run.samples.size());
      if (kind == sim::ControllerKind::Nitsmc) {
        print_ranges(run, sp, dt_s);
        compare_all<NitsmcInnerLoop>(run, sp, sp.nitsmc, dt_s, "nitsmc");
      } else {
        compare_all<BacksteppingInnerLoop>(run, sp, sp.bsc, dt_s, "bsc");
      }
    }
  }
}
