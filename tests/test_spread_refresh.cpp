// A refresh spread over steps (NewtonSettings::refresh_spread, control/newton.hpp) on a linear
// system whose held matrix's error propagator is known exactly. F_k(z) = s_k A z - b_k at step
// k, s_k = 1 + k eps: with the matrix of step j held, E = I - (s_j A)^-1 (s_k A) =
// -((k - j) eps / s_j) I, so every update shrinks by exactly r = (k - j) eps / s_j, and the
// matrix goes stale at a known rate. The right-hand side b_k = s_k b + k delta c moves the
// solution by about delta a step, so that each step has updates to judge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "underact/control/newton.hpp"
#include "underact/core/equilibration.hpp"
#include "underact/core/pivoted_lu.hpp"

using namespace underact;

namespace {

constexpr int kN = 20;  // above the explicit inverse's 16 unknowns: a matrix a refresh spreads for

struct DriftingLinear final : NewtonSystem {
  Eigen::MatrixXd A;
  Eigen::VectorXd b, c;
  double eps, delta, scale = 1.0;  // scale: s_k times any jump
  int k = 0;
  DriftingLinear(double eps_, double delta_) : eps(eps_), delta(delta_) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    A = Eigen::MatrixXd::Zero(kN, kN);
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j)
        A(i, j) = (i == j ? 4.0 : 0.0) + (std::abs(i - j) < 3 ? u(rng) : 0.0);
    b = Eigen::VectorXd::NullaryExpr(kN, [&] { return u(rng); });
    c = Eigen::VectorXd::NullaryExpr(kN, [&] { return u(rng); });
  }
  double s() const { return scale * (1.0 + k * eps); }
  Eigen::VectorXd rhs() const { return s() * b + double(k) * delta * c; }
  Eigen::MatrixXd matrix() const { return s() * A; }
  Eigen::VectorXd solution() const { return matrix().partialPivLu().solve(rhs()); }
  void residual(const VecIn& z, VecOut F) override { F = matrix() * z - rhs(); }
  void jacobian(const VecIn&, MatOut J) override { J = matrix(); }
};

struct Solver {
  NewtonMatrix held;
  NewtonWorkspace w;
  NewtonReport rep;
  NewtonSettings s;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(kN);
  explicit Solver(int spread) {
    held.resize(kN, true);
    w.resize(kN, true);
    s.refresh_spread = spread;
    // the residual test passes once the updates are near the step tolerance (rows scaled to
    // about 1), so that the update tests decide: from delta = 1e-4, three to five updates a step
    s.tolerance = 1e-5;
  }
  Status solve(NewtonSystem& sys) { return solve_newton(z, sys, s, held, w, rep); }
};

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * size_t(a.size())) == 0;
}

}  // namespace

TEST(SpreadRefresh, TheHeldMatrixIsReplacedByOneFactorisedOverTheNextSteps) {
  // eps = 0.06: the matrix of step j contracts by r = (k - j) 0.06 / s_j, past
  // reuse_contraction = 0.2 after four or five steps, and never past 1/2 (two updates together
  // by a quarter) before the spread one replaces it: no step refreshes at once after the first.
  // Without the spread the same steps refresh at once whenever r passes 0.2.
  const int S = 5, steps = 60;
  DriftingLinear sys(0.06, 1e-4);
  Solver spread(S), at_once(0);
  int pieces_seen = 0, replaced = 0, at_once_refreshes = 0, expected_piece = 0;
  int piece_one_step = -1;
  Eigen::MatrixXd piece_one_matrix;
  for (int k = 0; k < steps; ++k) {
    sys.k = k;
    ASSERT_EQ(spread.solve(sys), Status::Ok) << k;
    const Eigen::VectorXd x = sys.solution();
    // the error left: within (1 - c) / c = 4 step tolerances of the solution
    EXPECT_LE((spread.z - x).cwiseAbs().maxCoeff(), 4.0 * spread.s.step_tolerance) << k;
    if (k > 0) {
      EXPECT_EQ(spread.rep.jacobians, 0) << "step " << k << " refreshed at once";
    }
    const int p = spread.rep.spread_piece;
    if (expected_piece > 0) {
      EXPECT_EQ(p, expected_piece) << "step " << k;  // the pieces on consecutive steps
    }
    if (p == 1) {
      piece_one_step = k;
      piece_one_matrix = sys.matrix();  // evaluated at this step's solution
    }
    if (p > 0) ++pieces_seen;
    expected_piece = (p > 0 && p < S) ? p + 1 : 0;
    if (p == S) {
      // the new held matrix: the one evaluated S - 1 steps ago, equilibrated, and its factors
      // those of a refresh's LU, to the bit
      ++replaced;
      EXPECT_EQ(k - piece_one_step, S - 1);
      Eigen::MatrixXd Js(kN, kN);
      Eigen::VectorXd rs(kN), cs(kN);
      equilibrate(piece_one_matrix, rs, cs, Js);
      EXPECT_TRUE(same_bits(spread.held.Js, Js)) << k;
      EXPECT_TRUE(spread.held.rs == rs && spread.held.cs == cs) << k;
      PivotedLu lu;
      lu.resize(kN);
      lu.compute(Js);
      EXPECT_TRUE(same_bits(spread.w.pivoted.matrixLU(), lu.matrixLU())) << k;
      EXPECT_EQ(spread.held.next, 0);
    }
    ASSERT_EQ(at_once.solve(sys), Status::Ok) << k;
    EXPECT_EQ(at_once.rep.spread_piece, 0);
    if (k > 0) at_once_refreshes += at_once.rep.jacobians;
  }
  std::printf("[ figures ] %d steps: %d spread refreshes, none at once; without: %d at once\n",
              steps, replaced, at_once_refreshes);
  EXPECT_GE(replaced, 5);  // a spread refresh every five to eight steps
  EXPECT_TRUE(pieces_seen % S == 0 || spread.held.next > 0);  // none dropped
  EXPECT_GE(at_once_refreshes, 5);
}

TEST(SpreadRefresh, AHeldMatrixThatNoLongerContractsIsRefreshedAtOnce) {
  // At step 10 the system jumps: s_k triples, and the held matrix's updates grow twofold, r =
  // 2. The first judged update asks for a spread refresh, the second shows two updates that
  // together grew (r^2 = 4 > 1/4), and the step refreshes at once, dropping the spread one.
  DriftingLinear sys(0.0, 1e-4);  // no drift: the held matrix is exact until the jump
  Solver n(5);
  for (int k = 0; k < 10; ++k) {
    sys.k = k;
    ASSERT_EQ(n.solve(sys), Status::Ok);
    if (k > 0) {
      EXPECT_EQ(n.rep.jacobians, 0) << k;
    }
  }
  sys.k = 10;
  sys.scale = 3.0;
  ASSERT_EQ(n.solve(sys), Status::Ok);
  EXPECT_EQ(n.rep.jacobians, 1);
  // the step's first update (never judged), the two that grew, one with the new matrix (exact:
  // the solution) and one to show it
  EXPECT_EQ(n.rep.iterations, 5);
  EXPECT_EQ(n.held.next, 0);  // the new matrix is exact: nothing left to spread
  EXPECT_LE((n.z - sys.solution()).cwiseAbs().maxCoeff(), n.s.step_tolerance);
  // an update that grows tenfold is not kept for a second one: s_k times 12, r = 11
  sys.k = 11;
  sys.scale = 36.0;
  ASSERT_EQ(n.solve(sys), Status::Ok);
  EXPECT_EQ(n.rep.jacobians, 1);
  EXPECT_EQ(n.rep.iterations, 4);  // the first update, the one that grew, two with the new one
}

namespace {

// F_k(z) = s_k A (z - x_k): the solution x_k is the test's, the matrix drifts as DriftingLinear's
// (so that spread refreshes come every few steps), and every point where the matrix is evaluated
// is recorded.
struct Targeted final : NewtonSystem {
  DriftingLinear drift{0.06, 0.0};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(kN);
  std::vector<Eigen::VectorXd> at;
  void residual(const VecIn& z, VecOut F) override { F = drift.matrix() * (z - x); }
  void jacobian(const VecIn& z, MatOut J) override {
    at.emplace_back(z);
    J = drift.matrix();
  }
};

}  // namespace

TEST(SpreadRefresh, ItsMatrixIsEvaluatedWhereTheSolutionWillBeAtTheFirstStepThatUsesIt) {
  // The solution moves on a line, x_k = x_0 + k v with |v| = 1e-3: a spread refresh's matrix,
  // evaluated at the end of step k and first used at step k + S, is evaluated at z_k + S (z_k -
  // z_(k-1)), which is x_(k+S) to within the two solutions' errors (each within 4 step
  // tolerances of its x), not at z_k, S |v| away.
  const int S = 4, steps = 60;
  Targeted sys;
  const Eigen::VectorXd x0 = sys.drift.b,
                        v = 1e-3 * sys.drift.c / sys.drift.c.cwiseAbs().maxCoeff();
  Solver n(S);
  Eigen::VectorXd z_before;
  int evaluated_ahead = 0;
  for (int k = 0; k < steps; ++k) {
    sys.drift.k = k;
    sys.x = x0 + double(k) * v;
    sys.at.clear();
    ASSERT_EQ(n.solve(sys), Status::Ok) << k;
    if (n.rep.spread_piece == 1) {
      ASSERT_EQ(sys.at.size(), 1u) << k;  // only the spread refresh's matrix in this step
      const Eigen::VectorXd& p = sys.at.back();
      const Eigen::VectorXd ahead = n.z + double(S) * (n.z - z_before);
      const Eigen::VectorXd x_first_use = x0 + double(k + S) * v;
      EXPECT_LE((p - ahead).cwiseAbs().maxCoeff(), 1e-15) << k;
      EXPECT_LE((p - x_first_use).cwiseAbs().maxCoeff(), (2 * S + 1) * 4.0 * n.s.step_tolerance)
          << k;
      EXPECT_GE((p - n.z).cwiseAbs().maxCoeff(), 0.5 * S * v.cwiseAbs().maxCoeff()) << k;
      ++evaluated_ahead;
    }
    z_before = n.z;
  }
  EXPECT_GE(evaluated_ahead, 5);
}

TEST(SpreadRefresh, ItsMatrixIsEvaluatedAtTheSolutionWhereTheMotionIsAsLargeAsTheUnknowns) {
  // The solution alternates, x_k = x_0 + (-1)^k w with |w| = 0.5 where |x_0| <= 1: the line
  // through two steps' solutions says nothing of the next, and S times the motion exceeds the
  // unknowns' size; the matrix is evaluated at the step's own solution. Each step starts within
  // 1e-4 of its solution (the warm start is the caller's).
  const int S = 4, steps = 60;
  Targeted sys;
  const Eigen::VectorXd x0 = sys.drift.b, w = 0.5 * sys.drift.c / sys.drift.c.cwiseAbs().maxCoeff();
  Solver n(S);
  int evaluated_there = 0;
  for (int k = 0; k < steps; ++k) {
    sys.drift.k = k;
    sys.x = x0 + (k % 2 == 0 ? 1.0 : -1.0) * w;
    n.z = sys.x + 1e-4 * sys.drift.b;
    sys.at.clear();
    ASSERT_EQ(n.solve(sys), Status::Ok) << k;
    if (n.rep.spread_piece == 1) {
      ASSERT_EQ(sys.at.size(), 1u) << k;
      EXPECT_TRUE(sys.at.back() == n.z) << k;
      ++evaluated_there;
    }
  }
  EXPECT_GE(evaluated_there, 5);
}

TEST(SpreadRefresh, SettingsOutsideTheirRangeAreRefused) {
  for (int bad : {-1, 1, 2, 17}) {
    NewtonSettings s;
    s.refresh_spread = bad;
    EXPECT_THROW(s.validate(), std::exception) << bad;
  }
  for (int ok : {0, 3, 16}) {
    NewtonSettings s;
    s.refresh_spread = ok;
    EXPECT_NO_THROW(s.validate()) << ok;
  }
}
