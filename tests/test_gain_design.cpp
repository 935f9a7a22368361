// Gain design (gain_design.hpp), robustness sweeps (sweep.hpp) and the thread pool they run on
// (parallel.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"
#include "underact/core/parallel.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/design/sweep.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

scenario::ControlScenario planar() {
  return scenario::load_control_scenario(std::string(UNDERACT_EXAMPLES_DIR) +
                                         "/acroboter_planar.yaml");
}

// The designer of a scenario from gains `g`.
struct Design {
  GainDesigner designer;
  Design(const scenario::ControlScenario& s, const Gains& g)
      : designer(scenario::closed_loop_problem(s), scenario::resting_task(s), s.gain_configuration,
                 s.gain_schedule, g, s.design) {}
};

}  // namespace

TEST(Parallel, RunsEveryItemOnceAndRethrowsTheFirstFailure) {
  for (int threads : {1, 2, 5}) {
    std::vector<std::atomic<int>> seen(100);
    parallel_for(100, threads, [&](int i) { ++seen[static_cast<size_t>(i)]; });
    for (const auto& s : seen) EXPECT_EQ(s.load(), 1) << threads << " threads";
    EXPECT_THROW(parallel_for(10, threads,
                              [](int i) {
                                if (i == 3) throw std::runtime_error("item 3");
                              }),
                 std::runtime_error);
  }
  EXPECT_EQ(thread_count(3), 3);
  EXPECT_GE(thread_count(0), 1);
}

TEST(GainDesign, DesignedRadiusIsBelowTheDefaultsAndMatchesTheStabilityAnalysis) {
  // A short design (4 quasi-Newton iterations, one noisy run per evaluation) from the default
  // gains. Its radius at rest must fall below the defaults' 0.9955 (and below 1), and the
  // designer's radius must be what `stability` computes for the written gains: central
  // differences of whole loop periods (step 1e-6) against the designer's analytic controller
  // part, equal to the differences' accuracy (1e-6).
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "about 1700 closed-loop runs: too slow under the sanitizers; the dev preset "
                  "runs it";
#endif
  scenario::ControlScenario s = planar();
  s.design.iterations = 4;
  s.design.noise_runs = 1;
  Design D(s, s.gains);
  const GainDesigner& designer = D.designer;
  const auto [A0, B0] = designer.structure_of(s.gains);
  // the default gains are of the structure: K = H0 A reproduces them
  const Gains back = designer.gains_of(A0, B0);
  EXPECT_LT((back.K_P - s.gains.K_P).cwiseAbs().maxCoeff(), 1e-12 * s.gains.K_P.norm());
  EXPECT_LT((back.K_D - s.gains.K_D).cwiseAbs().maxCoeff(), 1e-12 * s.gains.K_D.norm());
  const double rho0 = designer.spectral_radius(A0, B0);
  EXPECT_NEAR(rho0, 0.995477, 5e-7);  // docs/control.md, "Stability"
  const GainDesign d = designer.design(A0, B0);
  EXPECT_LT(d.figures.spectral_radius, rho0 - 1e-3);
  EXPECT_LT(d.figures.spectral_radius, 1.0);
  EXPECT_TRUE(d.figures.run_failure.empty()) << d.figures.run_failure;
  EXPECT_TRUE(std::isfinite(d.figures.run_cost));
  EXPECT_GT(d.figures.gain_margin_high, 1.0);
  EXPECT_LT(d.figures.gain_margin_low, 1.0);

  auto c = scenario::make_controller(s, scenario::resting_task(s), d.gains, s.dt);
  Simulator plant(*s.model, s.plant);
  const StabilityResult r = analyse_stability(*c, plant, s.dt, s.t_start);
  EXPECT_NEAR(r.spectral_radius, d.figures.spectral_radius, 1e-6);
}

TEST(GainDesign, UnstableStartingGainsAreStabilisedFirst) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "a hundred closed-loop runs: too slow under the sanitizers; the dev preset "
                  "runs it";
#endif
  // Four times the default K_P: radius 1.025 at rest. The design lowers the radius alone on
  // the linearisation first, to below 0.999, then runs one iteration of the full cost, which
  // must keep the loop stable. (Its runs need not reach the end yet: after one iteration a
  // cable still slackens at 4.98 s; the run's failure is charged, not fatal.)
  scenario::ControlScenario s = planar();
  s.design.iterations = 1;
  s.design.noise_runs = 1;
  const Gains wild = fixed_gains(4.0 * s.gains.K_P, s.gains.K_D);
  Design D(s, wild);
  const GainDesigner& designer = D.designer;
  const auto [A0, B0] = designer.structure_of(wild);
  EXPECT_GT(designer.spectral_radius(A0, B0), 1.02);
  double stage_rho = 2.0;
  const GainDesign d = designer.design(A0, B0, [&](int it, double, double rho) {
    if (it < 0) stage_rho = rho;
  });
  EXPECT_LT(stage_rho, 0.999);
  EXPECT_LT(d.figures.spectral_radius, 1.0);
}

TEST(GainDesign, SettingsAreValidatedWithTheirField) {
  // the settings' own field, and where a scenario file has it
  auto field = [](auto change) {
    GainDesignSettings d;
    change(d);
    try {
      d.validate();
    } catch (const Error& e) {
      return e.field() + " = " + io::in_scenario(e, io::ScenarioPart::Design).field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field([](auto& d) { d.spectral_radius = 1.5; }),
            "spectral_radius = design.spectral_radius");
  EXPECT_EQ(field([](auto& d) { d.delay_samples = 2; }),
            "delay_samples = design.noise.delay_samples");
  EXPECT_EQ(field([](auto& d) { d.noise_runs = -1; }), "noise_runs = design.noise.runs");
  EXPECT_EQ(field([](auto& d) { d.noise_weight = -1; }), "noise_weight = design.noise.weight");
  EXPECT_EQ(field([](auto& d) { d.position_noise = -1; }),
            "position_noise = design.noise.position");
  EXPECT_EQ(field([](auto& d) { d.iterations = 0; }), "iterations = design.iterations");
  EXPECT_EQ(field([](auto& d) { d.settle_time = -1; }), "settle_time = design.settle_time");
  EXPECT_EQ(field([](auto& d) { d.threads = -1; }), "threads = design.threads");
  EXPECT_EQ(field([](auto& d) { d.rate_time = -1; }), "rate_time = design.lqr.rate_time");
  EXPECT_EQ(field([](auto& d) { d.input_weights = Eigen::VectorXd::Zero(4); }),
            "input_weights = design.input_weights");
  EXPECT_EQ(field([](auto&) {}), "(accepted)");
}

TEST(Sweep, DrawsAreReproducibleAndWithinTheirBounds) {
  SweepSettings w;
  w.runs = 200;
  w.parameters = {{"m_SU", 0.2}, {"L34", 0.05}};
  const auto a = sample_sweep(w), b = sample_sweep(w);
  ASSERT_EQ(a.size(), 200u);
  int delayed = 0;
  double lo = 2, hi = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].factors, b[i].factors);
    EXPECT_EQ(a[i].noise_seed, b[i].noise_seed);
    ASSERT_EQ(a[i].factors.size(), 2u);
    EXPECT_GE(a[i].factors[0], 0.8);
    EXPECT_LE(a[i].factors[0], 1.2);
    EXPECT_GE(a[i].factors[1], 0.95);
    EXPECT_LE(a[i].factors[1], 1.05);
    lo = std::min(lo, a[i].factors[0]);
    hi = std::max(hi, a[i].factors[0]);
    delayed += a[i].delay;
  }
  // 200 uniform draws cover most of the interval, and both delays come up (binomial(200, 1/2))
  EXPECT_LT(lo, 0.85);
  EXPECT_GT(hi, 1.15);
  EXPECT_GT(delayed, 60);
  EXPECT_LT(delayed, 140);
  w.seed = 2;
  EXPECT_NE(sample_sweep(w)[0].factors, a[0].factors);
}

TEST(Sweep, StatisticsAreQuantilesOfTheRunsThatRan) {
  std::vector<SweepRun> runs(5);
  for (int i = 0; i < 5; ++i) {
    runs[i].output_error_peak = Eigen::VectorXd::Constant(1, i + 1.0);  // 1 .. 5
    runs[i].input_peak = Eigen::VectorXd::Constant(1, 10.0 * (i + 1));
    runs[i].tension_min = 20.0 - i;
  }
  runs[4].status = Status::SlackCable;  // left out: 1 .. 4 remain
  const SweepStatistics st = sweep_statistics(runs);
  EXPECT_EQ(st.runs, 5);
  EXPECT_EQ(st.succeeded, 4);
  EXPECT_DOUBLE_EQ(st.output_error_peak[0].median, 2.5);
  EXPECT_DOUBLE_EQ(st.output_error_peak[0].p95, 1.0 + 0.95 * 3.0);  // linear interpolation
  EXPECT_DOUBLE_EQ(st.output_error_peak[0].max, 4.0);
  EXPECT_DOUBLE_EQ(st.input_peak[0].max, 40.0);
  EXPECT_DOUBLE_EQ(st.tension_min.max, 17.0);  // the least tension's minimum
  EXPECT_DOUBLE_EQ(st.tension_min.p95, 17.0 + 0.05 * 3.0);
}

TEST(Sweep, ARunWithoutParameterErrorsIsTheClosedLoopWithItsNoiseAndDelay) {
  // Two draws: the sweep's figures must be those of the closed loop run directly with the
  // draw's seed and delay (the same code path, so equal to the last bit).
  scenario::ControlScenario s = planar();
  s.sweep.runs = 2;
  s.sweep.delays = {1};
  s.sweep.parameters.clear();
  const auto draws = sample_sweep(s.sweep);
  const Sweep sweep = scenario::sweep(s);
  const auto runs = sweep.run(s.gains, draws);
  for (size_t i = 0; i < draws.size(); ++i) {
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    Simulator plant(*s.plant_model, s.plant);
    start_closed_loop(*c, plant, s.t_start, s.initial_offset);
    ClosedLoopSettings L = s.loop;
    L.position_noise = s.sweep.position_noise;
    L.velocity_noise = s.sweep.velocity_noise;
    L.seed = draws[i].noise_seed;
    L.delay_samples = 1;
    double peak = 0.0;
    const auto out = run_closed_loop(*c, plant, s.task, s.dt, L, [&](const ClosedLoopSample& x) {
      peak = std::max(peak, std::abs(x.u[0]));
    });
    EXPECT_EQ(out.status, runs[i].status);
    EXPECT_EQ(peak, runs[i].input_peak[0]);
    EXPECT_GT(peak, 10.0);  // the noise is there: F_L stays within 3.2 N without it
  }
  EXPECT_NE(runs[0].input_peak[0], runs[1].input_peak[0]);  // two seeds, two runs
}
