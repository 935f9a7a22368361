// The sparse LU of the mid-sized Newton matrices (core/sparse_lu.hpp): its factors against
// the backward error of Gaussian elimination, its solve against Eigen's, its column order on a
// matrix whose fill is known, and its factors as a function of the matrix alone (a
// refactorisation gives a fresh factorisation's bits, whatever came before).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "underact/control/newton.hpp"
#include "underact/core/pivoted_lu.hpp"
#include "underact/core/sparse_lu.hpp"

using namespace underact;

namespace {

const double kEps = std::numeric_limits<double>::epsilon();

// Rows of very different scales (as the unscaled Newton matrices), and, if `sparse`, only the
// diagonal and an eighth of the 4 x 4 blocks kept (as their block pattern; its column order's
// bound is 0.11 to 0.23 N^2, below kDenseFill, where a quarter's reaches 0.26).
Eigen::MatrixXd test_matrix(int N, int trial, bool sparse, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::MatrixXd A(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const bool kept = !sparse || i == j || ((i / 4) * 7 + (j / 4) * 3 + trial) % 8 == 0;
      A(i, j) = kept ? U(rng) * std::pow(10.0, (i * 3 + trial) % 9 - 4) : 0.0;
    }
  return A;
}

// L (unit lower) and U of the factors' dense storage.
void split(const SparseLu& lu, Eigen::MatrixXd& L, Eigen::MatrixXd& Uf) {
  const Eigen::Index N = lu.size();
  const Eigen::Map<const Eigen::MatrixXd> LU(lu.factors().LU, N, N);
  L = Eigen::MatrixXd::Identity(N, N);
  Uf = Eigen::MatrixXd::Zero(N, N);
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = 0; j < N; ++j) (i > j ? L(i, j) : Uf(i, j)) = LU(i, j);
}

// P A Q of the factors' permutations.
Eigen::MatrixXd permuted(const SparseLu& lu, const Eigen::MatrixXd& A) {
  const Eigen::Index N = A.rows();
  Eigen::MatrixXd PAQ(N, N);
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index k = 0; k < N; ++k) PAQ(lu.factors().perm[i], k) = A(i, lu.columns()[k]);
  return PAQ;
}

// x = A^-1 b from the factors: the dense substitution, then x = Q y.
Eigen::VectorXd solve(const SparseLu& lu, const Eigen::VectorXd& b) {
  Eigen::VectorXd y(b.size()), x(b.size());
  lu_solve(lu.factors(), b, y);
  for (Eigen::Index k = 0; k < b.size(); ++k) x[lu.columns()[k]] = y[k];
  return x;
}

bool same_factors(const SparseLu& a, const SparseLu& b) {
  const Eigen::Index N = a.size();
  return N == b.size() &&
         std::memcmp(a.factors().LU, b.factors().LU, sizeof(double) * N * N) == 0 &&
         std::memcmp(a.factors().perm, b.factors().perm, sizeof(int) * N) == 0 &&
         std::memcmp(a.columns(), b.columns(), sizeof(int) * N) == 0;
}

}  // namespace

TEST(SparseLu, FactorsPAQToTheBackwardErrorAndSolvesAsEigensLu) {
  // P A Q = L U to the backward error of Gaussian elimination, |PAQ - LU| <= 2 N eps |L| |U|
  // (c = 2 for the rounding of each product and subtraction, as PivotedLu's), |L_ij| <= 1 (a
  // first factorisation pivots on the largest candidates), and the solve against Eigen's partial
  // pivoting to the forward-error bound 4 N cond eps |x|. Sizes 1 to 128, full (eliminated densely)
  // and block-sparse (by the search).
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int N : {1, 5, 65, 68, 100, 128}) {
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::MatrixXd A = test_matrix(N, trial, trial >= 2, rng);
      SparseLu lu;
      lu.resize(N);
      ASSERT_TRUE(lu.compute(A));
      if (N >= 65) {  // full: dense
        EXPECT_EQ(lu.counts().dense, trial < 2 ? 1 : 0) << "N = " << N;
      }
      Eigen::MatrixXd L, Uf;
      split(lu, L, Uf);
      EXPECT_LE(L.cwiseAbs().maxCoeff(), 1.0) << "N = " << N;  // a first factorisation: partial
      const Eigen::MatrixXd bound = 2.0 * N * kEps * (L.cwiseAbs() * Uf.cwiseAbs());
      const Eigen::MatrixXd err = (permuted(lu, A) - L * Uf).cwiseAbs();
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
          ASSERT_LE(err(i, j), bound(i, j)) << "N = " << N << ", trial " << trial;
      Eigen::VectorXd b(N);
      for (int i = 0; i < N; ++i) b[i] = U(rng);
      const Eigen::VectorXd x = solve(lu, b), xe = A.partialPivLu().solve(b);
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
      const double cond = svd.singularValues()[0] / svd.singularValues()[N - 1];
      EXPECT_LE((x - xe).norm(), 4.0 * N * cond * kEps * xe.norm()) << "N = " << N;
      // the stored entries are what the factors need: at most the dense triangles
      EXPECT_LE(lu.lower_entries() + lu.upper_entries(), N * (N - 1));
    }
  }
}

TEST(SparseLu, TheFactorsAreThoseOfTheMatrixAndItsPatternNotOfTheHistory) {
  // A sequence of block-sparse matrices whose entries drift, so that pivots lose their place at
  // some of them; at t = 20 an entry of the pattern is zero, at t = 30 an entry appears outside
  // it (and is gone again after). After each, the one object that has factorised all before
  // (its refactorisations, searches from a column on, new orders) holds the bits of a fresh
  // object's factors given a copy of the pattern as it was (with its pivots: the search forced
  // along them); the pattern grew once, at t = 30.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int N = 68;
  const Eigen::MatrixXd A0 = test_matrix(N, 2, true, rng);
  Eigen::MatrixXd drift = A0;
  for (int i = 0; i < N * N; ++i)
    if (A0.data()[i] != 0.0) drift.data()[i] = U(rng) * std::abs(A0.data()[i]);
  int outside = 0;  // (outside, 40) is not in A0's pattern
  while (A0(outside, 40) != 0.0) ++outside;
  SparseLu held;
  held.resize(N);
  SparseLu::Pattern pattern;
  pattern.resize(N);
  for (int t = 0; t <= 40; ++t) {
    Eigen::MatrixXd A = A0 + (0.002 * t) * drift;
    if (t == 20) A(7, 7) = 0.0;
    if (t == 30) A(outside, 40) = 0.3;
    const SparseLu::Pattern before = pattern;
    ASSERT_TRUE(held.compute(A, 0.0, pattern));
    EXPECT_EQ(pattern == before, t != 0 && t != 30) << "t = " << t;
    SparseLu fresh;  // given the pattern as it was, with its pivots
    fresh.resize(N);
    SparseLu::Pattern copy = before;
    fresh.compute(A, 0.0, copy);
    ASSERT_TRUE(same_factors(held, fresh)) << "t = " << t;
    ASSERT_EQ(copy.pivots, pattern.pivots);
  }
  // every way was taken: the structure kept, a search for moved pivots, two orders (the first
  // pattern's and the grown one's)
  const SparseLu::Counts& c = held.counts();
  std::printf("%ld refactorisations, %ld searches, %ld orders\n", c.refactorisations, c.searches,
              c.orderings);
  EXPECT_GT(c.refactorisations, 10);
  EXPECT_GT(c.searches, 3);
  EXPECT_EQ(c.orderings, 2);
  EXPECT_EQ(pattern.extensions, 2);
}

TEST(SparseLu, EntriesAtRoundOffOfTheirRowAreDropped) {
  // Entries at or below kDropped of their row's largest (the round-off of terms that cancel)
  // are factorised as zeros: the factors of A with such entries added are A's to the bit, and
  // an entry of 1e-13 of its row is kept. An equilibrated matrix (every row's largest 1) gets
  // the same factors when it says so.
  std::mt19937 rng(8);
  const int N = 68;
  Eigen::MatrixXd A = test_matrix(N, 3, true, rng);
  const Eigen::VectorXd rows = A.cwiseAbs().rowwise().maxCoeff();
  Eigen::MatrixXd noisy = A;
  int added = 0;
  for (int i = 0; i < N; ++i)
    for (int j : {(i * 5 + 3) % N, (i * 11 + 7) % N})
      if (A(i, j) == 0.0) {
        noisy(i, j) = 1e-17 * rows[i] * (i % 2 ? 1 : -1);
        ++added;
      }
  ASSERT_GT(added, N);
  SparseLu a, b;
  a.resize(N);
  b.resize(N);
  a.compute(A);
  b.compute(noisy);
  EXPECT_TRUE(same_factors(a, b));
  Eigen::MatrixXd kept = A;
  const int col = (3 * 5 + 3) % N;  // row 3's added entry, on a zero of A
  ASSERT_EQ(A(3, col), 0.0);
  kept(3, col) = 1e-13 * rows[3];
  b.compute(kept);
  EXPECT_FALSE(same_factors(a, b));
  // equilibrated: rows, then columns, by their largest magnitudes
  Eigen::MatrixXd S = rows.cwiseInverse().asDiagonal() * A;
  S = S * S.cwiseAbs().colwise().maxCoeff().cwiseInverse().asDiagonal();
  a.compute(S);
  b.compute(S, 1.0);
  EXPECT_TRUE(same_factors(a, b));
}

TEST(SparseLu, TheColumnOrderFindsATridiagonalMatrixsBand) {
  // A diagonally dominant tridiagonal matrix with its rows and columns shuffled (the same
  // permutation): eliminated in its columns' order it fills (PivotedLu's factors), while the
  // minimum degree of A^T A's graph (a path's square) eliminates along the path from an end,
  // and the factors keep A's pattern: N - 1 entries in L, N - 1 in U, no fill.
  const int N = 100;
  std::mt19937 rng(4);
  std::vector<int> p(N);
  for (int i = 0; i < N; ++i) p[i] = i;
  std::shuffle(p.begin(), p.end(), rng);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  for (int i = 0; i < N; ++i) {
    A(p[i], p[i]) = 4.0 + 0.01 * i;
    if (i + 1 < N) A(p[i], p[i + 1]) = A(p[i + 1], p[i]) = 1.0 - 0.003 * i;
  }
  SparseLu lu;
  lu.resize(N);
  ASSERT_TRUE(lu.compute(A));
  const Eigen::MatrixXd dense = A.partialPivLu().matrixLU();
  int dense_entries = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) dense_entries += i != j && dense(i, j) != 0.0;
  std::printf("tridiagonal, shuffled: L %d and U %d entries; %d in the columns' order\n",
              lu.lower_entries(), lu.upper_entries(), dense_entries);
  EXPECT_EQ(lu.lower_entries(), N - 1);
  EXPECT_EQ(lu.upper_entries(), N - 1);
  EXPECT_GT(dense_entries, 3 * (N - 1));  // 378 with this shuffle
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(N, -1.0, 1.0);
  EXPECT_LE((A * solve(lu, b) - b).norm(), 10.0 * N * kEps * b.norm());
}

TEST(SparseLu, AZeroColumnGivesAZeroPivotAndANonFiniteEntryIsReported) {
  std::mt19937 rng(9);
  const int N = 70;
  Eigen::MatrixXd A = test_matrix(N, 1, true, rng);
  A.col(20).setZero();
  SparseLu lu;
  lu.resize(N);
  ASSERT_TRUE(lu.compute(A));  // finite, singular
  EXPECT_EQ(lu.pivots().cwiseAbs().minCoeff(), 0.0);
  A(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(lu.compute(A));
  A(3, 3) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(lu.compute(A));
}

TEST(SparseLu, ADensePatternIsEliminatedByPivotedLuForGood) {
  // A full matrix: its A^T A is full, the bound N^2 is above kDenseFill N^2, and the pattern is
  // marked dense; its factors are PivotedLu's of A to the bit, in the columns' own order, and a
  // later matrix of few entries on that pattern is eliminated densely too.
  std::mt19937 rng(21);
  const int N = 80;
  const Eigen::MatrixXd A = test_matrix(N, 0, false, rng);
  SparseLu lu;
  lu.resize(N);
  SparseLu::Pattern p;
  p.resize(N);
  ASSERT_TRUE(lu.compute(A, 0.0, p));
  EXPECT_TRUE(p.dense);
  PivotedLu reference;
  reference.resize(N);
  reference.compute(A);
  EXPECT_EQ(std::memcmp(lu.factors().LU, reference.factors().LU, sizeof(double) * N * N), 0);
  EXPECT_EQ(std::memcmp(lu.factors().perm, reference.factors().perm, sizeof(int) * N), 0);
  for (int k = 0; k < N; ++k) ASSERT_EQ(lu.columns()[k], k);
  const Eigen::MatrixXd B = test_matrix(N, 2, true, rng);
  ASSERT_TRUE(lu.compute(B, 0.0, p));
  EXPECT_EQ(lu.counts().dense, 2);
  EXPECT_EQ(lu.counts().searches, 0);
  // a new pattern (a held matrix forgotten) that is found dense again: ordered (its last two
  // columns, a 2 x 2 block of their own, first), then eliminated in the columns' own order
  Eigen::MatrixXd C = A;
  C.bottomLeftCorner(2, N - 2).setZero();
  C.topRightCorner(N - 2, 2).setZero();
  SparseLu::Pattern fresh;
  fresh.resize(N);
  ASSERT_TRUE(lu.compute(C, 0.0, fresh));
  EXPECT_TRUE(fresh.dense);
  EXPECT_EQ(lu.counts().orderings, 2);
  for (int k = 0; k < N; ++k) ASSERT_EQ(lu.columns()[k], k);
  reference.compute(C);
  EXPECT_EQ(std::memcmp(lu.factors().LU, reference.factors().LU, sizeof(double) * N * N), 0);
}

namespace {

// F(z) = T z + 0.01 sin(z) - b with T a diagonally dominant tridiagonal matrix whose rows and
// columns are shuffled: a small sparse system whose ordered LU has a column order of its own.
struct ShuffledTridiagonal final : NewtonSystem {
  Eigen::MatrixXd T;
  Eigen::VectorXd b;
  explicit ShuffledTridiagonal(int N) : T(Eigen::MatrixXd::Zero(N, N)), b(N) {
    std::mt19937 rng(6);
    std::vector<int> p(N);
    for (int i = 0; i < N; ++i) p[i] = i;
    std::shuffle(p.begin(), p.end(), rng);
    for (int i = 0; i < N; ++i) {
      T(p[i], p[i]) = 4.0 + 0.1 * i;
      if (i + 1 < N) T(p[i], p[i + 1]) = T(p[i + 1], p[i]) = 1.0;
      b[i] = std::cos(i);
    }
  }
  void residual(const VecIn& z, VecOut F) override {
    F = T * z + 0.01 * z.array().sin().matrix() - b;
  }
  void jacobian(const VecIn& z, MatOut J) override {
    J = T;
    J.diagonal() += 0.01 * z.array().cos().matrix();
  }
};

}  // namespace

TEST(SparseLu, TheNewtonSolveWithTheOrderedLuReusesItsMatrix) {
  // Up to 16 unknowns the dense solver keeps the held matrix as its explicit inverse; the
  // ordered LU's factors are those of P A Q, so it substitutes instead. Two solves of a small
  // shuffled tridiagonal system, the second after a small change of b: the first forms the
  // matrix, the second converges with it held (no new matrix), and both to the tolerance.
  const int N = 12;
  ShuffledTridiagonal sys(N);
  NewtonSettings settings;
  settings.linear_solver = LinearSolver::Ordered;
  NewtonMatrix held;
  held.resize(N, true, true);
  NewtonWorkspace w;
  w.resize(N, true, true);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(N), F(N);
  NewtonReport rep;
  ASSERT_EQ(solve_newton(z, sys, settings, held, w, rep), Status::Ok);
  EXPECT_EQ(rep.jacobians, 1);
  bool identity = true;  // the column order is not the identity (else this tests nothing)
  for (int k = 0; k < N; ++k) identity = identity && w.sparse_lu.columns()[k] == k;
  EXPECT_FALSE(identity);
  sys.b *= 1.001;
  ASSERT_EQ(solve_newton(z, sys, settings, held, w, rep), Status::Ok);
  EXPECT_EQ(rep.jacobians, 0);
  sys.residual(z, F);
  EXPECT_LE(F.cwiseAbs().maxCoeff(), 1e-9);
}
