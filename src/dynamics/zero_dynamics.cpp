// The internal dynamics of the servo outputs at a rest (dynamics/zero_dynamics.hpp).
#include "underact/dynamics/zero_dynamics.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "underact/core/error.hpp"
#include "underact/dynamics/analysis.hpp"

namespace underact {

const char* internal_dynamics_name(InternalDynamics kind) {
  switch (kind) {
    case InternalDynamics::Flat:
      return "flat";
    case InternalDynamics::MinimumPhase:
      return "minimum phase";
    case InternalDynamics::Marginal:
      return "marginal";
    case InternalDynamics::NonMinimumPhase:
      return "non-minimum phase";
  }
  return "?";
}

double ZeroDynamics::growth_rate() const {
  double g = eigenvalues.size() ? -INFINITY : 0.0;
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) g = std::max(g, eigenvalues[i].real());
  return g;
}

namespace {
// An orthonormal basis of the null space of A (its columns), by the SVD; `what` names A.
Eigen::MatrixXd null_space(const Eigen::MatrixXd& A, int expected, const char* what) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const double tol = 1e-10 * std::max(1.0, s.size() ? s[0] : 0.0);
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) rank += s[i] > tol;
  if (A.cols() - rank != expected)
    throw Error(std::string(what) + " has rank " + std::to_string(rank) + " on the constraints' " +
                    "tangent space, where the internal dynamics need " +
                    std::to_string(A.cols() - expected),
                "outputs");
  return svd.matrixV().rightCols(expected);
}
}  // namespace

ZeroDynamics zero_dynamics(const Model& model, const VecIn& q0, const VecIn& u0,
                           const VecIn& lambda0, double tolerance) {
  const int n = model.n(), l = model.l();
  if (model.output_count() != l)
    throw Error("the internal dynamics need as many servo outputs as inputs (" +
                    std::to_string(model.output_count()) + " for " + std::to_string(l) + ")",
                "outputs");
  const Linearisation L = linearise(model, q0, u0, lambda0);
  const int d = static_cast<int>(L.N.cols()), r = d - l;
  ZeroDynamics z;
  z.free_motions = std::max(0, r);
  if (r <= 0) return z;  // fully actuated on the tangent space: nothing left to move
  Eigen::MatrixXd H(n, l);
  model.input_matrix(q0, H);
  // the motions that keep the outputs (A_h N Z = 0) and the equations no input reaches
  const Eigen::MatrixXd Z = null_space(model.output_matrix() * L.N, r, "the outputs' matrix");
  const Eigen::MatrixXd W = null_space((L.N.transpose() * H).transpose(), r, "the inputs' matrix");
  const Eigen::MatrixXd A2 = W.transpose() * L.mass * Z, A1 = W.transpose() * L.damping * Z,
                        A0 = W.transpose() * L.stiffness * Z;
  // s^2 A2 + s A1 + A0: with A2 regular, the companion matrix; else the pencil's finite
  // eigenvalues (its infinite ones are the algebraic parts)
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2 * r, 2 * r),
                  E = Eigen::MatrixXd::Identity(2 * r, 2 * r);
  B.topRightCorner(r, r).setIdentity();
  B.bottomLeftCorner(r, r) = -A0;
  B.bottomRightCorner(r, r) = -A1;
  E.bottomRightCorner(r, r) = A2;
  const Eigen::JacobiSVD<Eigen::MatrixXd> a2(A2);
  z.motions = L.N * Z;
  const double scale = std::max({A2.norm(), A1.norm(), A0.norm(), 1e-300});
  const bool regular = a2.singularValues()[r - 1] > 1e-9 * scale;
  if (regular) {
    Eigen::MatrixXd C = B;
    C.bottomRows(r) = A2.partialPivLu().solve(B.bottomRows(r));
    Eigen::EigenSolver<Eigen::MatrixXd> es(C);
    if (es.info() != Eigen::Success)
      throw Error("the eigenvalue iteration on the internal dynamics did not converge at this rest",
                  "outputs");
    z.eigenvalues = es.eigenvalues();
    z.mode_states = es.eigenvectors();
    z.modes = z.motions.cast<std::complex<double>>() * z.mode_states.topRows(r);
    for (Eigen::Index k = 0; k < z.modes.cols(); ++k) {
      Eigen::Index at = 0;
      z.modes.col(k).cwiseAbs().maxCoeff(&at);
      if (std::abs(z.modes(at, k)) > 0) {
        const std::complex<double> c = z.modes(at, k);
        z.modes.col(k) /= c;
        z.mode_states.col(k) /= c;
      }
    }
  } else {
    Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> qz(B / scale, E, false);
    if (qz.info() != Eigen::Success)
      throw Error("the QZ iteration on the internal dynamics' pencil did not converge at this rest",
                  "outputs");
    std::vector<std::complex<double>> ev;
    // the infinite eigenvalues are the zeros of beta / alpha; a p-fold one (a Jordan block at
    // infinity) is computed as p values of beta / alpha of modulus about (c eps)^(1/p), so they
    // are told apart from large finite ones as zero eigenvalues are (round_off_zero_eigenvalues),
    // with c up to 1e8: measured 2e-7 (p = 2, the quadrotor) and 3.3e-3 (p = 4, the spatial
    // ACROBOTER's Section 6 outputs at their final rest), i.e. c = 2e2 and 5e5; a single finite
    // eigenvalue is taken as infinite only beyond 4.5e7 times the pencil's scale
    const Eigen::Index count = qz.betas().size();
    Eigen::VectorXcd mu(count);
    for (Eigen::Index i = 0; i < count; ++i)
      mu[i] = std::abs(qz.alphas()[i]) > 0 ? qz.betas()[i] / qz.alphas()[i]
                                           : std::complex<double>(1.0, 0.0);
    const std::vector<bool> infinite =
        round_off_zero_eigenvalues(mu, 1.0, 1e8 * std::numeric_limits<double>::epsilon());
    for (Eigen::Index i = 0; i < count; ++i)
      if (!infinite[size_t(i)]) ev.push_back(qz.alphas()[i] / qz.betas()[i] * scale);
    // B / scale with E unscaled: the eigenvalues of (B, E) are scale times those of (B/scale, E)
    z.eigenvalues = Eigen::Map<Eigen::VectorXcd>(ev.data(), static_cast<Eigen::Index>(ev.size()));
  }
  if (z.eigenvalues.size() == 0) return z;
  const double g = z.growth_rate();
  z.kind = g > tolerance     ? InternalDynamics::NonMinimumPhase
           : g >= -tolerance ? InternalDynamics::Marginal
                             : InternalDynamics::MinimumPhase;
  return z;
}

}  // namespace underact
