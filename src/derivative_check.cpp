#include "underact/derivative_check.hpp"

#include <algorithm>

namespace underact {

double DerivativeErrors::worst_relative() const {
  auto rel = [](double e, double s) { return e / std::max(1.0, s); };
  return std::max({rel(phi_q, phi_q_scale), rel(phi_t, phi_t_scale), rel(gamma, gamma_scale),
                   rel(dPhiT_lambda, dPhiT_lambda_scale), rel(dHu, dHu_scale)});
}

DerivativeErrors check_derivatives(const Model& model, const VecIn& q, const VecIn& v,
                                   const VecIn& lambda, const VecIn& u, double t, double step) {
  const int n = model.n(), m = model.m(), l = model.l();
  const double h = step;
  DerivativeErrors r;
  r.step = h;
  Eigen::VectorXd qp(n), qm(n), fp(m), fm(m);
  Eigen::MatrixXd J(m, n), Jp(m, n), Jm(m, n), Hp(n, l), Hm(n, l);
  Eigen::MatrixXd K(n, n), Kfd(n, n);

  model.constraint_jacobian(q, t, J);
  Eigen::MatrixXd Jfd(m, n);
  for (int j = 0; j < n; ++j) {
    qp = q;
    qm = q;
    qp[j] += h;
    qm[j] -= h;
    model.phi(qp, t, fp);
    model.phi(qm, t, fm);
    Jfd.col(j) = (fp - fm) / (2 * h);
  }
  if (m > 0) {
    r.phi_q = (J - Jfd).cwiseAbs().maxCoeff();
    r.phi_q_scale = J.cwiseAbs().maxCoeff();

    Eigen::VectorXd pt(m), ptfd(m);
    model.phi_t(q, t, pt);
    model.phi(q, t + h, fp);
    model.phi(q, t - h, fm);
    ptfd = (fp - fm) / (2 * h);
    r.phi_t = (pt - ptfd).cwiseAbs().maxCoeff();
    r.phi_t_scale = pt.cwiseAbs().maxCoeff();

    Eigen::VectorXd g(m), gp(m), gm(m), tp(m), tm(m);
    model.gamma(q, v, t, g);
    qp = q + h * v;
    qm = q - h * v;
    model.constraint_jacobian(qp, t + h, Jp);
    model.constraint_jacobian(qm, t - h, Jm);
    model.phi_t(qp, t + h, tp);
    model.phi_t(qm, t - h, tm);
    gp = Jp * v + tp;
    gm = Jm * v + tm;
    r.gamma = (g - (gp - gm) / (2 * h)).cwiseAbs().maxCoeff();
    r.gamma_scale = g.cwiseAbs().maxCoeff();

    model.dPhiT_lambda_dq(q, t, lambda, K);
    for (int j = 0; j < n; ++j) {
      qp = q;
      qm = q;
      qp[j] += h;
      qm[j] -= h;
      model.constraint_jacobian(qp, t, Jp);
      model.constraint_jacobian(qm, t, Jm);
      Kfd.col(j) = (Jp.transpose() * lambda - Jm.transpose() * lambda) / (2 * h);
    }
    r.dPhiT_lambda = (K - Kfd).cwiseAbs().maxCoeff();
    r.dPhiT_lambda_scale = K.cwiseAbs().maxCoeff();
  }
  if (l > 0) {
    model.dHu_dq(q, u, K);
    for (int j = 0; j < n; ++j) {
      qp = q;
      qm = q;
      qp[j] += h;
      qm[j] -= h;
      model.input_matrix(qp, Hp);
      model.input_matrix(qm, Hm);
      Kfd.col(j) = (Hp * u - Hm * u) / (2 * h);
    }
    r.dHu = (K - Kfd).cwiseAbs().maxCoeff();
    r.dHu_scale = K.cwiseAbs().maxCoeff();
  }
  return r;
}

}  // namespace underact
