// A controller's state (control/controller_state.hpp) is a value: restored, the controller goes
// on bit for bit as it would have, the Newton matrix it was reusing included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "helpers.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/controller.hpp"
#include "underact/core/error.hpp"
#include "underact/io/scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

using Measurements = std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>>;

// The measurements of a closed-loop run of the scenario (the plant's q, q' at each instant).
Measurements measurements(const scenario::ControlScenario& s, int steps) {
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  Simulator plant(*s.plant_model, s.plant);
  start_closed_loop(*c, plant, s.t_start, s.initial_offset);
  Measurements m;
  for (int k = 0; k < steps; ++k) {
    EXPECT_EQ(plant.advance(c->u(), s.dt), Status::Ok);
    m.emplace_back(plant.q(), plant.v());
    EXPECT_EQ(c->step(plant.q(), plant.v()), Status::Ok) << k;
  }
  return m;
}

// The controller fed the measurements m restored from a snapshot taken before step snapshot_at
// repeats its inputs to the bit, on itself and on a second controller built alike.
void expect_restored_run_repeats(const scenario::ControlScenario& s, const Measurements& m,
                                 int snapshot_at) {
  const int steps = static_cast<int>(m.size());
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  c->initialise(s.t_start);
  ControllerState snapshot;
  std::vector<Eigen::VectorXd> first;
  long matrices = 0;
  for (int k = 0; k < steps; ++k) {
    if (k == snapshot_at) snapshot = c->state();
    ASSERT_EQ(c->step(m[k].first, m[k].second), Status::Ok);
    if (k >= snapshot_at) {
      first.push_back(c->u());
      matrices += c->report().jacobians;
    }
  }
  // steps that reused the held matrix: the snapshot must carry it for the repeat to be exact
  EXPECT_LT(matrices, steps - snapshot_at);
  c->restore(snapshot);
  EXPECT_EQ(c->t(), snapshot.t);
  long again = 0;  // a restore that forgot the held matrix would evaluate more
  for (int k = snapshot_at; k < steps; ++k) {
    ASSERT_EQ(c->step(m[k].first, m[k].second), Status::Ok);
    ASSERT_EQ(c->u(), first[size_t(k - snapshot_at)]) << "step " << k;
    again += c->report().jacobians;
  }
  EXPECT_EQ(again, matrices);
  // and on a second controller built alike
  auto d = scenario::make_controller(s, s.task, s.gains, s.dt);
  d->initialise(s.t_start);
  d->restore(snapshot);
  for (int k = snapshot_at; k < steps; ++k) {
    ASSERT_EQ(d->step(m[k].first, m[k].second), Status::Ok);
    ASSERT_EQ(d->u(), first[size_t(k - snapshot_at)]) << "second controller, step " << k;
  }
}

void expect_restored_run_repeats(const scenario::ControlScenario& s, int steps, int snapshot_at) {
  expect_restored_run_repeats(s, measurements(s, steps), snapshot_at);
}

}  // namespace

TEST(ControllerState, RestoredPartitionedControllerRepeatsItsStepsExactly) {
  expect_restored_run_repeats(
      scenario::load_control_scenario(test::example("acroboter_planar.yaml")), 300, 120);
}

// The planar controller's 11 unknowns keep the held matrix also as its explicit inverse, formed
// when the matrix has shown that it is kept: at its first update, in a step after its own, that
// passes the contraction test (or at the start of the step after one that reused it to its end
// untested, as a linear model's single update is). So never in the step that evaluated it, at
// most once per matrix, never for a matrix that the very next step replaces (where the motion is
// fast, every step refreshes: the rule formed an inverse at the start of each of those steps,
// for nothing), and for every matrix that a later step reuses to its end. A state taken between
// the refresh and the inverse, and one taken after it (the inverse formed again at once from
// `reused`), both repeat the run to the bit when restored.
TEST(ControllerState, TheSmallHeldMatrixIsInvertedOnceItIsKept) {
  const auto s = scenario::load_control_scenario(test::example("acroboter_planar.yaml"));
  const int steps = 1200;  // the whole run: 12 s
  const auto m = measurements(s, steps);
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  c->initialise(s.t_start);
  std::vector<int> matrices, inverses;
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(c->step(m[k].first, m[k].second), Status::Ok);
    matrices.push_back(c->report().jacobians);
    inverses.push_back(c->report().inverses);
  }
  int replaced_at_once = 0, kept = 0, before_inverse = -1, after_inverse = -1;
  bool inverted = false;  // the held matrix has its inverse
  for (int k = 1; k < steps; ++k) {
    const auto i = size_t(k);
    EXPECT_LE(inverses[i], 1) << k;
    if (inverses[i] > 0) {
      EXPECT_FALSE(inverted) << "a second inverse of one matrix, step " << k;
      EXPECT_EQ(matrices[i], 0) << k;  // not in a step that evaluates a matrix
    }
    if (matrices[i - 1] > 0 && matrices[i] > 0) {
      EXPECT_EQ(inverses[i], 0) << "a matrix replaced by the next step inverted, step " << k;
      ++replaced_at_once;
    }
    if (matrices[i - 1] > 0 && matrices[i] == 0) {
      EXPECT_EQ(inverses[i], 1) << "a matrix reused by the next step not inverted, step " << k;
      ++kept;
      if (k > 100 && before_inverse < 0) {
        before_inverse = k;     // the state after the refresh, before the inverse
        after_inverse = k + 1;  // ... and after it
      }
    }
    if (matrices[i] > 0) inverted = false;
    if (inverses[i] > 0) inverted = true;
  }
  EXPECT_GT(kept, 20);
  EXPECT_GT(replaced_at_once, 20);  // the run has fast stretches
  ASSERT_GT(before_inverse, 0);
  expect_restored_run_repeats(s, m, before_inverse);
  expect_restored_run_repeats(s, m, after_inverse);
}

TEST(ControllerState, RestoredFullControllerRepeatsItsStepsExactly) {
  auto s = scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
  s.controller.discretisation = Discretisation::of(DiscretisationKind::Bdf2);  // the extension
  expect_restored_run_repeats(s, 200, 80);
}

TEST(ControllerState, RestoredSparseControllerRepeatsItsStepsExactly) {
  auto s = scenario::load_control_scenario(test::example("overhead_crane.yaml"));
  s.controller.newton.linear_solver = LinearSolver::Sparse;
  expect_restored_run_repeats(s, 200, 50);
}

TEST(ControllerState, AStateOfAnotherControllerIsRefused) {
  const auto a = scenario::load_control_scenario(test::example("acroboter_planar.yaml"));
  const auto b = scenario::load_control_scenario(test::example("overhead_crane.yaml"));
  auto ca = scenario::make_controller(a, a.task, a.gains, a.dt);
  auto cb = scenario::make_controller(b, b.task, b.gains, b.dt);
  ca->initialise(a.t_start);
  cb->initialise(b.t_start);
  try {
    ca->restore(cb->state());
    FAIL() << "a state of another size was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "state");
  }
}

TEST(ControllerState, AStateOfAnotherPeriodIsRefused) {
  // the same scenario at 5 ms and 10 ms: every size agrees, the steps do not (the memory and the
  // solutions are of a 5 ms step); this was accepted and went on wrong
  const auto s = scenario::load_control_scenario(test::example("acroboter_planar.yaml"));
  auto fine = scenario::make_controller(s, s.task, s.gains, 0.005);
  auto coarse = scenario::make_controller(s, s.task, s.gains, 0.01);
  fine->initialise(s.t_start);
  coarse->initialise(s.t_start);
  ASSERT_EQ(fine->state().z.size(), coarse->state().z.size());
  try {
    coarse->restore(fine->state());
    FAIL() << "a state of a 5 ms controller was accepted by a 10 ms one";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "state");
    EXPECT_NE(std::string(e.what()).find("sampling period of 0.005 s, this one's is 0.01 s"),
              std::string::npos)
        << e.what();
  }
  // and a controller of the same period takes it
  auto other = scenario::make_controller(s, s.task, s.gains, 0.005);
  other->initialise(s.t_start);
  other->restore(fine->state());
  EXPECT_EQ(other->t(), fine->t());
}

TEST(ControllerState, ASnapshotTakenDuringASpreadRefreshRepeatsExactly) {
  // A spread refresh's matrix and how far its LU has come are part of the state, its partial
  // factors workspace: restored between two pieces (its matrix not yet equilibrated; its LU
  // part way), on the controller itself and on a second one whose workspace has seen nothing,
  // the run goes on to the bit.
  const auto s = scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
  ASSERT_GE(s.controller.newton.refresh_spread, 4);  // the shipped scenario spreads its refreshes
  const int steps = 700;
  const auto m = measurements(s, steps);
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  c->initialise(s.t_start);
  int raw = -1, part_way = -1;  // the first snapshots of each kind
  for (int k = 0; k < steps && (raw < 0 || part_way < 0); ++k) {
    const NewtonMatrix& h = c->state().newton;
    if (raw < 0 && h.next == 2) raw = k;
    if (part_way < 0 && h.next >= 4 && h.next_columns > 0) part_way = k;
    ASSERT_EQ(c->step(m[k].first, m[k].second), Status::Ok);
  }
  ASSERT_GE(raw, 0);
  ASSERT_GE(part_way, 0);
  expect_restored_run_repeats(s, m, raw);
  expect_restored_run_repeats(s, m, part_way);
}

TEST(ControllerState, RestoredOrderedControllerRepeatsItsStepsExactly) {
  // the sparse LU's pattern and pivots are part of the held matrix: a restored state (on the
  // controller itself and on a second one, whose LU has seen nothing) factorises as before
  auto s = scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
  s.controller.discretisation = Discretisation::of(DiscretisationKind::Bdf2);
  s.controller.newton.linear_solver = LinearSolver::Ordered;
  expect_restored_run_repeats(s, 200, 80);
}

namespace {

// The scenario's closed loop, its measurements fed to a controller with each linear solver:
// another LU (another column order and pivots) changes each step's iterates, and each solution
// still meets the Newton tolerances: an update of at most step_tolerance of an unknown's size,
// or 100 times that at the round-off floor. So the inputs agree within 100 step_tolerance of
// their largest magnitude.
void expect_ordered_agrees(const scenario::ControlScenario& s) {
  const Measurements m = measurements(s, 300);
  scenario::ControlScenario o = s;
  o.controller.newton.linear_solver = LinearSolver::Ordered;
  auto dense = scenario::make_controller(s, s.task, s.gains, s.dt);
  auto ordered = scenario::make_controller(o, o.task, o.gains, o.dt);
  dense->initialise(s.t_start);
  ordered->initialise(s.t_start);
  double largest = 0.0, worst = 0.0;
  for (const auto& [q, v] : m) {
    ASSERT_EQ(dense->step(q, v), Status::Ok);
    ASSERT_EQ(ordered->step(q, v), Status::Ok);
    largest = std::max(largest, dense->u().cwiseAbs().maxCoeff());
    worst = std::max(worst, (dense->u() - ordered->u()).cwiseAbs().maxCoeff());
  }
  std::printf("inputs differ by %.3g of %.3g\n", worst, largest);
  EXPECT_GT(worst, 0.0);  // another LU indeed
  EXPECT_LE(worst, 100.0 * s.controller.newton.step_tolerance * largest);
}

}  // namespace

TEST(ControllerState, TheOrderedLinearSolverAgreesWithTheDenseWithinTheNewtonTolerances) {
  // the tower crane (its refresh a quarter shorter with it), and the mass-spring chain's 12
  // unknowns, whose dense held matrix is also kept as its explicit inverse (not so the ordered)
  expect_ordered_agrees(scenario::load_control_scenario(test::example("tower_crane.yaml")));
  expect_ordered_agrees(scenario::load_control_scenario(test::example("mass_spring_chain.yaml")));
}
