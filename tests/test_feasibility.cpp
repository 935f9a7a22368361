// Input limits in the scenario (`limits:`), the task played at another speed (time_scaled),
// and feasibility before the run (scenario/feasibility.hpp): the fastest uniform time scaling
// of the two fast tasks, feasible at it and not 5 % faster.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "helpers.hpp"
#include "underact/control/actuator_limits.hpp"
#include "underact/core/error.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/trajectory.hpp"
#include "underact/scenario/feasibility.hpp"
#include "underact/studies/closed_form.hpp"

using namespace underact;

namespace {

const char* kPlanarFast = "acroboter_planar_fast.yaml";
const char* kRectangleFast = "acroboter_spatial_rectangle_fast.yaml";

}  // namespace

// p played at speed v from t0: its k-th derivative is v^k p^(k)(t0 + v (t - t0)), and its
// first two against central differences of its values (step 1e-4 s: truncation O(h^2 p''')
// about 1e-8 here, round-off 1e-16 / 1e-4; the tolerance 1e-6 of the derivative's size).
TEST(TimeScaling, DerivativesScaleWithTheSpeed) {
  const TrajectoryPtr p = atan_step(0.25, 2.5, 6.0);
  const double v = 2.7, t0 = 1.0;
  const TrajectoryPtr q = time_scaled(p, v, t0);
  for (double t : {0.0, 2.0, 2.8, 3.3, 7.0}) {
    const double tau = t0 + v * (t - t0);
    for (int k = 0; k <= 6; ++k)
      EXPECT_NEAR(q->derivative(t, k), std::pow(v, k) * p->derivative(tau, k),
                  1e-12 * std::max(1.0, std::abs(std::pow(v, k) * p->derivative(tau, k))));
    const double h = 1e-4;
    const double d1 = (q->value(t + h) - q->value(t - h)) / (2 * h);
    const double d2 = (q->value(t + h) - 2 * q->value(t) + q->value(t - h)) / (h * h);
    EXPECT_NEAR(d1, q->derivative(t, 1), 1e-6 * std::max(1.0, std::abs(q->derivative(t, 1))));
    EXPECT_NEAR(d2, q->derivative(t, 2), 1e-4 * std::max(1.0, std::abs(q->derivative(t, 2))));
  }
  // a piecewise move: its joins move to t0 + (join - t0) / v
  const TrajectoryPtr m = std::make_shared<Piecewise>(
      std::vector<double>{0.0, 2.0, 5.0},
      std::vector<TrajectoryPtr>{constant(0.0), rest_to_rest(2.0, 5.0, 0.0, 1.0, 4),
                                 constant(1.0)});
  const TrajectoryPtr ms = time_scaled(m, 2.0, 0.0);
  EXPECT_EQ(ms->breakpoints(), (std::vector<double>{1.0, 2.5}));
  EXPECT_NEAR(ms->value(1.75), m->value(3.5), 1e-15);
  EXPECT_THROW(time_scaled(m, 0.0, 0.0), Error);
}

// The climber that balances the path (the spatial double pendulum's closed form) depends on the
// path's accelerations: played faster it is rebuilt from the path played faster, not its own
// values played faster (which would put the climber where the slower path needs it).
TEST(TimeScaling, AClosedFormOfThePathIsRebuiltFromThePathScaled) {
  const TrajectoryPtr x = atan_step(0.2, 2.0, 3.0), y = atan_step(0.1, 1.5, 3.5),
                      z = constant(-1.5), h = constant(0.5);
  const TrajectoryPtr xe = double_pendulum_climber(x, y, z, h, 5.0, 0.5, 9.81, 0);
  const double v = 3.0;
  const TrajectoryPtr rebuilt =
      double_pendulum_climber(time_scaled(x, v, 0.0), time_scaled(y, v, 0.0),
                              time_scaled(z, v, 0.0), time_scaled(h, v, 0.0), 5.0, 0.5, 9.81, 0);
  const TrajectoryPtr scaled = time_scaled(affine(xe, 2.0, 0.1), v, 0.0);
  double naive_gap = 0.0;
  for (double t = 0.0; t < 2.0; t += 0.05) {
    for (int k = 0; k <= 2; ++k)
      EXPECT_NEAR(scaled->derivative(t, k), 2.0 * rebuilt->derivative(t, k) + (k ? 0.0 : 0.1),
                  1e-12)
          << t << " " << k;
    naive_gap = std::max(naive_gap, std::abs(xe->value(v * t) - rebuilt->value(t)));
  }
  EXPECT_GT(naive_gap, 1e-3);  // the naive wrap would be millimetres off
}

// `limits:`: a number (|u| <= b), [lower, upper], {min, max}, `cables:` for every cable not named
// on its own; run.input_limits is the same list; errors name the field.
TEST(InputLimits, ScenarioKeys) {
  const auto s = scenario::load_control_scenario(test::example(kPlanarFast));
  ASSERT_EQ(s.input_limits.size(), 4u);
  const Model& m = *s.model;
  EXPECT_EQ(s.input_limits[0].input, m.input_index("F_L"));
  EXPECT_EQ(s.input_limits[0].lower, -20.0);
  EXPECT_EQ(s.input_limits[0].upper, 20.0);
  for (size_t i = 1; i < 4; ++i) {
    EXPECT_TRUE(m.inputs()[size_t(s.input_limits[i].input)]->tension_only());
    EXPECT_EQ(s.input_limits[i].lower, 5.0);
    EXPECT_EQ(s.input_limits[i].upper, 200.0);
  }
  const std::string base = io::read_text_file(test::example(kPlanarFast));
  const std::string block = "  F_L: 20 ";
  auto with = [&](const std::string& to) {
    std::string t = base;
    t.replace(t.find(block), block.size(), to);
    return t;
  };
  const auto one =
      scenario::load_control_scenario_text(with("  F1: {min: 8}\n  F_L: [-3, 9] "), "limits.yaml");
  ASSERT_EQ(one.input_limits.size(), 4u);  // F1 its own, F2 and F3 from cables:
  EXPECT_EQ(one.input_limits[0].upper, std::numeric_limits<double>::infinity());
  EXPECT_EQ(one.input_limits[0].lower, 8.0);
  EXPECT_EQ(one.input_limits[1].lower, -3.0);
  EXPECT_EQ(one.input_limits[1].upper, 9.0);
  // bounds without cables: (yaml-cpp's default node is a null node, not the key's absence)
  const auto no_cables = scenario::load_control_scenario_text(
      test::edited(base, "  cables: {min: 5, max: 200}", ""), "limits.yaml");
  ASSERT_EQ(no_cables.input_limits.size(), 1u);
  EXPECT_EQ(no_cables.input_limits[0].upper, 20.0);
  auto fails = [&](const std::string& text, const std::string& field) {
    try {
      scenario::load_control_scenario_text(text, "limits.yaml");
      ADD_FAILURE() << "accepted; expected " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("field '" + field + "'"), std::string::npos) << e.what();
    }
  };
  fails(with("  F_X: 20 "), "limits.F_X");
  fails(with("  F_L: [3, -3] "), "limits.F_L");
  fails(with("  F_L: -2 "), "limits.F_L");
  fails(with("  F_L: {mid: 2} "), "limits.F_L.mid");
  fails(with("  F_L: {} "), "limits.F_L");
  fails(with("  F_L: [1, 2, 3] "), "limits.F_L");
  std::string twice = base;
  const std::string run_line = "  divergence_limit: 0.5";
  twice.replace(twice.find(run_line), run_line.size(), run_line + "\n  input_limits: {F_L: 30}");
  fails(twice, "limits.F_L");
}

// The monitor with one-sided and two-sided bounds: the least margin and when, the instants
// outside, the first and the last.
TEST(InputLimits, TheMonitorReportsMarginsAndExcesses) {
  InputLimitMonitor mon(
      {{0, 5.0, std::numeric_limits<double>::infinity()}, InputLimit::symmetric(1, 2.0)});
  const double us[][2] = {{10, 0}, {6, 1.5}, {4, -2.5}, {3, 1}, {7, 3}};
  for (int k = 0; k < 5; ++k) mon.observe(0.1 * k, Eigen::Vector2d(us[k][0], us[k][1]));
  const auto& r = mon.reports();
  EXPECT_DOUBLE_EQ(r[0].least_margin, -2.0);
  EXPECT_DOUBLE_EQ(r[0].least_margin_t, 0.3);
  EXPECT_EQ(r[0].steps_over, 2);
  EXPECT_DOUBLE_EQ(r[0].first_over_t, 0.2);
  EXPECT_DOUBLE_EQ(r[0].last_over_t, 0.3);
  EXPECT_DOUBLE_EQ(r[1].least_margin, -1.0);
  EXPECT_DOUBLE_EQ(r[1].least_margin_t, 0.4);
  EXPECT_EQ(r[1].steps_over, 2);
  EXPECT_DOUBLE_EQ(r[1].peak, 3.0);
}

// The two fast tasks leave their bounds as written; the fastest uniform time scaling found keeps
// every input inside them for the whole task, and 5 % faster it does not.
TEST(Feasibility, TheFastestTimeScalingIsFeasibleAndFivePercentMoreIsNot) {
  for (const char* file : {kPlanarFast, kRectangleFast}) {
    SCOPED_TRACE(file);
    const auto s = scenario::load_control_scenario(test::example(file));
    const scenario::FeasibilityRun as_written = scenario::feasibility(s);
    EXPECT_EQ(as_written.summary.status, Status::Ok) << as_written.summary.reason;
    EXPECT_FALSE(as_written.feasible());
    const scenario::TimeScaling ts = scenario::fastest_time_scaling(s);
    ASSERT_TRUE(std::isfinite(ts.speed));
    EXPECT_LT(ts.speed, 1.0);
    EXPECT_LE(ts.faster / ts.speed, 1.0 + 1.01e-3);
    const scenario::FeasibilityRun at = scenario::feasibility(s, ts.speed);
    EXPECT_TRUE(at.feasible());
    EXPECT_NEAR(at.summary.t_end, s.t_start + (s.task_end() - s.t_start) / ts.speed, s.dt);
    for (const InputLimitReport& r : at.summary.input_limits) EXPECT_GE(r.least_margin, 0.0);
    EXPECT_FALSE(scenario::feasibility(s, 1.05 * ts.speed).feasible());
  }
  // a scenario without limits has nothing to check
  auto none = scenario::load_control_scenario(test::example("acroboter_planar.yaml"));
  EXPECT_THROW(scenario::feasibility(none), Error);
}
