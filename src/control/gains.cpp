// The gains of the control law from their structure A, B: fixed at one configuration or
// scheduled with the desired one.
#include "underact/control/gains.hpp"

#include <string>

#include "underact/core/error.hpp"

namespace underact {

Gains zero_gains(const Model& model) {
  const int n = model.n();
  return {Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n), {}, {}};
}

Gains gains_of_structure(const Model& model, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         GainSchedule schedule, const VecIn& q0) {
  const int n = model.n(), l = model.l();
  if (A.rows() != l || A.cols() != n || B.rows() != l || B.cols() != n)
    throw Error("the gains' structure A, B must be l x n = " + std::to_string(l) + " x " +
                    std::to_string(n),
                "gains");
  Gains g = zero_gains(model);
  if (schedule == GainSchedule::Desired) {
    g.A = A;
    g.B = B;
    return g;
  }
  Eigen::MatrixXd H0(n, l);
  model.input_matrix(q0, H0);
  g.K_P = H0 * A;
  g.K_D = H0 * B;
  return g;
}

void ktilde_structure(const Model& model, const Eigen::VectorXd& P, const Eigen::VectorXd& D,
                      const Eigen::MatrixXd& Kt, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  const int n = model.n(), l = model.l();
  if (Kt.rows() != l || Kt.cols() != n)
    throw Error("Ktilde must be l x n = " + std::to_string(l) + " x " + std::to_string(n),
                "K_tilde");
  auto diag = [&](const Eigen::VectorXd& v, const char* f) {
    if (v.size() == 1) return Eigen::VectorXd(Eigen::VectorXd::Constant(l, v[0]));
    if (v.size() != l) throw Error("needs 1 or l = " + std::to_string(l) + " entries", f);
    return v;
  };
  A = diag(P, "P").asDiagonal() * Kt;
  B = diag(D, "D").asDiagonal() * Kt;
}

Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Kt) {
  Eigen::MatrixXd A, B;
  ktilde_structure(model, P, D, Kt, A, B);  // validates
  const int n = model.n(), l = model.l();
  Eigen::MatrixXd H0(n, l);
  model.input_matrix(q0, H0);
  const Eigen::VectorXd p = P.size() == 1 ? Eigen::VectorXd::Constant(l, P[0]) : P;
  const Eigen::VectorXd d = D.size() == 1 ? Eigen::VectorXd::Constant(l, D[0]) : D;
  Gains g = zero_gains(model);
  g.K_P = H0 * p.asDiagonal() * Kt;  // (H0 diag(P)) Ktilde, as the paper writes it
  g.K_D = H0 * d.asDiagonal() * Kt;
  return g;
}

}  // namespace underact
