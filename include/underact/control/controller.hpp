#pragma once
/// \file control/controller.hpp
/// One place to build a computed-torque controller: the formulation, the discretisation and the
/// Newton settings as data (ControllerSettings), and make_controller() to turn them, a model, a
/// task and gains into a solver. The scenario reader (io/control_scenario.hpp), the CLI, the
/// gain design, the sweeps and the Python module all build their controllers here.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "underact/control/full_inverse_dynamics.hpp"
#include "underact/control/partitioned_inverse_dynamics.hpp"
#include "underact/control/projected_inverse_dynamics.hpp"

namespace underact {

/// The two formulations (partitioned_inverse_dynamics.hpp, full_inverse_dynamics.hpp).
enum class Formulation {
  Partitioned,  ///< the paper's (40)-(45): q_c from the task in closed form
  Full          ///< every coordinate unknown, the servo constraints as equations
};

template <>
struct NameTable<Formulation> {
  static constexpr std::pair<Formulation, const char*> entries[] = {
      {Formulation::Partitioned, "partitioned"}, {Formulation::Full, "full"}};
};

/// How to build a controller.
struct ControllerSettings {
  Formulation formulation = Formulation::Partitioned;
  Discretisation discretisation;  ///< backward Euler (the paper's) by default
  /// Full formulation only: how the servo constraints are imposed; unset, the default of the
  /// linear solver (default_servo_constraints).
  std::optional<ServoConstraints> servo_constraints;
  /// The minimal or full extension's prescribed coordinates (indices into q: l, or m + l), in
  /// place of the column-pivoted QR's choice at the initial positions; empty: that choice.
  std::vector<int> prescribed;
  NewtonSettings newton;
  /// Bounds on the applied inputs (InverseDynamicsSolver::set_input_bounds; l each, infinite
  /// where a side has none); empty: none, the paper's law unchanged.
  Eigen::VectorXd input_lower, input_upper;
  /// The governed path (InverseDynamicsSolver::set_governor); null: the task as written.
  std::shared_ptr<const PathGovernor> governor;
  /// The servo-constraint treatment that applies (the set one, else the default).
  ServoConstraints servo() const {
    return servo_constraints ? *servo_constraints : default_servo_constraints(newton.linear_solver);
  }
};

/// The controller of `settings` for `model`, `task` and `gains` at sampling period dt, s. The
/// task and the gains are copied; the model must outlive the controller (a temporary model is
/// refused at compile time). Throws underact::Error on inconsistent dimensions, a singular mass
/// matrix or bad settings (the field named).
std::unique_ptr<InverseDynamicsSolver> make_controller(const Model& model, const Task& task,
                                                       const Gains& gains, double dt,
                                                       const ControllerSettings& settings = {});
std::unique_ptr<InverseDynamicsSolver> make_controller(
    const Model&& model, const Task& task, const Gains& gains, double dt,
    const ControllerSettings& settings = {}) = delete;

}  // namespace underact
