#include "underact/control/controller.hpp"

#include "underact/core/error.hpp"

namespace underact {

std::unique_ptr<InverseDynamicsSolver> make_controller(const Model& model, const Task& task,
                                                       const Gains& gains, double dt,
                                                       const ControllerSettings& s) {
  if (s.formulation == Formulation::Full)
    return std::make_unique<FullInverseDynamics>(model, task, gains, dt, s.newton, s.discretisation,
                                                 s.servo());
  return std::make_unique<PartitionedInverseDynamics>(model, task, gains, dt, s.newton,
                                                      s.discretisation);
}

}  // namespace underact
