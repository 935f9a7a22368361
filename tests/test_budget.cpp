// The guards every run passes before it starts (docs/reliability.md): the work budget, the
// table's values, the time grid of whole steps, empty windows reported as absent, and the model
// checks that refuse inputs and constraints acting on nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "helpers.hpp"
#include "underact/core/budget.hpp"
#include "underact/core/time_grid.hpp"
#include "underact/core/window_peak.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;
using test::field_of;

namespace {

struct CountingSink final : RowSink {
  int begun = 0, rows = 0;
  void begin(const std::vector<std::string>&) override { ++begun; }
  void row(const std::vector<double>&, Status) override { ++rows; }
};

}  // namespace

TEST(Budget, RowsAndWorkBeyondTheBudgetAreRefusedNamingTheField) {
  Budget b;
  b.rows = 100;
  b.work = 1e4;
  EXPECT_EQ(field_of([&] { b.check(100, 100, "the run", "run.t_end"); }), "");  // at the bound
  EXPECT_EQ(field_of([&] { b.check(101, 1, "the run", "run.t_end"); }), "run.t_end");
  EXPECT_EQ(field_of([&] { b.check(100, 101, "the run", "run.t_end"); }), "run.t_end");
  EXPECT_EQ(field_of([&] { b.check(50, 100, "the sweep", "--runs", 3.0); }), "--runs");  // tables
  // products beyond a long, and numbers that are not numbers, are refused, never wrapped
  EXPECT_NE(field_of([&] { b.check(1e300, 1e300, "the run", "f"); }), "");
  EXPECT_NE(field_of([&] { b.check(std::nan(""), 1, "the run", "f"); }), "");
  EXPECT_NE(field_of([&] { b.check(1, std::nan(""), "the run", "f"); }), "");
  try {
    b.check(101, 1, "the run", "run.t_end");
  } catch (const BudgetExceeded& e) {
    EXPECT_NE(std::string(e.what()).find("101 rows"), std::string::npos) << e.what();
  }
}

TEST(Budget, ValuesOfATableAndTheBoundsThemselvesAreChecked) {
  Budget b;
  b.values = 1000;
  EXPECT_EQ(field_of([&] { b.check_values(100, 10, "the table", "f"); }), "");
  EXPECT_EQ(field_of([&] { b.check_values(100, 11, "the table", "f"); }), "f");
  EXPECT_EQ(field_of([&] { b.validate(); }), "");
  Budget bad;
  bad.rows = -1;
  EXPECT_EQ(field_of([&] { bad.validate(); }), "budget.rows");
  bad = Budget{};
  bad.work = std::nan("");
  EXPECT_EQ(field_of([&] { bad.validate(); }), "budget.work");
  bad = Budget{};
  bad.values = 2.5;
  EXPECT_EQ(field_of([&] { bad.validate(); }), "budget.values");
}

TEST(Budget, BudgetedRowsRefusesAWideTableBeforeItsFirstRow) {
  Budget b;
  b.values = 30;
  CountingSink sink;
  BudgetedRows narrow(sink, b, 10, "the table", "run.t_end");
  narrow.begin({"t", "a", "b"});  // 10 x 3 = 30 values: fits
  narrow.row({0, 1, 2}, Status::Ok);
  EXPECT_EQ(sink.begun, 1);
  EXPECT_EQ(sink.rows, 1);
  BudgetedRows wide(sink, b, 10, "the table", "run.t_end");
  EXPECT_THROW(wide.begin({"t", "a", "b", "c"}), BudgetExceeded);
  EXPECT_EQ(sink.begun, 1);  // the sink never saw the wide table
}

// What loading builds is held to the budget, and its refusal stays the budget's own kind (a
// front end says how to raise it): the robust LQR's 27 plants, each linearised at its rest, and
// the governed path's table.
TEST(Budget, LoadingAScenarioIsWithinTheBudget) {
  Budget small;
  small.work = 1e4;
  for (const char* file : {"acroboter_planar_robust.yaml", "acroboter_planar_fast.yaml"}) {
    try {
      (void)scenario::load_control_scenario(test::example(file), small);
      ADD_FAILURE() << file << ": loaded within 1e4 work units";
    } catch (const BudgetExceeded& e) {
      const std::string field = e.field();
      EXPECT_TRUE(field == "design.robust" || field == "controller.governor") << e.what();
    }
    EXPECT_NO_THROW((void)scenario::load_control_scenario(test::example(file)));
  }
}

TEST(TimeGrid, StepsAreWholeAndCheckedAtTheGridsLargestTime) {
  EXPECT_EQ(grid_steps(0.0, 12.0, 0.01, "t_end", "dt"), 1200);
  EXPECT_EQ(grid_steps(-1.0, 1.0, 0.5, "t_end", "dt"), 4);
  EXPECT_EQ(field_of([] { grid_steps(0.0, -1.0, 0.01, "t_end", "dt"); }), "t_end");
  EXPECT_EQ(field_of([] { grid_steps(0.0, 1.0, 0.0, "t_end", "dt"); }), "dt");
  EXPECT_EQ(field_of([] { grid_steps(0.0, 1.0, std::nan(""), "t_end", "dt"); }), "dt");
  EXPECT_EQ(field_of([] { grid_steps(0.0, 1.0, 2.0, "t_end", "dt"); }), "dt");
  EXPECT_NE(field_of([] {
              grid_steps(0.0, std::numeric_limits<double>::infinity(), 1.0, "t_end", "dt");
            }),
            "");
  // a step of 1e-4 s is not resolved at 1e12 s (a double resolves 2.4e-4 s there)
  EXPECT_EQ(field_of([] { grid_steps(1e12 - 1.0, 1e12, 1e-4, "t_end", "dt"); }), "dt");
}

TEST(TimeGrid, AcceptedGridsKeepTheirSpacingToTheStatedBound) {
  // at the bound dt = 1e-11 T the spacing of the rounded times stays within 2.2e-5 of dt (the
  // rounding of t0 + k dt is at most half an ulp of T, 2^-53 T, at each end of a step)
  const double t0 = 9.9e6, dt = 1e-4;  // dt just above 1e-11 T
  const long n = grid_steps(t0, t0 + 0.1, dt, "t_end", "dt");
  EXPECT_EQ(n, 1000);
  double worst = 0.0;
  for (long k = 0; k < n; ++k)
    worst = std::max(worst, std::abs((grid_time(t0, k + 1, dt) - grid_time(t0, k, dt)) / dt - 1.0));
  EXPECT_LE(worst, 2.2e-5);
  EXPECT_GT(worst, 0.0);  // the bound is not vacuous: the spacing does move at 1e7 s
  // and the last time is the end, not a sum of rounded increments past it
  EXPECT_NEAR(grid_time(t0, n, dt), t0 + 0.1, 2.0 * std::nextafter(t0, 2 * t0) - 2.0 * t0);
}

TEST(WindowPeak, AnEmptyWindowIsAbsentNotZero) {
  WindowPeak w(2);
  EXPECT_TRUE(w.empty());
  EXPECT_TRUE(std::isnan(w.value()[0]));
  EXPECT_TRUE(std::isnan(w.value()[1]));
  Eigen::Vector2d a(-3.0, 0.5), b(1.0, -2.0);
  w.observe(a);
  w.observe(b);
  EXPECT_FALSE(w.empty());
  EXPECT_EQ(w.value()[0], 3.0);
  EXPECT_EQ(w.value()[1], 2.0);
}

TEST(ModelChecks, InputsAndConstraintsActingOnNothingAreRefusedAtTheirElement) {
  const std::string base =
      "dimension: 2\nelements:\n"
      "  - {kind: anchor, name: A, position: [0, 0]}\n"
      "  - {kind: anchor, name: B, position: [1, 0]}\n"
      "  - {kind: point, name: P, coordinates: [x, z], mass: 1}\n"
      "  - {kind: cable, name: T, points: [A, P]}\n";
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      io::load_model_string(text, "m.yaml");
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(base + "initial: {positions: {x: 0.5, z: -1}}\n"), "");
  const std::string force = error_of(base + "  - {kind: link_force, name: F, points: [A, B]}\n" +
                                     "initial: {positions: {x: 0.5, z: -1}}\n");
  EXPECT_NE(force.find("m.yaml:7"), std::string::npos) << force;
  EXPECT_NE(force.find("input 'F' acts on no coordinate"), std::string::npos) << force;
  const std::string distance =
      error_of(base + "  - {kind: distance, name: D, points: [A, B], length: 1}\n" +
               "initial: {positions: {x: 0.5, z: -1}}\n");
  EXPECT_NE(distance.find("m.yaml:7"), std::string::npos) << distance;
  EXPECT_NE(distance.find("constraint 'D' does not depend on any coordinate"), std::string::npos)
      << distance;
}
