// The gains of the control law from their structure A, B: fixed at one configuration or
// scheduled with the desired one.
#include "underact/control/gains.hpp"

#include <string>

#include "underact/core/error.hpp"

namespace underact {

namespace {

// P or D per input: l entries, or one broadcast to all (underact::Error naming `field`).
Eigen::VectorXd per_input(const Eigen::VectorXd& v, int l, const char* field) {
  if (v.size() == 1) return Eigen::VectorXd::Constant(l, v[0]);
  if (v.size() != l) throw Error("needs 1 or l = " + std::to_string(l) + " entries", field);
  return v;
}

}  // namespace

Gains fixed_gains(const Eigen::MatrixXd& K_P, const Eigen::MatrixXd& K_D) {
  Gains g;
  g.K_P = K_P;
  g.K_D = K_D;
  return g;
}

Gains zero_gains(const Model& model) {
  const int n = model.n();
  return fixed_gains(Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n));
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
  A = per_input(P, l, "P").asDiagonal() * Kt;
  B = per_input(D, l, "D").asDiagonal() * Kt;
}

Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Kt) {
  Eigen::MatrixXd A, B;
  ktilde_structure(model, P, D, Kt, A, B);  // validates
  const int n = model.n(), l = model.l();
  Eigen::MatrixXd H0(n, l);
  model.input_matrix(q0, H0);
  Gains g = zero_gains(model);
  // (H0 diag(P)) Ktilde, as the paper writes it (not H0 A: the products round differently)
  g.K_P = H0 * per_input(P, l, "P").asDiagonal() * Kt;
  g.K_D = H0 * per_input(D, l, "D").asDiagonal() * Kt;
  return g;
}

}  // namespace underact
