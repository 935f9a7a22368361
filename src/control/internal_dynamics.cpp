// The servo outputs classified along a task (control/internal_dynamics.hpp).
#include "underact/control/internal_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "consistent_start.hpp"
#include "underact/control/task.hpp"

namespace underact {

namespace {
constexpr double kStep = 0.05;      // s of task time between the rests followed ...
constexpr double kMostSteps = 1e4;  // ... unless the task is longer than 500 s

int severity(InternalDynamics k) {
  switch (k) {
    case InternalDynamics::Flat:
      return 0;
    case InternalDynamics::MinimumPhase:
      return 1;
    case InternalDynamics::Marginal:
      return 2;
    case InternalDynamics::NonMinimumPhase:
      return 3;
  }
  return 0;
}
}  // namespace

InternalDynamicsAlong internal_dynamics_along(const Model& model, const Task& task, double t0,
                                              double t_end, int samples) {
  const int n = model.n(), l = model.l(), m = model.m();
  const detail::StartProblem problem = detail::full_start_problem(model, task);
  Eigen::VectorXd w(n + l + m);
  w << model.initial_positions(), Eigen::VectorXd::Zero(l + m);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  InternalDynamicsAlong r;
  double worst_growth = -INFINITY;
  double t_prev = t0;
  const double step = std::max(kStep, (t_end - t0) / kMostSteps);
  for (int i = 0; i < std::max(1, samples); ++i) {
    const double t = samples > 1 ? t0 + (t_end - t0) * i / (samples - 1) : t0;
    // the rest followed along the task from the last instant in steps of at most `step` of task
    // time, each warm-starting the next: one jump of a whole interval can land Newton on another
    // branch of the rests (a robot's other configuration, with other internal dynamics)
    const int steps = std::max(1, static_cast<int>(std::ceil((t - t_prev) / step)));
    for (int k = 1; k <= steps; ++k)
      w = problem.solve(t_prev + (t - t_prev) * k / steps, w, detail::Motion{zero, zero});
    t_prev = t;
    r.t.push_back(t);
    r.at.push_back(zero_dynamics(model, w.head(n), w.segment(n, l), w.tail(m)));
    const ZeroDynamics& z = r.at.back();
    if (severity(z.kind) > severity(r.kind)) r.kind = z.kind;
    if (z.eigenvalues.size() && z.growth_rate() > worst_growth) {
      worst_growth = z.growth_rate();
      r.worst = i;
    }
  }
  return r;
}

}  // namespace underact
