#include "underact/model/derivative_check.hpp"

#include <algorithm>

namespace underact {
namespace {

// out.col(j) = (f(q + h e_j) - f(q - h e_j)) / 2h, with f(q, result) writing out.rows() values.
template <class F>
void central_columns(const VecIn& q, double h, Eigen::MatrixXd& out, F f) {
  Eigen::VectorXd qp = q, qm = q, fp(out.rows()), fm(out.rows());
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    qp[j] += h;
    qm[j] -= h;
    f(qp, fp);
    f(qm, fm);
    out.col(j) = (fp - fm) / (2 * h);
    qp[j] = qm[j] = q[j];
  }
}

}  // namespace

double DerivativeErrors::worst_relative() const {
  auto rel = [](double e, double s) { return e / std::max(1.0, s); };
  return std::max({rel(phi_q, phi_q_scale), rel(phi_t, phi_t_scale), rel(gamma, gamma_scale),
                   rel(dPhiT_lambda, dPhiT_lambda_scale), rel(dHu, dHu_scale),
                   rel(dQe_dq, dQe_dq_scale), rel(dQe_dv, dQe_dv_scale)});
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
  central_columns(q, h, Jfd,
                  [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) { model.phi(x, t, f); });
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
    central_columns(q, h, Kfd, [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
      model.constraint_jacobian(x, t, Jp);
      f = Jp.transpose() * lambda;
    });
    r.dPhiT_lambda = (K - Kfd).cwiseAbs().maxCoeff();
    r.dPhiT_lambda_scale = K.cwiseAbs().maxCoeff();
  }
  if (l > 0) {
    model.dHu_dq(q, u, K);
    central_columns(q, h, Kfd, [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
      model.input_matrix(x, Hp);
      f = Hp * u;
    });
    r.dHu = (K - Kfd).cwiseAbs().maxCoeff();
    r.dHu_scale = K.cwiseAbs().maxCoeff();
  }
  if (model.has_passive_forces()) {
    Eigen::MatrixXd Kv(n, n), Kvfd(n, n);
    model.passive_force_derivatives(q, v, K, Kv);
    central_columns(q, h, Kfd, [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
      model.passive_forces(x, v, f);
    });
    central_columns(v, h, Kvfd, [&](const Eigen::VectorXd& x, Eigen::VectorXd& f) {
      model.passive_forces(q, x, f);
    });
    r.dQe_dq = (K - Kfd).cwiseAbs().maxCoeff();
    r.dQe_dq_scale = K.cwiseAbs().maxCoeff();
    r.dQe_dv = (Kv - Kvfd).cwiseAbs().maxCoeff();
    r.dQe_dv_scale = Kv.cwiseAbs().maxCoeff();
  }
  return r;
}

}  // namespace underact
