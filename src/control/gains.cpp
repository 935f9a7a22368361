// The gains of the control law from their structure A, B: fixed at one configuration or
// scheduled with the desired one.
#include "underact/control/gains.hpp"

#include <algorithm>
#include <cmath>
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

std::pair<int, double> GainPath::locate(double t) const {
  const int K = samples();
  if (K < 2 || !(t > times[0])) return {0, 0.0};
  if (!(t < times[K - 1])) return {K - 1, 0.0};
  // nearly uniform instants: a guess from the mean spacing, then the neighbours
  const double spacing = (times[K - 1] - times[0]) / (K - 1);
  int j = std::clamp(static_cast<int>((t - times[0]) / spacing), 0, K - 2);
  while (j > 0 && times[j] > t) --j;
  while (j < K - 2 && times[j + 1] <= t) ++j;
  return {j, (t - times[j]) / (times[j + 1] - times[j])};
}

namespace {
// the block of sample j of a path matrix whose samples are `width` columns wide
auto sample_block(const Eigen::MatrixXd& M, int j, Eigen::Index width) {
  return M.middleCols(j * width, width);
}
}  // namespace

void Gains::add_product(GainTerm term, double t, const Eigen::VectorXd& x, Eigen::VectorXd& out,
                        Eigen::VectorXd& tmp) const {
  const Eigen::MatrixXd& fixed = term == GainTerm::A ? A : term == GainTerm::B ? B : K_I;
  if (!along_path()) {
    tmp.noalias() = fixed.lazyProduct(x);
    out += tmp;
    return;
  }
  const Eigen::MatrixXd& M = term == GainTerm::A ? path.A : term == GainTerm::B ? path.B : path.K_I;
  const auto [j, a] = path.locate(t);
  tmp.noalias() = sample_block(M, j, x.size()).lazyProduct(x);
  out += (1.0 - a) * tmp;
  if (a > 0.0) {
    tmp.noalias() = sample_block(M, j + 1, x.size()).lazyProduct(x);
    out += a * tmp;
  }
}

void Gains::structure_at(double t, Eigen::MatrixXd& A_t, Eigen::MatrixXd& B_t,
                         Eigen::MatrixXd& K_I_t) const {
  if (!along_path()) {
    A_t = A;
    B_t = B;
    K_I_t = K_I;
    return;
  }
  const auto [j, a] = path.locate(t);
  auto at = [&, j = j, a = a](const Eigen::MatrixXd& M, Eigen::Index width, Eigen::MatrixXd& out) {
    if (M.size() == 0) {
      out.resize(0, 0);
      return;
    }
    out = (1.0 - a) * sample_block(M, j, width);
    if (a > 0.0) out += a * sample_block(M, j + 1, width);
  };
  at(path.A, A.cols(), A_t);
  at(path.B, B.cols(), B_t);
  at(path.K_I, K_I.cols(), K_I_t);
}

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
