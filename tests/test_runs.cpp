// The C++ API: the controller factory, the runs of runs.hpp with their statistics
// and row sinks, and what the solvers, the closed loop and the simulator own.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>
#include <utility>

#include "helpers.hpp"
#include "rows.hpp"
#include "underact/control/controller.hpp"
#include "underact/control/projected_inverse_dynamics.hpp"
#include "underact/control/runs.hpp"
#include "underact/core/error.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

scenario::ControlScenario example_scenario(const char* name) {
  return scenario::load_control_scenario(test::example(name));
}

using test::Rows;  // keeps everything, to recompute the statistics from the rows

// Whether a controller (or simulator) can be made from a model of value category M.
template <class M>
constexpr bool can_make_controller = requires(M&& m, const Task& t, const Gains& g) {
  make_controller(std::forward<M>(m), t, g, 0.01);
};

}  // namespace

TEST(Api, TemporaryModelsAreRefusedAtCompileTime) {
  // A solver, a simulator or a factory-made controller keeps a reference to its model: built
  // from a temporary model it would dangle, so that does not compile.
  static_assert(!std::is_constructible_v<PartitionedInverseDynamics, Model&&, const Task&,
                                         const Gains&, double>);
  static_assert(
      !std::is_constructible_v<FullInverseDynamics, Model&&, const Task&, const Gains&, double>);
  static_assert(!std::is_constructible_v<Simulator, Model&&>);
  static_assert(!can_make_controller<Model>);
  static_assert(std::is_constructible_v<PartitionedInverseDynamics, const Model&, const Task&,
                                        const Gains&, double>);
  static_assert(std::is_constructible_v<Simulator, const Model&>);
  static_assert(can_make_controller<const Model&>);
  SUCCEED();
}

TEST(Api, ClosedLoopOwnsItsTask) {
  // The closed loop evaluates p(t) from its own copy of the task: built from a temporary copy
  // it runs as one built from the scenario's task.
  const auto s = example_scenario("acroboter_planar.yaml");
  ClosedLoopSettings loop = s.loop;
  loop.t_end = 2.0;
  std::vector<double> ref, tmp;
  for (std::vector<double>* out : {&ref, &tmp}) {
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    Simulator plant(*s.plant_model, s.plant);
    start_closed_loop(*c, plant, s.t_start, s.initial_offset);
    ClosedLoop cl = out == &ref ? ClosedLoop(*c, plant, s.task, s.dt, loop)
                                : ClosedLoop(*c, plant, Task(s.task), s.dt, loop);
    const auto r = cl.run([&](const ClosedLoopSample& x) {
      out->push_back(x.p[0]);
      out->push_back(x.u[1]);
    });
    ASSERT_EQ(r.status, Status::Ok) << r.reason;
  }
  EXPECT_EQ(ref, tmp);
}

TEST(Api, FactoryBuildsTheFormulationAndDiscretisationAsked) {
  const auto s = example_scenario("acroboter_planar.yaml");
  ControllerSettings c;
  auto p = make_controller(*s.model, s.task, s.gains, s.dt, c);
  EXPECT_NE(dynamic_cast<PartitionedInverseDynamics*>(p.get()), nullptr);
  EXPECT_STREQ(p->discretisation().name(), "backward_euler");
  c.formulation = Formulation::Full;
  c.discretisation = Discretisation::of(parse_name<DiscretisationKind>("bdf2", "test"));
  auto f = make_controller(*s.model, s.task, s.gains, 0.005, c);
  // the default treatment, for every discretisation
  EXPECT_NE(dynamic_cast<ProjectedInverseDynamics*>(f.get()), nullptr);
  EXPECT_STREQ(f->discretisation().name(), "bdf2");
  EXPECT_EQ(f->dt(), 0.005);
  c.servo_constraints = ServoConstraints::Position;
  auto fp = make_controller(*s.model, s.task, s.gains, s.dt, c);
  EXPECT_EQ(dynamic_cast<FullInverseDynamics&>(*fp).servo_constraints(),
            ServoConstraints::Position);
  EXPECT_EQ(parse_name<Formulation>("full", "f"), Formulation::Full);
  try {
    parse_name<Formulation>("diagonal", "controller.formulation");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "controller.formulation");
  }
  // settings the solver refuses name their field
  c.newton.max_iterations = 0;
  EXPECT_THROW(make_controller(*s.model, s.task, s.gains, s.dt, c), Error);
}

TEST(Runs, ClosedLoopStatisticsAreThoseOfItsRows) {
  // The summary of run_simulate recomputed from the rows it streamed: the constraint violation
  // after the first second, the least tension, each input's peak, each output's error over the
  // run and its last second.
  const auto s = example_scenario("acroboter_planar.yaml");
  const Model& m = *s.model;
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  Simulator plant(*s.plant_model, s.plant);
  Rows rows;
  ClimberClosedForms ref(s.reference, s.task, m);
  const RunSummary r =
      run_simulate(*c, plant, s.t_start, s.initial_offset, s.loop, {&ref, {}, &rows});
  ASSERT_EQ(r.status, Status::Ok) << r.reason;
  ASSERT_EQ(rows.rows.size(), size_t(r.steps + 1));
  EXPECT_EQ(r.steps, 1200);
  EXPECT_EQ(rows.columns.front(), "t");
  EXPECT_EQ(int(rows.col("cf:x1_double")) + 3, int(rows.columns.size()));
  double phi = 0, tension = INFINITY;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.l()), e = Eigen::VectorXd::Zero(m.output_count()),
                  e1 = e;
  for (size_t i = 0; i < rows.rows.size(); ++i) {
    const double t = rows.at(i, "t");
    if (t >= 1.0 - 1e-9)
      for (const auto& n : m.constraint_names())
        phi = std::max(phi, std::abs(rows.at(i, "phi:" + n)));
    for (int k = 0; k < m.l(); ++k) {
      const double v = rows.at(i, "u:" + m.input_names()[k]);
      u[k] = std::max(u[k], std::abs(v));
      if (k > 0) tension = std::min(tension, v);  // F1..F3 are the cables
    }
    for (int k = 0; k < m.output_count(); ++k) {
      const std::string& o = m.outputs()[k].name;
      const double err = std::abs(rows.at(i, "h:" + o) - rows.at(i, "p:" + o));
      e[k] = std::max(e[k], err);
      if (t >= 11.0 - 1e-9) e1[k] = std::max(e1[k], err);
    }
  }
  EXPECT_EQ(r.constraint_violation_max, phi);
  EXPECT_EQ(r.cable_tension_min, tension);
  EXPECT_EQ(r.input_abs_max, u);
  EXPECT_EQ(r.output_error_abs_max, e);
  EXPECT_EQ(r.output_error_abs_max_last_1s, e1);
  EXPECT_LT(e1.maxCoeff(), e.maxCoeff());  // the last second is not the whole run
  EXPECT_GT(r.newton_iterations_median, 0.0);
  // without a sink: the same figures
  auto c2 = scenario::make_controller(s, s.task, s.gains, s.dt);
  Simulator plant2(*s.plant_model, s.plant);
  const RunSummary q = run_simulate(*c2, plant2, s.t_start, s.initial_offset, s.loop);
  EXPECT_EQ(q.output_error_abs_max, r.output_error_abs_max);
  EXPECT_EQ(q.cable_tension_min, r.cable_tension_min);
}

TEST(Runs, FeedforwardClimberErrorIsThatOfItsRows) {
  const auto s = example_scenario("acroboter_planar.yaml");
  auto c = scenario::make_controller(s, s.task, zero_gains(*s.model), s.dt);
  Rows rows;
  ClimberClosedForms ref(s.reference, s.task, *s.model);
  const RunSummary r = run_inverse(*c, s.t_start, s.loop.t_end, {&ref, {}, &rows});
  ASSERT_EQ(r.status, Status::Ok);
  ASSERT_EQ(rows.rows.size(), 1201u);
  double single = 0, dbl = 0;
  for (size_t i = 0; i < rows.rows.size(); ++i) {
    single = std::max(single, std::abs(rows.at(i, "qd:x1") - rows.at(i, "cf:x1_single")));
    dbl = std::max(dbl, std::abs(rows.at(i, "qd:x1") - rows.at(i, "cf:x1_double")));
  }
  EXPECT_EQ(ref.vs_single(), single);
  EXPECT_EQ(ref.vs_double(), dbl);
  EXPECT_EQ(ref.undefined_rows(), 0);
  // and the summary carries them under their names
  const Record f = run_figures(r, *s.model);
  ASSERT_NE(f.find("climber_vs_double_pendulum_closed_form_abs_max"), nullptr);
  EXPECT_EQ(f.find("climber_vs_double_pendulum_closed_form_abs_max")->value, dbl);
  EXPECT_LT(dbl, single);  // the double pendulum is the better reference (docs/control.md)
  // the rows' u are the controller's, and p the task's
  Eigen::VectorXd p(s.model->output_count());
  for (size_t i : {size_t(0), size_t(450), size_t(600), size_t(1200)}) {
    s.task.desired_outputs(rows.at(i, "t"), 0, p);
    EXPECT_EQ(rows.at(i, "p:x"), p[0]);
    EXPECT_EQ(rows.at(i, "p:z"), p[1]);
  }
}

TEST(Runs, AFailedRunStopsWithItsReasonAndKeepsItsRows) {
  // The paper's printed gains: unstable, the run stops at 3.82 s (docs/control.md).
  const auto s = example_scenario("acroboter_planar_paper_gains.yaml");
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  Simulator plant(*s.plant_model, s.plant);
  Rows rows;
  const RunSummary r =
      run_simulate(*c, plant, s.t_start, s.initial_offset, s.loop, {{}, {}, &rows});
  EXPECT_NE(r.status, Status::Ok);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_NEAR(r.t_end, 3.82, 0.05);
  // every instant up to the failure, the failing one included
  EXPECT_GE(rows.rows.size(), size_t(r.steps + 1));
  EXPECT_NEAR(rows.rows.back()[0], r.t_end, 1e-9);
}

TEST(Runs, OpenLoopReportsASlackCableWithItsRow) {
  const auto s = example_scenario("acroboter_planar.yaml");
  const Model& m = *s.model;
  InputSeries series;
  series.source = "u.csv";
  for (int k = 0; k < 30; ++k) series.t.push_back(0.01 * k);
  series.u.resize(30, m.l());
  series.u.rowwise() = Eigen::RowVector4d(0, 53.955, 27.42, 27.42);
  series.u(10, 2) = -1.0;
  Simulator plant(m);
  plant.reset(m.initial_positions(), m.initial_velocities(), 0.0, true);
  Rows rows;
  const RunSummary r = run_open_loop(plant, series, {{}, {}, &rows});
  EXPECT_EQ(r.status, Status::SlackCable);
  EXPECT_NE(r.reason.find("cable 'F2'"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("u.csv data row 11"), std::string::npos) << r.reason;
  EXPECT_EQ(r.steps, 10);
  EXPECT_EQ(rows.rows.size(), 11u);
  double phi = 0;
  for (size_t i = 0; i < rows.rows.size(); ++i)
    phi = std::max(phi, std::abs(rows.at(i, "phi:L34")));
  EXPECT_EQ(r.constraint_violation_max, phi);
}
