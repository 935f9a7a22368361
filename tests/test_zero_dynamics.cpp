// The internal dynamics of the servo outputs at a rest (dynamics/zero_dynamics.hpp; docs/control.md
// "Internal dynamics of the servo outputs"), against their closed forms on the cart-pole (cart
// of mass m_c, a bob m_b on a massless rod L, the force on the cart): with the cart's position
// held the bob swings on a fixed pivot, L theta'' = +-g theta, so the internal dynamics are
// +-sqrt(g/L) inverted (non-minimum phase) and +-i sqrt(g/L) hanging (marginal); with the bob's
// horizontal position held, x_c = x_b - L sin(theta) and the pendulum's equation leaves
// m_b g L theta = 0: no internal motion (flat).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "helpers.hpp"
#include "underact/control/internal_dynamics.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/dynamics/zero_dynamics.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {
ZeroDynamics at_rest(const Model& m) {
  const RestAnalysis r = analyse_initial_rest(m);
  EXPECT_TRUE(r.equilibrium.holds);
  return zero_dynamics(m, r.q, r.equilibrium.u, r.equilibrium.lambda);
}

// the cart-pole file with the cart's position as its output
Model cart_output(const std::string& file) {
  std::string t = io::read_text_file(test::example(file));
  const std::string bob = "  x_bob: x_b", task = "    x_bob:";
  t.replace(t.find(bob), bob.size(), "  x_cart: x_c");
  t.replace(t.find(task), task.size(), "    x_cart:");
  return io::load_model_string(t, test::example(file));
}

constexpr double kG = 9.81, kL = 0.5;
}  // namespace

TEST(ZeroDynamics, TheInvertedCartPoleWithTheCartAsOutputIsNonMinimumPhase) {
  const ZeroDynamics z = at_rest(cart_output("cart_pole_inverted.yaml"));
  EXPECT_EQ(z.free_motions, 1);
  EXPECT_EQ(z.kind, InternalDynamics::NonMinimumPhase);
  ASSERT_EQ(z.eigenvalues.size(), 2);
  const double w = std::sqrt(kG / kL);  // 4.429 1/s
  EXPECT_NEAR(z.growth_rate(), w, 1e-9 * w);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::abs(z.eigenvalues[i].real()), w, 1e-9 * w);
    EXPECT_NEAR(z.eigenvalues[i].imag(), 0.0, 1e-9 * w);
  }
  // the motion is the bob's about the held cart: x_c still, x_b moving
  ASSERT_EQ(z.modes.rows(), 3);
  EXPECT_NEAR(std::abs(z.modes(0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(z.modes(1, 0)), 1.0, 1e-12);
}

TEST(ZeroDynamics, TheHangingCartPoleWithTheCartAsOutputIsMarginal) {
  const ZeroDynamics z = at_rest(cart_output("cart_pole_hanging.yaml"));
  EXPECT_EQ(z.kind, InternalDynamics::Marginal);
  ASSERT_EQ(z.eigenvalues.size(), 2);
  const double w = std::sqrt(kG / kL);
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_NEAR(z.eigenvalues[i].real(), 0.0, 1e-9 * w);
    EXPECT_NEAR(std::abs(z.eigenvalues[i].imag()), w, 1e-9 * w);
  }
}

TEST(ZeroDynamics, TheBobsPositionAsOutputIsFlat) {
  for (const char* file : {"cart_pole_hanging.yaml", "cart_pole_inverted.yaml"}) {
    const ZeroDynamics z = at_rest(io::load_model_file(test::example(file)));
    EXPECT_EQ(z.free_motions, 1) << file;
    EXPECT_EQ(z.kind, InternalDynamics::Flat) << file;
    EXPECT_EQ(z.eigenvalues.size(), 0) << file;
  }
}

// The field's benchmarks whose outputs are known to be flat (the inverse algebraic in the
// outputs and their derivatives): the mass-spring chain with the last mass as output (Seifried
// and Blajer 2013), the overhead and tower cranes with the load as output, the quadrotor with
// its slung load's position and its yaw (Sreenath, Lee and Kumar 2013), and the planar
// ACROBOTER (the paper's outputs: its inverse is algebraic, Section 5).
TEST(ZeroDynamics, TheFieldsFlatBenchmarksAreFlat) {
  for (const char* file : {"mass_spring_chain.yaml", "overhead_crane.yaml", "tower_crane.yaml",
                           "quadrotor_slung_load.yaml", "acroboter_planar.yaml"}) {
    const ZeroDynamics z = at_rest(io::load_model_file(test::example(file)));
    EXPECT_GT(z.free_motions, 0) << file;  // under-actuated: there are motions to pin down
    EXPECT_EQ(z.kind, InternalDynamics::Flat) << file << ": " << z.eigenvalues.transpose();
  }
}

TEST(ZeroDynamics, TheRestsAreFollowedAlongTheTaskOnOneBranch) {
  // The spatial ACROBOTER's waypoint path: with 9 instants, each rest once warm-started from the
  // one 1.5 s of task earlier, Newton landed at t = 7.5 s on another configuration of the robot
  // and read its outputs as non-minimum phase (eigenvalues 207.5, 133.9, 50.1, 44.7 1/s); the rests
  // are followed in steps of 50 ms now, and 9 instants agree with 25 (flat at every one, as the
  // Section 6 outputs are).
  const auto s = scenario::load_control_scenario(test::example("acroboter_spatial_waypoints.yaml"));
  for (const int samples : {9, 25}) {
    const InternalDynamicsAlong a =
        internal_dynamics_along(*s.model, s.task, s.t_start, s.loop.t_end, samples);
    for (size_t i = 0; i < a.at.size(); ++i)
      EXPECT_EQ(a.at[i].kind, InternalDynamics::Flat)
          << samples << " instants, t = " << a.t[i] << ": " << a.at[i].eigenvalues.transpose();
  }
}
