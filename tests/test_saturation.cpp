// Saturation of the applied inputs with the integral action's anti-windup
// (InverseDynamicsSolver::set_input_bounds, `controller.saturate`; docs/control.md
// "Saturation and anti-windup"): every applied input within its bounds, the integral frozen in
// the steps whose inputs are held, and the scenario key.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "helpers.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/core/error.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/scenario/feasibility.hpp"

using namespace underact;

// The robust controller on a unit 20 % heavier than its model, F_L held within 10 N (the start
// from the 1 cm offset asks for 19.6 N): every applied input within its bounds at every step,
// some steps held, and in each of those the integral where the step before left it; the run
// still reaches the end and holds x within 1 mm after 3 s.
TEST(Saturation, HoldsTheInputsAndFreezesTheIntegral) {
  scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_planar_robust.yaml"));
  s.plant_model = std::make_shared<Model>(s.plant_family.scaled({{"m_SU", 1.2}}));
  const double inf = std::numeric_limits<double>::infinity(), bound = 10.0;
  s.controller.input_lower = Eigen::VectorXd::Constant(s.model->l(), -inf);
  s.controller.input_upper = Eigen::VectorXd::Constant(s.model->l(), inf);
  s.controller.input_lower[0] = -bound;
  s.controller.input_upper[0] = bound;
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  Simulator plant(*s.plant_model, s.plant);
  start_closed_loop(*c, plant, s.t_start, s.initial_offset);
  Eigen::VectorXd before = c->state().integral;
  long held = 0, frozen = 0;
  double x_late = 0.0, largest = 0.0;
  const ClosedLoopOutcome out =
      run_closed_loop(*c, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& x) {
        largest = std::max(largest, std::abs(x.u[0]));
        if (c->report().inputs_held > 0) {
          ++held;
          if (c->state().integral == before) ++frozen;
        }
        before = c->state().integral;
        if (x.t >= 3.0) x_late = std::max(x_late, std::abs(x.h[0] - x.p[0]));
      });
  ASSERT_EQ(out.status, Status::Ok) << out.reason;
  EXPECT_LE(largest, bound);
  // the summary's count of the steps at the bound
  s.loop.t_end = s.t_start + 1.0;
  s.input_limits = {InputLimit::symmetric(0, bound)};
  const RunSummary r = scenario::run_simulate(s).summary;
  ASSERT_EQ(r.input_limits.size(), 1u);
  EXPECT_EQ(r.input_limits[0].steps_over, 0);
  EXPECT_GT(r.input_limits[0].steps_active, 0);
  EXPECT_GE(r.input_limits[0].least_margin, 0.0);
  EXPECT_GT(held, 0);
  EXPECT_EQ(frozen, held);
  EXPECT_LT(x_late, 1e-3);
  // without the bounds the same run asks for more than 10 N
  s.controller.input_lower.resize(0);
  s.controller.input_upper.resize(0);
  EXPECT_GT(scenario::run_simulate(s).summary.input_abs_max[0], bound);
}

// controller.saturate holds the inputs within limits: (every bounded input, the others free);
// without limits: it is refused at its line.
TEST(Saturation, ScenarioKey) {
  const std::string base = io::read_text_file(test::example("acroboter_planar_fast.yaml"));
  std::string t = base;
  const std::string governed = "  governor: true";  // the governor needs the limits too
  t.erase(t.find(governed), governed.size());
  const std::string at = "  formulation: partitioned ";
  t.replace(t.find(at), at.size(), "  saturate: true\n" + at);
  const auto s = scenario::load_control_scenario_text(t, "saturate.yaml");
  ASSERT_EQ(s.controller.input_lower.size(), 4);
  EXPECT_EQ(s.controller.input_lower[0], -20.0);
  EXPECT_EQ(s.controller.input_upper[0], 20.0);
  EXPECT_EQ(s.controller.input_lower[1], 5.0);
  EXPECT_EQ(s.controller.input_upper[3], 200.0);
  std::string none = t;  // the limits: section cut out
  const size_t from = none.find("\nlimits:"), to = none.find("\nstability:");
  none.erase(from, to - from);
  try {
    scenario::load_control_scenario_text(none, "saturate.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("field 'controller.saturate'"), std::string::npos)
        << e.what();
  }
  // the step's own check of the bounds
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  EXPECT_THROW(c->set_input_bounds(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)), Error);
  EXPECT_THROW(c->set_input_bounds(Eigen::VectorXd::Ones(4), Eigen::VectorXd::Ones(4)), Error);
}

// The saturated scenario at three times its speed, F_L held within 10 N where its task asks for
// more: the scenario's feedforward is never held (the inputs the task needs, so that feasibility
// finds the bound left, exactly as without saturation), and the library's feedforward of a
// controller with bounds flags every row whose inputs it held (they do not realise the task).
TEST(Saturation, TheFeedforwardIsNeverHeldAndHeldRowsAreFlagged) {
  scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_planar_robust.yaml"));
  const double inf = std::numeric_limits<double>::infinity(), bound = 10.0;
  s.input_limits = {InputLimit::symmetric(0, bound)};
  scenario::ControlScenario saturated = s;
  saturated.controller.input_lower = Eigen::VectorXd::Constant(s.model->l(), -inf);
  saturated.controller.input_upper = Eigen::VectorXd::Constant(s.model->l(), inf);
  saturated.controller.input_lower[0] = -bound;
  saturated.controller.input_upper[0] = bound;
  const scenario::FeasibilityRun free = scenario::feasibility(s, 3.0);
  const scenario::FeasibilityRun held = scenario::feasibility(saturated, 3.0);
  ASSERT_FALSE(free.feasible());
  EXPECT_FALSE(held.feasible());
  ASSERT_EQ(held.summary.input_limits.size(), 1u);
  EXPECT_EQ(held.summary.input_limits[0].steps_over, free.summary.input_limits[0].steps_over);
  EXPECT_GT(held.summary.input_limits[0].steps_over, 0);
  EXPECT_EQ(held.summary.input_abs_max[0], free.summary.input_abs_max[0]);
  EXPECT_EQ(held.summary.inputs_held_rows, 0);
  // the library's feedforward of the bounded controller
  const scenario::ControlScenario fast = scenario::time_scaled(saturated, 3.0);
  auto c = scenario::make_controller(fast, fast.task, zero_gains(*fast.model), fast.dt);
  const RunSummary r = underact::run_inverse(*c, fast.t_start, fast.loop.t_end);
  EXPECT_EQ(r.status, Status::Inaccurate);
  EXPECT_EQ(r.inputs_held_rows, free.summary.input_limits[0].steps_over);
  EXPECT_NE(r.reason.find("do not realise the task"), std::string::npos) << r.reason;
  EXPECT_LE(r.input_abs_max[0], bound);
}
