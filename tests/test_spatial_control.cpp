// The spatial ACROBOTER under computed-torque control (SPEC_SPATIAL, task 1, the paper-style
// output set): the feedforward's climber path against the spatial double pendulum's closed form,
// its order, the servo constraints and the cables along the run.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "underact/feedforward.hpp"
#include "underact/io/scenario.hpp"

using namespace underact;

namespace {

io::ControlScenario section6(DiscretisationKind kind) {
  io::ControlScenario s =
      io::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
  s.discretisation = Discretisation::of(kind);
  s.servo_constraints = default_servo_constraints(s.discretisation);
  return s;
}

struct Figures {
  double climber_error = 0.0;  // m, distance in the ceiling plane from the closed form
  double servo_error = 0.0;    // max |h(q^d) - p(t)| over the run
  double tension_min = 0.0;    // N, the least cable tension
};

Figures feedforward_figures(const io::ControlScenario& s, double dt) {
  const int n = s.model->n();
  const Gains zero{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n)};
  auto c = io::make_solver(s, s.task, zero, dt);
  const FeedforwardRun r = run_feedforward(*c, s.t_start, s.loop.t_end);
  EXPECT_EQ(r.status, Status::Ok) << "dt " << dt;
  const auto& R = s.reference;
  Figures f;
  f.climber_error = climber_closed_form_error(r, s.task, R.climber, R.climber_y, R.x, R.y, R.z,
                                              R.h_cc, R.m_su, R.m_cc, R.g);
  const Model& m = *s.model;
  Eigen::VectorXd h(m.output_count()), p(m.output_count());
  f.tension_min = INFINITY;
  for (Eigen::Index k = 0; k < r.u.rows(); ++k) {
    m.outputs(r.q.row(k).transpose(), h);
    s.task.desired_outputs(r.t[static_cast<size_t>(k)], 0, p);
    f.servo_error = std::max(f.servo_error, (h - p).cwiseAbs().maxCoeff());
    for (int i = 0; i < m.l(); ++i)
      if (m.inputs()[i]->tension_only()) f.tension_min = std::min(f.tension_min, r.u(k, i));
  }
  return f;
}

}  // namespace

// With the SU's orientation held, the cables' resultant passes through C and the CG, so the
// spatial task is the double pendulum of Section 4 exactly, and the computed climber path must
// converge to its closed form at the discretisation's order: halving dt divides the error by
// 2^order (measured: backward Euler 4.78 -> 2.35 mm, BDF2 110 -> 27.5 um).
TEST(SpatialControl, FeedforwardClimberConvergesToTheSpatialClosedForm) {
  for (DiscretisationKind kind : {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2}) {
    const io::ControlScenario s = section6(kind);
    const Figures a = feedforward_figures(s, 0.01), b = feedforward_figures(s, 0.005);
    const double order = std::log2(a.climber_error / b.climber_error);
    const int expected = s.discretisation.order();
    EXPECT_GT(order, expected - 0.15) << s.discretisation.name();
    EXPECT_LT(order, expected + 0.3) << s.discretisation.name();
    EXPECT_LT(a.climber_error, expected == 1 ? 6e-3 : 2e-4) << s.discretisation.name();
    // the servo constraints hold to Newton's tolerance, and every cable pulls
    EXPECT_LT(a.servo_error, 1e-9);
    EXPECT_GT(a.tension_min, 15.0);
    std::printf(
        "%s: climber vs closed form %.3g m (10 ms), %.3g m (5 ms), order %.2f; least "
        "tension %.2f N\n",
        s.discretisation.name(), a.climber_error, b.climber_error, order, a.tension_min);
  }
}
