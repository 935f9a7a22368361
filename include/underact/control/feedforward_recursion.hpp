#pragma once
/// \file control/feedforward_recursion.hpp
/// The feedforward's own recursion along its task: the controller's step, measured at its own
/// desired state (so that the gains play no part), linearised in the memory it starts from. Its
/// spectral radius says whether the discrete servo problem carries its own errors forward
/// (< 1) or amplifies them (> 1): the latter is a servo problem that is singular or
/// ill-conditioned at that period, whatever the plant (docs/control.md, "Servo outputs the
/// method can serve").

#include <functional>
#include <string>
#include <vector>

#include "underact/control/inverse_dynamics.hpp"

namespace underact {

/// One instant of the recursion.
struct RecursionPoint {
  double t = 0.0;
  double radius = 0.0;  ///< spectral radius of the memory's map over one step
  std::string mode;     ///< the coordinates its dominant mode moves most (describe_mode)
  /// InverseDynamicsSolver::split_condition at the instant: the condition of the block that
  /// splits the coordinates into differenced and prescribed ones (NaN: no split)
  double split_condition = 0.0;
};

struct FeedforwardRecursion {
  std::vector<RecursionPoint> points;
  Status status = Status::Ok;  ///< a feedforward step that failed ends the analysis
  std::string reason;
  int every = 1;  ///< steps between the instants analysed
  /// The coordinates the formulation prescribes in place of differencing them
  /// (InverseDynamicsSolver::prescribed), by name; empty when it chooses none.
  std::vector<std::string> prescribed;
  /// The instant of the largest radius (a NaN shows), or nullptr when there is none.
  const RecursionPoint* worst() const;
  /// How much the recursion can amplify an error along the task: the product of the radii
  /// above 1 over every step, each instant's radius standing for the `every` steps around it
  /// (exp of sum every ln max(1, radius)); 1 when it never exceeds 1, infinite for a NaN.
  double amplification() const;
};

/// The feedforward of `feedforward` (a controller with zero gains, or any: its measurement is
/// its own desired state) from t0 to t_end, linearised every `every` steps (from the first).
/// Throws underact::Error if the start fails or every < 1.
FeedforwardRecursion analyse_feedforward_recursion(
    InverseDynamicsSolver& feedforward, double t0, double t_end, int every = 1,
    const std::function<void(double)>& progress = {});

}  // namespace underact
