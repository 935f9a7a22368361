// The simplified Newton iteration's stopping test (control/newton.hpp) on a system whose
// contraction is known exactly. F(z) = a (z - 1) with a Newton matrix a / (1 - theta): every
// update made with that matrix shrinks the error by theta, d_k = (1 - theta) theta^k from z = 0,
// and the error left after update k is theta^(k+1) = theta / (1 - theta) d_k, the test's
// estimate (docs/performance.md, "The error left after a simplified update").
#include <gtest/gtest.h>

#include <cmath>

#include "underact/control/newton.hpp"

using namespace underact;

namespace {

struct KnownContraction final : NewtonSystem {
  double a = 3.0, theta;
  explicit KnownContraction(double th) : theta(th) {}
  void residual(const VecIn& z, VecOut F) override { F[0] = a * (z[0] - 1.0); }
  void jacobian(const VecIn&, MatOut J) override { J(0, 0) = a / (1.0 - theta); }
};

// A one-unknown Newton solver: its held matrix and workspace kept across solves.
struct OneUnknown {
  NewtonMatrix held;
  NewtonWorkspace w;
  NewtonReport rep;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(1);
  OneUnknown() {
    held.resize(1, true);
    w.resize(1, true);
  }
  Status solve(NewtonSystem& sys, const NewtonSettings& s) {
    return solve_newton(z, sys, s, held, w, rep);
  }
};

struct Solve {
  Status status;
  int updates;
  double error;
};

// reuse_contraction just above theta: the matrix is kept, and the estimate's theta (at least
// reuse_contraction) is about the true one
Solve solve(double theta, double step_tolerance) {
  KnownContraction sys(theta);
  NewtonSettings s;
  s.tolerance = 1e-2;  // the residual test passes early: the update test decides
  s.step_tolerance = step_tolerance;
  s.reuse_contraction = theta + 0.05;
  s.max_iterations = 60;
  OneUnknown n;
  const Status st = n.solve(sys, s);
  EXPECT_EQ(n.rep.jacobians, 1);
  return {st, n.rep.iterations, std::abs(n.z[0] - 1.0)};
}

}  // namespace

TEST(NewtonConvergence, StopsWhenTheErrorLeftIsWithinTheStepTolerance) {
  // theta = 0.1, tolerance 2e-6: the estimate, 0.15 / 0.85 d_k with the refresh bound 0.15 for
  // theta, meets it after update k = 5 (six updates, error theta^6 = 1e-6); a test on the
  // update itself, d_k <= 2e-6, would wait for k = 6.
  const Solve fast = solve(0.1, 2e-6);
  ASSERT_EQ(fast.status, Status::Ok);
  EXPECT_EQ(fast.updates, 6);
  EXPECT_NEAR(fast.error, 1e-6, 1e-14);  // theta^6, to the round-off of six updates of z ~ 1
  // theta = 0.3, tolerance 5e-6: the estimate (0.35 / 0.65 d_k) meets it after update k = 10
  // (11 updates, error 0.3^11 = 1.8e-6), as the update test does; a bound without the 1 - theta
  // (0.35 d_k) would stop after 9 with 0.3^10 = 5.9e-6 left, above the tolerance. (Beyond
  // theta = 0.5 the update test is the weaker one and stops first; the refresh bound,
  // reuse_contraction = 0.2 by default, keeps theta below it.)
  const Solve slow = solve(0.3, 5e-6);
  ASSERT_EQ(slow.status, Status::Ok);
  EXPECT_EQ(slow.updates, 11);
  EXPECT_LE(slow.error, 5e-6);
  EXPECT_NEAR(slow.error, std::pow(0.3, 11), 1e-14);
}

namespace {

// F(z) = a (z - c) with its exact Newton matrix a, for a and c changed between solves.
struct Line final : NewtonSystem {
  double a = 3.0, c = 1.0;
  void residual(const VecIn& z, VecOut F) override { F[0] = a * (z[0] - c); }
  void jacobian(const VecIn&, MatOut J) override { J(0, 0) = a; }
};

}  // namespace

TEST(NewtonConvergence, AnUpdateWithANewMatrixIsNotJudgedAgainstTheOld) {
  // The held matrix a = 3 from a first solve; then a = 0.3, c = 2: the held matrix is ten times
  // the true one, so the simplified updates contract by theta = 0.9 (0.1 and 0.09 from z = 1)
  // and the second asks for a new matrix. Its update, exact, is 0.81, nine times the one before,
  // a ratio of two matrices' updates that says nothing of the new one: judged, it would ask for
  // a third matrix; with the new one held, the next update (round-off) shows it converged.
  Line sys;
  const NewtonSettings s;
  OneUnknown n;
  ASSERT_EQ(n.solve(sys, s), Status::Ok);
  EXPECT_EQ(n.rep.jacobians, 1);
  sys.a = 0.3;
  sys.c = 2.0;
  ASSERT_EQ(n.solve(sys, s), Status::Ok);
  EXPECT_EQ(n.rep.jacobians, 1);
  EXPECT_NEAR(n.z[0], 2.0, 1e-12);
}

namespace {

// F(z) = A (z - c) (two unknowns) with its exact Newton matrix A; A and c set between solves.
struct Plane final : NewtonSystem {
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  void residual(const VecIn& z, VecOut F) override { F = A * (z - c); }
  void jacobian(const VecIn&, MatOut M) override { M = A; }
};

}  // namespace

TEST(NewtonConvergence, OneSmallRatioDoesNotShowAFasterContraction) {
  // A held matrix B whose error propagator E = I - B^-1 is far from normal, as the ACROBOTER's
  // (docs/performance.md, "The held matrix's error propagator"): E = [[0, a], [b, 0]] turns each
  // update into the other unknown, scaled by b = 0.003 and a = 0.3 in turn, so the ratios of
  // the updates alternate. From an update (s, 0), s = 1e-3: d_1 = 3e-6 after d_0 = 1e-3, a ratio
  // of 0.003, with E^2 (e_0) = 9e-7 still to come. Read as the contraction, that ratio gave an
  // estimate of 9e-9 and stopped the step within its step tolerance of 1e-8, leaving 90 times
  // it. Taken at least reuse_contraction (0.2), it asks for the next update, whose ratio of 0.3
  // refreshes the matrix, and the step ends at the solution.
  const double a = 0.3, b = 0.003, s_0 = 1e-3;
  Eigen::Matrix2d E;
  E << 0.0, a, b, 0.0;
  const Eigen::Matrix2d B = (Eigen::Matrix2d::Identity() - E).inverse();
  Plane sys;
  NewtonSettings s;
  s.tolerance = 1e-2;  // the update tests decide
  s.step_tolerance = 1e-8;
  NewtonMatrix held;
  NewtonWorkspace w;
  NewtonReport rep;
  held.resize(2, true);
  w.resize(2, true);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(2);
  sys.A = B;  // the first solve holds B
  sys.c << 0.5, 0.5;
  ASSERT_EQ(solve_newton(z, sys, s, held, w, rep), Status::Ok);
  ASSERT_EQ(rep.jacobians, 1);
  // the second: F = z - c with the error e_0 = -B (s_0, 0), so that B's first update is (s_0, 0)
  sys.A = Eigen::Matrix2d::Identity();
  sys.c -= -B * Eigen::Vector2d(s_0, 0.0);
  ASSERT_EQ(solve_newton(z, sys, s, held, w, rep), Status::Ok);
  const double left = (z - Eigen::VectorXd(sys.c)).cwiseAbs().maxCoeff();
  EXPECT_LE(left, s.step_tolerance);
  EXPECT_EQ(rep.jacobians, 1);  // the ratio of 0.3 refreshed the matrix
}
