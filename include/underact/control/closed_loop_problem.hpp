#pragma once
/// \file control/closed_loop_problem.hpp
/// A closed-loop problem as one description: the controller's model and settings, the task, the
/// plant and the run. The gain design and the robustness sweeps make all their runs from one
/// (design/gain_design.hpp, design/sweep.hpp); a scenario file gives one
/// (scenario::closed_loop_problem).

#include <memory>

#include "underact/control/closed_loop.hpp"
#include "underact/control/controller.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

struct ClosedLoopProblem {
  /// The controller's model and the nominal plant's (often the same); shared, so that the
  /// problem and whatever copies it keep them alive.
  std::shared_ptr<const Model> model, plant_model;
  Task task;                       ///< what the servo outputs are to follow
  ControllerSettings controller;   ///< formulation, discretisation, servo constraints, Newton
  double dt = 0.01;                ///< sampling period, s
  double t_start = 0.0;            ///< s
  SimulatorSettings plant;         ///< the plant's integration
  ClosedLoopSettings loop;         ///< the end of the run, its divergence limit, noise, delay
  Eigen::VectorXd initial_offset;  ///< the plant's initial position error (n), m

  /// A controller of the problem's model and settings for `task` and `gains` at dt (it copies
  /// both; the problem's model must outlive it). Throws underact::Error naming the field.
  std::unique_ptr<InverseDynamicsSolver> make_controller(const Task& task,
                                                         const Gains& gains) const {
    return underact::make_controller(*model, task, gains, dt, controller);
  }
};

}  // namespace underact
