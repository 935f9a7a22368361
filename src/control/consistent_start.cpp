#include "consistent_start.hpp"

#include <Eigen/QR>

#include "underact/core/error.hpp"

namespace underact::detail {

Eigen::VectorXd min_norm_correction(const Eigen::MatrixXd& A, const Eigen::VectorXd& r) {
  if (A.rows() == 0) return Eigen::VectorXd::Zero(A.cols());
  return A.completeOrthogonalDecomposition().solve(r);
}

std::vector<Eigen::VectorXd> start_stencil(const StartProblem& p, double t0, double h,
                                           const Eigen::VectorXd& guess, int back, int passes) {
  const int S = back + 3;
  std::vector<Eigen::VectorXd> W(S), Q(S);
  auto t_of = [&](int j) { return t0 + (j - back) * h; };
  // Start: the accelerations only the task and the constraints demand (the rest zero), twice so
  // that they are evaluated at the solution's own positions.
  for (int j = 0; j < S; ++j) {
    const double t = t_of(j);
    W[j] = j == 0 ? guess : W[j - 1];
    for (int round = 0; round < 2; ++round) {
      const Eigen::VectorXd q = p.positions(t, W[j]);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
      W[j] = p.solve(t, W[j], p.consistent(t, q, zero, zero));
    }
  }
  for (int pass = 0; pass < passes; ++pass) {
    for (int j = 0; j < S; ++j) Q[j] = p.positions(t_of(j), W[j]);
    std::vector<Eigen::VectorXd> A(S), V(S);
    for (int j = 1; j < S - 1; ++j) {
      A[j] = (Q[j + 1] - 2.0 * Q[j] + Q[j - 1]) / (h * h);
      V[j] = (Q[j + 1] - Q[j - 1]) / (2.0 * h);
    }
    A[0] = 2.0 * A[1] - A[2];
    A[S - 1] = 2.0 * A[S - 2] - A[S - 3];
    V[0] = (-3.0 * Q[0] + 4.0 * Q[1] - Q[2]) / (2.0 * h);
    V[S - 1] = (3.0 * Q[S - 1] - 4.0 * Q[S - 2] + Q[S - 3]) / (2.0 * h);
    for (int j = 0; j < S; ++j)
      W[j] = p.solve(t_of(j), W[j], p.consistent(t_of(j), Q[j], V[j], A[j]));
  }
  return W;
}

Eigen::VectorXd solve_start_system(
    Eigen::VectorXd w,
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::MatrixXd&)>& sys,
    const std::string& what) {
  // Started far from the solution (multipliers at zero, a load already moving) a full step can
  // overshoot into a region where Newton diverges: steps are halved until the residual drops.
  Eigen::VectorXd F, Ft;
  Eigen::MatrixXd J, Jt;
  sys(w, F, J);
  for (int it = 0; it < 50; ++it) {
    Eigen::VectorXd r(J.rows()), c(J.cols());
    for (Eigen::Index i = 0; i < J.rows(); ++i) {
      const double mx = J.row(i).cwiseAbs().maxCoeff();
      r[i] = mx > 0 ? 1 / mx : 1;
    }
    const Eigen::MatrixXd Jr = r.asDiagonal() * J;
    for (Eigen::Index j = 0; j < J.cols(); ++j) {
      const double mx = Jr.col(j).cwiseAbs().maxCoeff();
      c[j] = mx > 0 ? 1 / mx : 1;
    }
    const Eigen::VectorXd Fr = r.cwiseProduct(F);
    if (!Fr.allFinite()) break;
    if (Fr.cwiseAbs().maxCoeff() < 1e-12) return w;
    const Eigen::MatrixXd Js = Jr * c.asDiagonal();
    const Eigen::VectorXd dw = c.cwiseProduct(Js.completeOrthogonalDecomposition().solve(Fr));
    const double merit = Fr.norm();
    double alpha = 1.0;
    for (int half = 0;; ++half) {
      const Eigen::VectorXd wt = w - alpha * dw;
      sys(wt, Ft, Jt);
      if ((Ft.allFinite() && r.cwiseProduct(Ft).norm() < merit) || half == 20) {
        w = wt;
        F = Ft;
        J = Jt;
        break;
      }
      alpha *= 0.5;
    }
  }
  throw Error("consistent initialisation did not converge (" + what +
                  "): check the task's first values and the model's initial positions",
              "task");
}

}  // namespace underact::detail
