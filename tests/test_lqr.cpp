// The LQR of the sampled plant (lqr.hpp): the Riccati solver against the definition of its
// solution, the prescribed degree of stability, the mapping onto K_P = H0 A, K_D = H0 B against
// the stability analysis of the whole loop, and the planar Section 6 targets of the LQR with
// the designed gains.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "helpers.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/design/lqr.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

double radius(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

// A random plant with growing modes: A = 1.05 x a random orthogonal matrix plus noise.
void random_plant(unsigned seed, int n, int l, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd X = test::random_vector(rng, n * n, 1.0).reshaped(n, n);
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(X).householderQ();
  A = 1.05 * Q + 0.05 * test::random_vector(rng, n * n, 1.0).reshaped(n, n);
  B = test::random_vector(rng, n * l, 1.0).reshaped(n, l);
}

scenario::ControlScenario example_scenario(const char* file) {
  return scenario::load_control_scenario(test::example(file));
}

double loop_radius(const scenario::ControlScenario& s, const Gains& g) {
  auto c = scenario::make_controller(s, scenario::resting_task(s), g, s.dt);
  Simulator plant(*s.model, s.plant);
  return analyse_stability(*c, plant, s.dt, s.t_start).spectral_radius;
}

}  // namespace

// The doubling algorithm's P satisfies the Riccati equation to round-off and is the cost to go
// of its own feedback: P = sum_k (A - B F)^T^k (Q + F^T R F) (A - B F)^k.
TEST(Lqr, RiccatiSolutionSatisfiesItsEquationAndIsTheCostToGo) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Eigen::MatrixXd A, B;
    random_plant(seed, 8, 3, A, B);
    ASSERT_GT(radius(A), 1.0);  // open loop unstable
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(8, 8),
                          R = 0.5 * Eigen::MatrixXd::Identity(3, 3);
    Eigen::MatrixXd P;
    int doublings = 0;
    ASSERT_TRUE(solve_dare(A, B, Q, R, P, &doublings));
    EXPECT_LT(doublings, 20);
    const Eigen::MatrixXd S = R + B.transpose() * P * B;
    const Eigen::MatrixXd res = Q + A.transpose() * P * A -
                                A.transpose() * P * B * S.ldlt().solve(B.transpose() * P * A) - P;
    EXPECT_LT(res.norm(), 1e-10 * P.norm()) << "seed " << seed;
    const Eigen::MatrixXd F = S.ldlt().solve(B.transpose() * P * A);
    const Eigen::MatrixXd Acl = A - B * F;
    EXPECT_LT(radius(Acl), 1.0);
    Eigen::MatrixXd X;
    ASSERT_TRUE(lyapunov_sum(Acl.transpose(), Q + F.transpose() * R * F, X));
    EXPECT_LT((X - P).norm(), 1e-9 * P.norm()) << "seed " << seed;
  }
}

// With the degree of stability rho every closed-loop eigenvalue lies inside rho, and a rho no
// feedback can reach is refused with an error, not a wrong gain.
TEST(Lqr, PrescribedDegreeOfStabilityBoundsTheRadius) {
  Eigen::MatrixXd A, B;
  random_plant(4, 6, 2, A, B);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(6, 6), R = Eigen::MatrixXd::Identity(2, 2);
  for (double rho : {1.0, 0.9, 0.5}) {
    const Eigen::MatrixXd F = lqr_feedback(A, B, Q, R, rho);
    EXPECT_LT(radius(A - B * F), rho) << rho;
  }
  // one input on a plant whose two growing modes it cannot reach: B in the stable subspace
  Eigen::MatrixXd A2 = Eigen::MatrixXd::Zero(3, 3), B2 = Eigen::MatrixXd::Zero(3, 1);
  A2.diagonal() << 1.2, 1.1, 0.5;
  B2(2, 0) = 1.0;
  EXPECT_THROW(
      lqr_feedback(A2, B2, Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Identity(1, 1), 1.0),
      Error);
}

// The gain mapped onto K_P = H0 A, K_D = H0 B gives the whole sampled loop (controller with
// its memory, zero-order hold, plant), linearised by central differences of loop periods, the
// radius of the ideal state feedback Px - Pu F, to the differences' accuracy: the controller
// at rest applies du = A e + B e' exactly. Both formulations, planar and spatial.
TEST(Lqr, StructuredGainRealisesTheStateFeedbackInTheWholeLoop) {
  for (const char* file : {"acroboter_planar.yaml", "acroboter_spatial_section6.yaml"}) {
    const scenario::ControlScenario s = example_scenario(file);
    const SampledLoop L = scenario::resting_plant_loop(s);
    const LqrWeights w = s.design.lqr_weights(s.model->output_count(), s.model->l());
    Eigen::MatrixXd A, B;
    lqr_structure(L, s.model->output_matrix(), w, 0.99, A, B);
    Eigen::MatrixXd Fx(L.l, 2 * L.d);
    Fx << A * L.N, B * L.N;
    const double ideal = radius(L.Px - L.Pu * Fx);
    EXPECT_LT(ideal, 0.99) << file;
    Eigen::MatrixXd H0(s.model->n(), s.model->l());
    s.model->input_matrix(s.gain_configuration, H0);
    const double whole = loop_radius(s, fixed_gains(H0 * A, H0 * B));
    EXPECT_NEAR(whole, ideal, 1e-6) << file;
    std::printf("%s: LQR radius %.6f, whole loop %.6f\n", file, ideal, whole);
  }
}

// The LQR's targets on the planar Section 6 scenario, with the LQR gains of the scenario's
// design: section (x weighted as 1/(0.1 mm)^2, soft cable gains; bound 0.99): spectral radius
// <= 0.990 and below the defaults' 0.9955; in the 12 s run from the 1 cm offset |x error| <= 1 mm
// from t = 3 s on, through the move, every cable >= 5 N and |F_L| <= 10 N; and under the noise
// and delay study (0.1 mm, 1 mm/s, one-sample delay, four seeds, the same for both gain sets)
// the peak |F_L| at most half of the default gains'.
TEST(Lqr, PlanarDesignMeetsItsTargets) {
  const scenario::ControlScenario s = example_scenario("acroboter_planar.yaml");
  ASSERT_EQ(s.design.method, GainMethod::Lqr);
  ASSERT_EQ(s.design.noise_runs, 4);
  ASSERT_EQ(s.design.delay_samples, 1);
  const GainDesigner designer = scenario::gain_designer(s);
  const auto [A0, B0] = designer.structure_of(s.gains);
  const GainFigures before = designer.figures(A0, B0, false);
  const GainDesign d = designer.design_lqr();
  const GainFigures& f = d.figures;
  const Model& m = *s.model;
  const int F_L = m.input_index("F_L"), x = 0;
  EXPECT_TRUE(f.run_failure.empty()) << f.run_failure;
  EXPECT_LE(f.spectral_radius, 0.990);
  EXPECT_LT(f.spectral_radius, before.spectral_radius);
  EXPECT_NEAR(f.spectral_radius, loop_radius(s, d.gains), 1e-6);  // the written gains' radius
  EXPECT_LE(f.output_error_peak[x], 1e-3);
  EXPECT_LE(std::max(-f.input_min[F_L], f.input_max[F_L]), 10.0);
  for (int i = 0; i < m.l(); ++i) {
    if (m.inputs()[i]->tension_only()) {
      EXPECT_GE(f.input_min[i], 5.0) << m.input_names()[i];
    }
  }
  EXPECT_LE(f.noisy_input_peak[F_L], 0.5 * before.noisy_input_peak[F_L]);
  std::printf(
      "planar LQR: radius %.6f (defaults %.6f), x error from 3 s %.3f mm (%.3f), F_L %.2f .. %.2f "
      "N, least tension %.2f N, F_L under noise and delay %.1f N (defaults %.1f N)\n",
      f.spectral_radius, before.spectral_radius, 1e3 * f.output_error_peak[x],
      1e3 * before.output_error_peak[x], f.input_min[F_L], f.input_max[F_L],
      f.input_min.tail(3).minCoeff(), f.noisy_input_peak[F_L], before.noisy_input_peak[F_L]);
}
