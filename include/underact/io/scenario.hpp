#pragma once
/// \file io/scenario.hpp
/// Scenario files (docs/scenario_format.md). A closed-form scenario describes a desired path
/// of the swinging unit, the pendulum parameters, a time grid, and optionally open-loop runs of
/// a position-controlled double-pendulum plant fed by the closed forms.

#include <string>
#include <vector>

#include "underact/pendulum.hpp"

namespace underact::io {

/// A `closed_form:` scenario.
struct ClosedFormScenario {
  std::string name;
  std::string file;
  double m_su = 5.0;                             ///< swinging unit mass, kg
  double m_cc = 0.5;                             ///< cable connector mass, kg (double pendulum)
  double g = 9.81;                               ///< m/s^2
  double t_start = 0.0, t_end = 0.0, dt = 0.01;  ///< output grid, s
  /// Path variants: the path is read once per shape (`moves` and `rest_to_rest` entries
  /// without their own shape take it); a single unnamed variant when `shapes` is absent.
  std::vector<std::string> shapes;
  std::vector<PathTrajectories> paths;
  /// Open-loop plant runs (`open_loop:` present).
  bool open_loop = false;
  double plant_m_cu = 1.0;  ///< climber mass of the plant, kg (prescribed: only conditioning)
  double plant_m_cc = 0.5;  ///< connector mass of the plant, kg
  int substeps = 10;        ///< RK4 steps per output period
  std::vector<PendulumModel> feedforward{PendulumModel::Single, PendulumModel::Double};
};

/// Loads a closed-form scenario; throws underact::Error naming file, line and field.
ClosedFormScenario load_closed_form_scenario(const std::string& path);

}  // namespace underact::io

#include <memory>

#include "underact/closed_loop.hpp"
#include "underact/inverse_dynamics.hpp"
#include "underact/task.hpp"

namespace underact::io {

/// A control scenario: the model (inline, or `model: file.yaml`) with `task`, `controller`,
/// `plant`, `run`, and optional `reference` and `stability` sections (docs/scenario_format.md).
struct ControlScenario {
  std::string name, file;
  std::shared_ptr<const Model> model;        ///< the controller's model
  std::shared_ptr<const Model> plant_model;  ///< the plant's (the same unless `plant.model`)
  Task task;
  std::string formulation = "partitioned";  ///< or "full"
  double dt = 0.01, t_start = 0.0;
  Gains gains;
  NewtonSettings newton;
  SimulatorSettings plant;
  Eigen::VectorXd initial_offset;  ///< added to the plant's initial positions (n), m
  ClosedLoopSettings loop;
  /// Closed-form reference of the climber coordinate (paper Fig. 5a): the double and single
  /// pendulum models along the task's x, z, h_cc outputs.
  struct Reference {
    bool enabled = false;
    int climber = -1;               ///< coordinate index
    int x = -1, z = -1, h_cc = -1;  ///< output indices
    double m_su = 0.0, m_cc = 0.0, g = 9.81;
  } reference;
  /// Constant outputs of the resting reference for `stability` (default p(t_start)).
  Eigen::VectorXd stability_outputs;
};

/// Loads a control scenario; throws underact::Error naming file, line and field.
ControlScenario load_control_scenario(const std::string& path);

/// A solver of the scenario's formulation for the given task and gains.
std::unique_ptr<InverseDynamicsSolver> make_solver(const ControlScenario& s, const Task& task,
                                                   const Gains& gains, double dt);

}  // namespace underact::io
