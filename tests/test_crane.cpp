#include <gtest/gtest.h>

#include "helpers.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/model_yaml.hpp"

using namespace underact;

TEST(OverheadCrane, LoadsAndHangsWithRopeTensionMg) {
  const Model model = io::load_model_file(test::example("overhead_crane.yaml"));
  EXPECT_EQ(model.n(), 4);
  EXPECT_EQ(model.m(), 1);
  EXPECT_EQ(model.l(), 2);
  EXPECT_EQ(model.underactuation(), 1);
  const double m_L = 2.0, g = 9.81, r = 0.05;
  const auto eq = static_equilibrium(model, model.initial_positions());
  EXPECT_EQ(eq.rank, 3);
  EXPECT_LT(eq.residual, 1e-12);
  EXPECT_NEAR(eq.lambda[0], m_L * g, 1e-12);  // the rope multiplier is its tension (N)
  EXPECT_NEAR(eq.u[0], 0.0, 1e-12);           // no trolley force
  EXPECT_NEAR(eq.u[1], -r * m_L * g, 1e-12);  // drum torque holds the load: -r m g
  // held, the crane stays at rest (a stable pendulum: no amplification)
  Simulator sim(model);
  sim.reset(model.initial_positions(), Eigen::VectorXd::Zero(4));
  for (int k = 0; k < 200; ++k) ASSERT_EQ(sim.advance(eq.u, 0.01), Status::Ok);
  EXPECT_LT((sim.q() - model.initial_positions()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(sim.lambda()[0], m_L * g, 1e-9);
}
