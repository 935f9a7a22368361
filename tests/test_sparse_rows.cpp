// The nonzeros of a constant matrix, row by row: its products against the dense
// coefficient-based product they replace in the controllers' residuals, to the bit.
#include <gtest/gtest.h>

#include <random>

#include "underact/core/sparse_rows.hpp"

using namespace underact;

TEST(SparseRows, ProductsEqualTheDenseCoefficientProductToTheBit) {
  // Random matrices with about half their entries exactly zero, an empty row and an empty
  // column among them; sizes of the planar and the spatial models and a non-square one. The
  // products must equal lazyProduct exactly: the residuals they replace are compared bit for bit
  // across the shipped scenarios (scripts/identity.py), and a different summation order would
  // show there as round-off.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  std::bernoulli_distribution zero(0.5);
  for (const auto& [rows, cols] : {std::pair{7, 7}, std::pair{19, 19}, std::pair{10, 19}}) {
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::MatrixXd A(rows, cols);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) A(i, j) = zero(rng) ? 0.0 : U(rng);
      A.row(trial % rows).setZero();
      A.col(trial % cols).setZero();
      const SparseRows S(A);
      ASSERT_EQ(S.rows(), rows);
      ASSERT_EQ(S.cols(), cols);
      ASSERT_EQ(S.nonzeros(), (A.array() != 0.0).count());
      Eigen::VectorXd x(cols), base(rows);
      for (int j = 0; j < cols; ++j) x[j] = U(rng);
      for (int i = 0; i < rows; ++i) base[i] = U(rng);
      const Eigen::VectorXd dense = A.lazyProduct(x);
      Eigen::VectorXd y(rows), plus = base, minus = base;
      S.product(x, y);
      S.add_product(x, plus);
      S.subtract_product(x, minus);
      Eigen::VectorXd want_plus = base, want_minus = base;
      want_plus.noalias() += A.lazyProduct(x);
      want_minus.noalias() -= A.lazyProduct(x);
      for (int i = 0; i < rows; ++i) {
        EXPECT_EQ(y[i], dense[i]) << rows << "x" << cols << " row " << i;
        EXPECT_EQ(plus[i], want_plus[i]) << rows << "x" << cols << " row " << i;
        EXPECT_EQ(minus[i], want_minus[i]) << rows << "x" << cols << " row " << i;
      }
    }
  }
}

TEST(SparseRows, AZeroMatrixKeepsNothingAndAddsNothing) {
  // a scheduled gain leaves K_P = 0 in the residual: its products must cost nothing and change
  // nothing
  const SparseRows S(Eigen::MatrixXd::Zero(19, 19));
  EXPECT_EQ(S.nonzeros(), 0);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(19, -1.0, 1.0), out = x, y(19);
  S.add_product(x, out);
  EXPECT_EQ(out, x);
  S.product(x, y);
  EXPECT_EQ(y, Eigen::VectorXd::Zero(19));
}
