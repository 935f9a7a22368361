// The paper's Section 6 run from C++ alone, without a YAML file: the planar ACROBOTER built
// element by element, its task, the default gains (52), the controller from the one factory,
// the plant, and the closed loop with its statistics. It prints the figures that
// `underact simulate examples/acroboter_planar.yaml` writes to summary.json (the test
// examples.cpp_section6 compares them).
#include <cstdio>
#include <underact/control/controller.hpp>
#include <underact/control/runs.hpp>
#include <underact/model/builder.hpp>

using namespace underact;

int main() {
  const double m_CU = 1.0, m_CC = 0.5, m_SU = 5.0, L34 = 0.5;  // kg, kg, kg, m
  auto v2 = [](double a, double b) {
    SpatialVector v(2);
    v << a, b;
    return v;
  };
  // The model: q = [x1, x2, z2, x3, z3, x4, z4], u = [F_L, F1, F2, F3] (Fig. 4).
  ModelBuilder b(2, "acroboter_planar");
  b.add_carriage("CU", "x1", m_CU, v2(0, 0), v2(1, 0))
      .add_force("F_L", "x1")
      .add_point("P2", {"x2", "z2"}, m_CC)
      .add_point("P3", {"x3", "z3"})
      .add_point("P4", {"x4", "z4"});
  RigidBody2DSpec su;
  su.name = "SU";
  su.point_i = "P3";
  su.point_j = "P4";
  su.mass = m_SU;
  su.length = L34;
  su.cg_xi = L34 / 2;
  su.inertia = m_SU * L34 * L34 / 12;
  su.constraint = "L34";
  b.add_rigid_body_2d(su)
      .add_cable("F1", "CU", "P2")
      .add_cable("F2", "P2", "P3")
      .add_cable("F3", "P2", "P4")
      .add_output("x", "(x3 + x4)/2")
      .add_output("z", "(z3 + z4)/2")
      .add_output("h_cc", "z2 - (z3 + z4)/2")
      .add_output("tilt", "z3 - z4");
  for (auto [c, q] : {std::pair{"x2", 0.0},
                      {"z2", -1.0},
                      {"x3", -L34 / 2},
                      {"z3", -1.5},
                      {"x4", L34 / 2},
                      {"z4", -1.5}})
    b.set_initial_position(c, q);
  const Model model = b.build();

  // The task (50): the outputs' trajectories, and q_c = C p + c0 for z2, x3, z3, z4 and, by
  // (48) with tilt 0, x4: the whole swinging unit, which then fixes the constraint L34 alone.
  Task task;
  task.outputs = {atan_step(0.25, 2.5, 6.0), ramp(-1.5, 0.02), constant(0.5), constant(0.0)};
  task.controlled = {2, 3, 4, 6, 5};
  task.C.resize(5, 4);
  task.C << 0, 1, 1, 0,  // z2 = z + h_cc
      1, 0, 0, 0,        // x3 = x - L34/2
      0, 1, 0, 0.5,      // z3 = z + tilt/2
      0, 1, 0, -0.5,     // z4 = z - tilt/2
      1, 0, 0, 0;        // x4 = x + L34/2
  task.c0.resize(5);
  task.c0 << 0, -L34 / 2, 0, 0, L34 / 2;

  // The default gains: K_P = H0 diag(P) Ktilde, K_D = H0 diag(D) Ktilde, (52).
  Eigen::MatrixXd Kt(4, 7);
  Kt << 120, -30, 0, 5, 0, 5, 0, 0, 0, 20, 0, 0, 0, 0, 0, 0, 0, 0, 10, 0, 0, 0, 0, 0, 0, 0, 0, 10;
  const Gains gains =
      gains_from_ktilde(model, model.initial_positions(), Eigen::Vector4d(0.25, 10, 10, 10),
                        Eigen::Vector4d(0.2, 1, 0.3, 0.3), Kt);

  // The controller (partitioned, backward Euler, 10 ms) and the plant (RK4, 10 substeps).
  ControllerSettings settings;  // the defaults: Formulation::Partitioned, backward Euler
  settings.newton.max_iterations = 20;
  settings.newton.tolerance = 1e-10;
  auto controller = make_controller(model, task, gains, 0.01, settings);
  Simulator plant(model);

  // The swinging unit starts 1 cm off in x; 12 s of closed loop.
  Eigen::VectorXd offset = Eigen::VectorXd::Zero(model.n());
  offset[model.coordinate_index("x3")] = offset[model.coordinate_index("x4")] = 0.01;
  ClosedLoopSettings loop;
  loop.t_end = 12.0;
  const RunSummary r = run_simulate(*controller, plant, 0.0, offset, loop);

  std::printf("status %s\n", r.status == Status::Ok ? "ok" : r.reason.c_str());
  std::printf("steps %ld\n", r.steps);
  std::printf("constraint_violation_max_after_1s %.17g\n", r.constraint_violation_max);
  std::printf("cable_tension_min %.17g\n", r.cable_tension_min);
  for (int k = 0; k < model.l(); ++k)
    std::printf("input_abs_max.%s %.17g\n", model.input_names()[k].c_str(), r.input_abs_max[k]);
  for (int k = 0; k < model.output_count(); ++k)
    std::printf("output_error_abs_max_last_1s.%s %.17g\n", model.outputs()[k].name.c_str(),
                r.output_error_abs_max_last_1s[k]);
  return r.status == Status::Ok ? 0 : 1;
}
