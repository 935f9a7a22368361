// The field's benchmarks against their closed forms (docs/closed_forms.md): the rotary tower
// crane and the mass-spring chain, their feedforward at 10, 5, 2 and 1 ms with backward Euler
// and BDF2 against the exact inputs, and the orders of convergence.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "helpers.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/benchmarks.hpp"

using namespace underact;

namespace {

const double kSteps[] = {0.01, 0.005, 0.002, 0.001};

// The largest relative input error of the scenario's feedforward at each step (rows) for each
// input (columns), with the discretisation `kind` and the scenario's servo constraints.
Eigen::MatrixXd errors(const std::string& file, DiscretisationKind kind,
                       Eigen::MatrixXd (*exact)(const FeedforwardRun&, const Task&),
                       const std::string& shape = "") {
  scenario::ControlScenario s = scenario::load_control_scenario(test::example(file));
  if (!shape.empty()) {
    std::ifstream in(test::example(file));
    std::stringstream text;
    text << in.rdbuf();
    const std::string yaml = test::edited(text.str(), "shape: c6", "shape: " + shape);
    EXPECT_FALSE(yaml.empty());
    s = scenario::load_control_scenario_text(yaml, test::example(file));
  }
  s.controller.discretisation = Discretisation::of(kind);
  Eigen::MatrixXd e(4, s.model->l());
  for (int i = 0; i < 4; ++i) {
    const Gains zero = zero_gains(*s.model);
    auto c = scenario::make_controller(s, s.task, zero, kSteps[i]);
    const FeedforwardRun r = run_feedforward(*c, s.t_start, s.loop.t_end);
    EXPECT_EQ(r.status, Status::Ok) << file << " dt " << kSteps[i];
    e.row(i) = relative_input_errors(r, exact(r, s.task)).transpose();
  }
  return e;
}

Eigen::MatrixXd crane_exact(const FeedforwardRun& r, const Task& t) {
  return tower_crane_inputs(r, t, 0, 1, 2, TowerCraneParameters{});
}
Eigen::MatrixXd chain_exact(const FeedforwardRun& r, const Task& t) {
  return spring_chain_inputs(r, t, 0, SpringChainParameters{});
}

// log(e_i / e_(i+1)) / log(h_i / h_(i+1))
double order(const Eigen::MatrixXd& e, int i, int input) {
  return std::log(e(i, input) / e(i + 1, input)) / std::log(kSteps[i] / kSteps[i + 1]);
}

void report(const char* what, const char* kind, const Eigen::MatrixXd& e) {
  std::cout << "[ figures  ] " << what << " " << kind << ":";
  for (int i = 0; i < 4; ++i) {
    std::cout << "  " << kSteps[i] * 1000 << " ms";
    for (Eigen::Index k = 0; k < e.cols(); ++k) std::cout << " " << e(i, k);
  }
  std::cout << "\n";
}

}  // namespace

TEST(Benchmarks, TheTowerCranesFeedforwardConvergesToItsClosedForm) {
  // the projected servo constraints (the example's): backward Euler first order, BDF2 second,
  // down to 1 ms, every input (measured: tau 3.9e-2 .. 3.9e-3 and 8.6e-4 .. 8.6e-6)
  const Eigen::MatrixXd be =
      errors("tower_crane.yaml", DiscretisationKind::BackwardEuler, crane_exact);
  const Eigen::MatrixXd bdf2 = errors("tower_crane.yaml", DiscretisationKind::Bdf2, crane_exact);
  report("tower crane [tau, F_r, tau_d]", "backward_euler", be);
  report("tower crane [tau, F_r, tau_d]", "bdf2", bdf2);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(order(be, i, k), 1.0, 0.05) << "input " << k << ", " << kSteps[i] << " s";
      EXPECT_NEAR(order(bdf2, i, k), 2.0, 0.1) << "input " << k << ", " << kSteps[i] << " s";
    }
    EXPECT_LT(bdf2(1, k), 0.01) << "BDF2 at 5 ms, input " << k;  // within 1 % of its peak
  }
}

TEST(Benchmarks, TheMassSpringChainsFeedforwardConvergesToItsClosedForm) {
  // F needs the path's sixth derivative, through four differences (x2 from the path, x1 from
  // x2'', F from x1''). Backward Euler: first order down to 1 ms. BDF2 errs by h^2 times the
  // path's eighth derivative, which a c6 move (its seventh jumps where it starts and ends) does
  // not have: first order there; a c8 move gives second order from 10 to 2 ms. At 1 ms a floor:
  // the round-off of the step's own solve (a few ulp of the positions) amplified by the four
  // differences, h^-4, measured 6.4e-5 of the peak. Before the moves were summed about their
  // middle in long double (docs/closed_forms.md, "Rest-to-rest moves in round-off") the path's
  // own round-off made that floor 5.5e-4 at 2 ms and 8.3e-3 at 1 ms.
  const Eigen::MatrixXd be =
      errors("mass_spring_chain.yaml", DiscretisationKind::BackwardEuler, chain_exact);
  const Eigen::MatrixXd bdf2 =
      errors("mass_spring_chain.yaml", DiscretisationKind::Bdf2, chain_exact);
  const Eigen::MatrixXd c8 =
      errors("mass_spring_chain.yaml", DiscretisationKind::Bdf2, chain_exact, "c8");
  report("chain [F]", "backward_euler", be);
  report("chain [F]", "bdf2", bdf2);
  report("chain [F], c8 path", "bdf2", c8);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(order(be, i, 0), 1.0, 0.1) << kSteps[i] << " s";
  EXPECT_NEAR(order(bdf2, 0, 0), 1.0, 0.1);  // c6: the move's ends
  EXPECT_NEAR(order(c8, 0, 0), 2.0, 0.1);
  EXPECT_NEAR(order(c8, 1, 0), 2.0, 0.1);
  EXPECT_LT(bdf2(1, 0), 0.01);  // BDF2 at 5 ms within 1 % of the peak (c6 as shipped)
  EXPECT_LT(c8(1, 0), 0.001);
  EXPECT_LT(c8(3, 0), 3e-4);  // the floor at 1 ms, a 28th of the path's round-off's before
}
