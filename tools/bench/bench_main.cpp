// quv-bench: how long one control step, one plant step, one step of quv-sim run's loop, one
// trajectory.csv row and a whole scenario run take on the host.
//
//   build/host/bin/quv-bench [--benchmark_filter=...]   (any Google Benchmark flag)
//
// The controller benchmarks replay a logged helix closed loop (state and reference change every
// iteration, in the order the real loop sees them), so branch and cache behaviour are realistic.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "quv/control/backstepping.hpp"
#include "quv/control/controller.hpp"
#include "quv/control/nitsmc.hpp"
#include "quv/control/paper_defaults.hpp"
#include "quv/sim/plant.hpp"
#include "quv/sim/actuated_plant.hpp"
#include "quv/sim/rk4.hpp"
#include "quv/sim/run_output.hpp"
#include "quv/sim/simulation.hpp"

namespace {

using namespace quv;
using namespace quv::sim;

constexpr double kControlDt_s = 0.01;  // 100 Hz
constexpr double kPlantDt_s = 0.001;

// A helix closed loop, 60 s at 100 Hz: 6001 (state, reference, U) triples.
const RunResult& helix_log() {
  static const RunResult log = [] {
    RunConfig cfg;
    cfg.scenario = ScenarioKind::Helix;
    cfg.duration_s = 60.0;
    return run_closed_loop(cfg, SimParams{});
  }();
  return log;
}

template <class T> NavState<T> cast_nav(const NavState<double>& n) {
  return {T(n.xi), T(n.eta), T(n.zeta), T(n.phi), T(n.theta), T(n.u), T(n.v), T(n.w), T(n.p), T(n.q)};
}
template <class T> TrajectoryPoint<T> cast_ref(const TrajectoryPoint<double>& r) {
  TrajectoryPoint<T> o{};
  for (int i = 0; i < 3; ++i) {
    o.pos[i] = T(r.pos[i]);
    o.vel[i] = T(r.vel[i]);
    o.acc[i] = T(r.acc[i]);
  }
  return o;
}

template <class T> struct Replay {
  std::vector<NavState<T>> nav;
  std::vector<TrajectoryPoint<T>> ref;
  Replay() {
    for (const Sample& s : helix_log().samples) {
      nav.push_back(cast_nav<T>(s.nav));
      ref.push_back(cast_ref<T>(s.ref));
    }
  }
};

template <class T, class Controller> void run_controller(benchmark::State& state, Controller& ctl) {
  static const Replay<T> replay;
  const size_t n = replay.nav.size();
  size_t i = 0;
  for (auto _ : state) {
    ControlOutput<T> out = ctl.step(replay.nav[i], replay.ref[i], T(kControlDt_s));
    benchmark::DoNotOptimize(out);
    if (++i == n) {
      i = 0;
      ctl.reset();  // the log starts again at t = 0
    }
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ControlStep_Nitsmc_double(benchmark::State& state) {
  TrackingController<double, NitsmcInnerLoop<double>> ctl(default_controller_config(), default_nitsmc_gains());
  run_controller<double>(state, ctl);
}
BENCHMARK(BM_ControlStep_Nitsmc_double);

void BM_ControlStep_Nitsmc_float(benchmark::State& state) {
  TrackingController<float, NitsmcInnerLoop<float>> ctl(default_controller_config().cast<float>(),
                                                       default_nitsmc_gains().cast<float>());
  run_controller<float>(state, ctl);
}
BENCHMARK(BM_ControlStep_Nitsmc_float);

void BM_ControlStep_Bsc_double(benchmark::State& state) {
  TrackingController<double, BacksteppingInnerLoop<double>> ctl(default_controller_config(), default_bsc_gains());
  run_controller<double>(state, ctl);
}
BENCHMARK(BM_ControlStep_Bsc_double);

// One RK4 step (four Plant::derivative calls) at dt = 1 ms. Every 1000 steps the state and the held
// wrench are reloaded from the helix log so the state never decays towards denormals.
void BM_PlantRk4Step(benchmark::State& state) {
  const std::vector<Sample>& log = helix_log().samples;
  const Plant plant(paper_vehicle(), /*hold_yaw=*/true);
  size_t k = 0;
  Vec12 x = PlantState::from_nav(log[k].nav).x;
  Vec6 tau = wrench_to_tau(log[k].U);
  int steps = 0;
  for (auto _ : state) {
    x = rk4_step([&](const Vec12& y) { return plant.derivative(y, tau); }, x, kPlantDt_s);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
    if (++steps == 1000) {
      steps = 0;
      k = (k + 1) % log.size();
      x = PlantState::from_nav(log[k].nav).x;
      tau = wrench_to_tau(log[k].U);
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantRk4Step);

// One step of quv-sim run's loop as the helix flies it at dt 0.01 s: the reference, one NITSMC
// step on the true state, the ideal actuators' clip and one RK4 step of the plant. The loop is
// closed, so the states are the real ones; it starts again from t = 0 after 800 s.
void BM_PlantAndControlStep(benchmark::State& state) {
  const SimParams params;
  const Plant plant(params.plant, /*hold_yaw=*/true);
  const NavState<double> x0 = initial_state(ScenarioKind::Helix);
  TrackingController<double, NitsmcInnerLoop<double>> ctl(params.controller, params.nitsmc);
  std::optional<ActuatedPlant> vehicle;  // holds the plant by reference: started again by emplace
  vehicle.emplace(plant, ActuatorKind::Ideal, params.actuator_limit, params.thrusters, x0, 0.0);
  constexpr double kDt_s = 0.01;
  long k = 0;
  for (auto _ : state) {
    const ControlOutput<double> out =
        ctl.step(vehicle->nav(), desired_trajectory(ScenarioKind::Helix, k * kDt_s), kDt_s);
    ctl.report_saturation(vehicle->command_wrench(out.U));
    vehicle->step(kDt_s);
    benchmark::DoNotOptimize(out);
    if (++k == 80000) {
      k = 0;
      ctl.reset();
      vehicle.emplace(plant, ActuatorKind::Ideal, params.actuator_limit, params.thrusters, x0, 0.0);
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantAndControlStep);

// One row of trajectory.csv into memory, with the writer quv-sim uses (shortest round-trip text,
// std::to_chars), over the rows of a real helix run.
void BM_TrajectoryCsvRow(benchmark::State& state) {
  const std::vector<Sample>& log = helix_log().samples;
  char row[kMaxTrajectoryRowChars];
  size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const char* end = put_trajectory_row(row, log[i]);
    bytes += static_cast<size_t>(end - row);
    benchmark::DoNotOptimize(row);
    if (++i == log.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_TrajectoryCsvRow);

// The same row as quv-sim wrote it before (snprintf, %.6f and %.9g: not round-trip), for the
// comparison in the README.
void BM_TrajectoryCsvRow_printf(benchmark::State& state) {
  const std::vector<Sample>& log = helix_log().samples;
  char row[512];
  size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const Sample& s = log[i];
    const NavState<double>& n = s.nav;
    const int len = std::snprintf(
        row, sizeof row,
        "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u\n",
        s.t_s, n.xi, n.eta, n.zeta, n.phi, n.theta, n.u, n.v, n.w, n.p, n.q, s.ref.pos[0], s.ref.pos[1],
        s.ref.pos[2], s.phi_d, s.theta_d, s.w_d, s.U.U1, s.U.U2, s.U.U3, s.flags);
    bytes += static_cast<size_t>(len);
    benchmark::DoNotOptimize(row);
    if (++i == log.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
}
BENCHMARK(BM_TrajectoryCsvRow_printf);

// The whole trajectory.csv of the 800 s helix at dt 0.01 s (80,001 rows) written to a file in the
// temporary directory (into the page cache: the disk's own speed is not measured).
void BM_WriteTrajectoryCsv800s(benchmark::State& state) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Helix;
  cfg.duration_s = 800.0;
  cfg.dt_s = 0.01;
  static const RunResult run = run_closed_loop(cfg, SimParams{});
  const std::string path = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") + "/quv-bench-trajectory.csv";
  for (auto _ : state) {
    if (const std::string err = write_trajectory_csv(path, run); !err.empty()) {
      state.SkipWithError(err.c_str());
      break;
    }
  }
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(run.samples.size()));
}
BENCHMARK(BM_WriteTrajectoryCsv800s)->Iterations(5)->Unit(benchmark::kMillisecond);

// A whole 800 s helix run with the default SimParams, NITSMC, control at 100 Hz.
void BM_HelixRun800s(benchmark::State& state, double dt_s) {
  RunConfig cfg;
  cfg.scenario = ScenarioKind::Helix;
  cfg.controller = ControllerKind::Nitsmc;
  cfg.duration_s = 800.0;
  cfg.dt_s = dt_s;
  cfg.control_hz = 100.0;
  if (const std::string why = validate(cfg); !why.empty()) {
    state.SkipWithError(why.c_str());
    return;
  }
  const SimParams params;
  for (auto _ : state) {
    RunResult r = run_closed_loop(cfg, params);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK_CAPTURE(BM_HelixRun800s, dt_0_01s, 0.01)->Iterations(5)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HelixRun800s, dt_0_001s, 0.001)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
