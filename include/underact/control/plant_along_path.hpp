#pragma once
/// \file control/plant_along_path.hpp
/// The plant's part of the sampled loop linearised along the task's nominal motion (the
/// feedforward's: the loop's when the plant follows it exactly), at instants of the task rather
/// than about one rest: what the LQR along the path (design/path_lqr.hpp) is designed on.

#include <functional>
#include <string>
#include <vector>

#include "underact/control/sampled_loop.hpp"

namespace underact {

/// The plant over one period at instants t0 + steps[i] dt of the task.
struct PlantAlongPath {
  /// each instant's plant part: dt, n, d, l, the tangent basis N there, the desired
  /// configuration q_ref and the feedforward's inputs u_ref, Px and Pu (no controller part)
  std::vector<SampledLoop> samples;
  std::vector<long> steps;  ///< the step of each instant, increasing from 0
  double t0 = 0.0;
  /// Ok, or why the feedforward or the plant failed along the way (then the instants before)
  Status status = Status::Ok;
  std::string reason;
};

/// Runs `feedforward` (a controller without gains for the task, at its period) from t0 to
/// t_end, measured at its own desired state, and linearises `plant` over one period about the
/// desired state under the step's inputs at steps 0, every, 2 every, ... and at the last step,
/// in the tangent coordinates of each instant (linearise_plant: differences `how` of step
/// eps). `progress`, if set, gets the time of each instant. Throws underact::Error when the
/// start fails (field "stability.every" for every < 1).
PlantAlongPath linearise_plant_along_path(InverseDynamicsSolver& feedforward, Simulator& plant,
                                          double t0, double t_end, int every,
                                          const std::function<void(double)>& progress = {},
                                          double eps = 1e-6,
                                          PlantDifferences how = PlantDifferences::Central);

}  // namespace underact
