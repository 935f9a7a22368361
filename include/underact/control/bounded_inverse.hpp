#pragma once
/// \file control/bounded_inverse.hpp
/// The bounded (stable) inverse of servo outputs with internal dynamics (docs/control.md, "The
/// bounded inverse"). Outputs that are not minimum phase leave unstable internal dynamics, and
/// the causal inverse (the controller's step, marching forward from rest) diverges. Their
/// bounded inverse is not causal: the robot starts to move before the outputs do
/// (pre-actuation) and settles after they stop (post-actuation). Here it is the servo-constraint
/// DAE solved as one boundary value problem over a horizon extended before and after the
/// motion, discretised by central differences (second order, symmetric in time), by Newton on
/// the whole trajectory with a sparse LU. At the horizon's start the internal state lies on the
/// unstable modes of the rest there (nothing stable is excited before the motion); at its end on
/// the stable and marginal modes of the rest there (nothing unstable is left growing).
///
/// Offline: it allocates, and its cost grows with the horizon's instants.

#include <Eigen/Core>
#include <functional>
#include <limits>

#include "underact/core/names.hpp"
#include "underact/dynamics/zero_dynamics.hpp"
#include "underact/model/model.hpp"

namespace underact {

struct Task;

struct BoundedInverseSettings {
  /// How much of the internal motion the horizon's ends may leave (relative): the horizon is
  /// extended ln(1 / decay) / sigma before the outputs move (sigma the slowest unstable rate of
  /// the starting rest) and after they stop (the slowest stable rate of the final rest).
  double decay = 1e-9;
  /// Each extension at most this long, s.
  double max_extension = 60.0;
  /// Newton on the whole trajectory: at most this many iterations, converged when no position
  /// changes by more than `tolerance` (relative to 1 m or the largest position).
  int max_iterations = 30;
  double tolerance = 1e-12;
  /// The horizon reaches at least back to this time and on to this one, s (NaN: as the decay
  /// needs): a second inverse at another period on the same horizon (its error estimate).
  double horizon_start = std::numeric_limits<double>::quiet_NaN();
  double horizon_end = std::numeric_limits<double>::quiet_NaN();
};

struct BoundedInverse {
  double dt = 0.0;
  /// The instants t_0 .. t_N (N + 1), s: the run's own grid extended by whole periods.
  Eigen::VectorXd t;
  /// One row per instant: positions and velocities (n), inputs (l), multipliers (m) and the
  /// desired outputs (l), in model order.
  Eigen::MatrixXd q, v, u, lambda, p;
  /// When the outputs move: the last instant at their start value and the first at their end
  /// value, s.
  double outputs_from = 0.0, outputs_until = 0.0;
  /// When the robot moves: the first instant some coordinate is off the starting rest by more
  /// than 1e-3 of its largest excursion from it, and the last it is off the final rest by more
  /// than 1e-3 of its largest excursion from that; pre-actuation lasts outputs_from -
  /// moves_from, post-actuation moves_until - outputs_until.
  double moves_from = 0.0, moves_until = 0.0;
  /// The internal dynamics at the starting and the final rest.
  ZeroDynamics start, end;
  /// The boundary conditions: at the start (the stable and marginal modes held at rest) and
  /// at the end (the unstable ones).
  int start_conditions = 0, end_conditions = 0;
  int iterations = 0;        ///< Newton's iterations
  double last_change = 0.0;  ///< the largest position change of the last iteration, m
  double pre_actuation() const { return outputs_from - moves_from; }
  double post_actuation() const { return moves_until - outputs_until; }
};

/// The bounded inverse of `task` for `model` from t0 to t_end at period dt, the outputs held at
/// p(t0) before t0 and at p(t_end) after t_end (the task is evaluated on [t0, t_end] only): the
/// horizon begins at t0, or earlier by whole periods when the pre-actuation needs it, and ends at
/// t_end or later. Throws underact::Error (field "task" or "inverse") when a rest of the outputs
/// cannot be found, when the internal dynamics have algebraic parts (no modes to split) or
/// when Newton does not converge. `horizon`, when set, is told the horizon's instants before
/// the solve (a budget's check may throw there).
BoundedInverse bounded_inverse(const Model& model, const Task& task, double t0, double t_end,
                               double dt, const BoundedInverseSettings& settings = {},
                               const std::function<void(long instants)>& horizon = {});

/// How `inverse` and `simulate` invert the servo outputs (`controller.inverse`).
enum class InverseMethod {
  Auto,    ///< bounded when the outputs are non-minimum phase at the task's start, else causal
  Causal,  ///< the controller's step, marching forward (the paper's)
  Bounded  ///< the bounded inverse (bounded_inverse)
};

template <>
struct NameTable<InverseMethod> {
  static constexpr std::pair<InverseMethod, const char*> entries[] = {
      {InverseMethod::Auto, "auto"},
      {InverseMethod::Causal, "causal"},
      {InverseMethod::Bounded, "bounded"}};
};

}  // namespace underact
