// underact_accuracy: the convergence study of the discretisations (docs/control.md,
// "Discretisation"). Prints one CSV row per run:
//   case,formulation,discretisation,servo_constraints,dt,error,roughness,condition,status
// - acroboter: examples/acroboter_planar.yaml's feedforward, error = max |x1 - x1 of the
//   double-pendulum closed form| (m);
// - crane: examples/overhead_crane.yaml's feedforward, error = the relative input error against
//   the closed form (13)/(17) (solve_crane), roughness = the largest second difference of F_t
//   over the move (N); crane_c4: the same with the paths' shape c4 instead of the shipped c6.
// Usage: underact_accuracy EXAMPLES_DIR > accuracy.csv   (scripts/accuracy.sh plots it)
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>

#include "underact/core/error.hpp"
#include "underact/io/scenario.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/feedforward.hpp"

using namespace underact;

namespace {

const char* servo_name(const scenario::ControlScenario& s) {
  if (s.controller.formulation != Formulation::Full) return "task";
  return name_of(s.controller.servo());
}

FeedforwardRun feedforward(const scenario::ControlScenario& s, double dt) {
  const Gains zero = zero_gains(*s.model);
  auto c = scenario::make_controller(s, s.task, zero, dt);
  return run_feedforward(*c, s.t_start, s.loop.t_end);
}

void row(const scenario::ControlScenario& s, const char* what, double dt, double err, double rough,
         const FeedforwardRun& r) {
  std::printf("%s,%s,%s,%s,%.6g,%.6e,%.6e,%.3e,%s\n", what, name_of(s.controller.formulation),
              s.controller.discretisation.name(), servo_name(s), dt, err, rough, r.max_condition,
              name_of(r.status));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: underact_accuracy EXAMPLES_DIR > accuracy.csv\n";
    return 2;
  }
  const std::string dir = argv[1];
  const bool progress = isatty(2);
  try {
    std::printf(
        "case,formulation,discretisation,servo_constraints,dt,error,roughness,condition,"
        "status\n");
    const DiscretisationKind kinds[] = {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2,
                                        DiscretisationKind::Bdf3};
    {
      const scenario::ControlScenario base =
          scenario::load_control_scenario(dir + "/acroboter_planar.yaml");
      const auto& R = base.reference;
      for (const char* formulation : {"partitioned", "full"})
        for (DiscretisationKind kind : kinds)
          for (double dt : {0.04, 0.02, 0.01, 0.005, 0.0025, 0.00125, 0.001}) {
            scenario::ControlScenario s = base;
            s.controller.formulation = parse_name<Formulation>(formulation, "formulation");
            s.controller.discretisation = Discretisation::of(kind);
            s.controller.servo_constraints =
                default_servo_constraints(s.controller.newton.linear_solver);
            if (progress)
              std::fprintf(stderr, "\racroboter %s %s dt %g s      ", formulation,
                           s.controller.discretisation.name(), dt);
            const FeedforwardRun r = feedforward(s, dt);
            const double e = r.status == Status::Ok
                                 ? climber_closed_form_error(r, s.task, R.climber, R.x, R.z, R.h_cc,
                                                             R.m_su, R.m_cc, R.g)
                                 : NAN;
            row(s, "acroboter", dt, e, NAN, r);
          }
    }
    // the crane as shipped (c6 paths), and with c4 paths (a kink in F_t where a move starts)
    const std::string crane = dir + "/overhead_crane.yaml";
    std::string c4 = io::read_text_file(crane);
    for (size_t at; (at = c4.find("shape: c6")) != std::string::npos;)
      c4.replace(at, 9, "shape: c4");
    for (const char* what : {"crane", "crane_c4"}) {
      const scenario::ControlScenario base = std::string(what) == "crane"
                                                 ? scenario::load_control_scenario(crane)
                                                 : scenario::load_control_scenario_text(c4, crane);
      const int x = 0, z = 1;  // the outputs x_load, z_load
      for (DiscretisationKind kind : kinds)
        for (ServoConstraints servo :
             {ServoConstraints::Position, ServoConstraints::MinimalExtension,
              ServoConstraints::Projected})
          for (double dt : {0.01, 0.005, 0.0025, 0.00125, 0.001}) {
            scenario::ControlScenario s = base;
            s.controller.discretisation = Discretisation::of(kind);
            s.controller.servo_constraints = servo;
            if (progress)
              std::fprintf(stderr, "\r%s %s %s dt %g s      ", what,
                           s.controller.discretisation.name(), servo_name(s), dt);
            const FeedforwardRun r = feedforward(s, dt);
            const CraneInputError e =
                crane_input_error(r, s.task, x, z, CraneParameters{}, 0.5, 4.5);
            row(s, what, dt, e.relative, e.roughness, r);
          }
    }
    if (progress) std::fprintf(stderr, "\r%60s\r", "");
  } catch (const Error& e) {
    std::cerr << "underact_accuracy: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
