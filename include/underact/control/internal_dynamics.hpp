#pragma once
/// \file control/internal_dynamics.hpp
/// The servo outputs classified along a task (docs/control.md, "Internal dynamics of the servo
/// outputs"): the zero dynamics (dynamics/zero_dynamics.hpp) at the rests of the outputs held at
/// their values p(t) at instants along the task. What the period does (the discretisation's own
/// stability) is apart from this: it is a property of the model and its outputs.

#include <vector>

#include "underact/dynamics/zero_dynamics.hpp"
#include "underact/model/model.hpp"

namespace underact {

struct Task;

struct InternalDynamicsAlong {
  std::vector<double> t;         ///< the instants, s
  std::vector<ZeroDynamics> at;  ///< the internal dynamics at the outputs' rest there
  /// The worst kind along the task (non-minimum phase, then marginal, then minimum phase, then
  /// flat) and the instant with the largest growth rate.
  InternalDynamics kind = InternalDynamics::Flat;
  int worst = 0;
};

/// The internal dynamics at `samples` instants evenly from t0 to t_end (both included; samples
/// >= 1: t0 only), each at the outputs' rest followed from the initial positions along the task
/// in steps of at most 50 ms (so that the rests stay on one branch; 1e4 steps over a task
/// longer than 500 s). Throws underact::Error (field "task" or "outputs") when a rest of the
/// outputs cannot be found or the outputs are not l independent ones.
InternalDynamicsAlong internal_dynamics_along(const Model& model, const Task& task, double t0,
                                              double t_end, int samples = 9);

}  // namespace underact
