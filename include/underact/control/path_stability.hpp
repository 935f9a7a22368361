#pragma once
/// \file control/path_stability.hpp
/// Stability along the path (docs/control.md, "Stability along the path"): the sampled closed
/// loop linearised about its nominal motion at instants t_k of the task, not about a rest. The
/// nominal motion is the feedforward's (the loop's when the plant follows it exactly). At each
/// instant the controller's step from the feedforward's state, measured at the feedforward's
/// result (the gains' terms zero, the same solution), is linearised from its Newton matrix, and the
/// plant over one period about the desired state under the step's inputs, in tangent coordinates of
/// the constraint manifold there; the frozen map x_k -> x_{k+1} has the eigenvalues of that
/// instant. A frozen radius above 1 is a mode that grows while the motion passes there: it predicts
/// the growth that a rest cannot show, to the extent that the motion changes slowly against the
/// mode.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "underact/control/inverse_dynamics.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

/// The frozen loop at one instant.
struct PathStabilityPoint {
  double t = 0.0;
  double spectral_radius = 0.0;
  double growth_rate = 0.0, frequency = 0.0;  ///< of the dominant mode, 1/s and rad/s
  std::string dominant_mode;                  ///< describe_mode of it
  /// the feedforward's own recursion, decoupled under scheduled gains (StabilityResult)
  double feedforward_radius = std::numeric_limits<double>::quiet_NaN();
};

struct PathStability {
  std::vector<PathStabilityPoint> points;
  int state_dimension = 0;
  /// Ok, or the step that failed along the way (then the points before it)
  Status status = Status::Ok;
  std::string reason;
  /// The point of the largest frozen radius (the first of equals), or nullptr without points.
  const PathStabilityPoint* worst() const;
};

/// The loop of `controller` (built for the task to follow, with its gains) and `plant`, with
/// `delay` samples of input delay, linearised at t0 + k dt for every `every`-th k up to t_end;
/// `feedforward`: the same controller (model, task, period, settings) without gains, which
/// gives the nominal motion. `progress`, if set, gets the time of each instant analysed.
/// Throws underact::Error when the start fails.
PathStability analyse_stability_along_path(InverseDynamicsSolver& controller,
                                           InverseDynamicsSolver& feedforward, Simulator& plant,
                                           double t0, double t_end, int every = 1, int delay = 0,
                                           const std::function<void(double)>& progress = {},
                                           double eps = 1e-6);

}  // namespace underact
