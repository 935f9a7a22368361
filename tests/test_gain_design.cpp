// Gain design (gain_design.hpp) and the thread pool it runs on (parallel.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "underact/error.hpp"
#include "underact/gain_design.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/parallel.hpp"
#include "underact/stability.hpp"

using namespace underact;

namespace {

io::ControlScenario planar() {
  return io::load_control_scenario(std::string(UNDERACT_EXAMPLES_DIR) + "/acroboter_planar.yaml");
}

Task resting(const io::ControlScenario& s) {
  Task rest = s.task;
  for (int k = 0; k < s.model->output_count(); ++k)
    rest.outputs[k] = constant(s.stability_outputs[k]);
  return rest;
}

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
  io::ControlScenario s = planar();
  const Task rest = resting(s);
  s.design.iterations = 4;
  s.design.noise_runs = 1;
  GainDesigner designer(
      *s.model, [&](const Task& t, const Gains& g) { return io::make_solver(s, t, g, s.dt); },
      s.plant, rest, s.task, s.gain_configuration, s.gains, s.dt, s.t_start, s.loop,
      s.initial_offset, s.design);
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

  auto c = io::make_solver(s, rest, d.gains, s.dt);
  Simulator plant(*s.model, s.plant);
  const StabilityResult r = analyse_stability(*c, plant, s.dt, s.t_start);
  EXPECT_NEAR(r.spectral_radius, d.figures.spectral_radius, 1e-6);
}

TEST(GainDesign, UnstableStartingGainsAreRefusedNamingTheGains) {
  io::ControlScenario s = planar();
  const Task rest = resting(s);
  const Gains wild{4.0 * s.gains.K_P, s.gains.K_D};  // four times K_P: radius 1.025
  GainDesigner designer(
      *s.model, [&](const Task& t, const Gains& g) { return io::make_solver(s, t, g, s.dt); },
      s.plant, rest, s.task, s.gain_configuration, wild, s.dt, s.t_start, s.loop, s.initial_offset,
      s.design);
  const auto [A0, B0] = designer.structure_of(wild);
  EXPECT_GT(designer.spectral_radius(A0, B0), 1.0);
  try {
    designer.design(A0, B0);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "controller.gains");
  }
}

TEST(GainDesign, SettingsAreValidatedWithTheirField) {
  auto field = [](auto change) {
    GainDesignSettings d;
    change(d);
    try {
      d.validate();
    } catch (const Error& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(field([](auto& d) { d.spectral_radius = 1.5; }), "design.spectral_radius");
  EXPECT_EQ(field([](auto& d) { d.delay_samples = 2; }), "design.noise.delay_samples");
  EXPECT_EQ(field([](auto& d) { d.noise_runs = -1; }), "design.noise.runs");
  EXPECT_EQ(field([](auto& d) { d.noise_weight = -1; }), "design.noise.weight");
  EXPECT_EQ(field([](auto& d) { d.position_noise = -1; }), "design.noise");
  EXPECT_EQ(field([](auto& d) { d.iterations = 0; }), "design.iterations");
  EXPECT_EQ(field([](auto& d) { d.settle_time = -1; }), "design.settle_time");
  EXPECT_EQ(field([](auto& d) { d.threads = -1; }), "design.threads");
  EXPECT_EQ(field([](auto& d) { d.input_weights = Eigen::VectorXd::Zero(4); }),
            "design.input_weights");
  EXPECT_EQ(field([](auto&) {}), "(accepted)");
}
