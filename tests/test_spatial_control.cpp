// The spatial ACROBOTER under computed-torque control (docs/assumptions.md: Section 6 in space, the
// paper-style output set): the feedforward's climber path against the spatial double pendulum's
// closed form, its order, the servo constraints and the cables along the run.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "underact/control/actuator_limits.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/io/scenario.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/closed_form.hpp"
#include "underact/studies/feedforward.hpp"

using namespace underact;

namespace {

scenario::ControlScenario section6(DiscretisationKind kind) {
  scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
  s.controller.discretisation = Discretisation::of(kind);
  s.controller.servo_constraints = default_servo_constraints(s.controller.newton.linear_solver);
  return s;
}

struct Figures {
  double climber_error = 0.0;  // m, distance in the ceiling plane from the closed form
  double servo_error = 0.0;    // max |h(q^d) - p(t)| over the run
  double tension_min = 0.0;    // N, the least cable tension
};

Figures feedforward_figures(const scenario::ControlScenario& s, double dt) {
  const Gains zero = zero_gains(*s.model);
  auto c = scenario::make_controller(s, s.task, zero, dt);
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
    m.output_values(r.q.row(k).transpose(), h);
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
    const scenario::ControlScenario s = section6(kind);
    const Figures a = feedforward_figures(s, 0.01), b = feedforward_figures(s, 0.005);
    const double order = std::log2(a.climber_error / b.climber_error);
    const int expected = s.controller.discretisation.order();
    EXPECT_GT(order, expected - 0.15) << s.controller.discretisation.name();
    EXPECT_LT(order, expected + 0.3) << s.controller.discretisation.name();
    EXPECT_LT(a.climber_error, expected == 1 ? 6e-3 : 2e-4) << s.controller.discretisation.name();
    // the servo constraints hold to Newton's tolerance, and every cable pulls
    EXPECT_LT(a.servo_error, 1e-9);
    EXPECT_GT(a.tension_min, 15.0);
    std::printf(
        "%s: climber vs closed form %.3g m (10 ms), %.3g m (5 ms), order %.2f; least "
        "tension %.2f N\n",
        s.controller.discretisation.name(), a.climber_error, b.climber_error, order, a.tension_min);
  }
}

// Section 6 in space, closed loop, 12 s (docs/assumptions.md), with the
// LQR gains designed when the scenario is read (gains: lqr): the plant's constraints hold after
// 1 s, every cable pulls, each output's error in the last second is below 1e-4 (m, or the
// direction cosines' measure), and the plant's climber converges to the spatial double
// pendulum's closed form from t = 3 s on (after the 1 cm start error has decayed) at the
// order of backward Euler, 5 ms against 10 ms with the same gains.
TEST(SpatialControl, Section6ClosedLoopWithDesignedGains) {
  double climber[2];
  for (int run = 0; run < 2; ++run) {
    scenario::ControlScenario s =
        scenario::load_control_scenario(test::example("acroboter_spatial_section6.yaml"));
    ASSERT_EQ(s.gains_source, io::GainsSource::Lqr);
    if (run == 1) {
      s.dt = 0.005;  // the same PD gains (N/m, N s/m), designed for 10 ms, sampled twice as fast
    }
    const Model& m = *s.model;
    auto ctrl = scenario::make_controller(s, s.task, s.gains, s.dt);
    Simulator plant(*s.plant_model, s.plant);
    start_closed_loop(*ctrl, plant, s.t_start, s.initial_offset);
    const auto& R = s.reference;
    double phi = 0.0, tension = INFINITY, cf = 0.0;
    Eigen::VectorXd last = Eigen::VectorXd::Zero(m.output_count());
    const ClosedLoopOutcome out =
        run_closed_loop(*ctrl, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& k) {
          if (k.t >= 1.0 - 1e-9) phi = std::max(phi, k.phi.cwiseAbs().maxCoeff());
          if (k.t >= s.loop.t_end - 1.0 - 1e-9) last = last.cwiseMax((k.h - k.p).cwiseAbs());
          for (int i = 0; i < m.l(); ++i)
            if (m.inputs()[i]->tension_only()) tension = std::min(tension, k.u[i]);
          if (k.t < 3.0 - 1e-9) return;
          const PendulumPath p{s.task.outputs[R.x]->expand(k.t), s.task.outputs[R.y]->expand(k.t),
                               s.task.outputs[R.z]->expand(k.t),
                               s.task.outputs[R.h_cc]->expand(k.t)};
          DoublePendulumSolution d;
          ASSERT_EQ(solve_double_pendulum(p, R.m_su, R.m_cc, R.g, d), Status::Ok);
          cf = std::max(cf,
                        std::hypot(k.q[R.climber] - d.x_cu.c[0], k.q[R.climber_y] - d.y_cu.c[0]));
        });
    ASSERT_EQ(out.status, Status::Ok) << out.reason;
    EXPECT_LE(phi, 1e-10);
    EXPECT_GT(tension, 0.0);
    for (int k = 0; k < m.output_count(); ++k) EXPECT_LE(last[k], 1e-4) << m.outputs()[k].name;
    climber[run] = cf;
    std::printf(
        "dt %.3f s: max |phi| after 1 s %.2g, least tension %.2f N, largest last-second "
        "error %.2g, climber vs closed form from 3 s %.3g m\n",
        s.dt, phi, tension, last.maxCoeff(), cf);
  }
  const double order = std::log2(climber[0] / climber[1]);
  EXPECT_GT(order, 0.85);
  EXPECT_LT(order, 1.3);
  std::printf("closed-loop climber order %.2f\n", order);
}

// The prescribed climber of the fans set: the closed form as a trajectory. Its value is the
// closed form's; its first and second derivatives match central differences of its value (step
// 1e-3 s: truncation h^2 |x'''|/6 and h^2 |x''''|/12 of order 1e-6 here, round-off 1e-16/h^2
// = 1e-10); beyond the second derivative it is NaN, not a wrong number.
TEST(SpatialControl, ClimberClosedFormTrajectoryCarriesTwoExactDerivatives) {
  const auto x = atan_step(0.25, 2.5, 6.0), y = atan_step(0.15, 2.5, 6.0), z = ramp(-1.5, 0.02),
             h = constant(0.5);
  const auto cx = double_pendulum_climber(x, y, z, h, 5.0, 0.5, 9.81, 0);
  const auto cy = double_pendulum_climber(x, y, z, h, 5.0, 0.5, 9.81, 1);
  const double dt = 1e-3;
  for (double t : {2.0, 5.5, 6.0, 6.3, 9.0}) {
    DoublePendulumSolution d;
    ASSERT_EQ(solve_double_pendulum({x->expand(t), y->expand(t), z->expand(t), h->expand(t)}, 5.0,
                                    0.5, 9.81, d),
              Status::Ok);
    EXPECT_EQ(cx->value(t), d.x_cu.c[0]);
    EXPECT_EQ(cy->value(t), d.y_cu.c[0]);
    for (const auto& c : {cx, cy}) {
      const double fm = c->value(t - dt), f0 = c->value(t), fp = c->value(t + dt);
      EXPECT_NEAR(c->derivative(t, 1), (fp - fm) / (2 * dt), 1e-5) << t;
      EXPECT_NEAR(c->derivative(t, 2), (fp - 2 * f0 + fm) / (dt * dt), 1e-4) << t;
      EXPECT_TRUE(std::isnan(c->derivative(t, 3)));
    }
  }
}

// The Section 7 experiment in space with the fans (docs/assumptions.md): the SU's CG stays
// within 1 mm of the slanted rectangle (the paper's open-loop experiment: 60 mm), every cable
// pulls, and the fans stay far inside their limits, checked at every step.
TEST(SpatialControl, RectangleWithFansStaysWithinAMillimetre) {
  const scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_spatial_rectangle.yaml"));
  ASSERT_EQ(s.input_limits.size(), 3u);
  const Model& m = *s.model;
  auto ctrl = scenario::make_controller(s, s.task, s.gains, s.dt);
  Simulator plant(*s.plant_model, s.plant);
  start_closed_loop(*ctrl, plant, s.t_start, s.initial_offset);
  InputLimitMonitor limits(s.input_limits);
  double deviation = 0.0, tension = INFINITY, phi = 0.0;
  const ClosedLoopOutcome out =
      run_closed_loop(*ctrl, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& k) {
        limits.observe(k.t, k.u);
        deviation = std::max(deviation, (k.h.head<3>() - k.p.head<3>()).norm());  // x, y, z
        if (k.t >= 1.0 - 1e-9) phi = std::max(phi, k.phi.cwiseAbs().maxCoeff());
        for (int i = 0; i < m.l(); ++i)
          if (m.inputs()[i]->tension_only()) tension = std::min(tension, k.u[i]);
      });
  ASSERT_EQ(out.status, Status::Ok) << out.reason;
  EXPECT_LE(deviation, 1e-3);
  EXPECT_GT(tension, 0.0);
  EXPECT_LE(phi, 1e-10);
  for (const auto& r : limits.reports()) {
    EXPECT_EQ(r.steps_over, 0) << m.input_names()[r.bound.input];
    EXPECT_LT(r.peak, 0.1 * r.bound.upper) << m.input_names()[r.bound.input];
    std::printf("%s: peak %.3g (limit %g) at t = %.2f s\n", m.input_names()[r.bound.input].c_str(),
                r.peak, r.bound.upper, r.peak_t);
  }
  std::printf("rectangle: largest CG deviation from the path %.3f mm, least tension %.2f N\n",
              1e3 * deviation, tension);
}

TEST(InputLimits, MonitorReportsWhenWhatAndHowMuch) {
  InputLimitMonitor mon({InputLimit::symmetric(1, 2.0)});
  Eigen::VectorXd u(2);
  const double us[][2] = {{9, 1}, {9, -2.5}, {9, 1.5}, {9, 3.0}};
  for (int k = 0; k < 4; ++k) {
    u << us[k][0], us[k][1];
    mon.observe(0.1 * k, u);
  }
  const auto& r = mon.reports().at(0);
  EXPECT_EQ(r.steps_over, 2);
  EXPECT_DOUBLE_EQ(r.first_over_t, 0.1);
  EXPECT_DOUBLE_EQ(r.peak, 3.0);
  EXPECT_DOUBLE_EQ(r.peak_t, 0.30000000000000004);
}
