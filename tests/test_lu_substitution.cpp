// The substitution loops of the Newton solve against the textbook column-oriented substitution
// (to the bit: the shipped scenarios are compared bit for bit across optimisations with
// scripts/identity.py) and against Eigen's own solve (to round-off).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "helpers.hpp"
#include "underact/core/lu_substitution.hpp"
#include "underact/core/pivoted_lu.hpp"

using namespace underact;
using test::same_bits;

namespace {

// The reference: P b, then unit-lower columns 0..N-1, then upper columns N-1..0, each x_j
// divided by its pivot (or multiplied by the pivot's reciprocal, 1 / u_jj rounded) before its
// column is subtracted from the rows above.
Eigen::VectorXd textbook_solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu,
                               const Eigen::VectorXd& b, bool reciprocal = false) {
  const Eigen::MatrixXd& LU = lu.matrixLU();
  const auto& perm = lu.permutationP().indices();
  const Eigen::Index N = b.size();
  Eigen::VectorXd x(N);
  for (Eigen::Index i = 0; i < N; ++i) x[perm[i]] = b[i];
  for (Eigen::Index j = 0; j < N; ++j)
    for (Eigen::Index i = j + 1; i < N; ++i) x[i] -= LU(i, j) * x[j];
  for (Eigen::Index j = N - 1; j >= 0; --j) {
    if (reciprocal)
      x[j] *= 1.0 / LU(j, j);
    else
      x[j] /= LU(j, j);
    for (Eigen::Index i = 0; i < j; ++i) x[i] -= LU(i, j) * x[j];
  }
  return x;
}

// An N x N matrix with rows of very different scales, as the Newton matrices (row i scaled by
// 10^((i * stride + trial) % 9 - 4)).
Eigen::MatrixXd scaled_random(int N, int trial, int stride, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::MatrixXd A(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A(i, j) = U(rng) * std::pow(10.0, (i * stride + trial) % 9 - 4);
  return A;
}

}  // namespace

TEST(LuSubstitution, SolveAndInverseEqualTheTextbookSubstitutionToTheBit) {
  // Sizes with every remainder of the four-column blocks, the planar systems' and the spatial
  // robot's 68 unknowns; matrices with rows of very different scales, as the Newton matrices.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int N : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13, 19, 68}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::MatrixXd A = scaled_random(N, trial, 7, rng);
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
      Eigen::VectorXd b(N), x(N);
      for (int i = 0; i < N; ++i) b[i] = U(rng);
      lu_solve(lu, b, x);
      const Eigen::VectorXd ref = textbook_solve(lu, b);
      ASSERT_TRUE(same_bits(x, ref)) << "N = " << N << ", trial " << trial;
      // and the solve itself: Eigen's solve from the same factors differs only in the order of
      // its sums, a backward error of N eps in each factor, so a forward difference below
      // N cond(A) eps relative to x (the factor 4 for the two factors and their product)
      const Eigen::VectorXd eig = lu.solve(b);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
      const double cond = svd.singularValues()[0] / svd.singularValues()[N - 1];
      EXPECT_LE((x - eig).norm(), 4.0 * N * cond * 2.2e-16 * eig.norm()) << "N = " << N;
      Eigen::MatrixXd X(N, N);
      lu_inverse(lu, X);
      for (int c = 0; c < N; ++c) {
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(N, c);
        ASSERT_TRUE(same_bits(X.col(c), textbook_solve(lu, e))) << "N = " << N << ", column " << c;
      }
    }
  }
}

TEST(LuSubstitution, TheReciprocalPivotsSolveIsTheTextbookOneWithReciprocalsToTheBit) {
  // The reused factorisation's solve multiplies by the pivots' reciprocals. It is the textbook
  // substitution with x_j * (1 / u_jj) to the bit, and lu_solve's to round-off: each unknown of
  // U gets one rounding more (of the reciprocal), a relative perturbation of eps in its pivot,
  // which the back substitution carries as it carries the factors' own backward error (the
  // bound of the test above).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int differing = 0, compared = 0;
  for (int N : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13, 19, 68}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::MatrixXd A = scaled_random(N, trial, 5, rng);
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
      Eigen::VectorXd b(N), x(N), xd(N), r(N);
      for (int i = 0; i < N; ++i) b[i] = U(rng);
      lu_reciprocal_pivots(lu, r);
      for (int j = 0; j < N; ++j) ASSERT_EQ(r[j], 1.0 / lu.matrixLU()(j, j));
      lu_solve(lu, r, b, x);
      ASSERT_TRUE(same_bits(x, textbook_solve(lu, b, true))) << "N = " << N << ", trial " << trial;
      lu_solve(lu, b, xd);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
      const double cond = svd.singularValues()[0] / svd.singularValues()[N - 1];
      EXPECT_LE((x - xd).norm(), 4.0 * N * cond * 2.2e-16 * xd.norm()) << "N = " << N;
      differing += !same_bits(x, xd);
      ++compared;
    }
  }
  // the two are different computations: most systems of more than a few unknowns differ in
  // some bit (else this test could not tell the one from the other)
  EXPECT_GT(differing, compared / 2);
}

TEST(LuSubstitution, TheInverseProductIsTheColumnByColumnProductToTheBit) {
  // The reused small matrix's correction -Jinv F: the product column by column (x = 0, then
  // x += X.col(j) * (-b_j) for j = 0..N-1) is the reference, at sizes with every remainder of
  // the four-row blocks; entries of very different scales, so that another order of the sums
  // would round differently.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int reordered_differs = 0;
  for (int N : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13, 16, 19, 36}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::MatrixXd X = scaled_random(N, trial, 5, rng).transpose();
      Eigen::VectorXd b(N), x(N), ref = Eigen::VectorXd::Zero(N), rev = Eigen::VectorXd::Zero(N);
      for (int i = 0; i < N; ++i) b[i] = U(rng) * std::pow(10.0, i % 5 - 2);
      for (int j = 0; j < N; ++j) {
        const double f = -b[j];
        for (int i = 0; i < N; ++i) ref[i] += X(i, j) * f;
      }
      for (int j = N - 1; j >= 0; --j)  // the sums in the other order: not the same bits
        for (int i = 0; i < N; ++i) rev[i] += X(i, j) * -b[j];
      inverse_times_negated(X, b, x);
      ASSERT_TRUE(same_bits(x, ref)) << "N = " << N << ", trial " << trial;
      reordered_differs += !same_bits(rev, ref);
    }
  }
  EXPECT_GT(reordered_differs, 0);  // the comparison can tell the order of the sums
}

TEST(PivotedLu, FactorsWithPartialPivotingAndSolvesAsEigensLu) {
  // PA = LU to the backward error of Gaussian elimination (|PA - LU| <= c N eps |L| |U|, with
  // c = 2 for the rounding of each product and subtraction), |L_ij| <= 1 (partial pivoting),
  // and the solve against Eigen's to the forward-error bound 4 N cond eps |x| (the same bound as
  // above). Dense rows of very different scales, and the same with three quarters of the
  // entries exact zeros in blocks (as the Newton matrices, whose zero columns the update skips).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double eps = std::numeric_limits<double>::epsilon();
  for (int N : {1, 5, 65, 68, 100, 128}) {
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::MatrixXd A = scaled_random(N, trial, 3, rng);
      if (trial >= 2)  // block-sparse: keep the diagonal and a quarter of the 4 x 4 blocks
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j)
            if (i != j && ((i / 4) * 7 + (j / 4) * 3 + trial) % 4 != 0) A(i, j) = 0.0;
      PivotedLu lu;
      lu.resize(N);
      lu.compute(A);
      const LuFactors f = lu.factors();
      const Eigen::MatrixXd& LU = lu.matrixLU();
      Eigen::MatrixXd L = Eigen::MatrixXd::Identity(N, N), Uf = Eigen::MatrixXd::Zero(N, N);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) (i > j ? L(i, j) : Uf(i, j)) = LU(i, j);
      EXPECT_LE(L.cwiseAbs().maxCoeff(), 1.0) << "N = " << N;
      Eigen::MatrixXd PA(N, N);
      for (int i = 0; i < N; ++i) PA.row(f.perm[i]) = A.row(i);
      const Eigen::MatrixXd bound = 2.0 * N * eps * (L.cwiseAbs() * Uf.cwiseAbs());
      const Eigen::MatrixXd err = (PA - L * Uf).cwiseAbs();
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          ASSERT_LE(err(i, j), bound(i, j)) << "N = " << N << ", trial " << trial;
      Eigen::VectorXd b(N), x(N);
      for (int i = 0; i < N; ++i) b[i] = U(rng);
      lu_solve(f, b, x);
      const Eigen::VectorXd xe = A.partialPivLu().solve(b);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
      const double cond = svd.singularValues()[0] / svd.singularValues()[N - 1];
      EXPECT_LE((x - xe).norm(), 4.0 * N * cond * eps * xe.norm()) << "N = " << N;
    }
  }
}

namespace {

// The unblocked right-looking elimination: for each pivot (the first entry of largest
// magnitude at or below the diagonal, its row swapped across the matrix), the multipliers
// divided by it and every later column with a nonzero entry in the pivot row updated at once.
Eigen::MatrixXd unblocked_lu(Eigen::MatrixXd a, std::vector<int>& rows) {
  const int N = static_cast<int>(a.rows());
  rows.resize(N);
  for (int i = 0; i < N; ++i) rows[i] = i;
  for (int j = 0; j < N; ++j) {
    int p = j;
    for (int i = j + 1; i < N; ++i)
      if (std::abs(a(i, j)) > std::abs(a(p, j))) p = i;
    if (p != j) {
      a.row(j).swap(a.row(p));
      std::swap(rows[j], rows[p]);
    }
    if (a(j, j) == 0.0) continue;
    for (int i = j + 1; i < N; ++i) a(i, j) /= a(j, j);
    for (int k = j + 1; k < N; ++k) {
      if (a(j, k) == 0.0) continue;
      for (int i = j + 1; i < N; ++i) a(i, k) -= a(i, j) * a(j, k);
    }
  }
  return a;
}

}  // namespace

TEST(PivotedLu, IsTheTextbookEliminationToTheBit) {
  // The factors and the row order of the unblocked right-looking elimination, bit for bit (any
  // reordering of an entry's subtractions, as a blocked or delayed update might make, shows
  // here); dense, block-sparse (exact zeros in the pivot rows, whose columns both leave alone),
  // with zero columns (zero pivots), and with ties of magnitude (entries +-1, +-2) for the
  // pivot search.
  std::mt19937 rng(23);
  std::uniform_int_distribution<int> small(-2, 2);
  for (int N : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13, 36, 68, 71}) {
    for (int trial = 0; trial < 8; ++trial) {
      Eigen::MatrixXd A = scaled_random(N, trial, 3, rng);
      if (trial % 4 >= 1)
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j)
            if (i != j && ((i / 4) * 7 + (j / 4) * 3 + trial) % 4 != 0) A(i, j) = 0.0;
      if (trial % 4 == 2 && N > 2) A.col(trial % N).setZero();
      if (trial % 4 == 3)
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j)
            if (A(i, j) != 0.0) A(i, j) = small(rng);
      PivotedLu lu;
      lu.resize(N);
      lu.compute(A);
      std::vector<int> rows;
      const Eigen::MatrixXd ref = unblocked_lu(A, rows);
      ASSERT_TRUE(same_bits(lu.matrixLU(), ref)) << "N = " << N << ", trial " << trial;
      for (int i = 0; i < N; ++i) ASSERT_EQ(lu.factors().perm[rows[i]], i) << "N = " << N;
    }
  }
}

TEST(PivotedLu, AFactorisationInPiecesIsTheWholeOnesToTheBit) {
  // start / eliminate / eliminate_for / finish, split anywhere (a spread refresh's LU), gives
  // compute()'s factors and row order to the bit, and counts the same work; a budget stops the
  // piece at the first column at which the work done reaches it.
  std::mt19937 rng(5);
  for (int N : {1, 2, 17, 36, 68}) {
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::MatrixXd A = scaled_random(N, trial, 3, rng);
      if (trial % 2 == 1)  // block-sparse: exact zeros in the pivot rows
        for (int i = 0; i < N; ++i)
          for (int j = 0; j < N; ++j)
            if (i != j && ((i / 4) * 7 + (j / 4) * 3 + trial) % 4 != 0) A(i, j) = 0.0;
      PivotedLu whole, pieces;
      whole.resize(N);
      pieces.resize(N);
      whole.compute(A);
      for (int cut : {0, 1, N / 3, N - 1, N}) {
        pieces.start(A);
        pieces.eliminate(0, cut);
        pieces.eliminate(cut, N);
        pieces.finish();
        ASSERT_TRUE(same_bits(pieces.matrixLU(), whole.matrixLU())) << N << " cut " << cut;
        for (int i = 0; i < N; ++i) ASSERT_EQ(pieces.factors().perm[i], whole.factors().perm[i]);
        EXPECT_EQ(pieces.work(), whole.work());
      }
      // by budget: three pieces of a third of the work each, then the rest
      pieces.start(A);
      Eigen::Index j = 0;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Index end = pieces.eliminate_for(j, whole.work() / 3.0);
        EXPECT_GE(end, std::min<Eigen::Index>(j + 1, N));  // at least a column where one is left
        // the first third of the work ends before the last column (the work of the columns
        // left after column j falls as (N - j)^3)
        if (k == 0 && N >= 17) {
          EXPECT_LT(end, N - 1) << N;
        }
        j = end;
      }
      pieces.eliminate(j, N);
      pieces.finish();
      ASSERT_TRUE(same_bits(pieces.matrixLU(), whole.matrixLU())) << N << " by budget";
      EXPECT_EQ(pieces.work(), whole.work());
      // the work is N a column for the pivot's search and row exchange and the entries
      // updated: at least the N (N - 1) / 2 divisions of a matrix with no zero pivot, at most
      // those and the dense trailing updates, sum of (N - j - 1)^2
      double dense = 0.0;
      for (int c = 0; c < N; ++c) dense += double(N) + double(N - c) * double(N - c - 1);
      EXPECT_LE(whole.work(), dense);
      EXPECT_GE(whole.work(), double(N) * double(N));
      if (trial % 2 == 0) {
        EXPECT_GE(whole.work(), double(N) * double(N) + double(N) * double(N - 1) / 2.0);
      }
    }
  }
}
