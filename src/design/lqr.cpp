#include "underact/design/lqr.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "underact/control/sampled_loop.hpp"
#include "underact/core/error.hpp"

namespace underact {

bool solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                const Eigen::MatrixXd& R, Eigen::MatrixXd& P, int* iterations) {
  // SDA: A_0 = A, G_0 = B R^-1 B^T, H_0 = Q;
  //   W = I + G_k H_k,  A_k+1 = A_k W^-1 A_k,  G_k+1 = G_k + A_k W^-1 G_k A_k^T,
  //   H_k+1 = H_k + A_k^T H_k W^-1 A_k;   H_k -> P, A_k -> 0 (quadratically).
  const Eigen::Index n = A.rows();
  Eigen::MatrixXd Ak = A, G = B * R.ldlt().solve(B.transpose()), H = Q;
  G = 0.5 * (G + G.transpose());
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (int k = 0; k < 64; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + G * H);
    const Eigen::MatrixXd WA = W.solve(Ak), WG = W.solve(G);
    const Eigen::MatrixXd Hn = H + Ak.transpose() * H * WA;
    G = G + Ak * WG * Ak.transpose();
    G = 0.5 * (G + G.transpose());
    Ak = Ak * WA;
    const double change = (Hn - H).norm() / std::max(Hn.norm(), 1e-300);
    H = 0.5 * (Hn + Hn.transpose());
    if (!H.allFinite() || !Ak.allFinite()) return false;
    if (change < 1e-14 || Ak.norm() < 1e-14 * std::max(1.0, A.norm())) {
      P = H;
      if (iterations) *iterations = k + 1;
      return true;
    }
  }
  return false;
}

Eigen::MatrixXd lqr_feedback(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R, double rho) {
  if (!(rho > 0.0)) throw Error("the spectral radius bound must be positive", "design");
  const Eigen::MatrixXd As = A / rho, Bs = B / rho;
  Eigen::MatrixXd P;
  if (!solve_dare(As, Bs, Q, R, P))
    throw Error(
        "the Riccati equation of the LQR design has no stabilising solution: a mode the inputs "
        "cannot move stays outside the spectral radius bound " +
            std::to_string(rho),
        "design");
  const Eigen::MatrixXd F = (R + Bs.transpose() * P * Bs).ldlt().solve(Bs.transpose() * P * As);
  // the scaled loop must be stable (else the solution found is not the stabilising one)
  const double r =
      Eigen::EigenSolver<Eigen::MatrixXd>(As - Bs * F, false).eigenvalues().cwiseAbs().maxCoeff();
  if (!(r < 1.0))
    throw Error("the LQR design found no gain that keeps every mode inside the bound " +
                    std::to_string(rho) + " (scaled radius " + std::to_string(r) + ")",
                "design");
  return F;
}

namespace {

// the LQR's state weight on [eta, zeta] (docs/control.md, "LQR on the sampled plant")
Eigen::MatrixXd state_weight(const SampledLoop& loop, const Eigen::MatrixXd& E,
                             const LqrWeights& w) {
  const int d = loop.d;
  const double wmax = w.outputs.size() ? w.outputs.maxCoeff() : 1.0;
  const Eigen::MatrixXd Qo = E.transpose() * w.outputs.asDiagonal() * E +
                             (w.regularisation * wmax) * Eigen::MatrixXd::Identity(d, d);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(2 * d, 2 * d);
  Q.topLeftCorner(d, d) = Qo;
  Q.bottomRightCorner(d, d) = (w.rate_time * w.rate_time) * Qo;
  return Q;
}

void check_weights(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w) {
  if (w.outputs.size() != A_h.rows() || w.inputs.size() != loop.l)
    throw Error("one weight per servo output and per input", "design");
}

}  // namespace

LqrProblem lqr_problem(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w) {
  check_weights(loop, A_h, w);
  LqrProblem p;
  const int d = loop.d, no = static_cast<int>(A_h.rows()), l = loop.l;
  p.d = d;
  p.outputs = no;
  p.E = A_h * loop.N;  // output errors per tangent coordinate
  p.R = w.inputs.asDiagonal();
  p.integral = w.integral_time > 0.0;
  if (!p.integral) {
    p.A = loop.Px;
    p.B = loop.Pu;
    p.Q = state_weight(loop, p.E, w);
    return p;
  }
  if (!std::isfinite(w.integral_time))
    throw Error("must be positive for integral action", "design.lqr.integral_time");
  // x = [eta, zeta, iota]: iota+ = iota - h E eta (the controller's update at the step
  // that measures eta), the plant as before
  p.A = Eigen::MatrixXd::Zero(2 * d + no, 2 * d + no);
  p.A.topLeftCorner(2 * d, 2 * d) = loop.Px;
  p.A.block(2 * d, 0, no, d) = -loop.dt * p.E;
  p.A.bottomRightCorner(no, no).setIdentity();
  p.B = Eigen::MatrixXd::Zero(2 * d + no, l);
  p.B.topRows(2 * d) = loop.Pu;
  p.Q = Eigen::MatrixXd::Zero(2 * d + no, 2 * d + no);
  p.Q.topLeftCorner(2 * d, 2 * d) = state_weight(loop, p.E, w);
  p.Q.bottomRightCorner(no, no) =
      (w.outputs / (w.integral_time * w.integral_time)).asDiagonal().toDenseMatrix();
  return p;
}

void feedback_structure(const SampledLoop& loop, const LqrProblem& p, const Eigen::MatrixXd& F,
                        Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& K_I) {
  const int d = p.d;
  if (!p.integral) {
    A = F.leftCols(d) * loop.N.transpose();
    B = F.rightCols(d) * loop.N.transpose();
    K_I.resize(0, 0);
    return;
  }
  const Eigen::MatrixXd FI = F.rightCols(p.outputs);
  K_I = -FI;
  A = (F.leftCols(d) + loop.dt * FI * p.E) * loop.N.transpose();
  B = F.middleCols(d, d) * loop.N.transpose();
}

void lqr_structure(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                   double rho, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  LqrWeights plain = w;
  plain.integral_time = 0.0;
  const LqrProblem p = lqr_problem(loop, A_h, plain);
  Eigen::MatrixXd K_I;
  feedback_structure(loop, p, lqr_feedback(p.A, p.B, p.Q, p.R, rho), A, B, K_I);
}

void lqr_structure(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                   double rho, Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& K_I) {
  if (!(w.integral_time > 0.0) || !std::isfinite(w.integral_time))
    throw Error("must be positive for integral action", "design.lqr.integral_time");
  const LqrProblem p = lqr_problem(loop, A_h, w);
  feedback_structure(loop, p, lqr_feedback(p.A, p.B, p.Q, p.R, rho), A, B, K_I);
}

}  // namespace underact
