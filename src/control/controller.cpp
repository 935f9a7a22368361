#include "underact/control/controller.hpp"

#include "underact/core/error.hpp"

namespace underact {

std::unique_ptr<InverseDynamicsSolver> make_controller(const Model& model, const Task& task,
                                                       const Gains& gains, double dt,
                                                       const ControllerSettings& s) {
  std::unique_ptr<InverseDynamicsSolver> c;
  if (!s.prescribed.empty() &&
      (s.formulation != Formulation::Full || (s.servo() != ServoConstraints::MinimalExtension &&
                                              s.servo() != ServoConstraints::FullExtension)))
    throw Error(
        "the prescribed coordinates are the minimal or full extension's (formulation: "
        "full): the " +
            std::string(s.formulation == Formulation::Full ? name_of(s.servo())
                                                           : "partitioned formulation") +
            " chooses none",
        "prescribed");
  if (s.formulation == Formulation::Full && s.servo() == ServoConstraints::Projected)
    c = std::make_unique<ProjectedInverseDynamics>(model, task, gains, dt, s.newton,
                                                   s.discretisation);
  else if (s.formulation == Formulation::Full)
    c = std::make_unique<FullInverseDynamics>(model, task, gains, dt, s.newton, s.discretisation,
                                              s.servo(), s.prescribed);
  else
    c = std::make_unique<PartitionedInverseDynamics>(model, task, gains, dt, s.newton,
                                                     s.discretisation);
  if (s.input_lower.size() || s.input_upper.size())
    c->set_input_bounds(s.input_lower, s.input_upper);
  if (s.governor) c->set_governor(s.governor);
  return c;
}

}  // namespace underact
