#pragma once
/// \file scenario/feasibility.hpp
/// Feasibility before the run (docs/control.md, "Feasibility before the run"): the feedforward
/// of a scenario's task checked against its inputs' bounds (`limits:`), where and by how much
/// each is left, and the fastest uniform time scaling of the task that keeps every input inside
/// them. The computed-torque law has no freedom in its inputs: for a given output trajectory
/// they are determined, so a task that needs more than an input gives can only be slowed down.

#include <functional>
#include <limits>

#include "underact/scenario/control_scenario.hpp"

namespace underact::scenario {

/// The scenario with its task played `speed` times as fast from t_start (Task time_scaled) and
/// its run ending when the scaled task does: t_start + (t_end - t_start) / speed, rounded up to
/// a whole sampling period. Throws underact::Error (field "speed") unless speed is positive.
ControlScenario time_scaled(const ControlScenario& s, double speed);

/// Throws underact::Error (field "limits") when the scenario bounds no input.
void require_limits(const ControlScenario& s);

/// The feedforward of the task at one speed against the scenario's limits.
struct FeasibilityRun {
  double speed = 1.0;
  RunSummary summary;  ///< its input_limits: one report per bound
  /// The feedforward reached the end with every input inside its bounds at every step.
  bool feasible() const;
};

/// The feedforward of the scenario's task played at `speed` (rows to `rows` if set), within
/// the budget (require_limits first).
FeasibilityRun feasibility(const ControlScenario& s, double speed = 1.0, RowSink* rows = nullptr,
                           const Budget& budget = {});

/// The fastest uniform time scaling found: from speed 1, up (or down, when 1 is not feasible)
/// by factors of 2^(1/4) between 1/16 and 16 to the first change, then bisection to a relative
/// 1e-3. `speed` is the fastest feasible speed found (NaN: none in [1/16, 16] is), `faster` the
/// slowest infeasible one above it (infinite: 16 is feasible too).
struct TimeScaling {
  double speed = std::numeric_limits<double>::quiet_NaN();
  double faster = std::numeric_limits<double>::infinity();
  int runs = 0;  ///< feedforward runs made
};
/// `progress`, if set, gets each speed tried and whether it was feasible.
TimeScaling fastest_time_scaling(const ControlScenario& s, const Budget& budget = {},
                                 const std::function<void(double, bool)>& progress = {});

/// The report under its names (feasibility.json): the run at the scenario's speed (each bound
/// with its first and last instants outside, the time outside, its worst excess and least
/// margin) and the time scaling (the speed, the task's duration at it).
Record feasibility_record(const ControlScenario& s, const FeasibilityRun& at_speed,
                          const TimeScaling& scaling);

}  // namespace underact::scenario
