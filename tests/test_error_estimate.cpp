// The feedforward's error estimate (control/error_estimate.hpp) and the settled start at small
// steps (InverseDynamicsSolver::initialise).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "helpers.hpp"
#include "partition.hpp"
#include "rows.hpp"
#include "underact/control/error_estimate.hpp"
#include "underact/control/runs.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/slung_load_quadrotor.hpp"

using namespace underact;

namespace {

// A shipped scenario at another period and discretisation. The feedforward does not use the
// gains, so `gains: lqr` is not designed again for the new period.
scenario::ControlScenario example_scenario(const char* name, double dt, DiscretisationKind kind) {
  scenario::RunOptions o;
  o.dt = dt;
  o.discretisation = kind;
  scenario::ControlScenario s = io::read_control_scenario(test::example(name));  // not designed
  s.gains_source = io::GainsSource::Given;
  return scenario::with_options(s, o);
}

using test::Rows;

// The feedforward's F_L (the planar climber's force) at every row.
std::vector<double> feedforward_FL(const scenario::ControlScenario& s) {
  Rows rows;
  scenario::ControlScenario t = s;
  t.error_estimate.enabled = false;
  EXPECT_EQ(scenario::run_inverse(t, &rows).summary.status, Status::Ok);
  std::vector<double> f;
  for (const auto& r : rows.rows) f.push_back(r[rows.col("u:F_L")]);
  return f;
}

// The name of the input with the worst ratio of estimate to size.
std::string worst_input(const RunSummary& r, const Model& model) {
  const int i = r.error_estimate.worst_input;
  return i >= 0 ? model.input_names()[size_t(i)] : "";
}

}  // namespace

TEST(ErrorEstimate, RichardsonFactorsOfTheOrders) {
  // e(h) = C h^p, u(h) - u(h/2) = C h^p (1 - 2^-p): e(h) = (u(h) - u(h/2)) 2^p / (2^p - 1)
  EXPECT_DOUBLE_EQ(HalfStepEstimate::factor(1), 2.0);
  EXPECT_DOUBLE_EQ(HalfStepEstimate::factor(2), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(HalfStepEstimate::factor(3), 8.0 / 7.0);
}

TEST(ErrorEstimate, TracksTheErrorAgainstAFinerRun) {
  // Backward Euler at 10 ms on the planar ACROBOTER: the estimate (from 5 ms) against the
  // error measured with an independent pair, 10 ms and 2.5 ms (Richardson with a ratio of 4:
  // e(h) = (u(h) - u(h/4)) 4 / 3). In the asymptotic range the two agree to O(h) relative: on
  // the rows where the error matters (above a tenth of its peak), their median ratio within
  // 10 % of one and nine rows in ten within 25 %; the rest lie where the error changes sign,
  // both estimates small and their ratio not (0.6 to 1.5 there).
  const auto s = example_scenario("acroboter_planar.yaml", 0.01, DiscretisationKind::BackwardEuler);
  Rows rows;
  const RunSummary r = scenario::run_inverse(s, &rows).summary;
  ASSERT_EQ(r.status, Status::Ok) << r.reason;
  const std::vector<double> fine = feedforward_FL(
      example_scenario("acroboter_planar.yaml", 0.0025, DiscretisationKind::BackwardEuler));
  ASSERT_EQ(fine.size(), 4 * (rows.rows.size() - 1) + 1);
  double peak = 0.0;
  std::vector<double> measured(rows.rows.size());
  for (size_t k = 0; k < rows.rows.size(); ++k) {
    measured[k] = 4.0 / 3.0 * std::abs(rows.rows[k][rows.col("u:F_L")] - fine[4 * k]);
    peak = std::max(peak, measured[k]);
  }
  ASSERT_GT(peak, 0.01);  // first order at 10 ms: a visible error (0.09 N)
  std::vector<double> ratio;
  for (size_t k = 0; k < rows.rows.size(); ++k)
    if (measured[k] >= 0.1 * peak)
      ratio.push_back(rows.rows[k][rows.col("uerr:F_L")] / measured[k]);
  ASSERT_GT(ratio.size(), 50u);
  std::sort(ratio.begin(), ratio.end());
  EXPECT_NEAR(ratio[ratio.size() / 2], 1.0, 0.1);
  const auto within =
      std::count_if(ratio.begin(), ratio.end(), [](double r) { return std::abs(r - 1.0) <= 0.25; });
  EXPECT_GE(double(within), 0.9 * double(ratio.size()));
  EXPECT_NEAR(r.error_estimate.estimate_max[0], peak, 0.25 * peak);
  for (Status st : rows.status) EXPECT_EQ(st, Status::Ok);
}

TEST(ErrorEstimate, NoRowClaimsOkWhenTheInputsAreWrong) {
  // BDF2 at 1 ms on the planar ACROBOTER as the paper partitions it (x4 uncontrolled, its
  // acceleration differenced): the climber force grows to tens of newtons where the exact peak
  // is 3.0 N (10 ms: 3.02 N). Every row whose F_L is off by more than a newton from the 10 ms
  // run there must be flagged, and the run is Inaccurate.
  auto paper = [](double dt) {
    auto s = example_scenario("acroboter_planar.yaml", dt, DiscretisationKind::Bdf2);
    s.task = test::without_controlled(s.task, s.model->coordinate_index("x4"));
    return s;
  };
  const auto s = paper(0.001);
  Rows rows;
  const RunSummary r = scenario::run_inverse(s, &rows).summary;
  EXPECT_EQ(r.status, Status::Inaccurate);
  EXPECT_NE(r.reason.find("not vouched for"), std::string::npos) << r.reason;
  EXPECT_GT(r.error_estimate.rows_over, 0);
  const std::vector<double> coarse = feedforward_FL(paper(0.01));
  int wrong = 0;
  for (size_t k = 0; k < rows.rows.size(); k += 10) {
    const double f = rows.rows[k][rows.col("u:F_L")];
    if (std::abs(f - coarse[k / 10]) <= 1.0) continue;
    ++wrong;
    EXPECT_EQ(rows.status[k], Status::Inaccurate) << "t = " << rows.rows[k][0] << " F_L " << f;
  }
  EXPECT_GT(wrong, 10);  // the case is one where rows are wrong
}

TEST(ErrorEstimate, ThePlanarClimberForceHoldsDownToOneMillisecond) {
  // The shipped planar partition fixes the whole swinging unit (x4 with x3, z3, z4), so no
  // coordinate the outputs determine is differenced: at every period from 10 ms down to 1 ms,
  // with both schemes, every row is vouched for and the peak |F_L| (start-up included) is
  // within 5 % of the 10 ms run's. The paper's partition, x4 differenced, for contrast: its
  // 1 ms peak is off by more than 5 % with both.
  for (auto kind : {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2}) {
    auto peak = [&](double dt, bool paper) {
      auto s = example_scenario("acroboter_planar.yaml", dt, kind);
      if (paper) s.task = test::without_controlled(s.task, s.model->coordinate_index("x4"));
      Rows rows;
      const RunSummary r = scenario::run_inverse(s, &rows).summary;
      if (!paper) {
        EXPECT_EQ(r.status, Status::Ok) << "dt " << dt << ": " << r.reason;
        EXPECT_EQ(r.error_estimate.rows_over, 0) << "dt " << dt;
      }
      double p = 0.0;
      for (const auto& row : rows.rows) p = std::max(p, std::abs(row[rows.col("u:F_L")]));
      return p;
    };
    const double ref = peak(0.01, false);
    for (double dt : {0.005, 0.0025, 0.001}) {
      const double p = peak(dt, false);
      std::cout << "[ figures  ] " << name_of(kind) << " dt " << dt << ": peak |F_L| " << p
                << " N (10 ms: " << ref << " N)\n";
      EXPECT_NEAR(p, ref, 0.05 * ref) << name_of(kind) << " dt " << dt;
    }
    const double paper_ref = peak(0.01, true), paper_1ms = peak(0.001, true);
    std::cout << "[ figures  ] " << name_of(kind) << " paper's partition: peak |F_L| " << paper_1ms
              << " N at 1 ms, " << paper_ref << " N at 10 ms\n";
    EXPECT_GT(std::abs(paper_1ms - paper_ref), 0.05 * paper_ref) << name_of(kind);
  }
}

TEST(ErrorEstimate, AFailedHalfStepRunVouchesForNothingAfterIt) {
  // The spatial Section 6 feedforward with the servo constraints at position level (the
  // shipped full extension runs at 1 ms) runs at 2 ms with backward Euler, but not at 1 ms (its
  // Newton stalls at 0.015 s): from where the half-step run fails, no row is vouched for, and
  // the reason says why.
  auto s =
      example_scenario("acroboter_spatial_section6.yaml", 0.002, DiscretisationKind::BackwardEuler);
  s.controller.servo_constraints = ServoConstraints::Position;
  s.loop.t_end = 1.0;
  Rows rows;
  const RunSummary r = scenario::run_inverse(s, &rows).summary;
  const ErrorEstimateReport& e = r.error_estimate;
  ASSERT_NE(e.half_step_status, Status::Ok);
  EXPECT_EQ(r.status, Status::Inaccurate);
  EXPECT_NE(r.reason.find("half-step run failed"), std::string::npos) << r.reason;
  for (size_t k = 0; k < rows.rows.size(); ++k)
    if (rows.rows[k][0] >= e.half_step_failed_t) {
      EXPECT_EQ(rows.status[k], Status::Inaccurate) << "t = " << rows.rows[k][0];
      EXPECT_TRUE(std::isnan(rows.rows[k][rows.col("uerr:F3")]));
    }
}

TEST(ErrorEstimate, OffLeavesTheRunAsItWas) {
  // run.error_estimate: false: no uerr columns and the same rows, bit for bit.
  auto s = example_scenario("acroboter_planar.yaml", 0.01, DiscretisationKind::Bdf2);
  Rows with, without;
  scenario::run_inverse(s, &with);
  s.error_estimate.enabled = false;
  const RunSummary r = scenario::run_inverse(s, &without).summary;
  EXPECT_EQ(r.error_estimate.rows, 0);
  ASSERT_EQ(with.rows.size(), without.rows.size());
  for (const auto& c : without.columns) EXPECT_NE(c.rfind("uerr:", 0), 0u) << c;
  const size_t fl = without.col("u:F_L"), fl_with = with.col("u:F_L");
  for (size_t k = 0; k < with.rows.size(); ++k)
    EXPECT_EQ(with.rows[k][fl_with], without.rows[k][fl]);
}

TEST(ErrorEstimate, TheToleranceMustBePositive) {
  auto s = example_scenario("acroboter_planar.yaml", 0.01, DiscretisationKind::Bdf2);
  auto half = scenario::make_controller(s, s.task, zero_gains(*s.model), 0.005);
  for (double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    try {
      HalfStepEstimate e(*half, bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& err) {
      EXPECT_EQ(err.field(), "run.error_tolerance");
    }
  }
}

TEST(InverseDynamics, TheStartHoldsAtSmallSteps) {
  // The quasi-static start alone rang through the first steps like O(h^(1-k)): max |F_L| over
  // the first 0.2 s was 0.21 N at 10 ms, 1.7 N at 5 ms, 13 N at 2.5 ms and 206 N at 1 ms
  // (backward Euler), where the motion itself asks 0.004 N. Settled, the start gives the
  // motion's value within 0.01 N, a twentieth of the old ringing at 10 ms. Below that what is
  // left is the partitioned formulation's round-off, which grows through the whole run, not
  // only at its start, and which the error estimate flags: 2e-3 N with backward Euler at
  // 2.5 ms, 0.1 N with BDF2 at 2.5 ms (so BDF2 is held to 10 and 5 ms here).
  for (DiscretisationKind kind : {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2})
    for (double dt : {0.01, 0.005, 0.0025}) {
      if (kind == DiscretisationKind::Bdf2 && dt < 0.005) continue;
      auto s = example_scenario("acroboter_planar.yaml", dt, kind);
      s.loop.t_end = 0.2;
      const std::vector<double> f = feedforward_FL(s);
      double worst = 0.0;
      for (double x : f) worst = std::max(worst, std::abs(x - 0.004));
      std::cout << "[ figures  ] " << name_of(kind) << " dt " << dt
                << " s: max |F_L - 0.004 N| over the first 0.2 s " << worst << " N\n";
      EXPECT_LT(worst, 1e-2) << name_of(kind) << " dt " << dt;
    }
}

TEST(InverseDynamics, NewtonAtRoundOffStopsInsteadOfFailing) {
  // The spatial Section 6 feedforward at 5 ms, with the position-level servo constraints for
  // backward Euler and the minimal extension for BDF2 (the shipped full extension and the
  // default projected treatment have no such steps): steps whose row-scaled residual has
  // reached round-off (1e-16 .. 7e-14) while the updates of the ill-conditioned unknowns no
  // longer shrink used to iterate to max_iterations and fail the run (backward Euler at 4.78 s,
  // BDF2 at 0.005 s at 2.5 ms). They are accepted and counted, and the run, which reaches its
  // end, is vouched for by its error estimate throughout. Backward Euler's run had 3 such steps
  // until the stop on the error estimate took theta at least reuse_contraction; it has none
  // since, and BDF2's run has hundreds.
  for (DiscretisationKind kind : {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2}) {
    auto s = example_scenario("acroboter_spatial_section6.yaml", 0.005, kind);
    s.controller.servo_constraints = kind == DiscretisationKind::BackwardEuler
                                         ? ServoConstraints::Position
                                         : ServoConstraints::MinimalExtension;
    const RunSummary r = scenario::run_inverse(s).summary;
    EXPECT_EQ(r.status, Status::Ok) << name_of(kind) << ": " << r.reason;
    EXPECT_NEAR(r.t_end, 12.0, 1e-9);
    if (kind == DiscretisationKind::Bdf2) {
      EXPECT_GT(r.round_off_floor_steps, 0);
    }
    std::cout << "[ figures  ] spatial Section 6 at 5 ms, " << name_of(kind) << ": "
              << r.round_off_floor_steps << " of " << r.steps
              << " steps accepted at round-off; worst estimate ratio "
              << r.error_estimate.worst_ratio << "\n";
  }
}

// Each input in its own units: the quadrotor's body torques (N m, a hundredth of the thrust in
// N) need the load's 6th derivative, and at 0.5 ms the positions' round-off through the four
// differences that takes is no longer small (docs/control.md, "The quadrotor's torques at small
// steps"). With BDF3 at 0.5 ms a torque is wrong by more than the tolerance of its own peak at
// some rows (8 measured), yet by less than 5 % of the thrust's peak there: judged against 5 % of
// the thrust, as earlier versions did, the run would be vouched for. Judged against their own
// peaks, every such row is flagged and the worst input is a torque. The exact inputs: the closed
// form from the flat outputs (docs/closed_forms.md, "A quadrotor with a slung load").
TEST(ErrorEstimate, EachInputIsJudgedInItsOwnUnits) {
  const auto s = example_scenario("quadrotor_slung_load.yaml", 0.0005, DiscretisationKind::Bdf3);
  Rows rows;
  const RunSummary r = scenario::run_inverse(s, &rows).summary;
  EXPECT_EQ(r.status, Status::Inaccurate) << r.reason;
  const std::string worst = worst_input(r, *s.model);
  EXPECT_TRUE(worst == "M_x" || worst == "M_y" || worst == "M_z") << worst;
  const char* names[] = {"thrust", "M_x", "M_y", "M_z"};
  std::vector<std::array<double, 4>> exact;
  std::array<double, 4> peak{};
  for (size_t k = 0; k < rows.rows.size(); ++k) {
    std::array<Taylor, 3> x;
    for (size_t i = 0; i < 3; ++i) x[i] = s.task.outputs[i]->expand(rows.at(k, "t"));
    SlungLoadSolution out;
    ASSERT_EQ(solve_slung_load_quadrotor(x, SlungLoadQuadrotor{}, out), Status::Ok);
    exact.push_back({out.thrust.c[0], out.M[0], out.M[1], out.M[2]});
    for (size_t i = 0; i < 4; ++i) peak[i] = std::max(peak[i], std::abs(exact.back()[i]));
  }
  int wrong = 0;
  for (size_t k = 0; k < rows.rows.size(); ++k)
    for (size_t i = 1; i < 4; ++i) {
      const double e = std::abs(rows.at(k, std::string("u:") + names[i]) - exact[k][i]);
      if (e <= 0.1 * peak[i]) continue;
      ++wrong;
      EXPECT_LT(e, 0.05 * peak[0]);  // what the cross-unit floor let through
      EXPECT_EQ(rows.status[k], Status::Inaccurate) << names[i] << " at t = " << rows.at(k, "t");
    }
  std::cout << "[ figures  ] quadrotor BDF3 at 0.5 ms: " << wrong
            << " torque values off the closed form by more than 0.1 of their peak; " << r.reason
            << "\n";
  EXPECT_GT(wrong, 0);  // the premise: its torques are wrong somewhere (measured: 8 values)
}
