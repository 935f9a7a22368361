#pragma once
/// \file dynamics/plant.hpp
/// What the closed loop drives: anything that holds a state in a model's natural coordinates,
/// takes the inputs, and moves on in time. The library's forward simulator (simulator.hpp) is
/// one plant; a user's own simulator, a MuJoCo model or a robot driver are
/// others. The closed loop (ClosedLoop, run_simulate), the sweeps and the gain design's runs
/// take any of them (examples/cpp/own_plant.cpp).

#include <functional>
#include <memory>
#include <string>

#include "underact/core/status.hpp"
#include "underact/model/model.hpp"

namespace underact {

class Plant {
 public:
  virtual ~Plant() = default;
  /// The model whose coordinates q and v are, and whose inputs u are: its constraints and servo
  /// outputs are what the loop reports as the plant's phi and h. For a plant that is not the
  /// library's simulator, the model describes its geometry (often the controller's own).
  virtual const Model& model() const = 0;
  /// Puts the plant in the state (q, v) at time t (n each); with `project`, onto its
  /// constraints first. Throws underact::Error when it cannot (a state out of range).
  virtual void reset(const VecIn& q, const VecIn& v, double t, bool project) = 0;
  /// Moves on to the time t_next (> t()) with the inputs u (l) held constant (zero-order hold):
  /// t() is t_next afterwards. Returns Status::Ok, or why it could not (the state is then
  /// undefined). Should not allocate: the loop calls it once a sampling period.
  virtual Status advance_to(const VecIn& u, double t_next) = 0;
  /// The state: positions and velocities (n each) at t().
  virtual const Eigen::VectorXd& q() const = 0;
  virtual const Eigen::VectorXd& v() const = 0;
  virtual double t() const = 0;
};

struct SimulatorSettings;

/// Makes the plant of one run from that run's plant model (a scenario's plant model, or a sweep
/// draw's) and the plant settings; the model outlives the plant.
using PlantFactory =
    std::function<std::unique_ptr<Plant>(const Model& plant_model, const SimulatorSettings&)>;

/// Whether the factory's plant of `changed` (a plant model with a parameter changed) differs
/// from its plant of `nominal`: both put at the nominal model's initial positions at rest, then
/// advanced one period `dt` with the inputs one unit above those that hold the nominal start at
/// rest; false when their states agree to 1e-6 of the period's motion (round-off), or when the
/// changed model's plant cannot take the nominal state (a plant whose geometry is its own, such
/// as a MuJoCo model's, does not follow the model's lengths). Throws what the factory throws for
/// the nominal model.
bool plant_follows(const PlantFactory& factory, const Model& nominal, const Model& changed,
                   const SimulatorSettings& settings, double dt);

}  // namespace underact
