#pragma once
/// \file control/closed_loop_problem.hpp
/// A closed-loop problem as one description: the controller's model and settings, the task, the
/// plant and the run. The gain design and the robustness sweeps make all their runs from one
/// (design/gain_design.hpp, design/sweep.hpp); a scenario file gives one
/// (scenario::closed_loop_problem).

#include <functional>
#include <memory>
#include <vector>

#include "underact/control/actuator_limits.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/controller.hpp"
#include "underact/dynamics/hidden_state_plant.hpp"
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
  /// The plants of the runs (a user's own simulator or driver); empty: the library's Simulator.
  PlantFactory plant_factory;
  /// The inputs' bounds the runs are checked against (reported, not enforced; the controller's
  /// own bounds, controller.input_lower/upper, hold the inputs).
  std::vector<InputLimit> input_limits;

  /// A controller of the problem's model and settings for `task` and `gains` at dt (it copies
  /// both; the problem's model must outlive it). Throws underact::Error naming the field.
  std::unique_ptr<InverseDynamicsSolver> make_controller(const Task& task,
                                                         const Gains& gains) const {
    return underact::make_controller(*model, task, gains, dt, controller);
  }
  /// The plant of a run whose plant model is `plant_model` (it must outlive the plant):
  /// plant_factory's, or a Simulator with the settings `plant`; seen through the controller
  /// model's coordinates (HiddenStatePlant) when the plant model has more.
  std::unique_ptr<Plant> make_plant(const Model& plant_model) const {
    std::unique_ptr<Plant> p = plant_factory ? plant_factory(plant_model, plant)
                                             : std::make_unique<Simulator>(plant_model, plant);
    if (model && !same_coordinates(plant_model, *model))
      return std::make_unique<HiddenStatePlant>(std::move(p), *model);
    return p;
  }
};

}  // namespace underact
