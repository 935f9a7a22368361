#include "consistent_start.hpp"

#include <Eigen/QR>

#include "underact/control/task.hpp"
#include "underact/core/error.hpp"

namespace underact::detail {

void subtract_passive_forces(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                             Eigen::VectorXd& F, Eigen::MatrixXd& K2) {
  if (!model.has_passive_forces()) return;
  const int n = model.n();
  Eigen::VectorXd Qe(n);
  Eigen::MatrixXd Kq(n, n), Kv(n, n);
  model.passive_forces(q, v, Qe);
  model.passive_force_derivatives(q, v, Kq, Kv);
  F.head(n) -= Qe;
  K2 += Kq;
}

StartProblem full_start_problem(const Model& model, const Task& task) {
  const int n = model.n(), m = model.m(), l = model.l();
  StartProblem problem;
  problem.positions = [n](double, const Eigen::VectorXd& w) { return Eigen::VectorXd(w.head(n)); };
  problem.consistent = [n, m, l, &model, &task](double t, const Eigen::VectorXd& q,
                                                const Eigen::VectorXd& v_est,
                                                const Eigen::VectorXd& a_est) {
    // the least change of the estimates with [Phi_q; A_h] v = [-phi_t; p'] and
    // [Phi_q; A_h] a = [-gamma; p'']
    Eigen::MatrixXd Pq(m, n), A(m + l, n);
    Eigen::VectorXd pt(m), pd(l), pdd(l), gam(m), rhs(m + l);
    model.constraint_jacobian(q, t, Pq);
    model.phi_t(q, t, pt);
    task.desired_outputs(t, 1, pd);
    task.desired_outputs(t, 2, pdd);
    A << Pq, model.output_matrix();
    rhs << -pt, pd;
    const Eigen::VectorXd v = v_est + min_norm_correction(A, rhs - A * v_est);
    model.gamma(q, v, t, gam);
    rhs << -gam, pdd;
    return Motion{v, a_est + min_norm_correction(A, rhs - A * a_est)};
  };
  problem.solve = [n, m, l, &model, &task](double t, const Eigen::VectorXd& w,
                                           const Motion& motion) {
    Eigen::VectorXd p(l);
    task.desired_outputs(t, 0, p);
    const Eigen::VectorXd Ma = model.mass_matrix() * motion.a;
    return solve_start_system(
        w,
        [&](const Eigen::VectorXd& ww, Eigen::VectorXd& F, Eigen::MatrixXd& J) {
          const Eigen::VectorXd q = ww.head(n), u = ww.segment(n, l), lam = ww.tail(m);
          Eigen::MatrixXd Pq(m, n), H(n, l), K1(n, n), K2(n, n);
          Eigen::VectorXd ph(m), hq(l);
          model.constraint_jacobian(q, t, Pq);
          model.input_matrix(q, H);
          model.phi(q, t, ph);
          model.output_values(q, hq);
          model.dPhiT_lambda_dq(q, t, lam, K1);
          model.dHu_dq(q, u, K2);
          F.resize(n + m + l);
          F.head(n) = Ma + Pq.transpose() * lam - model.gravity_force() - H * u;
          subtract_passive_forces(model, q, motion.v, F, K2);
          F.segment(n, m) = ph;
          F.tail(l) = hq - p;
          J = Eigen::MatrixXd::Zero(n + m + l, n + l + m);
          J.block(0, 0, n, n) = K1 - K2;
          J.block(0, n, n, l) = -H;
          J.block(0, n + l, n, m) = Pq.transpose();
          J.block(n, 0, m, n) = Pq;
          J.block(n + m, 0, l, n) = model.output_matrix();
        },
        "full");
  };
  return problem;
}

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
