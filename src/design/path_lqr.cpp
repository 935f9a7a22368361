#include "underact/design/path_lqr.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "underact/core/error.hpp"

namespace underact {
namespace {

// T: the state of instant a's coordinates carried into instant b's, eta_b = N_b^T N_a eta_a for
// positions and velocities (the tangent spaces of neighbouring instants differ by O(dt)); the
// integrated output errors are the same coordinates at both.
Eigen::MatrixXd carried(const SampledLoop& a, const SampledLoop& b, int size) {
  const int d = a.d;
  const Eigen::MatrixXd R = b.N.transpose() * a.N;
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(size, size);
  T.topLeftCorner(d, d) = R;
  T.block(d, d, d, d) = R;
  return T;
}

}  // namespace

GainPath path_lqr(const PlantAlongPath& along, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                  double rho, PathLqrReport* report) {
  const int I = static_cast<int>(along.samples.size());
  if (I == 0)
    throw Error("the LQR along the path needs at least one instant of the task", "design");
  if (!(rho > 0.0)) throw Error("the spectral radius bound must be positive", "design");
  std::vector<LqrProblem> p;
  p.reserve(static_cast<size_t>(I));
  for (const SampledLoop& L : along.samples) p.push_back(lqr_problem(L, A_h, w));
  const SampledLoop& first = along.samples.front();
  const int n = first.n, l = first.l, no = static_cast<int>(A_h.rows());
  const int nx = static_cast<int>(p.front().A.rows());
  const double dt = first.dt;
  // the end: the stationary LQR of the last instant (the task's end rest, held after it)
  std::vector<Eigen::MatrixXd> F(static_cast<size_t>(I));
  Eigen::MatrixXd P;
  {
    const LqrProblem& e = p.back();
    F.back() = lqr_feedback(e.A, e.B, e.Q, e.R, rho);
    if (!solve_dare(e.A / rho, e.B / rho, e.Q, e.R, P))
      throw Error("the Riccati equation at the task's end has no stabilising solution", "design");
  }
  long riccati_steps = 0;
  Eigen::MatrixXd As, Bs, BtP, G;
  for (int i = I - 2; i >= 0; --i) {
    // P is in instant i+1's coordinates: carried back into instant i's
    const Eigen::MatrixXd T = carried(along.samples[static_cast<size_t>(i)],
                                      along.samples[static_cast<size_t>(i) + 1], nx);
    P = T.transpose() * P * T;
    As = p[static_cast<size_t>(i)].A / rho;
    Bs = p[static_cast<size_t>(i)].B / rho;
    const Eigen::MatrixXd& Q = p[static_cast<size_t>(i)].Q;
    const Eigen::MatrixXd& R = p[static_cast<size_t>(i)].R;
    for (long k = along.steps[static_cast<size_t>(i) + 1] - 1;
         k >= along.steps[static_cast<size_t>(i)]; --k) {
      BtP = Bs.transpose() * P;
      G = (R + BtP * Bs).ldlt().solve(BtP * As);  // F_k
      P = Q + As.transpose() * P * (As - Bs * G);
      P = 0.5 * (P + P.transpose()).eval();
      ++riccati_steps;
    }
    if (!P.allFinite() || !G.allFinite())
      throw Error("the Riccati recursion along the path left finite numbers at t = " +
                      number_text(along.t0 + along.steps[static_cast<size_t>(i)] * dt) + " s",
                  "design");
    F[static_cast<size_t>(i)] = G;
  }
  GainPath path;
  path.times.resize(I);
  path.A.resize(l, static_cast<Eigen::Index>(n) * I);
  path.B.resize(l, static_cast<Eigen::Index>(n) * I);
  if (w.integral_time > 0.0) path.K_I.resize(l, static_cast<Eigen::Index>(no) * I);
  Eigen::MatrixXd A, B, K_I;
  PathLqrReport r;
  r.instants = I;
  r.steps = riccati_steps;
  Eigen::MatrixXd last_A, last_B;
  for (int i = 0; i < I; ++i) {
    const size_t u = static_cast<size_t>(i);
    feedback_structure(along.samples[u], p[u], F[u], A, B, K_I);
    path.times[i] = along.t0 + along.steps[u] * dt;
    path.A.middleCols(static_cast<Eigen::Index>(i) * n, n) = A;
    path.B.middleCols(static_cast<Eigen::Index>(i) * n, n) = B;
    if (path.K_I.size()) path.K_I.middleCols(static_cast<Eigen::Index>(i) * no, no) = K_I;
    if (i > 0) {
      const double change =
          std::sqrt((A - last_A).squaredNorm() + (B - last_B).squaredNorm()) /
          std::max(std::sqrt(std::max(A.squaredNorm() + B.squaredNorm(),
                                      last_A.squaredNorm() + last_B.squaredNorm())),
                   1e-300);
      if (change > r.largest_relative_change) {
        r.largest_relative_change = change;
        r.largest_change_t = path.times[i];
      }
    }
    last_A = A;
    last_B = B;
  }
  if (report) *report = r;
  return path;
}

Gains gains_along(const GainPath& path, int n) {
  Gains g;
  g.K_P = g.K_D = Eigen::MatrixXd::Zero(n, n);
  g.A = path.A.leftCols(n);
  g.B = path.B.leftCols(n);
  if (path.K_I.size()) g.K_I = path.K_I.leftCols(path.K_I.cols() / path.samples());
  g.path = path;
  return g;
}

}  // namespace underact
