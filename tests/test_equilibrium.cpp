// The open-loop verdict at rest (dynamics/analysis.hpp; docs/model.md "Zero eigenvalues split by
// round-off"): a free-flying body's repeated zero eigenvalues, split by round-off into groups of
// equal modulus, are zero and not a growing mode; a genuine instability near zero is not.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "helpers.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/io/model_yaml.hpp"

using namespace underact;

namespace {
// The eigenvalues of [[0, 1], [0, 0]] chains: a Jordan block of size p at zero perturbed in its
// corner by d has the p roots of d, of modulus d^(1/p).
Linearisation chains(const Eigen::VectorXd& corners, int p) {
  const int k = static_cast<int>(corners.size());
  Linearisation L;
  L.A = Eigen::MatrixXd::Zero(k * p, k * p);
  for (int b = 0; b < k; ++b) {
    for (int i = 0; i + 1 < p; ++i) L.A(b * p + i, b * p + i + 1) = 1.0;
    L.A(b * p + p - 1, b * p) = corners[b];
  }
  return L;
}
}  // namespace

// The quadrotor carrying its load hovers with its inputs held: its two tilt chains (a tilt turns
// the thrust, which moves the body: a Jordan chain of four) and its yaw and height drift are
// computed as 12 eigenvalues of modulus up to 1.4e-3 1/s, which the raw largest real part calls
// growth; they are zero within round-off, and the pendulum's modes remain.
TEST(Equilibrium, AFreeFlyingBodysRepeatedZerosAreNotGrowth) {
  const Model model = io::load_model_file(test::example("quadrotor_slung_load.yaml"));
  const RestAnalysis r = analyse_initial_rest(model);
  ASSERT_TRUE(r.equilibrium.holds);
  const Linearisation& L = r.linearisation;
  EXPECT_GT(L.max_real_part(), 1e-5);  // what the verdict used to call unstable
  EXPECT_EQ(L.round_off_zeros(), L.eigenvalues.size() - 4);  // all but the load's swing
  EXPECT_LE(L.growth_rate(), 1e-12);
  for (int i = 0; i < L.eigenvalues.size(); ++i)
    EXPECT_TRUE(L.zero_within_round_off[size_t(i)] || std::abs(L.eigenvalues[i]) > 1.0) << i;
}

// The inverted cart-pole at rest, its cart force held: the pendulum falls at sqrt(g/l) (a
// single real eigenvalue, far above any round-off), and the cart's free drift (a zero pair)
// is zero within round-off.
TEST(Equilibrium, AGenuineInstabilityStaysUnstable) {
  const Model model = io::load_model_file(test::example("cart_pole_inverted.yaml"));
  const RestAnalysis r = analyse_initial_rest(model);
  ASSERT_TRUE(r.equilibrium.holds);
  EXPECT_GT(r.linearisation.growth_rate(), 1.0);
  EXPECT_NEAR(r.linearisation.growth_rate(), r.linearisation.max_real_part(), 1e-12);
}

// The rule itself on chains of known size: corners of 1e-15 (round-off) give groups within the
// bound; a corner of 1e-6 in a chain of two (a real pair +-1e-3) does not, nor 1e-3 in four.
TEST(Equilibrium, TheRoundOffBoundOfAGroup) {
  for (int p : {2, 3, 4}) {
    Linearisation L = chains(Eigen::Vector2d(1e-15, 3e-15), p);
    Eigen::EigenSolver<Eigen::MatrixXd> es(L.A);
    L.eigenvalues = es.eigenvalues();
    L.zero_within_round_off = round_off_zero_eigenvalues(L.eigenvalues, 1.0);
    EXPECT_EQ(L.round_off_zeros(), 2 * p) << "p = " << p;
  }
  for (auto [corner, p] : {std::pair{1e-6, 2}, {1e-3, 4}}) {
    Linearisation L = chains(Eigen::VectorXd::Constant(1, corner), p);
    Eigen::EigenSolver<Eigen::MatrixXd> es(L.A);
    L.eigenvalues = es.eigenvalues();
    L.zero_within_round_off = round_off_zero_eigenvalues(L.eigenvalues, 1.0);
    EXPECT_EQ(L.round_off_zeros(), 0) << corner;
    EXPECT_NEAR(L.growth_rate(), std::pow(corner, 1.0 / p), 1e-6 * std::pow(corner, 1.0 / p));
  }
}
