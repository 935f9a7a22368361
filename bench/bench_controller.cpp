// Controller and plant timings on the Section 6 scenario (Google Benchmark).
// Each controller benchmark replays the measured states of one default closed-loop run, so
// every step solves the same problem as in the run; per-step wall times are collected and
// their median and worst reported as counters (microseconds), besides the pass time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "underact/control/closed_loop.hpp"
#include "underact/core/pivoted_lu.hpp"
#include "underact/io/scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

struct Recording {
  scenario::ControlScenario s;
  std::vector<Eigen::VectorXd> q, v, u;  // measured states at t_1 .. t_N and applied inputs
};

// `dt` > 0: at that period (`gains: lqr` designed again for it, at the scenario's decay rate).
// `kind`: the controller of the loop discretises so, unless it is the scenario's own: the loop
// whose states a controller replays is that controller's own (a BDF2 controller replaying the
// states of a backward-Euler loop starts each step from a history that loop did not have).
Recording record(const std::string& formulation, const std::string& file = "acroboter_planar.yaml",
                 double dt = 0.0, std::optional<DiscretisationKind> kind = std::nullopt) {
  Recording r{
      scenario::load_control_scenario(std::string(UNDERACT_EXAMPLES_DIR) + "/" + file), {}, {}, {}};
  if (!formulation.empty())  // else the scenario's own
    r.s.controller.formulation = parse_name<Formulation>(formulation, "formulation");
  if (kind && *kind != r.s.controller.discretisation.kind)
    r.s.controller.discretisation = Discretisation::of(*kind);  // as the replay sets it
  if (dt > 0.0) {
    scenario::RunOptions o;
    o.dt = dt;
    r.s = scenario::with_options(r.s, o);
  }
  auto ctrl = scenario::make_controller(r.s, r.s.task, r.s.gains, r.s.dt);
  ctrl->initialise(r.s.t_start);
  Simulator plant(*r.s.plant_model, r.s.plant);
  plant.reset(ctrl->q_desired() + r.s.initial_offset, ctrl->v_desired(), r.s.t_start, true);
  bool first = true;
  run_closed_loop(*ctrl, plant, r.s.task, r.s.dt, r.s.loop, [&](const ClosedLoopSample& x) {
    if (!first) {
      r.q.push_back(x.q);
      r.v.push_back(x.v);
    }
    r.u.push_back(x.u);
    first = false;
  });
  return r;
}

// One recording per loop, made on first use.
const Recording& recorded(const std::string& formulation, const std::string& file, double dt,
                          std::optional<DiscretisationKind> kind) {
  static std::map<std::string, Recording> cache;
  const std::string key = formulation + "|" + file + "|" + std::to_string(dt) + "|" +
                          (kind ? std::string(name_of(*kind)) : std::string("own"));
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, record(formulation, file, dt, kind)).first;
  return it->second;
}

const Recording& recording(const std::string& formulation,
                           DiscretisationKind kind = DiscretisationKind::BackwardEuler) {
  return recorded(formulation, "acroboter_planar.yaml", 0.0, kind);
}

void report(benchmark::State& state, std::vector<double>& us) {
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
  state.counters["p999_us"] = us[us.size() * 999 / 1000];
  state.counters["worst_us"] = us.back();
  state.counters["steps"] = static_cast<double>(us.size());
}

// Replays the recording's measured states through a controller of its scenario, `kind`
// discretising, with the Newton options given; per-step times and Newton counts as counters.
void replay(benchmark::State& state, const Recording& r, bool fd, bool reuse,
            DiscretisationKind kind) {
  scenario::ControlScenario s = r.s;
  s.controller.newton.finite_difference_jacobian = fd;
  s.controller.newton.reuse_jacobian = reuse;
  s.controller.discretisation = Discretisation::of(kind);  // servo constraints: the scenario's,
                                                           // or the discretisation's default
  auto ctrl = scenario::make_controller(s, s.task, s.gains, s.dt);
  // all steps; those with a new matrix; the others; those with a piece of a spread refresh
  std::vector<double> us, refreshing, reusing, spreading;
  us.reserve(r.q.size() * 64);
  double jacobians = 0.0, iterations = 0.0, spread_matrices = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    ctrl->initialise(s.t_start);
    state.ResumeTiming();
    for (size_t k = 0; k < r.q.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const Status st = ctrl->step(r.q[k], r.v[k]);
      us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      if (st != Status::Ok) state.SkipWithError("controller step failed");
      jacobians += ctrl->report().jacobians;
      iterations += ctrl->report().iterations;
      (ctrl->report().jacobians > 0 ? refreshing : reusing).push_back(us.back());
      if (ctrl->report().spread_piece > 0) spreading.push_back(us.back());
      spread_matrices += ctrl->report().spread_piece == 1;
    }
  }
  // The tail of the steps themselves, apart from the machine's: each step's median over the
  // passes, and the p99 of those over the run's steps (a step that is slow in every pass shows
  // here; a pass preempted at some step does not).
  {
    const size_t n = r.q.size(), passes = n > 0 ? us.size() / n : 0;
    std::vector<double> per_step(n), times(passes);
    for (size_t k = 0; k < n && passes > 0; ++k) {
      for (size_t p = 0; p < passes; ++p) times[p] = us[p * n + k];
      std::nth_element(times.begin(), times.begin() + long(passes / 2), times.end());
      per_step[k] = times[passes / 2];
    }
    std::sort(per_step.begin(), per_step.end());
    if (n > 0) state.counters["step_median_p99_us"] = per_step[n * 99 / 100];
  }
  report(state, us);
  // the two kinds of step apart: the tail is the refresh steps' (median and share)
  for (auto [v, key] : {std::pair{&refreshing, "refresh_median_us"},
                        {&reusing, "reuse_median_us"},
                        {&spreading, "spread_median_us"}})
    if (!v->empty()) {
      std::nth_element(v->begin(), v->begin() + long(v->size() / 2), v->end());
      state.counters[key] = (*v)[v->size() / 2];
    }
  state.counters["refresh_share"] = double(refreshing.size()) / double(us.size());
  state.counters["jacobians_per_step"] = jacobians / static_cast<double>(us.size());
  // a spread refresh's matrices (evaluated at a step's end, factorised over the next steps)
  state.counters["spread_matrices_per_step"] = spread_matrices / static_cast<double>(us.size());
  state.counters["spread_share"] = double(spreading.size()) / double(us.size());
  state.counters["iterations_per_step"] = iterations / static_cast<double>(us.size());
}

void controller_steps(benchmark::State& state, const std::string& formulation, bool fd, bool reuse,
                      DiscretisationKind kind = DiscretisationKind::BackwardEuler) {
  replay(state, recording(formulation, kind), fd, reuse, kind);
}

// The production setting: analytic (45), Newton matrix reused across iterations and steps.
void BM_ControllerStepAnalytic(benchmark::State& state) {
  controller_steps(state, "partitioned", false, true);
}
// Analytic (45), a new Newton matrix every iteration (full Newton).
void BM_ControllerStepAnalyticFullNewton(benchmark::State& state) {
  controller_steps(state, "partitioned", false, false);
}
// The baseline a user without (45) would write: finite-difference Newton matrix, full Newton.
void BM_ControllerStepFiniteDifference(benchmark::State& state) {
  controller_steps(state, "partitioned", true, false);
}
// Finite differences with the same reuse as the production setting.
void BM_ControllerStepFiniteDifferenceReuse(benchmark::State& state) {
  controller_steps(state, "partitioned", true, true);
}
void BM_FullFormulationStep(benchmark::State& state) {
  controller_steps(state, "full", false, true);
}
// The other discretisations, production setting, replaying the same measured states (the
// full formulation's with the minimal extension, their default).
void BM_ControllerStepBdf2(benchmark::State& state) {
  controller_steps(state, "partitioned", false, true, DiscretisationKind::Bdf2);
}
void BM_ControllerStepBdf3(benchmark::State& state) {
  controller_steps(state, "partitioned", false, true, DiscretisationKind::Bdf3);
}
void BM_FullFormulationStepBdf2(benchmark::State& state) {
  controller_steps(state, "full", false, true, DiscretisationKind::Bdf2);
}

// The spatial ACROBOTER, Section 6 in space (examples/acroboter_spatial_section6.yaml: n = 19,
// 8 inputs, full formulation with the full extension, the LQR gains scheduled and designed when
// the scenario is read): the measured states of one closed-loop run replayed, as for the planar
// benchmarks; at 10 ms, and at 1 ms (the gains designed again for it).
const Recording& spatial_recording(DiscretisationKind kind = DiscretisationKind::BackwardEuler,
                                   double dt = 0.01) {
  return recorded("full", "acroboter_spatial_section6.yaml", dt == 0.01 ? 0.0 : dt, kind);
}
void spatial_steps(benchmark::State& state, DiscretisationKind kind, double dt = 0.01,
                   LinearSolver solver = LinearSolver::Dense) {
  Recording r = spatial_recording(kind, dt);
  r.s.controller.newton.linear_solver = solver;
  replay(state, r, false, true, kind);
}
// The servo-constraint literature's other benchmarks, as shipped (each scenario's own period,
// discretisation and gains): the tower crane slewing (backward Euler, the LQR along the path),
// the quadrotor carrying a slung load (BDF2, the LQR along the path), the mass-spring chain.
void example_steps(benchmark::State& state, const char* file,
                   LinearSolver solver = LinearSolver::Dense) {
  Recording r = recorded("", file, 0.0, std::nullopt);
  r.s.controller.newton.linear_solver = solver;
  replay(state, r, false, true, r.s.controller.discretisation.kind);
}
void BM_TowerCraneStep(benchmark::State& state) {
  example_steps(state, "tower_crane.yaml");
}
// The same replays with the sparse LU (linear_solver: ordered) factorising the dense matrix.
void BM_TowerCraneStepOrdered(benchmark::State& state) {
  example_steps(state, "tower_crane.yaml", LinearSolver::Ordered);
}
void BM_SpatialControllerStepOrdered(benchmark::State& state) {
  spatial_steps(state, DiscretisationKind::BackwardEuler, 0.01, LinearSolver::Ordered);
}
void BM_SpatialControllerStepBdf2At1msOrdered(benchmark::State& state) {
  spatial_steps(state, DiscretisationKind::Bdf2, 0.001, LinearSolver::Ordered);
}
void BM_QuadrotorSlungLoadStep(benchmark::State& state) {
  example_steps(state, "quadrotor_slung_load_lqr.yaml");
}
void BM_MassSpringChainStep(benchmark::State& state) {
  example_steps(state, "mass_spring_chain.yaml");
}

void BM_SpatialControllerStep1ms(benchmark::State& state) {
  spatial_steps(state, DiscretisationKind::BackwardEuler, 0.001);
}
void BM_SpatialControllerStepBdf2At1ms(benchmark::State& state) {
  spatial_steps(state, DiscretisationKind::Bdf2, 0.001);
}
void BM_SpatialControllerStep(benchmark::State& state) {
  spatial_steps(state, DiscretisationKind::BackwardEuler);
}
void BM_SpatialControllerStepBdf2(benchmark::State& state) {
  spatial_steps(state, DiscretisationKind::Bdf2);
}

// One Newton matrix at the solution of every step of the run: analytic (45) against central
// differences of the residual (2N residuals, step 1e-7 max(1, |z_j|), as the library's
// finite-difference option). `factorise`: the matrix's LU (what a refresh adds to the matrix),
// Eigen's (1) or PivotedLu's (2).
void newton_matrix(benchmark::State& state, const Recording& r, bool fd, int factorise = 0) {
  auto ctrl = scenario::make_controller(r.s, r.s.task, r.s.gains, r.s.dt);
  const int N = ctrl->unknowns();
  Eigen::MatrixXd J(N, N);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(N);
  PivotedLu plu;
  plu.resize(N);
  Eigen::VectorXd zt(N), fp(N), fm(N);
  std::vector<double> us;
  for (auto _ : state) {
    state.PauseTiming();
    ctrl->initialise(r.s.t_start);
    state.ResumeTiming();
    for (size_t k = 0; k < r.q.size(); ++k) {
      state.PauseTiming();
      ctrl->step(r.q[k], r.v[k]);
      const Eigen::VectorXd z = ctrl->z();
      if (factorise) ctrl->jacobian(z, J);
      state.ResumeTiming();
      const auto t0 = std::chrono::steady_clock::now();
      if (factorise == 1) {
        lu.compute(J);
      } else if (factorise == 2) {
        plu.compute(J);
      } else if (fd) {
        zt = z;
        for (int j = 0; j < N; ++j) {
          const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
          zt[j] = z[j] + h;
          ctrl->residual(zt, fp);
          zt[j] = z[j] - h;
          ctrl->residual(zt, fm);
          zt[j] = z[j];
          J.col(j) = (fp - fm) / (2.0 * h);
        }
      } else {
        ctrl->jacobian(z, J);
      }
      us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      benchmark::DoNotOptimize(J.data());
      benchmark::DoNotOptimize(lu.matrixLU().data());
      benchmark::DoNotOptimize(plu.matrixLU().data());
    }
  }
  report(state, us);
}
void BM_NewtonMatrixAnalytic(benchmark::State& state) {
  newton_matrix(state, recording("partitioned"), false);
}
void BM_NewtonMatrixFiniteDifference(benchmark::State& state) {
  newton_matrix(state, recording("partitioned"), true);
}
// The two parts of a refresh of the spatial step at 10 ms (68 unknowns): the Newton matrix and
// its LU.
void BM_SpatialNewtonMatrix(benchmark::State& state) {
  newton_matrix(state, spatial_recording(), false);
}
void BM_SpatialNewtonFactorisation(benchmark::State& state) {
  newton_matrix(state, spatial_recording(), false, 1);
}
void BM_SpatialNewtonPivotedLu(benchmark::State& state) {
  newton_matrix(state, spatial_recording(), false, 2);
}

void BM_PlantStep(benchmark::State& state) {
  const Recording& r = recording("partitioned");
  Simulator plant(*r.s.plant_model, r.s.plant);
  std::vector<double> us;
  us.reserve(r.u.size() * 64);
  const Eigen::VectorXd q0 = r.q.front(), v0 = r.v.front();
  for (auto _ : state) {
    state.PauseTiming();
    plant.reset(q0, v0, 0.0, false);
    state.ResumeTiming();
    for (size_t k = 0; k + 1 < r.u.size(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      plant.advance(r.u[k], r.s.dt);
      us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  report(state, us);
}

void BM_ClosedLoopRun12s(benchmark::State& state) {
  const Recording& r = recording("partitioned");
  auto ctrl = scenario::make_controller(r.s, r.s.task, r.s.gains, r.s.dt);
  Simulator plant(*r.s.plant_model, r.s.plant);
  const std::function<void(const ClosedLoopSample&)> sink = [](const ClosedLoopSample&) {};
  for (auto _ : state) {
    ctrl->initialise(r.s.t_start);
    plant.reset(ctrl->q_desired() + r.s.initial_offset, ctrl->v_desired(), r.s.t_start, true);
    const ClosedLoopOutcome out = run_closed_loop(*ctrl, plant, r.s.task, r.s.dt, r.s.loop, sink);
    if (out.status != Status::Ok) state.SkipWithError(out.reason.c_str());
  }
}

}  // namespace

BENCHMARK(BM_ControllerStepAnalytic)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ControllerStepAnalyticFullNewton)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ControllerStepFiniteDifference)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ControllerStepFiniteDifferenceReuse)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FullFormulationStep)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ControllerStepBdf2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ControllerStepBdf3)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FullFormulationStepBdf2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialControllerStep)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialControllerStepBdf2)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialControllerStep1ms)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialControllerStepBdf2At1ms)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_TowerCraneStep)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_TowerCraneStepOrdered)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialControllerStepOrdered)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SpatialControllerStepBdf2At1msOrdered)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_QuadrotorSlungLoadStep)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_MassSpringChainStep)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_NewtonMatrixAnalytic)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_NewtonMatrixFiniteDifference)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_SpatialNewtonMatrix)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_SpatialNewtonFactorisation)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_SpatialNewtonPivotedLu)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_PlantStep)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ClosedLoopRun12s)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK_MAIN();
