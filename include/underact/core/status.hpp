#pragma once
/// \file core/status.hpp
/// Status codes returned by solver and simulator steps (steps never throw).

#include <utility>

#include "underact/core/names.hpp"

namespace underact {

/// Outcome of one solver or simulator step.
enum class Status {
  Ok,                ///< step completed (Newton converged, integration accepted)
  MaxIterations,     ///< Newton reached its iteration bound without meeting the tolerance
  SingularJacobian,  ///< a linear system could not be solved
  NonFinite,         ///< a NaN or infinity appeared in the state, inputs or residual
  SlackCable,        ///< a tension-only cable was given or asked for a tension <= 0
  StepSizeTooSmall,  ///< the adaptive integrator could not meet its tolerance
  Diverged,          ///< a run exceeded its divergence criterion
  /// the controlled coordinates of the task (the partitioned formulation's q_c = C p + c0) do
  /// not meet the servo outputs: h(q^d) differs from p(t)
  OutputMismatch,
  /// a closed form's geometry is impossible (a unit at or above the ceiling, a cable connector
  /// not above the swinging unit)
  InfeasibleGeometry,
  /// a run would take more steps than its settings allow (ClosedLoopSettings::max_steps)
  LimitExceeded,
  /// a step was given an argument of the wrong size (a measurement of n entries, an input of l)
  InvalidArgument,
  /// a feedforward row whose inputs its error estimate cannot vouch for (error_estimate.hpp):
  /// the step is converged, but a run at half the step disagrees with it by more than the
  /// tolerance, or has failed
  Inaccurate,
};

/// The statuses' names ("ok", "max_iterations", ...): summaries, CSV rows, Python.
template <>
struct NameTable<Status> {
  static constexpr std::pair<Status, const char*> entries[] = {
      {Status::Ok, "ok"},
      {Status::MaxIterations, "max_iterations"},
      {Status::SingularJacobian, "singular_jacobian"},
      {Status::NonFinite, "non_finite"},
      {Status::SlackCable, "slack_cable"},
      {Status::StepSizeTooSmall, "step_size_too_small"},
      {Status::Diverged, "diverged"},
      {Status::OutputMismatch, "output_mismatch"},
      {Status::InfeasibleGeometry, "infeasible_geometry"},
      {Status::LimitExceeded, "limit_exceeded"},
      {Status::InvalidArgument, "invalid_argument"},
      {Status::Inaccurate, "inaccurate"}};
};

}  // namespace underact
