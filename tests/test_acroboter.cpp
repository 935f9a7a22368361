// The planar ACROBOTER model (docs/assumptions.md): static equilibrium at H0 and the open-loop
// tilt instability of force-controlled cables.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/model_yaml.hpp"

using namespace underact;

namespace {
constexpr double g = 9.81, m_SU = 5.0, m_CC = 0.5;

struct Fixture {
  Model model = io::load_model_file(test::example("acroboter_planar.yaml"));
  Eigen::VectorXd q0 = model.initial_positions();
  Equilibrium eq = static_equilibrium(model, q0);
};
}  // namespace

TEST(Acroboter, LoadsWithThePapersDimensions) {
  Fixture f;
  EXPECT_EQ(f.model.n(), 7);
  EXPECT_EQ(f.model.m(), 1);
  EXPECT_EQ(f.model.l(), 4);
  EXPECT_EQ(f.model.dof(), 6);
  EXPECT_EQ(f.model.underactuation(), 2);
  // H0 satisfies (48) exactly
  Eigen::VectorXd phi(1);
  f.model.phi(f.q0, 0.0, phi);
  EXPECT_LT(std::abs(phi[0]), 1e-15);
  // servo outputs (49) at H0: x = 0, z = -1.5, h_cc = 0.5, tilt = 0
  Eigen::VectorXd h(4);
  f.model.output_values(f.q0, h);
  EXPECT_LT((h - Eigen::Vector4d(0, -1.5, 0.5, 0)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Acroboter, StaticEquilibriumAtH0) {
  Fixture f;
  const auto& u = f.eq.u;
  // Independent hand calculation: the secondary cables have length sqrt(0.25^2 + 0.5^2) and
  // together carry m_SU g vertically: T = (m_SU g / 2) * l / 0.5 = 27.42 N.
  const double l2 = std::sqrt(0.25 * 0.25 + 0.5 * 0.5);
  const double T2 = 0.5 * m_SU * g * l2 / 0.5;
  EXPECT_EQ(f.eq.rank, 5);  // (u, lambda) unique
  EXPECT_LT(f.eq.residual, 1e-12);
  EXPECT_NEAR(u[0], 0.0, 1e-12);                // F_L
  EXPECT_NEAR(u[1], (m_SU + m_CC) * g, 1e-12);  // F1 = 53.955 N
  EXPECT_NEAR(u[2], T2, 1e-12);
  EXPECT_NEAR(u[3], T2, 1e-12);
  EXPECT_NEAR(u[2], 27.42, 0.005);  // docs/assumptions.md: 27.42 N for L34 = 0.5 m
  EXPECT_NEAR(u[2], u[3], 1e-12);
}

TEST(Acroboter, HeldEquilibriumStaysAtRest) {
  // Held constant for 1 s. Bound 1e-10 m: the unstable tilt mode (7.4 1/s) amplifies the
  // round-off of the initial state (~1e-16 m) by e^7.4 ~ 1.6e3 at most, while a real force
  // imbalance of only 1 mN would already move the 5 kg unit by ~1e-4 m in 1 s.
  Fixture f;
  Simulator sim(f.model);
  sim.reset(f.q0, Eigen::VectorXd::Zero(7));
  double drift = 0.0;
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(sim.advance(f.eq.u, 0.01), Status::Ok);
    drift = std::max(drift, (sim.q() - f.q0).cwiseAbs().maxCoeff());
  }
  std::cout << "[ figures  ] held equilibrium, max |q - q0| over 1 s: " << drift << " m\n";
  EXPECT_LT(drift, 1e-10);
  EXPECT_NEAR(sim.lambda()[0], f.eq.lambda[0], 1e-8);
}

TEST(Acroboter, OpenLoopTiltInstabilityGrowsAtTheLinearisedRate) {
  Fixture f;
  const Linearisation lin = linearise(f.model, f.q0, f.eq.u, f.eq.lambda);
  const int k = lin.dominant();
  const double s = lin.eigenvalues[k].real();
  EXPECT_LT(std::abs(lin.eigenvalues[k].imag()), 1e-9);  // a real eigenvalue
  EXPECT_NEAR(s, 7.4, 0.1);                              // docs/assumptions.md: about +7.4 1/s
  // The unstable mode is the tilt: z3 and z4 move in opposite directions, and more than any
  // other coordinate.
  const Eigen::VectorXd shape = lin.mode_shapes.col(k).real();
  Eigen::Index imax = 0;
  shape.cwiseAbs().maxCoeff(&imax);
  EXPECT_TRUE(imax == 4 || imax == 6) << "largest coordinate " << imax;
  EXPECT_LT(shape[4] * shape[6], 0.0);
  EXPECT_NEAR(std::abs(shape[4]), std::abs(shape[6]), 1e-6 * shape.cwiseAbs().maxCoeff());

  // Forward simulation of a 1e-6 m tilt under the constant equilibrium tensions.
  SimulatorSettings st;
  st.integrator = Integrator::DormandPrince45;
  st.rtol = 1e-11;
  st.atol = 1e-15;
  Simulator sim(f.model, st);
  Eigen::VectorXd q = f.q0;
  q[4] += 0.5e-6;
  q[6] -= 0.5e-6;
  sim.reset(q, Eigen::VectorXd::Zero(7));
  auto tilt = [&] { return sim.q()[4] - sim.q()[6]; };
  // The growth rate is read between 0.9 s and 1.3 s: late enough for the unstable mode to
  // dominate the neutral and oscillating ones excited by the perturbation (factor e^6.7 ~ 800),
  // early enough to stay linear (tilt < 2 cm over 0.5 m).
  double tilt1 = 0.0, tilt2 = 0.0;
  for (int i = 1; i <= 130; ++i) {
    ASSERT_EQ(sim.advance(f.eq.u, 0.01), Status::Ok);
    if (i == 90) tilt1 = tilt();
    if (i == 130) tilt2 = tilt();
  }
  const double rate = std::log(tilt2 / tilt1) / 0.4;
  std::cout << "[ figures  ] linearised eigenvalue " << s << " 1/s, simulated growth rate " << rate
            << " 1/s (relative difference " << std::abs(rate - s) / s << ")\n";
  EXPECT_GT(tilt2 / tilt1, 1.0);
  EXPECT_NEAR(rate, s, 0.02 * s);
}
