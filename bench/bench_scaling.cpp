// Scaling with model size (Google Benchmark): K planar ACROBOTER units side by side on one
// rail (bench/fleet.hpp), n = 7K, K = 1 .. 32. Each case runs 1 s of the inverse-dynamics
// problem (the controller fed its own desired state, 100 steps of 0.01 s) and reports the
// per-step median and worst wall time. Variants: the partitioned formulation with dense LU
// (the production path for one unit), the full formulation with dense LU, and the full
// formulation with Eigen's SparseLU; each with the Newton matrix reused across steps (the
// default) and with a new matrix every iteration (full Newton: the cost of a refresh).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fleet.hpp"
#include "underact/io/scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

constexpr const char* kVariants[] = {"partitioned_dense", "full_dense", "full_sparse"};

scenario::ControlScenario load_fleet(int K, int variant) {
  const bool partitioned = variant == 0;
  const std::string file =
      (std::filesystem::temp_directory_path() /
       ("underact_fleet_" + std::to_string(K) + "_" + kVariants[variant] + ".yaml"))
          .string();
  std::ofstream(file) << fleet::scenario_yaml(K, partitioned ? "partitioned" : "full",
                                              variant == 2 ? "sparse" : "dense");
  return scenario::load_control_scenario(file);
}

void BM_Scaling(benchmark::State& state) {
  const int K = static_cast<int>(state.range(0));
  const int variant = static_cast<int>(state.range(1));
  const bool reuse = state.range(2) != 0;
  scenario::ControlScenario s = load_fleet(K, variant);
  s.controller.newton.reuse_jacobian = reuse;
  auto ctrl = scenario::make_controller(s, s.task, s.gains, s.dt);
  constexpr int kSteps = 100;
  std::vector<double> us;
  double jacobians = 0.0;
  Eigen::VectorXd q, v;
  for (auto _ : state) {
    state.PauseTiming();
    ctrl->initialise(0.0);
    state.ResumeTiming();
    for (int k = 0; k < kSteps; ++k) {
      q = ctrl->q_desired();
      v = ctrl->v_desired();
      const auto t0 = std::chrono::steady_clock::now();
      const Status st = ctrl->step(q, v);
      us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      jacobians += ctrl->report().jacobians;
      if (st != Status::Ok) {
        const std::string why = std::string("controller step ") + std::to_string(k) +
                                " failed: " + name_of(st) + ", residual " +
                                std::to_string(ctrl->report().residual);
        state.SkipWithError(why.c_str());
        break;
      }
    }
  }
  const double steps = static_cast<double>(us.size());
  std::sort(us.begin(), us.end());
  state.counters["K"] = K;
  state.counters["n"] = s.model->n();
  state.counters["unknowns"] = ctrl->unknowns();
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["worst_us"] = us.back();
  state.counters["jacobians_per_step"] = jacobians / steps;
  state.SetLabel(std::string(kVariants[variant]) + (reuse ? "/reuse" : "/full_newton"));
}

}  // namespace

BENCHMARK(BM_Scaling)
    ->ArgNames({"K", "variant", "reuse"})
    ->ArgsProduct({{1, 2, 4, 8, 16, 32}, {0, 1, 2}, {1, 0}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
