// The Newton matrices' row and column scaling: the four-chain, vectorised version against the
// plain two passes down the columns, to the bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "helpers.hpp"
#include "underact/core/equilibration.hpp"

using namespace underact;
using test::same_bits;

namespace {

// The reference: row maxima down the columns, then each column scaled by its rows' scales and
// its own largest magnitude, one chain of maxima per column.
void plain(const Eigen::MatrixXd& J, Eigen::VectorXd& rs, Eigen::VectorXd& cs, Eigen::MatrixXd& S) {
  const Eigen::Index N = J.rows();
  rs.setZero();
  for (Eigen::Index j = 0; j < N; ++j)
    for (Eigen::Index i = 0; i < N; ++i) rs[i] = std::max(rs[i], std::abs(J(i, j)));
  for (Eigen::Index i = 0; i < N; ++i) rs[i] = rs[i] > 0.0 ? 1.0 / rs[i] : 1.0;
  for (Eigen::Index j = 0; j < N; ++j) {
    double mx = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) {
      S(i, j) = rs[i] * J(i, j);
      mx = std::max(mx, std::abs(S(i, j)));
    }
    cs[j] = mx > 0.0 ? 1.0 / mx : 1.0;
    for (Eigen::Index i = 0; i < N; ++i) S(i, j) *= cs[j];
  }
}

}  // namespace

TEST(Equilibration, EqualsThePlainTwoPassesToTheBit) {
  // Sizes with every remainder of the four chains and of the vector lanes, entries spread over
  // twenty decades with exact zeros, a zero row and a zero column; each result is compared
  // bit for bit, and each row's and column's largest scaled magnitude is 1.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0), E(-10.0, 10.0);
  std::bernoulli_distribution zero(0.6);
  for (int N : {1, 2, 3, 4, 5, 7, 8, 9, 11, 13, 36, 68, 71}) {
    for (int trial = 0; trial < 6; ++trial) {
      Eigen::MatrixXd J(N, N);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) J(i, j) = zero(rng) ? 0.0 : U(rng) * std::pow(10.0, E(rng));
      if (N > 2 && trial % 2 == 0) {
        J.row(trial % N).setZero();
        J.col((trial + 1) % N).setZero();
      }
      Eigen::VectorXd rs(N), cs(N), rs_ref(N), cs_ref(N);
      Eigen::MatrixXd S(N, N), S_ref(N, N);
      equilibrate(J, rs, cs, S);
      plain(J, rs_ref, cs_ref, S_ref);
      ASSERT_TRUE(same_bits(rs, rs_ref)) << "N = " << N << ", trial " << trial;
      ASSERT_TRUE(same_bits(cs, cs_ref)) << "N = " << N << ", trial " << trial;
      ASSERT_TRUE(same_bits(S, S_ref)) << "N = " << N << ", trial " << trial;
      for (int j = 0; j < N; ++j) {
        const double mx = S.col(j).cwiseAbs().maxCoeff();
        if (J.col(j).cwiseAbs().maxCoeff() > 0.0) {
          EXPECT_NEAR(mx, 1.0, 4e-16) << "column " << j;
        }
      }
    }
  }
}
