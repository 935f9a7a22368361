// The discretisations (discretisation.hpp) and the minimal extension of the servo constraints:
// the formulas' exactness, second-order convergence of the ACROBOTER's climber to the
// double-pendulum closed form and of the crane's inputs to theirs, no round-off floor down to
// 1.25 ms, the closed loop with BDF2 (docs/control.md, "Discretisation").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "helpers.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"
#include "underact/io/scenario.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/closed_form.hpp"
#include "underact/studies/feedforward.hpp"

using namespace underact;

namespace {

scenario::ControlScenario with(const char* file, DiscretisationKind kind) {
  scenario::ControlScenario s = scenario::load_control_scenario(test::example(file));
  s.controller.discretisation = Discretisation::of(kind);
  s.controller.servo_constraints = default_servo_constraints(s.controller.newton.linear_solver);
  return s;
}

FeedforwardRun feedforward(const scenario::ControlScenario& s, double dt) {
  const Gains zero = zero_gains(*s.model);
  auto c = scenario::make_controller(s, s.task, zero, dt);
  return run_feedforward(*c, s.t_start, s.loop.t_end);
}

double climber_error(const scenario::ControlScenario& s, double dt) {
  const FeedforwardRun r = feedforward(s, dt);
  EXPECT_EQ(r.status, Status::Ok) << "dt " << dt;
  const auto& R = s.reference;
  return climber_closed_form_error(r, s.task, R.climber, R.x, R.z, R.h_cc, R.m_su, R.m_cc, R.g);
}

}  // namespace

TEST(Discretisation, FormulasDifferentiatePolynomialsOfTheirOrderExactly) {
  // BDF-k is exact for polynomials of degree <= k and not for degree k + 1: the coefficients
  // are checked against x = (t/h)^d at t = h, 0, -h, ... (the derivative of the newest value).
  for (DiscretisationKind kind :
       {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2, DiscretisationKind::Bdf3}) {
    const Discretisation d = Discretisation::of(kind);
    for (int degree = 0; degree <= d.order() + 1; ++degree) {
      auto x = [&](int j) { return std::pow(1.0 - j, degree); };  // x at t = (1 - j) h, h = 1
      double lhs = x(0);
      for (int j = 1; j <= d.steps; ++j) lhs -= d.a[j - 1] * x(j);
      const double derivative = degree == 0 ? 0.0 : degree;  // d/dt t^d at t = 1
      if (degree <= d.order())
        EXPECT_NEAR(lhs / d.beta, derivative, 1e-13) << d.name() << " degree " << degree;
      else
        EXPECT_GT(std::abs(lhs / d.beta - derivative), 0.1) << d.name() << " degree " << degree;
    }
  }
}

TEST(Discretisation, NamesParseAndOthersAreRejectedWithTheField) {
  EXPECT_EQ(Discretisation::of(parse_name<DiscretisationKind>("bdf2", "f")).kind,
            DiscretisationKind::Bdf2);
  EXPECT_STREQ(Discretisation::of(parse_name<DiscretisationKind>("backward_euler", "f")).name(),
               "backward_euler");
  try {
    Discretisation::of(parse_name<DiscretisationKind>("bdf4", "controller.discretisation"));
    FAIL() << "bdf4 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "controller.discretisation");
  }
  // the default treatment is the projected one for every discretisation (the minimal
  // extension with the sparse solver, which serves no other extension)
  const auto s = scenario::load_control_scenario(test::example("overhead_crane.yaml"));
  EXPECT_EQ(s.controller.discretisation.kind, DiscretisationKind::BackwardEuler);
  EXPECT_EQ(s.controller.servo(), ServoConstraints::Projected);
  EXPECT_EQ(default_servo_constraints(LinearSolver::Sparse), ServoConstraints::MinimalExtension);
  EXPECT_EQ(default_servo_constraints(LinearSolver::Ordered), ServoConstraints::Projected);
  // as written in a scenario: formulation full and discretisation bdf2 run the projected
  // treatment; with minimal_extension named, the load's coordinates x_L, z_L are the ones the
  // outputs prescribe
  std::string text = io::read_text_file(test::example("overhead_crane.yaml"));
  const std::string key = "  formulation: full\n";
  ASSERT_NE(text.find(key), std::string::npos);
  text.replace(text.find(key), key.size(), key + "  discretisation: bdf2\n");
  auto b = scenario::load_control_scenario_text(text, test::example("overhead_crane.yaml"));
  EXPECT_EQ(b.controller.discretisation.kind, DiscretisationKind::Bdf2);
  EXPECT_EQ(b.controller.servo(), ServoConstraints::Projected);
  {
    auto c = scenario::make_controller(b, b.task, b.gains, b.dt);
    EXPECT_EQ(dynamic_cast<const FullInverseDynamics*>(c.get()), nullptr);
    EXPECT_EQ(c->prescribed(), std::vector<int>{});
  }
  b.controller.servo_constraints = ServoConstraints::MinimalExtension;
  auto c = scenario::make_controller(b, b.task, b.gains, b.dt);
  const auto* full = dynamic_cast<const FullInverseDynamics*>(c.get());
  ASSERT_NE(full, nullptr);
  EXPECT_EQ(full->servo_constraints(), ServoConstraints::MinimalExtension);
  std::vector<int> pc = full->prescribed_coordinates();
  std::sort(pc.begin(), pc.end());
  EXPECT_EQ(pc, (std::vector<int>{2, 3}));
}

TEST(Discretisation, Bdf2ClimberMeetsTheClosedFormAtSecondOrder) {
  // BDF2 at 10 ms within 1e-4 m of the double-pendulum closed form (backward Euler:
  // 1.9e-3 m), measured order >= 1.9 between successive halvings of 40 .. 5 ms; BDF3 at third
  // order (>= 2.8). Both formulations (the full one with the minimal extension, its default).
  const double dts[] = {0.04, 0.02, 0.01, 0.005};
  for (const char* formulation : {"partitioned", "full"})
    for (DiscretisationKind kind : {DiscretisationKind::Bdf2, DiscretisationKind::Bdf3}) {
      scenario::ControlScenario s = with("acroboter_planar.yaml", kind);
      s.controller.formulation = parse_name<Formulation>(formulation, "formulation");
      s.controller.servo_constraints = default_servo_constraints(s.controller.newton.linear_solver);
      double err[4];
      for (int i = 0; i < 4; ++i) err[i] = climber_error(s, dts[i]);
      std::cout << "[ figures  ] climber vs closed form, " << formulation << " "
                << s.controller.discretisation.name() << ": " << err[0] << " " << err[1] << " "
                << err[2] << " " << err[3] << " m at 40, 20, 10, 5 ms\n";
      const double min_order = kind == DiscretisationKind::Bdf2 ? 1.9 : 2.8;
      for (int i = 0; i < 3; ++i)
        EXPECT_GE(std::log2(err[i] / err[i + 1]), min_order)
            << formulation << " " << s.controller.discretisation.name() << " " << dts[i + 1];
      if (kind == DiscretisationKind::Bdf2) {
        EXPECT_LE(err[2], 1e-4) << formulation;
      }
    }
}

TEST(Discretisation, FullBdf2ClimberKeepsConvergingDownTo1ms) {
  // No round-off floor on Section 6: the full formulation with BDF2 and the minimal
  // extension keeps its second order below 5 ms, down to 1 ms: each step's error at least
  // (h_before / h)^1.8 times smaller (2.5 -> 1.25 -> 1 ms).
  scenario::ControlScenario s = with("acroboter_planar.yaml", DiscretisationKind::Bdf2);
  s.controller.formulation = Formulation::Full;
  s.controller.servo_constraints = ServoConstraints::MinimalExtension;
  const double dts[] = {0.0025, 0.00125, 0.001};
  double err[3];
  for (int i = 0; i < 3; ++i) err[i] = climber_error(s, dts[i]);
  std::cout << "[ figures  ] climber vs closed form, full bdf2: " << err[0] << " " << err[1] << " "
            << err[2] << " m at 2.5, 1.25, 1 ms\n";
  for (int i = 0; i < 2; ++i)
    EXPECT_GE(std::log(err[i] / err[i + 1]) / std::log(dts[i] / dts[i + 1]), 1.8) << dts[i + 1];
}

TEST(Discretisation, CraneInputsConvergeWithoutARoundOffFloor) {
  // On examples/overhead_crane.yaml, against the closed form (13)/(17): BDF2 (with
  // the minimal extension) within 1e-3 relative at 10 ms and 1e-4 at 2.5 ms, and smaller at
  // every smaller step, 10 .. 1.25 ms. The roughness of F_t (largest second difference over the
  // move) at 1.25 ms is that of the exact force, h^2 max |F_t''| (mean value theorem), to 5 %:
  // no noise on top.
  const scenario::ControlScenario s = with("overhead_crane.yaml", DiscretisationKind::Bdf2);
  ASSERT_EQ(s.controller.formulation, Formulation::Full);
  const double dts[] = {0.01, 0.005, 0.0025, 0.00125};
  double rel[4], rough = 0.0;
  for (int i = 0; i < 4; ++i) {
    const FeedforwardRun r = feedforward(s, dts[i]);
    ASSERT_EQ(r.status, Status::Ok) << dts[i];
    const CraneInputError e = crane_input_error(r, s.task, 0, 1, CraneParameters{}, 0.5, 4.5);
    rel[i] = e.relative;
    rough = e.roughness;
  }
  std::cout << "[ figures  ] crane relative input error, bdf2: " << rel[0] << " " << rel[1] << " "
            << rel[2] << " " << rel[3] << " at 10, 5, 2.5, 1.25 ms; roughness at 1.25 ms " << rough
            << " N\n";
  EXPECT_LE(rel[0], 1e-3);
  EXPECT_LE(rel[2], 1e-4);
  for (int i = 0; i < 3; ++i) EXPECT_LT(rel[i + 1], rel[i]) << dts[i + 1];
  // max |F_t''| of the closed form over the move, sampled finely
  double fpp = 0.0;
  for (double t = 0.5; t <= 4.5; t += 1e-4) {
    CraneSolution c;
    ASSERT_EQ(solve_crane(s.task.outputs[0]->expand(t), s.task.outputs[1]->expand(t), 5.0, 0.01,
                          0.05, 2.0, 9.81, c),
              Status::Ok);
    fpp = std::max(fpp, std::abs(c.F_t.derivative(2)));
  }
  const double smooth = 0.00125 * 0.00125 * fpp;
  std::cout << "[ figures  ] h^2 max |F_t''| at 1.25 ms: " << smooth << " N\n";
  EXPECT_LE(rough, 1.05 * smooth);
}

TEST(Discretisation, MinimalExtensionMeetsTheServoConstraintsAtEveryLevel) {
  // The desired state the extension hands to the PD terms: A q = p and A y = p' at every step
  // to Newton's accuracy (the trajectories' exact values; the position level alone leaves
  // A y a difference quotient, off by O(h)), on the crane and the ACROBOTER. Newton stops once
  // an update is below step_tolerance = 1e-6 relative; with the reused matrix the error left is
  // at most reuse_contraction = 0.2 times that: 2e-7 (measured 2.4e-9 m/s on the ACROBOTER).
  for (const char* file : {"overhead_crane.yaml", "acroboter_planar.yaml"}) {
    scenario::ControlScenario s = with(file, DiscretisationKind::Bdf2);
    s.controller.formulation = Formulation::Full;
    s.controller.servo_constraints = ServoConstraints::MinimalExtension;
    const FeedforwardRun r = feedforward(s, 0.005);
    ASSERT_EQ(r.status, Status::Ok) << file;
    const Eigen::MatrixXd& A = s.model->output_matrix();
    Eigen::VectorXd p(A.rows()), pd(A.rows()), h(A.rows());
    double ep = 0.0, ev = 0.0;
    for (size_t k = 0; k < r.t.size(); ++k) {
      s.task.desired_outputs(r.t[k], 0, p);
      s.task.desired_outputs(r.t[k], 1, pd);
      s.model->output_values(r.q.row(k).transpose(), h);
      ep = std::max(ep, (h - p).cwiseAbs().maxCoeff());
      ev = std::max(ev, (A * r.v.row(k).transpose() - pd).cwiseAbs().maxCoeff());
    }
    std::cout << "[ figures  ] " << file << " full bdf2: max |h(q) - p| " << ep
              << " m, max |A y - p'| " << ev << " m/s\n";
    EXPECT_LT(ep, 2e-7) << file;
    EXPECT_LT(ev, 2e-7) << file;
  }
}

TEST(Discretisation, PositionLevelServoConstraintsHaveTheFloorTheExtensionRemoves) {
  // The same crane with the servo constraints at position level only: round-off amplified like
  // eps / h^4 makes F_t rough at 1.25 ms, 100 times more than with the minimal extension.
  scenario::ControlScenario s = with("overhead_crane.yaml", DiscretisationKind::Bdf2);
  s.controller.servo_constraints = ServoConstraints::Position;
  const FeedforwardRun r = feedforward(s, 0.00125);
  ASSERT_EQ(r.status, Status::Ok);
  const double position = crane_input_error(r, s.task, 0, 1, {}, 0.5, 4.5).roughness;
  s.controller.servo_constraints = ServoConstraints::MinimalExtension;
  const double extended =
      crane_input_error(feedforward(s, 0.00125), s.task, 0, 1, {}, 0.5, 4.5).roughness;
  std::cout << "[ figures  ] F_t roughness at 1.25 ms, bdf2: position level " << position
            << " N, minimal extension " << extended << " N\n";
  EXPECT_GT(position, 100.0 * extended);
}

TEST(Discretisation, Bdf2ClosedLoopIsStableWithTheDefaultGains) {
  // The sampled closed loop of Section 6 with BDF2 (its memory two blocks
  // deep) and the default gains: spectral radius below 1, reported; and the 12 s run against
  // the plant with its initial offset: every step ok, cables taut, the constraints met to
  // round-off after 1 s (the plant's Baumgarte-stabilised RK4 gives ~1e-14).
  struct Case {
    DiscretisationKind kind;
    const char* formulation;
  };
  for (const Case& k :
       {Case{DiscretisationKind::Bdf2, "partitioned"},
        Case{DiscretisationKind::Bdf3, "partitioned"}, Case{DiscretisationKind::Bdf2, "full"}}) {
    scenario::ControlScenario s = with("acroboter_planar.yaml", k.kind);
    s.controller.formulation = parse_name<Formulation>(k.formulation, "formulation");
    const Task rest = scenario::resting_task(s);
    auto c = scenario::make_controller(s, rest, s.gains, s.dt);
    Simulator plant(*s.plant_model, s.plant);
    const StabilityResult r = analyse_stability(*c, plant, s.dt, 0.0);
    std::cout << "[ figures  ] spectral radius, " << name_of(s.controller.formulation) << " "
              << s.controller.discretisation.name() << ": " << r.spectral_radius << " (state "
              << c->memory().size() << " memory values)\n";
    EXPECT_LT(r.spectral_radius, 1.0);
    EXPECT_EQ(c->memory().size(), c->discretisation().steps * c->memory_block());
    auto ctrl = scenario::make_controller(s, s.task, s.gains, s.dt);
    Simulator sim(*s.plant_model, s.plant);
    start_closed_loop(*ctrl, sim, s.t_start, s.initial_offset);
    double tension = INFINITY, violation = 0.0;
    const ClosedLoopOutcome out =
        run_closed_loop(*ctrl, sim, s.task, s.dt, s.loop, [&](const ClosedLoopSample& x) {
          tension = std::min(tension, x.u.tail(3).minCoeff());  // u = [F_L, F1, F2, F3]
          if (x.t > 1.0) violation = std::max(violation, x.phi.cwiseAbs().maxCoeff());
        });
    std::cout << "[ figures  ] closed loop, " << name_of(s.controller.formulation) << " "
              << s.controller.discretisation.name() << ": " << out.steps
              << " steps, tensions >= " << tension << " N, |phi| after 1 s <= " << violation
              << "\n";
    EXPECT_EQ(out.status, Status::Ok) << out.reason;
    EXPECT_GT(tension, 0.0);
    EXPECT_LT(violation, 1e-10);
  }
}
