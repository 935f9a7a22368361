#pragma once
/// \file io/control_scenario.hpp
/// Control scenario files (docs/scenario_format.md): a model with its task, controller, plant,
/// run and optional reference and stability sections.

#include <map>
#include <memory>
#include <string>

#include "underact/control/closed_loop.hpp"
#include "underact/control/controller.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/control/actuator_limits.hpp"
#include "underact/control/inverse_dynamics.hpp"
#include "underact/control/runs.hpp"
#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/design/sweep.hpp"
#include "underact/control/task.hpp"
#include "underact/model/parametric_model.hpp"
#include "underact/studies/climber_reference.hpp"

namespace underact::io {

/// A control scenario: the model (inline, or `model: file.yaml`) with `task`, `controller`,
/// `plant`, `run`, and optional `reference` and `stability` sections (docs/scenario_format.md).
struct ControlScenario {
  std::string name, file;
  std::shared_ptr<const Model> model;        ///< the controller's model
  std::shared_ptr<const Model> plant_model;  ///< the plant's (the same unless `plant.model`)
  /// Both as functions of the parameters of the files that define them (sweeps, robust
  /// design): built again from the files as parsed, without reading them again.
  ParametricModel model_family, plant_family;
  Task task;
  /// `controller`: the formulation, the discretisation, the servo constraints and Newton
  ControllerSettings controller;
  double dt = 0.01, t_start = 0.0;
  Gains gains;
  /// `controller.gains: lqr`: the gains were designed when the scenario was read, by the LQR of
  /// the sampled plant with the design: section's weights and bound (gain_design.hpp).
  bool gains_designed = false;
  /// The configuration of H0 in K_P = H0 A, K_D = H0 B (`gains.configuration`; n), m.
  Eigen::VectorXd gain_configuration;
  SimulatorSettings plant;
  Eigen::VectorXd initial_offset;  ///< added to the plant's initial positions (n), m
  ClosedLoopSettings loop;
  /// `run.input_limits`: |u| bounds checked and reported at every step (the run goes on).
  std::vector<InputLimit> input_limits;
  /// Closed-form reference of the climber coordinate (paper Fig. 5a), `reference:`.
  ClimberReference reference;
  /// Constant outputs of the resting reference for `stability` (default p(t_start)).
  Eigen::VectorXd stability_outputs;
  /// What `design-gains` asks for (the `design:` section).
  GainDesignSettings design;
  /// What `sweep` samples (the `sweep:` section).
  SweepSettings sweep;
};

/// The sampled loop of the scenario linearised about its resting reference (the stability
/// outputs) with zero gains: its plant part Px, Pu, N is what the LQR designs on.
SampledLoop resting_plant_loop(const ControlScenario& s);

/// The LQR gains of the scenario (`controller.gains: lqr`): the sampled plant at rest about the
/// stability outputs, the design: section's weights and spectral radius bound, mapped onto
/// K_P = H0 A, K_D = H0 B (lqr.hpp). Throws underact::Error if no such gain exists.
Gains lqr_gains(const ControlScenario& s);

/// Loads a control scenario; throws underact::Error naming file, line and field.
ControlScenario load_control_scenario(const std::string& path);
/// The same from the text of a file named `source` (`model:` and `plant.model` references are
/// resolved relative to it).
ControlScenario load_control_scenario_text(const std::string& text, const std::string& source);

/// The plant's model with the `sweep.parameters` multiplied by `factors` (one each, in their
/// order: a robustness sweep's draw), built by its ParametricModel; the plant's model itself
/// when the sweep names no parameter.
std::shared_ptr<const Model> plant_model_with(const ControlScenario& s,
                                              const std::vector<double>& factors);

/// The task with its outputs held at `stability.outputs`: the resting reference about which
/// `stability` and `design-gains` linearise the loop.
Task resting_task(const ControlScenario& s);

/// Gains from a file of their own (what `design-gains -o` writes): K_P and K_D, n x n (A and B
/// are allowed and not read). Throws underact::Error naming file, line and field.
Gains load_gains_file(const std::string& path, int n);

/// The sampled closed loop of the scenario linearised about its resting reference (the
/// stability outputs) with the scenario's gains (`underact stability`).
StabilityResult scenario_stability(const ControlScenario& s);

/// A solver of the scenario's formulation for the given task and gains (make_controller with
/// controller_settings(s)); the scenario's model must outlive it.
std::unique_ptr<InverseDynamicsSolver> make_solver(const ControlScenario& s, const Task& task,
                                                   const Gains& gains, double dt);

}  // namespace underact::io
