// The quadrotor with a slung load (examples/quadrotor_slung_load.yaml) against its inverse
// dynamics in closed form from the flat outputs (docs/closed_forms.md, "A quadrotor with a
// slung load"), written independently of the solver: the feedforward converges to it at the
// scheme's order where the tool vouches for it, and no run the tool vouches for has an input
// off it by more than the error estimate's tolerance (0.1) of that input's own peak.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <utility>

#include "helpers.hpp"
#include "rows.hpp"
#include "underact/control/runs.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/slung_load_quadrotor.hpp"

using namespace underact;

namespace {

const char* kFile = "quadrotor_slung_load.yaml";
const char* kFigureEight = "quadrotor_figure_eight.yaml";
const char* kInputs[] = {"thrust", "M_x", "M_y", "M_z"};

// The example at another period and discretisation; `shape` replaces the moves' c6, and
// `far` moves the whole task and the robot 64 m along x and y (the example's file only).
scenario::ControlScenario quadrotor(double dt, DiscretisationKind kind, const char* shape = "c6",
                                    const char* file = kFile, bool far = false) {
  scenario::RunOptions o;
  o.dt = dt;
  o.discretisation = kind;
  std::string text = io::read_text_file(test::example(file));
  if (far) {
    for (const auto& [from, to] :
         {std::pair{"from: 0, moves: [[1, 4, 3]]", "from: 64, moves: [[1, 4, 67]]"},
          std::pair{"from: 0, moves: [[3, 6, 3]]", "from: 64, moves: [[3, 6, 67]]"},
          std::pair{"positions: {xX: a, yY: a, zZ: a, zL: -1}",
                    "positions: {xC: 64, yC: 64, xX: 64 + a, yX: 64, xY: 64, yY: 64 + a, xZ: 64, "
                    "yZ: 64, zZ: a, xL: 64, yL: 64, zL: -1}"}}) {
      text = test::edited(text, from, to);
      EXPECT_FALSE(text.empty()) << from;
    }
  }
  for (size_t at = 0; (at = text.find("shape: c6", at)) != std::string::npos; at += 9)
    text.replace(at + 7, 2, shape);
  scenario::ControlScenario s = io::read_control_scenario_text(text, test::example(file));
  s.gains_source = io::GainsSource::Given;
  return scenario::with_options(s, o);
}

// The closed form's inputs at time t along the scenario's task (outputs x_L, y_L, z_L first).
std::array<double, 4> exact_inputs(const scenario::ControlScenario& s, double t) {
  std::array<Taylor, 3> x;
  for (int i = 0; i < 3; ++i) x[static_cast<size_t>(i)] = s.task.outputs[i]->expand(t);
  SlungLoadQuadrotor p;  // the example's parameters: m_Q 0.5, m_L 0.087, link 1 m, J, g 9.81
  SlungLoadSolution out;
  EXPECT_EQ(solve_slung_load_quadrotor(x, p, out), Status::Ok) << "t = " << t;
  return {out.thrust.c[0], out.M[0], out.M[1], out.M[2]};
}

struct Judged {
  RunSummary summary;
  std::array<double, 4> error{};  // max |u - u_exact| / max |u_exact| per input
  std::array<double, 4> peak{};
};

Judged judge(double dt, DiscretisationKind kind, const char* shape = "c6", const char* file = kFile,
             bool far = false) {
  const auto s = quadrotor(dt, kind, shape, file, far);
  test::Rows rows;
  Judged j;
  j.summary = scenario::run_inverse(s, &rows).summary;
  std::array<double, 4> worst{};
  for (size_t r = 0; r < rows.rows.size(); ++r) {
    const auto u = exact_inputs(s, rows.at(r, "t"));
    for (size_t i = 0; i < 4; ++i) {
      j.peak[i] = std::max(j.peak[i], std::abs(u[i]));
      worst[i] = std::max(worst[i], std::abs(rows.at(r, std::string("u:") + kInputs[i]) - u[i]));
    }
  }
  for (size_t i = 0; i < 4; ++i) j.error[i] = worst[i] / j.peak[i];
  return j;
}

}  // namespace

TEST(SlungLoadQuadrotor, HoverNeedsTheWeightOfBothAndNoTorque) {
  const std::array<Taylor, 3> x = {Taylor::constant(0.3), Taylor::constant(-0.2),
                                   Taylor::constant(-1.0)};
  SlungLoadQuadrotor p;
  SlungLoadSolution out;
  ASSERT_EQ(solve_slung_load_quadrotor(x, p, out), Status::Ok);
  EXPECT_NEAR(out.thrust.c[0], (p.m_Q + p.m_L) * p.g, 1e-12);
  EXPECT_NEAR(out.tension.c[0], p.m_L * p.g, 1e-12);
  EXPECT_NEAR(out.C[2].c[0], 0.0, 1e-15);
  for (double m : out.M) EXPECT_EQ(m, 0.0);
}

TEST(SlungLoadQuadrotor, FeedforwardConvergesToTheClosedForm) {
  // BDF2 at 10 and 5 ms, where the tool vouches for it: every input within 10 % of its peak.
  // The thrust falls at second order (by 2^2, at least 0.8 of it). The torques take the load's
  // 6th derivative, and the c6 moves' 7th jumps where a move starts or ends: there (measured at
  // t = 1.01, 4.02, 6.02 s) they fall at first order only (2, at least 0.8 of it). With c8
  // moves the torques too fall at second order, from 5 to 2.5 ms.
  const Judged a = judge(0.01, DiscretisationKind::Bdf2),
               b = judge(0.005, DiscretisationKind::Bdf2);
  ASSERT_EQ(a.summary.status, Status::Ok) << a.summary.reason;
  ASSERT_EQ(b.summary.status, Status::Ok) << b.summary.reason;
  const Judged c = judge(0.005, DiscretisationKind::Bdf2, "c8"),
               d = judge(0.0025, DiscretisationKind::Bdf2, "c8");
  ASSERT_EQ(c.summary.status, Status::Ok) << c.summary.reason;
  ASSERT_EQ(d.summary.status, Status::Ok) << d.summary.reason;
  for (size_t i = 0; i < 4; ++i) {
    std::cout << "[ figures  ] " << kInputs[i] << " (peak " << a.peak[i]
              << "): BDF2 error, c6 moves: " << a.error[i] << " at 10 ms, " << b.error[i]
              << " at 5 ms (ratio " << a.error[i] / b.error[i] << "); c8 moves: " << c.error[i]
              << " at 5 ms, " << d.error[i] << " at 2.5 ms (ratio " << c.error[i] / d.error[i]
              << ")\n";
    EXPECT_LT(a.error[i], 0.1) << kInputs[i];
    EXPECT_GT(a.error[i] / b.error[i], i == 0 ? 3.2 : 1.6) << kInputs[i];
    EXPECT_GT(c.error[i] / d.error[i], 3.2) << kInputs[i];
  }
}

TEST(SlungLoadQuadrotor, TheTorquesKeepBdf2sOrderDownTo1ms) {
  // c8 moves, BDF2 at 2 and 1 ms, both vouched for. The thrust and the two tilting torques fall
  // at second order (by 2^2, at least 0.8 of it). Before the moves were summed about their middle
  // in long double (docs/closed_forms.md, "Rest-to-rest moves in round-off") the path's round-off
  // went through the torques' four differences, and the 1 ms torques were 4 % off their peaks
  // (c6) and not vouched for. The yaw torque (peak 0.0065 N m) keeps the floor of the positions'
  // own round-off through those differences (docs/control.md, "The quadrotor's torques at small
  // steps"): at 1 ms within 1 % of its peak (measured 8.5e-4).
  const Judged a = judge(0.002, DiscretisationKind::Bdf2, "c8"),
               b = judge(0.001, DiscretisationKind::Bdf2, "c8");
  ASSERT_EQ(a.summary.status, Status::Ok) << a.summary.reason;
  ASSERT_EQ(b.summary.status, Status::Ok) << b.summary.reason;
  for (size_t i = 0; i < 4; ++i) {
    std::cout << "[ figures  ] " << kInputs[i] << ": BDF2 error, c8 moves: " << a.error[i]
              << " at 2 ms, " << b.error[i] << " at 1 ms (ratio " << a.error[i] / b.error[i]
              << ")\n";
    EXPECT_LT(b.error[i], 0.01) << kInputs[i];
    if (i < 3) {
      EXPECT_GT(a.error[i] / b.error[i], 3.2) << kInputs[i];
    }
  }
}

TEST(SlungLoadQuadrotor, TheYawTorquesFloorIsThePositionsRoundOff) {
  // The floor of the yaw torque at 1 ms (c8 moves) is the positions' own round-off, half an ulp
  // of |q|, through the four differences the torques take: about eps |q| (G/h)^4, with a
  // difference's noise gain G = (1 + sum |a_j|) / beta, 4 for BDF2 and 6.7 for BDF3
  // (docs/control.md, "The quadrotor's torques at small steps"). So the same task 64 m from the
  // origin, whose coordinates' ulp is 32 times the 3 m task's, has a floor about 32 times higher,
  // and BDF3's is about (6.7/4)^4 = 7.7 times BDF2's. (Measured 29 and 9.8; the floor is the
  // largest of a noise, so within a factor 3 of either.)
  const Judged near = judge(0.001, DiscretisationKind::Bdf2, "c8"),
               far = judge(0.001, DiscretisationKind::Bdf2, "c8", kFile, true),
               bdf3 = judge(0.001, DiscretisationKind::Bdf3, "c8");
  std::cout << "[ figures  ] M_z error at 1 ms, c8 moves: BDF2 " << near.error[3] << ", 64 m away "
            << far.error[3] << " (x" << far.error[3] / near.error[3] << "); BDF3 " << bdf3.error[3]
            << " (x" << bdf3.error[3] / near.error[3] << ")\n";
  EXPECT_GT(far.error[3] / near.error[3], 32.0 / 3.0);
  EXPECT_LT(far.error[3] / near.error[3], 32.0 * 3.0);
  EXPECT_GT(bdf3.error[3] / near.error[3], 7.7 / 3.0);
  EXPECT_LT(bdf3.error[3] / near.error[3], 7.7 * 3.0);
  // the thrust, two derivatives lower, is far from any floor: the same at either place
  EXPECT_NEAR(far.error[0] / near.error[0], 1.0, 0.05);
}

TEST(SlungLoadQuadrotor, NoRunVouchedForHasAWrongInput) {
  // every discretisation at 10, 5, 2, 1 ms: a run the tool says ok has every input within the
  // error estimate's tolerance (0.1) of its own peak of the closed form
  int vouched = 0;
  for (const DiscretisationKind kind :
       {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2, DiscretisationKind::Bdf3})
    for (const double dt : {0.01, 0.005, 0.002, 0.001}) {
      const Judged j = judge(dt, kind);
      const double worst = *std::max_element(j.error.begin(), j.error.end());
      std::cout << "[ figures  ] " << name_of(kind) << " " << dt * 1e3
                << " ms: " << name_of(j.summary.status)
                << ", the worst input off the closed form by " << worst
                << " of its peak (the estimate's worst ratio "
                << j.summary.error_estimate.worst_ratio << ")\n";
      if (j.summary.status == Status::Ok) {
        ++vouched;
        EXPECT_LE(worst, 0.1) << name_of(kind) << " at " << dt << " s vouched for";
      }
    }
  EXPECT_GE(vouched, 4);  // not a test that a tool vouching for nothing would pass
}

TEST(SlungLoadQuadrotor, FigureEightFromHoverAndBackMeetsTheClosedFormAtSecondOrder) {
  // the sine-based task: at hover (every derivative of the load zero) before 1 s and after 21 s
  const auto s = quadrotor(0.01, DiscretisationKind::Bdf2, "c6", kFigureEight);
  for (double t : {0.5, 1.0, 21.0, 22.0})
    for (int i = 0; i < 3; ++i)
      for (int k = 1; k <= kMaxDerivative; ++k)
        EXPECT_NEAR(s.task.outputs[i]->derivative(t, k), 0.0, 1e-12)
            << i << " t " << t << " k " << k;
  EXPECT_GT(std::abs(s.task.outputs[0]->value(11.0 - 2.5)), 0.99);  // the loop's full width
  // BDF2 at 10 and 5 ms, both vouched for, every input within 10 % of its peak and falling at
  // second order (the c8 blend: no kink in the load's derivatives up to the 8th)
  const Judged a = judge(0.01, DiscretisationKind::Bdf2, "c6", kFigureEight),
               b = judge(0.005, DiscretisationKind::Bdf2, "c6", kFigureEight);
  ASSERT_EQ(a.summary.status, Status::Ok) << a.summary.reason;
  ASSERT_EQ(b.summary.status, Status::Ok) << b.summary.reason;
  for (size_t i = 0; i < 4; ++i) {
    std::cout << "[ figures  ] figure-eight " << kInputs[i] << " (peak " << a.peak[i]
              << "): BDF2 error " << a.error[i] << " at 10 ms, " << b.error[i] << " at 5 ms (ratio "
              << a.error[i] / b.error[i] << ")\n";
    EXPECT_LT(a.error[i], 0.1) << kInputs[i];
    EXPECT_GT(a.error[i] / b.error[i], 3.2) << kInputs[i];
  }
}
