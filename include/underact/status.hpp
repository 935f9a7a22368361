#pragma once
/// \file status.hpp
/// Status codes returned by solver and simulator steps (steps never throw).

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
};

/// Short machine-readable name of a status ("ok", "max_iterations", ...).
const char* to_string(Status s);

}  // namespace underact
