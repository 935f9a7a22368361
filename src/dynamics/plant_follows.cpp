// Whether a plant factory's plants follow a change of their plant model (dynamics/plant.hpp).
#include "underact/core/error.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/dynamics/plant.hpp"
#include "underact/model/model.hpp"

namespace underact {

bool plant_follows(const PlantFactory& factory, const Model& nominal, const Model& changed,
                   const SimulatorSettings& settings, double dt) {
  const Eigen::VectorXd q = nominal.initial_positions(), v = Eigen::VectorXd::Zero(nominal.n());
  // inputs one unit above those holding the nominal start, so that a mass changes the motion
  // (under gravity alone every mass falls alike)
  const Eigen::VectorXd u = static_equilibrium(nominal, q).u + Eigen::VectorXd::Ones(nominal.l());
  std::unique_ptr<Plant> a = factory(nominal, settings);
  a->reset(q, v, 0.0, true);
  const Eigen::VectorXd q0 = a->q();  // the nominal plant's own projection of the start
  if (a->advance_to(u, dt) != Status::Ok) return true;  // nothing to compare: assume it does
  std::unique_ptr<Plant> b = factory(changed, settings);
  try {
    b->reset(q0, v, 0.0, false);
  } catch (const Error&) {
    return false;  // the changed model's plant cannot be where the nominal one is
  }
  if (b->advance_to(u, dt) != Status::Ok) return true;
  // A plant that does not follow differs by round-off only (a MuJoCo model's sites solved onto
  // the points again: 1e-15 m); one that follows, by the parameter's relative change (a few
  // per cent) of the period's motion. The bound between them: 1e-6 of that motion.
  const double motion = (a->q() - q0).cwiseAbs().maxCoeff() + dt * a->v().cwiseAbs().maxCoeff();
  const double apart =
      (a->q() - b->q()).cwiseAbs().maxCoeff() + dt * (a->v() - b->v()).cwiseAbs().maxCoeff();
  return apart > 1e-6 * motion;
}

}  // namespace underact
