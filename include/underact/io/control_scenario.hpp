#pragma once
/// \file io/control_scenario.hpp
/// Control scenario files (docs/scenario_format.md): a model with its task, controller, plant,
/// run and optional reference, stability, design and sweep sections, read into a
/// ControlScenario as they are written. Resolving what they ask for (`gains: lqr`: gains
/// designed) is the scenario layer's (scenario/control_scenario.hpp).

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "underact/control/actuator_limits.hpp"
#include "underact/control/bounded_inverse.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/closed_loop_problem.hpp"
#include "underact/control/controller.hpp"
#include "underact/control/error_estimate.hpp"
#include "underact/control/task.hpp"
#include "underact/core/error.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/design/sweep.hpp"
#include "underact/dynamics/mujoco_plant.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/model/parametric_model.hpp"
#include "underact/studies/climber_reference.hpp"

namespace underact::io {

/// How a scenario's gains are given (`controller.gains`).
enum class GainsSource {
  Given,  ///< K_P and K_D, or P, D and K_tilde, or a gains file
  None,   ///< `none`: zero gains, the feedforward alone
  Lqr     ///< `lqr`: to be designed (scenario::resolve) by the LQR of the sampled plant at rest
};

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
  /// `controller.inverse`: how the runs invert the outputs (auto: bounded when they are not
  /// minimum phase at the task's start); `bounded` what scenario::resolve decided.
  InverseMethod inverse = InverseMethod::Auto;
  bool bounded = false;
  double dt = 0.01, t_start = 0.0;
  Gains gains;
  /// Where the gains come from; with Lqr they are zero until scenario::resolve designs them.
  GainsSource gains_source = GainsSource::Given;
  /// The configuration of H0 in K_P = H0 A, K_D = H0 B (`gains.configuration`; n), m.
  Eigen::VectorXd gain_configuration;
  /// `controller.gain_schedule`: fixed (H0, the paper's) or desired (H(q^d) every step).
  GainSchedule gain_schedule = GainSchedule::Fixed;
  /// `controller.integral_limit`: the integral action's bound per output, m s (empty: none).
  Eigen::VectorXd integral_limit;
  SimulatorSettings plant;
  /// The plant of the closed-loop runs (simulate, sweep, the design's runs), made from the plant
  /// model: empty, the library's Simulator with the settings above; set in code to drive a
  /// plant of one's own (examples/cpp/own_plant.cpp).
  PlantFactory plant_factory;
  /// `plant.mujoco`: a MuJoCo model as the plant (its factory is then plant_factory).
  MujocoPlantSpec mujoco;
  Eigen::VectorXd initial_offset;  ///< added to the plant's initial positions (n), m
  ClosedLoopSettings loop;
  /// Each input's bounds (`limits:`, and `run.input_limits`' |u| bounds), checked and reported
  /// at every step (the run goes on), and what `feasibility` checks the task against.
  std::vector<InputLimit> input_limits;
  /// `controller.governor`: the path governed within the limits (scenario::resolve makes its
  /// table into controller.governor and lengthens loop.t_end to the governed path's end).
  GovernorSettings governor;
  /// The task's end as written (run.t_end), which a governed run reaches later; NaN: loop.t_end
  /// (task_end()).
  double path_end = std::numeric_limits<double>::quiet_NaN();
  double task_end() const { return std::isnan(path_end) ? loop.t_end : path_end; }
  /// `run.error_estimate`, `run.error_tolerance`: the feedforward's half-step error estimate.
  ErrorEstimateSettings error_estimate;
  /// Closed-form reference of the climber coordinate (paper Fig. 5a), `reference:`.
  ClimberReference reference;
  /// Constant outputs of the resting reference for `stability` (default p(t_start)).
  Eigen::VectorXd stability_outputs;
  /// What `design-gains` asks for (the `design:` section).
  GainDesignSettings design;
  /// How scenario::resolve designed `gains: lqr`, in words (where, about what, the weights'
  /// sources); empty for other gains.
  std::string gains_design;
  /// What `sweep` samples (the `sweep:` section).
  SweepSettings sweep;
};

/// Reads a control scenario as it is written (its `gains: lqr` not yet designed: see
/// scenario::load_control_scenario); throws underact::Error naming file, line and field.
ControlScenario read_control_scenario(const std::string& path);
/// The same from the text of a file named `source` (`model:` and `plant.model` references are
/// resolved relative to it).
ControlScenario read_control_scenario_text(const std::string& text, const std::string& source);
/// Of the plant parameters with their relative errors (a sweep's or a design family's), those
/// the scenario's plant does not follow (plant_follows, over one period from its start; a
/// MuJoCo plant takes its geometry from its XML, and its masses only through
/// plant.mujoco.bodies): none for the library's own plant. The reader refuses a sweep of them.
std::vector<std::string> parameters_the_plant_ignores(
    const ControlScenario& s, const std::vector<std::pair<std::string, double>>& parameters);
/// Whether the file (a valid model file) is a control scenario too: it has `task` and
/// `controller` sections. Throws underact::Error as the model reader does.
bool is_control_scenario(const std::string& path);

/// Which settings of a scenario an error of the library names a field of.
enum class ScenarioPart { Controller, Plant, Loop, Design, Sweep };
/// The error with its field, a field of the part's settings as the library names it (`dt`,
/// `newton.tolerance`, `position_noise`), as the scenario file's path (`controller.dt`,
/// `controller.newton.tolerance`, `plant.measurement_noise.position`), for locate_in_file to
/// find its line. Errors located in a file already are returned as they are.
Error in_scenario(const Error& e, ScenarioPart part);

}  // namespace underact::io
