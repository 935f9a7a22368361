#pragma once
// The Python module's calls that take arrays, with the checks at its boundary, free of pybind11:
// the bindings (bind_model.cpp, bind_control.cpp) wrap them one to one, and the fuzz target
// fuzz/fuzz_arrays.cpp drives the same code with arrays of any length and value.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "underact/control/controller.hpp"
#include "underact/control/runs.hpp"
#include "underact/core/budget.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/scenario/control_scenario.hpp"

namespace underact::python {

/// A model as Python holds it: shared and never changed (the library's models are immutable).
struct SharedModel {
  std::shared_ptr<const Model> model;
  const Model& operator*() const { return *model; }
  const Model* operator->() const { return model.get(); }
};
inline SharedModel share(Model m) {
  return {std::make_shared<const Model>(std::move(m))};
}

using ScenarioPtr = std::shared_ptr<scenario::ControlScenario>;

/// A controller with what it refers to: the scenario keeps its model alive.
struct Controller {
  ScenarioPtr scenario;
  std::unique_ptr<InverseDynamicsSolver> solver;
};

/// A plant: the simulator with its model.
/// A plant: the library's simulator, or the one a scenario's plant factory makes (a MuJoCo
/// model).
struct Plant {
  SharedModel model;
  std::unique_ptr<underact::Plant> plant;
  /// The simulator when the plant is one (its multipliers, its own step), else null.
  Simulator* sim() const { return dynamic_cast<Simulator*>(plant.get()); }
};

/// The checks at the module's boundary: an argument of the wrong length or shape, or not finite,
/// raises underact::Error (a ValueError in Python) naming the argument, its length and the
/// expected one. `what` says what the entries are ("one per coordinate").
void expect_length(const Eigen::VectorXd& v, Eigen::Index n, const char* arg, const char* what);
void expect_shape(const Eigen::MatrixXd& a, Eigen::Index rows, Eigen::Index cols, const char* arg,
                  const char* what);
void expect_finite(const Eigen::MatrixXd& a, const char* arg);
/// A time: finite and within the model's range (|t| <= 1e12 s).
void expect_time(double t, const char* arg);

/// The scenario's controller (its gains, or zero gains for the feedforward).
Controller make_controller(const ScenarioPtr& s, bool feedforward);
/// A plant of `model` with validated settings.
Plant make_plant(SharedModel model, const SimulatorSettings& s);
/// The plant a factory makes (a scenario's MuJoCo plant) of the model.
Plant make_plant(SharedModel model, const PlantFactory& factory, const SimulatorSettings& s);
SimulatorSettings plant_settings(const std::string& integrator, int substeps, double alpha,
                                 double beta, double rtol, double atol);

/// Model.phi(q, t) and Model.h(q).
Eigen::VectorXd model_phi(const Model& model, const Eigen::VectorXd& q, double t);
Eigen::VectorXd model_h(const Model& model, const Eigen::VectorXd& q);

/// Controller.initialise(t0) and Controller.step(q, v).
void controller_initialise(Controller& c, double t0);
Status controller_step(Controller& c, const Eigen::VectorXd& q, const Eigen::VectorXd& v);

/// Plant.reset(q, v, t, project), Plant.advance(u, dt) and Plant.advance_to(u, t).
void plant_reset(Plant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double t,
                 bool project);
Status plant_advance(Plant& p, const Eigen::VectorXd& u, double dt);
Status plant_advance_to(Plant& p, const Eigen::VectorXd& u, double t);

/// start(controller, plant, t0, offset).
void start(Controller& c, Plant& p, double t0, const Eigen::VectorXd& offset);

/// simulate_open(model, t, u, q0, v0, ...): the rows into `rows`, held to `budget`.
RunSummary simulate_open_run(const Model& model, const std::vector<double>& t,
                             const Eigen::MatrixXd& u, const std::optional<Eigen::VectorXd>& q0,
                             const std::optional<Eigen::VectorXd>& v0,
                             const SimulatorSettings& settings, RowSink& rows,
                             const Budget& budget);

}  // namespace underact::python
