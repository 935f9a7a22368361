// The error a step leaves in z, against the step tolerance it stops on (control/newton.hpp:
// step_tolerance, the error left, relative, max |.| / max(1, |z_i|)). Each closed loop of the
// benchmark's robots runs as shipped; at every step a second controller is restored to the state
// the step started from and solves the same problem by full Newton (a new matrix at every
// iterate) to a step tolerance of 1e-10, whose error after its last update is of that update's
// square: its solution is the reference the step's is measured against (docs/performance.md,
// "The held matrix's error propagator").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "helpers.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

struct ErrorLeft {
  double largest = 0.0;  // the largest error left over the run, relative
  int over = 0;          // steps that left more than the step tolerance
  int steps = 0;
  double tolerance = 0.0;
};

// `step_tolerance` > 0: the controller's, instead of the scenario's
ErrorLeft error_left(const std::string& file, double t_end, double step_tolerance = 0.0) {
  scenario::ControlScenario s = scenario::load_control_scenario(test::example(file));
  s.loop.t_end = std::min(s.loop.t_end, t_end);
  if (step_tolerance > 0.0) s.controller.newton.step_tolerance = step_tolerance;
  auto ctrl = scenario::make_controller(s, s.task, s.gains, s.dt);
  // the reference: full Newton, a new matrix at every iterate, to 1e-10 (1e4 times tighter
  // than the shipped tolerance, 100 times the tightest checked)
  scenario::ControlScenario r = s;
  r.controller.newton.reuse_jacobian = false;
  r.controller.newton.step_tolerance = 1e-10;
  auto ref = scenario::make_controller(r, r.task, r.gains, r.dt);
  ctrl->initialise(s.t_start);
  Simulator plant(*s.plant_model, s.plant);
  plant.reset(ctrl->q_desired() + s.initial_offset, ctrl->v_desired(), s.t_start, true);
  ErrorLeft e;
  e.tolerance = s.controller.newton.step_tolerance;
  ControllerState before = ctrl->state();
  bool first = true;
  const auto out =
      run_closed_loop(*ctrl, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& x) {
        if (!first) {  // after a step: the same problem again, from the state it started from
          ref->restore(before);
          EXPECT_EQ(ref->step(x.q, x.v), Status::Ok) << file << " at t = " << x.t;
          const Eigen::VectorXd &z = ctrl->z(), &zr = ref->z();
          double worst = 0.0;
          for (Eigen::Index i = 0; i < z.size(); ++i)
            worst = std::max(worst, std::abs(z[i] - zr[i]) / std::max(1.0, std::abs(zr[i])));
          e.largest = std::max(e.largest, worst);
          e.over += worst > e.tolerance;
          ++e.steps;
        }
        first = false;
        before = ctrl->state();
      });
  EXPECT_EQ(out.status, Status::Ok) << file << ": " << out.reason;
  std::cout << "[ figures  ] " << file << ": largest error left " << e.largest
            << " (step tolerance " << e.tolerance << "), " << e.over << " of " << e.steps
            << " steps above it\n";
  return e;
}

}  // namespace

TEST(ErrorLeft, TheSimplifiedNewtonStepsLeaveLessThanTheirTolerance) {
  // The simplified Newton iteration stops on its last update or on the estimate theta / (1 -
  // theta) of the updates still to come, theta the ratio of its last two. Measured on these
  // runs: the largest error left 3.6e-8 (the spatial robot, 8 s with the fast stretch about 6 s),
  // 1.1e-8 (the quadrotor), 2.6e-9 (the tower crane), 2.7e-13 (the chain), all under 1e-6.
  for (const auto& [file, t_end] : {std::pair{"acroboter_spatial_section6.yaml", 8.0},
                                    {"quadrotor_slung_load_lqr.yaml", 12.0},
                                    {"tower_crane.yaml", 12.0},
                                    {"mass_spring_chain.yaml", 12.0}}) {
    const ErrorLeft e = error_left(file, t_end);
    EXPECT_GT(e.steps, 100) << file;
    EXPECT_LE(e.largest, e.tolerance) << file;
  }
}

TEST(ErrorLeft, ThePlanarRobotsErrorLeftFollowsItsTolerance) {
  // The planar robot's held matrix has an error propagator far from normal (the climber force
  // F_L): one ratio of two updates can read 0.003 where the next update shrinks by 0.3 only.
  // The stop on the estimate takes theta at least reuse_contraction c = 0.2, so the last update
  // it stops on is at most (1 - c) / c = 4 times the step tolerance, and the error left is
  // checked within that: measured 2.44e-6 at the shipped 1e-6 (48 of 1200 steps above 1e-6)
  // and 1.40e-8 at 1e-8. With the ratio alone it was 5.75e-6 and 9.0e-7, 90 times a tolerance
  // of 1e-8: a tighter tolerance did not tighten the steps (docs/control.md, "Convergence").
  for (const double tolerance : {0.0, 1e-8}) {
    const ErrorLeft e = error_left("acroboter_planar.yaml", 12.0, tolerance);
    EXPECT_GT(e.steps, 1000);
    EXPECT_LE(e.largest, 4.0 * e.tolerance) << "step tolerance " << e.tolerance;
  }
}
