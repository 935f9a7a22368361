// The governed path (control/path_governor.hpp, scenario/governor.hpp): trajectories followed
// along a path time s(t) (Trajectory::along), the governor's rate law and its exact
// discretisation, and the two fast tasks governed in closed loop: every input inside its bounds,
// the path completed, the swinging unit within 1 mm of its geometric path; with limits never
// reached, the runs are the ungoverned runs bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "helpers.hpp"
#include "rows.hpp"
#include "underact/control/controller.hpp"
#include "underact/control/path_governor.hpp"
#include "underact/core/error.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/trajectory.hpp"
#include "underact/scenario/feasibility.hpp"
#include "underact/scenario/governor.hpp"
#include "underact/studies/closed_form.hpp"

using namespace underact;

namespace {

// s(t) about t: the coefficients of t0 + a tau + b tau^2 + c tau^3
Taylor path_clock(double s0, double a, double b, double c) {
  Taylor s;
  s.c[0] = s0;
  s.c[1] = a;
  s.c[2] = b;
  s.c[3] = c;
  return s;
}

}  // namespace

// compose(p about s0, s) is p(s(t)) to the truncation order: against the atan step's own
// Taylor arithmetic applied to s (an independent evaluation), to round-off.
TEST(GovernedPath, CompositionIsTheFunctionOfThePathTime) {
  const double A = 0.25, r = 7.5, c = 6.0;
  const TrajectoryPtr p = atan_step(A, r, c);
  for (double s0 : {4.0, 5.9, 6.0, 6.3}) {
    const Taylor s = path_clock(s0, 0.6, -0.2, 0.05);
    const Taylor direct = (A * 2.0 / std::numbers::pi) * atan(r * (s - c));
    const Taylor composed = compose(p->expand(s0), s);
    for (int k = 0; k <= kMaxDerivative; ++k)
      EXPECT_NEAR(composed.c[k], direct.c[k], 1e-12 * std::max(1.0, std::abs(direct.c[k])))
          << "s0 " << s0 << " order " << k;
  }
}

// Trajectories built from others follow them along s; at s(t) = t they are their own expansion
// to round-off (the controller on schedule does not evaluate them along s at all).
TEST(GovernedPath, TrajectoriesFollowThePathTime) {
  const TrajectoryPtr m = std::make_shared<Piecewise>(
      std::vector<double>{0.0, 2.0, 5.0},
      std::vector<TrajectoryPtr>{constant(0.0), rest_to_rest(2.0, 5.0, 0.0, 1.0, 4),
                                 constant(1.0)});
  const TrajectoryPtr parts[] = {
      atan_step(0.25, 2.5, 6.0), sum({atan_step(0.1, 2.0, 3.0), ramp(-1.5, 0.02)}),
      affine(polynomial({1.0, 0.5, -0.25, 0.125}), 2.0, -1.0), m, time_scaled(m, 1.7, 0.5)};
  for (const TrajectoryPtr& p : parts)
    for (double t : {0.3, 2.5, 3.7, 4.9, 6.1}) {
      const Taylor e = p->expand(t), same = p->along(Taylor::variable(t));
      for (int k = 0; k <= kMaxDerivative; ++k)
        EXPECT_NEAR(same.c[k], e.c[k], 1e-14 * std::max(1.0, std::abs(e.c[k])));
      const Taylor s = path_clock(t, 0.7, 0.1, -0.03);
      const Taylor a = p->along(s), b = compose(p->expand(t), s);
      for (int k = 0; k <= kMaxDerivative; ++k)
        EXPECT_NEAR(a.c[k], b.c[k], 1e-12 * std::max(1.0, std::abs(b.c[k])));
    }
}

// The climber that balances the path is the closed form of the governed path's derivatives: at
// a uniform rate v it is the climber rebuilt from the path played v times as fast (orders 0..2,
// the closed form's exact ones).
TEST(GovernedPath, AClosedFormOfThePathFollowsTheGovernedPath) {
  const TrajectoryPtr x = atan_step(0.2, 2.0, 3.0), y = atan_step(0.1, 1.5, 3.5),
                      z = ramp(-1.5, 0.01), h = constant(0.5);
  const TrajectoryPtr xe = double_pendulum_climber(x, y, z, h, 5.0, 0.5, 9.81, 0);
  const double v = 1.8, t0 = 1.0;
  const TrajectoryPtr scaled = time_scaled(xe, v, t0);
  for (double t : {1.5, 2.2, 2.6}) {
    const Taylor s = path_clock(t0 + v * (t - t0), v, 0.0, 0.0);
    const Taylor a = xe->along(s), b = scaled->expand(t);
    for (int k = 0; k <= 2; ++k)
      EXPECT_NEAR(a.c[k], b.c[k], 1e-11 * std::max(1.0, std::abs(b.c[k]))) << "order " << k;
  }
}

// The lags' exact discretisation against the closed form of four equal lags driven by a step u
// of the rate from rest: r - 1 = u P(4, w t), d = s - t = u (t - sum_{k=0..3} P(k+1, w t) / w),
// with P(k+1, x) = 1 - e^-x sum_{j<=k} x^j / j!; the clock's derivatives of s against central
// differences of that closed form (step 1e-3 s: truncation h^2 s''' / 6, about 1e-7 of s').
TEST(GovernedPath, TheLagsAreDiscretisedExactly) {
  const double h = 0.01, w = 10.0, rate = 0.4, t0 = 2.0;
  GovernorSettings gs;
  gs.bandwidth = w;
  gs.min_rate = 0.25;
  const PathGovernor g(t0, h, std::vector<double>(2000, rate), h, gs);
  auto P = [](int k1, double x) {
    double s = 0.0, term = 1.0;
    for (int j = 0; j < k1; ++j) {
      s += term;
      term *= x / (j + 1);
    }
    return 1.0 - std::exp(-x) * s;
  };
  const double u = rate - 1.0;
  auto d = [&](double t) {
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) sum += P(k + 1, w * t);
    return u * (t - sum / w);
  };
  GovernorState st;
  g.start(st);
  EXPECT_TRUE(st.active);
  EXPECT_TRUE(st.on_schedule());
  for (int k = 1; k <= 150; ++k) {
    g.advance(st, t0 + (k - 1) * h);
    const double tau = k * h;
    EXPECT_NEAR(st.x[0], d(tau), 1e-13) << "step " << k;
    EXPECT_NEAR(1.0 + st.x[1], 1.0 + u * P(4, w * tau), 1e-13);
    if (k % 25 != 0) continue;
    const Taylor s = g.clock(st, t0 + tau);
    EXPECT_NEAR(s.c[0], t0 + tau + d(tau), 1e-13);
    const double e = 1e-3;
    const double d1 = (d(tau + e) - d(tau - e)) / (2 * e);
    const double d2 = (d(tau + e) - 2 * d(tau) + d(tau - e)) / (e * e);
    EXPECT_NEAR(s.c[1], 1.0 + d1, 1e-6);
    EXPECT_NEAR(2.0 * s.c[2], d2, 1e-4 * std::max(1.0, std::abs(d2)));
  }
  EXPECT_NEAR(st.least_rate, 1.0 + u * P(4, w * 1.5), 1e-13);
}

// The command is the least admissible rate over the preview ahead, linear between the table's
// points, the fastest rate beyond its end; a table that never slows leaves the path on schedule
// to its end.
TEST(GovernedPath, TheCommandLooksAhead) {
  GovernorSettings gs;  // preview 12 / 10 = 1.2 s
  std::vector<double> table(1001, 1.0);
  for (size_t i = 500; i <= 520; ++i) table[i] = 0.5;  // path times 5 .. 5.2 s
  const PathGovernor g(0.0, 0.01, table, 0.01, gs);
  EXPECT_DOUBLE_EQ(g.command(3.5), 1.0);
  EXPECT_DOUBLE_EQ(g.command(3.8), 0.5);  // 5 s within 1.2 s ahead
  EXPECT_DOUBLE_EQ(g.command(5.2), 0.5);
  EXPECT_DOUBLE_EQ(g.command(5.205), 0.75);  // between 0.5 at 5.20 and 1 at 5.21
  EXPECT_DOUBLE_EQ(g.command(20.0), 1.0);
  EXPECT_DOUBLE_EQ(g.admissible(5.1), 0.5);
  const PathGovernor free(0.0, 0.01, std::vector<double>(1001, 1.0), 0.01, gs);
  EXPECT_EQ(free.completion(0.0, 10.0, 1e6), 10.0);
  EXPECT_GT(g.completion(0.0, 10.0, 1e6), 10.1);  // 0.2 s of path at half the rate, at least
  EXPECT_TRUE(std::isnan(g.completion(0.0, 10.0, 100)));
  EXPECT_THROW(PathGovernor(0.0, 0.01, {}, 0.01, gs), Error);
  EXPECT_THROW(PathGovernor(0.0, 0.01, {0.01}, 0.01, gs), Error);  // below min_rate
  gs.margin = 1.0;
  EXPECT_THROW(gs.validate(), Error);
}

namespace {

// The largest distance of the swinging unit's outputs `names` (h:) from the geometric path,
// the polyline through the desired outputs (p:) of the rows at or after t_from.
double path_distance(const test::Rows& r, const std::vector<std::string>& names, double t_from) {
  const size_t n = r.rows.size();
  std::vector<Eigen::Vector3d> P(n), H(n);
  for (size_t i = 0; i < n; ++i) {
    P[i].setZero();
    H[i].setZero();
    for (size_t k = 0; k < names.size(); ++k) {
      P[i][long(k)] = r.at(i, "p:" + names[k]);
      H[i][long(k)] = r.at(i, "h:" + names[k]);
    }
  }
  double worst = 0.0;
  for (size_t i = 0; i < n; ++i) {
    if (r.at(i, "t") < t_from) continue;
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j + 1 < n; ++j) {
      const Eigen::Vector3d ab = P[j + 1] - P[j];
      const double l2 = ab.squaredNorm();
      const double w = l2 > 0.0 ? std::clamp((H[i] - P[j]).dot(ab) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, (P[j] + w * ab - H[i]).norm());
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

// The two fast tasks, governed, in closed loop: no input leaves its bounds at any step, the
// cables keep their least tension, the path is completed and the time lost reported, and the
// swinging unit stays within 1 mm of its geometric path (the planar one after its start's 10 mm
// offset has decayed, from 3 s). Without the governor the same loop leaves the bounds.
TEST(GovernedPath, TheFastTasksKeepTheirBounds) {
  struct Case {
    const char* file;
    std::vector<std::string> path;
    double from;
  };
  for (const Case& c : {Case{"acroboter_planar_fast.yaml", {"x", "z"}, 3.0},
                        Case{"acroboter_spatial_rectangle_fast.yaml", {"x", "y", "z"}, 0.0}}) {
    SCOPED_TRACE(c.file);
    const auto s = scenario::load_control_scenario(test::example(c.file));
    ASSERT_TRUE(s.controller.governor);
    EXPECT_GT(s.loop.t_end, s.task_end());  // the run lengthened to the governed path's end
    test::Rows rows;
    const RunSummary r = scenario::run_simulate(s, &rows).summary;
    ASSERT_EQ(r.status, Status::Ok) << r.reason;
    for (const InputLimitReport& l : r.input_limits) {
      EXPECT_EQ(l.steps_over, 0) << s.model->input_names()[size_t(l.bound.input)];
      EXPECT_GT(l.least_margin, 0.0);
    }
    EXPECT_GE(r.cable_tension_min, 5.0);
    ASSERT_TRUE(r.governor.governed);
    EXPECT_GE(r.governor.path_time_end, s.task_end() - 1e-9);  // the path completed
    EXPECT_NEAR(r.governor.time_lost, r.t_end - r.governor.path_time_end, 1e-12);
    EXPECT_GT(r.governor.time_lost, 0.1);
    EXPECT_LT(r.governor.least_rate, 1.0);
    EXPECT_LE(path_distance(rows, c.path, c.from), 1e-3);
    // the same loop as written leaves its bounds
    auto as_written = s;
    as_written.controller.governor = nullptr;
    as_written.loop.t_end = s.task_end();
    const RunSummary w = scenario::run_simulate(as_written).summary;
    long over = 0;
    for (const InputLimitReport& l : w.input_limits) over += l.steps_over;
    EXPECT_GT(over, 0);
  }
}

// With limits the task never reaches, the governed runs are the ungoverned ones bit for bit:
// the table holds rate 1 everywhere, the lags stay at rest and s(t) = t exactly (the planar
// Section 6 scenario's closed loop, the spatial rectangle's feedforward and closed loop).
TEST(GovernedPath, UnreachedLimitsChangeNothing) {
  struct Case {
    const char* file;
    std::string from, to;
  };
  for (const Case& c :
       {Case{"acroboter_planar.yaml", "\nreference:", "\nlimits: {F_L: 1000}\nreference:"},
        Case{"acroboter_spatial_rectangle.yaml",
             "\nstability:", "\nlimits: {cables: {min: 1}}\nstability:"}}) {
    SCOPED_TRACE(c.file);
    std::string text = test::edited(io::read_text_file(test::example(c.file)), c.from, c.to);
    ASSERT_FALSE(text.empty());
    if (const size_t at = text.find("\nreference:"); at != std::string::npos) {
      const size_t end = text.find("\nstability:", at);
      text.erase(at, end - at);  // the closed-form reference follows the task as written
    }
    const std::string governed =
        test::edited(text, "\ncontroller:\n", "\ncontroller:\n  governor: true\n");
    auto plain = scenario::load_control_scenario_text(text, test::example(c.file));
    plain.error_estimate.enabled = false;  // off on a governed path (it runs at half the period)
    const auto gov = scenario::load_control_scenario_text(governed, test::example(c.file));
    ASSERT_TRUE(gov.controller.governor);
    // the same gains for both: a governed path's LQR is the rest's, the plain task's is designed
    // along the path (docs/control.md, "LQR along the path")
    plain.gains = gov.gains;
    for (double r : gov.controller.governor->rates()) EXPECT_EQ(r, 1.0);
    EXPECT_EQ(gov.loop.t_end, plain.loop.t_end);
    for (bool closed : {false, true}) {
      test::Rows a, b;
      const RunSummary ra = closed ? scenario::run_simulate(plain, &a).summary
                                   : scenario::run_inverse(plain, &a).summary;
      const RunSummary rb =
          closed ? scenario::run_simulate(gov, &b).summary : scenario::run_inverse(gov, &b).summary;
      ASSERT_EQ(ra.status, rb.status);
      EXPECT_EQ(rb.governor.time_lost, 0.0);
      ASSERT_EQ(a.rows.size(), b.rows.size());
      for (size_t i = 0; i < a.rows.size(); ++i)
        for (const std::string& col : a.columns) {
          if (col == "step_time_us") continue;
          ASSERT_EQ(a.at(i, col), b.at(i, col)) << col << " row " << i;
        }
      EXPECT_EQ(b.at(b.rows.size() - 1, "path_time"), b.at(b.rows.size() - 1, "t"));
    }
  }
}

// A controller's state carries the governor's: restored, the governed run goes on bit for bit.
TEST(GovernedPath, TheStateCarriesTheGovernor) {
  const auto s = scenario::load_control_scenario(test::example("acroboter_planar_fast.yaml"));
  auto c = scenario::make_controller(s, s.task, zero_gains(*s.model), s.dt);
  c->initialise(s.t_start);
  Eigen::VectorXd q, v;
  for (int k = 0; k < 520; ++k) {  // into the slowed part (rate below 1 from about 4.8 s)
    q = c->q_desired();
    v = c->v_desired();
    ASSERT_EQ(c->step(q, v), Status::Ok);
  }
  ASSERT_LT(c->state().governor.x[1], 0.0);
  const ControllerState snap = c->state();
  std::vector<double> first;
  for (int k = 0; k < 30; ++k) {
    q = c->q_desired();
    v = c->v_desired();
    c->step(q, v);
    first.push_back(c->u()[0]);
    first.push_back(c->path_time());
  }
  c->restore(snap);
  for (int k = 0; k < 30; ++k) {
    q = c->q_desired();
    v = c->v_desired();
    c->step(q, v);
    EXPECT_EQ(c->u()[0], first[size_t(2 * k)]);
    EXPECT_EQ(c->path_time(), first[size_t(2 * k + 1)]);
  }
  // a governed state on a controller without a governor is refused
  auto plain = make_controller(*s.model, s.task, zero_gains(*s.model), s.dt);
  EXPECT_THROW(plain->restore(snap), Error);
}

// controller.governor: true or its settings; errors name the field; a path no rate down to
// min_rate keeps within the limits is refused, naming min_rate and the input.
TEST(GovernedPath, ScenarioKeys) {
  const std::string base = io::read_text_file(test::example("acroboter_planar_fast.yaml"));
  const std::string on = "  governor: true ";
  auto with = [&](const std::string& to) { return test::edited(base, on, to); };
  auto fails = [&](const std::string& text, const std::string& field, const std::string& says) {
    ASSERT_FALSE(text.empty());
    try {
      scenario::load_control_scenario_text(text, "governor.yaml");
      ADD_FAILURE() << "accepted; expected " << field;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("field '" + field + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(says), std::string::npos) << what;
    }
  };
  const auto set = scenario::load_control_scenario_text(
      with("  governor: {bandwidth: 5, margin: 0.1, preview: 2} "), "governor.yaml");
  EXPECT_EQ(set.governor.bandwidth, 5.0);
  EXPECT_EQ(set.governor.preview_time(), 2.0);
  EXPECT_EQ(set.controller.governor->settings().margin, 0.1);
  fails(with("  governor: {bandwidth: -1} "), "controller.governor.bandwidth", "positive");
  fails(with("  governor: {margin: 1.5} "), "controller.governor.margin", "[0, 1)");
  fails(with("  governor: {rate: 1} "), "controller.governor.rate", "");
  fails(with("  governor: {min_rate: 0.9} "), "controller.governor.min_rate", "'F_L'");
  fails(with("  governor: maybe "), "controller.governor", "");
  std::string none = base;  // the limits: section cut out
  none.erase(none.find("\nlimits:"), none.find("\nstability:") - none.find("\nlimits:"));
  fails(none, "controller.governor", "limits:");
  fails(test::edited(base, "\nstability:",
                     "\nreference:\n  closed_form: {climber: x1, x: x, z: z, h_cc: h_cc, m_su: "
                     "m_SU, m_cc: m_CC}\nstability:"),
        "controller.governor", "reference");
}

// The table holds, where the path is hardest, the fastest of its rates at which the feedforward
// keeps every input inside its bounds moved in by the margin: against the feasibility check of
// the task played uniformly at that rate (inside the moved bounds) and at the next rate up (not),
// for a lower and an upper bound of F_L on its own, with a margin of 60 %.
TEST(GovernedPath, TheTableHoldsTheFastestRateInsideTheMovedBounds) {
  const std::string base = io::read_text_file(test::example("acroboter_planar_fast.yaml"));
  for (const char* bound : {"[-20, 1000]", "[-1000, 20]"}) {
    SCOPED_TRACE(bound);
    std::string text = test::edited(base, "  F_L: 20 ", std::string("  F_L: ") + bound + " ");
    text = test::edited(text, "  cables: {min: 5, max: 200}", "");
    // a margin wide enough to move the rate by more than the table's step of 2^(1/8) (F_L
    // grows like the rate's fifth power here: 5 % of the bound is within one step)
    text = test::edited(text, "  governor: true ", "  governor: {margin: 0.6} ");
    ASSERT_FALSE(text.empty());
    const auto s = scenario::load_control_scenario_text(text, test::example("fast.yaml"));
    ASSERT_EQ(s.input_limits.size(), 1u);
    const std::vector<double>& rates = s.controller.governor->rates();
    const double slowest = *std::min_element(rates.begin(), rates.end());
    ASSERT_LT(slowest, 1.0);
    auto moved = s;  // the bounds the table was made against
    InputLimit& b = moved.input_limits[0];
    const double m = s.governor.margin;
    b.lower += m * std::abs(b.lower);
    b.upper -= m * std::abs(b.upper);
    EXPECT_TRUE(scenario::feasibility(moved, slowest).feasible());
    EXPECT_FALSE(scenario::feasibility(moved, slowest * std::pow(2.0, 0.125)).feasible());
  }
}
