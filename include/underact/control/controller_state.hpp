#pragma once
/// \file control/controller_state.hpp
/// What a computed-torque controller carries from one step to the next, as a value: copy it to
/// keep a snapshot, restore it (InverseDynamicsSolver::restore) to go on from there bit for bit.
/// The controller itself is its settings (model, task, gains, period, formulation, Newton), fixed
/// when it is built, this state, and scratch memory that each call overwrites.

#include <Eigen/Core>

#include "underact/control/newton.hpp"
#include "underact/control/path_governor.hpp"
#include "underact/core/status.hpp"

namespace underact {

/// Per-step report: Newton's figures and what the step found.
struct InverseDynamicsReport : NewtonReport {
  Status status = Status::Ok;
  int slack_input = -1;   ///< index of a tension input <= 0 (Status::SlackCable)
  int unmet_output = -1;  ///< index of the servo output missed (Status::OutputMismatch)
  /// index of a geometric constraint the controlled coordinates fix alone and miss
  /// (Status::OutputMismatch, partitioned formulation)
  int unmet_constraint = -1;
  /// inputs the controller's bounds held this step (set_input_bounds; 0 without bounds)
  int inputs_held = 0;
};

/// A controller's state between steps.
struct ControllerState {
  double t = 0.0;  ///< time of the last step (or of the start), s
  /// The start's time and the steps since: t = t_start + steps h exactly (a grid of whole
  /// steps, no sum of rounded increments).
  double t_start = 0.0;
  long steps = 0;
  /// The sampling period of the controller that made the state, s: a state goes on only in a
  /// controller of the same period (its memory and solutions are of that step).
  double h = 0.0;
  Eigen::VectorXd z;           ///< the last step's unknowns: its solution
  Eigen::VectorXd z_previous;  ///< the step's before: the warm start extrapolates from both
  bool have_previous = false;  ///< z_previous holds a converged step's solution
  /// The discretisation's memory: its k last [positions, velocities] blocks, newest first.
  Eigen::VectorXd memory;
  Eigen::VectorXd q_measured, v_measured;  ///< the last step's measurement (n each)
  /// The servo outputs' integrated errors of the integral action (Gains::K_I; empty without
  /// it): sum of h (p - h(q_measured)) over the steps since the start, each within its limit,
  /// m s.
  Eigen::VectorXd integral;
  /// The last step's result: desired positions and velocities (n), inputs (l), multipliers (m).
  Eigen::VectorXd q_desired, v_desired, u, lambda;
  /// The governed path's state (InverseDynamicsSolver::set_governor; inactive without one).
  GovernorState governor;
  InverseDynamicsReport report;  ///< what the last step did
  NewtonMatrix newton;           ///< the Newton matrix the simplified Newton reuses
};

}  // namespace underact
