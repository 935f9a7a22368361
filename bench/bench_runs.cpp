// Whole jobs (Google Benchmark): the plant per sampling period against MuJoCo's on the same job,
// the sweep's runs per second, and the LQR design of the spatial robot.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "underact/control/closed_loop.hpp"
#include "underact/design/sweep.hpp"
#include "underact/dynamics/mujoco_plant.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

std::string example(const std::string& file) {
  return std::string(UNDERACT_EXAMPLES_DIR) + "/" + file;
}

// The MuJoCo scenario (examples/acroboter_planar_mujoco.yaml: the planar ACROBOTER, robust LQR
// gains): one closed-loop run on its MuJoCo plant records the applied inputs. Both plant
// benchmarks replay them from the same state, period by period, on a plant of the scenario's
// plant model with the same integrator and step (RK4, 10 substeps of 1 ms per 10 ms period):
// MuJoCo's in its minimal coordinates, the library's in natural coordinates.
struct InputRecording {
  scenario::ControlScenario s;
  Eigen::VectorXd q0, v0;
  std::vector<Eigen::VectorXd> u;
};

const InputRecording& mujoco_recording() {
  static const InputRecording r = [] {
    InputRecording r{
        scenario::load_control_scenario(example("acroboter_planar_mujoco.yaml")), {}, {}, {}};
    auto ctrl = scenario::make_controller(r.s, r.s.task, r.s.gains, r.s.dt);
    const std::unique_ptr<Plant> plant =
        scenario::closed_loop_problem(r.s).make_plant(*r.s.plant_model);
    ctrl->initialise(r.s.t_start);
    plant->reset(ctrl->q_desired() + r.s.initial_offset, ctrl->v_desired(), r.s.t_start, true);
    r.q0 = plant->q();
    r.v0 = plant->v();
    run_closed_loop(*ctrl, *plant, r.s.task, r.s.dt, r.s.loop,
                    [&](const ClosedLoopSample& x) { r.u.push_back(x.u); });
    return r;
  }();
  return r;
}

void replay_inputs(benchmark::State& state, Plant& plant, const InputRecording& r) {
  std::vector<double> us;
  us.reserve(r.u.size() * 64);
  for (auto _ : state) {
    state.PauseTiming();
    plant.reset(r.q0, r.v0, r.s.t_start, false);
    state.ResumeTiming();
    for (size_t k = 0; k + 1 < r.u.size(); ++k) {
      const double t_next = r.s.t_start + static_cast<double>(k + 1) * r.s.dt;
      const auto t0 = std::chrono::steady_clock::now();
      const Status st = plant.advance_to(r.u[k], t_next);
      us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      if (st != Status::Ok) state.SkipWithError("the plant could not be integrated");
    }
  }
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
  state.counters["p999_us"] = us[us.size() * 999 / 1000];
  state.counters["worst_us"] = us.back();
  state.counters["steps"] = static_cast<double>(us.size());
}

void BM_PlantStepMujocoJobLibrary(benchmark::State& state) {
  if (!mujoco_available()) return state.SkipWithError("built without MuJoCo (libmujoco-dev)");
  const InputRecording& r = mujoco_recording();
  Simulator plant(*r.s.plant_model, r.s.plant);
  replay_inputs(state, plant, r);
}

void BM_PlantStepMujoco(benchmark::State& state) {
  if (!mujoco_available()) return state.SkipWithError("built without MuJoCo (libmujoco-dev)");
  const InputRecording& r = mujoco_recording();
  const std::unique_ptr<Plant> plant =
      scenario::closed_loop_problem(r.s).make_plant(*r.s.plant_model);
  replay_inputs(state, *plant, r);
}

// `underact sweep examples/acroboter_planar.yaml`'s runs (500 closed loops of 12 s, three
// parameters drawn, noise and delay) on all cores, without the report; runs per second.
void BM_SweepPlanar(benchmark::State& state) {
  static const scenario::ControlScenario s =
      scenario::load_control_scenario(example("acroboter_planar.yaml"));
  const Sweep sweep = scenario::sweep(s);
  const std::vector<SweepSample> samples = sample_sweep(s.sweep);
  for (auto _ : state) {
    const std::vector<SweepRun> runs = sweep.run(s.gains, samples);
    for (const SweepRun& run : runs)
      if (run.status != Status::Ok) state.SkipWithError("a sweep run failed");
  }
  state.counters["runs_per_s"] = benchmark::Counter(
      static_cast<double>(samples.size()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["runs"] = static_cast<double>(samples.size());
}

// The LQR design of the spatial ACROBOTER (examples/acroboter_spatial_section6.yaml: n = 19,
// 8 inputs, the scheduled gains' A and B), at its 10 ms and at 1 ms: along the whole task (the
// default: 1201 instants linearised, the recursion over every step), and about the start rest.
void spatial_design(benchmark::State& state, double dt, bool along_path = true) {
  static const scenario::ControlScenario s10 =
      scenario::load_control_scenario(example("acroboter_spatial_section6.yaml"));
  scenario::RunOptions o;
  o.dt = dt;
  scenario::ControlScenario s = dt == s10.dt ? s10 : scenario::with_options(s10, o);
  s.design.along_path = along_path;
  for (auto _ : state) {
    const Gains g = scenario::lqr_gains(s);
    benchmark::DoNotOptimize(g.K_P.data());
  }
}
void BM_SpatialLqrDesign(benchmark::State& state) {
  spatial_design(state, 0.01);
}
void BM_SpatialLqrDesign1ms(benchmark::State& state) {
  spatial_design(state, 0.001);
}
void BM_SpatialLqrDesignAtRest(benchmark::State& state) {
  spatial_design(state, 0.01, false);
}

}  // namespace

BENCHMARK(BM_PlantStepMujocoJobLibrary)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PlantStepMujoco)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SweepPlanar)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SpatialLqrDesign)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialLqrDesign1ms)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialLqrDesignAtRest)->Unit(benchmark::kMillisecond)->MinTime(1.0);
