#include "underact/design/family_lqr.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "underact/control/sampled_loop.hpp"
#include "underact/core/error.hpp"
#include "underact/design/gain_design.hpp"

namespace underact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A member's loop in the form Phi = (Ahat + Bhat F Chat) / rho, its stage cost
// Qhat + Chat^T F^T R F Chat and initial covariance (docs/control.md)
struct MemberLoop {
  Eigen::MatrixXd Ahat, Bhat, Chat, Qhat, S;
};

MemberLoop member_loop(const LqrMember& m, const Eigen::MatrixXd& S0) {
  MemberLoop L;
  const Eigen::Index nx = m.A.rows(), l = m.B.cols();
  if (m.delay == 0) {
    L.Ahat = m.A;
    L.Bhat = -m.B;
    L.Chat = m.C;
    L.Qhat = m.Q;
    L.S = S0;
    return L;
  }
  // z = [x, du_prev]: x+ = A x + B du_prev, du_prev+ = -F C x
  L.Ahat = Eigen::MatrixXd::Zero(nx + l, nx + l);
  L.Ahat.topLeftCorner(nx, nx) = m.A;
  L.Ahat.topRightCorner(nx, l) = m.B;
  L.Bhat = Eigen::MatrixXd::Zero(nx + l, l);
  L.Bhat.bottomRows(l) = -Eigen::MatrixXd::Identity(l, l);
  L.Chat = Eigen::MatrixXd::Zero(m.C.rows(), nx + l);
  L.Chat.leftCols(nx) = m.C;
  L.Qhat = Eigen::MatrixXd::Zero(nx + l, nx + l);
  L.Qhat.topLeftCorner(nx, nx) = m.Q;
  L.S = Eigen::MatrixXd::Zero(nx + l, nx + l);
  L.S.topLeftCorner(nx, nx) = S0;
  return L;
}

void check_members(const std::vector<LqrMember>& members, const Eigen::MatrixXd& S0,
                   const Eigen::MatrixXd& F) {
  if (members.empty()) throw Error("the family has no plant", "design.robust");
  for (const LqrMember& m : members)
    if (m.A.rows() != S0.rows() || m.C.rows() != F.cols() || m.C.cols() != m.A.rows() ||
        m.B.cols() != F.rows() || m.R.rows() != F.rows() || (m.delay != 0 && m.delay != 1))
      throw Error("a plant of the family does not fit the design's feedback", "design.robust");
}

// The cost and, if asked, the gradient and the preconditioner's factors
// E = sum (R + Bhat^T P Bhat / rho^2), Y = sum Chat X Chat^T.
double evaluate(const std::vector<LqrMember>& members, const Eigen::MatrixXd& S0, double rho,
                const Eigen::MatrixXd& F, Eigen::MatrixXd* G, Eigen::MatrixXd* E,
                Eigen::MatrixXd* Y) {
  double J = 0.0;
  if (G) G->setZero(F.rows(), F.cols());
  if (E) E->setZero(F.rows(), F.rows());
  if (Y) Y->setZero(F.cols(), F.cols());
  for (const LqrMember& m : members) {
    const MemberLoop L = member_loop(m, S0);
    const Eigen::MatrixXd K = F * L.Chat;  // the member's feedback, du = -K z
    const Eigen::MatrixXd Phi = (L.Ahat + L.Bhat * K) / rho;
    const Eigen::MatrixXd stage = L.Qhat + K.transpose() * m.R * K;
    Eigen::MatrixXd P;
    if (!lyapunov_sum(Phi.transpose(), stage, P)) return kInf;
    J += (P * L.S).trace();
    if (!G && !E && !Y) continue;
    Eigen::MatrixXd X;
    if (!lyapunov_sum(Phi, L.S, X)) return kInf;
    const Eigen::MatrixXd CX = L.Chat * X;
    // dJ = 2 tr(Chat X Phi^T P Bhat dF) / rho + 2 tr(Chat X Chat^T F^T R dF)
    if (G)
      *G += 2.0 * (L.Bhat.transpose() * P * Phi * CX.transpose() / rho +
                   m.R * F * CX * L.Chat.transpose());
    if (E) *E += m.R + L.Bhat.transpose() * P * L.Bhat / (rho * rho);
    if (Y) *Y += CX * L.Chat.transpose();
  }
  return J;
}

double worst(const std::vector<double>& r) {
  return *std::max_element(r.begin(), r.end());
}

}  // namespace

LqrMember lqr_member(const SampledLoop& model_loop, const LqrProblem& model,
                     const SampledLoop& plant, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                     int delay, std::string label) {
  if (plant.d != model_loop.d || plant.l != model_loop.l)
    throw Error("a plant of the family has other dimensions than the model", "design.robust");
  const LqrProblem p = lqr_problem(plant, A_h, w);
  LqrMember m;
  m.A = p.A;
  m.B = p.B;
  m.Q = p.Q;
  m.R = p.R;
  m.delay = delay;
  m.label = std::move(label);
  // The controller's u = -A dq - B dq' + K_I iota_k (at rest) with A, B, K_I of F
  // (feedback_structure) read in the plant's coordinates dq = N_p eta_p:
  //   F_eta,p = F_eta T + h F_I (E T - E_p), F_zeta,p = F_zeta T, F_I,p = F_I, T = N^T N_p.
  const int d = model.d, no = model.outputs;
  const Eigen::MatrixXd T = model_loop.N.transpose() * plant.N;
  m.C = Eigen::MatrixXd::Zero(model.A.rows(), model.A.rows());
  m.C.topLeftCorner(d, d) = T;
  m.C.block(d, d, d, d) = T;
  if (model.integral) {
    m.C.block(2 * d, 0, no, d) = model_loop.dt * (model.E * T - p.E);
    m.C.bottomRightCorner(no, no).setIdentity();
  }
  return m;
}

double family_lqr_cost(const std::vector<LqrMember>& members, const Eigen::MatrixXd& S0, double rho,
                       const Eigen::MatrixXd& F, Eigen::MatrixXd* gradient) {
  check_members(members, S0, F);
  return evaluate(members, S0, rho, F, gradient, nullptr, nullptr);
}

std::vector<double> family_radii(const std::vector<LqrMember>& members, const Eigen::MatrixXd& F) {
  std::vector<double> r;
  for (const LqrMember& m : members) {
    const MemberLoop L = member_loop(m, Eigen::MatrixXd::Zero(m.A.rows(), m.A.rows()));
    const Eigen::MatrixXd Phi = L.Ahat + L.Bhat * (F * L.Chat);
    r.push_back(
        Eigen::EigenSolver<Eigen::MatrixXd>(Phi, false).eigenvalues().cwiseAbs().maxCoeff());
  }
  return r;
}

Eigen::MatrixXd family_initial_covariance(int d, int outputs, const LqrWeights& w, double dt) {
  const double T = std::max(w.rate_time, dt);
  Eigen::VectorXd s(2 * d + outputs);
  s << Eigen::VectorXd::Ones(d), Eigen::VectorXd::Constant(d, 1.0 / (T * T)),
      Eigen::VectorXd::Constant(outputs, w.integral_time * w.integral_time);
  return s.asDiagonal();
}

FamilyLqr family_lqr(const std::vector<LqrMember>& members, const Eigen::MatrixXd& S0, double rho,
                     const Eigen::MatrixXd& F0, int max_iterations, double tolerance,
                     const std::function<void(int, double, double)>& progress) {
  check_members(members, S0, F0);
  if (!(rho > 0.0)) throw Error("the spectral radius bound must be positive", "design");
  FamilyLqr out;
  out.F = F0;
  out.radii_start = family_radii(members, F0);
  out.cost_start = evaluate(members, S0, rho, F0, nullptr, nullptr, nullptr);
  int it_total = 0;
  const Eigen::Index rows = F0.rows(), cols = F0.cols(), P = rows * cols;
  // Hewer's step for one member, D = -(1/2) E^-1 G Y^-1, as a matrix on vec(G):
  // (1/2) Y^-1 (x) E^-1 (Y, E symmetric), the BFGS's first inverse Hessian
  auto hewer = [&](const Eigen::MatrixXd& E, const Eigen::MatrixXd& Y) {
    const Eigen::MatrixXd Ei = E.ldlt().solve(Eigen::MatrixXd::Identity(rows, rows)),
                          Yi = Y.ldlt().solve(Eigen::MatrixXd::Identity(cols, cols));
    Eigen::MatrixXd H(P, P);
    for (Eigen::Index a = 0; a < cols; ++a)
      for (Eigen::Index b = 0; b < cols; ++b)
        H.block(a * rows, b * rows, rows, rows) = 0.5 * Yi(a, b) * Ei;
    return H;
  };
  // Minimises the cost of the loops scaled by `bound` from out.F (finite there) by BFGS, to a
  // relative decrease below `tolerance` per step. A stage (inside: true) ends once every member
  // is inside rho, or when the worst member's radius has not fallen for 10 steps (out.F then
  // the feedback where it was least).
  // every stage and the last minimisation share max_iterations steps (a bound on the work a
  // scenario file can ask for at load)
  auto minimise = [&](double bound, double tol, bool inside) {
    const int iterations = max_iterations - it_total;
    Eigen::MatrixXd G, E, Y, Gn, En, Yn;
    double J = evaluate(members, S0, bound, out.F, &G, &E, &Y);
    Eigen::MatrixXd H = hewer(E, Y), best = out.F;
    double best_r = kInf;
    int since_best = 0;
    for (int it = 0; it < iterations && std::isfinite(J); ++it) {
      const Eigen::Map<const Eigen::VectorXd> g(G.data(), P);
      Eigen::VectorXd d = -H * g;
      if (!(d.dot(g) < 0.0)) {
        H = hewer(E, Y);
        d = -H * g;
      }
      const double slope = d.dot(g);
      const Eigen::Map<const Eigen::MatrixXd> D(d.data(), rows, cols);
      double eta = 1.0, Jn = kInf;
      Eigen::MatrixXd Fn;
      for (int ls = 0; ls < 40; ++ls, eta *= 0.5) {
        Fn = out.F + eta * D;
        Jn = evaluate(members, S0, bound, Fn, nullptr, nullptr, nullptr);
        if (Jn <= J + 1e-4 * eta * slope) break;
      }
      if (!(Jn < J)) break;
      evaluate(members, S0, bound, Fn, &Gn, &En, &Yn);
      const Eigen::VectorXd sv = eta * d, yv = Eigen::Map<const Eigen::VectorXd>(Gn.data(), P) - g;
      const double sy = sv.dot(yv);
      if (sy > 1e-12 * sv.norm() * yv.norm()) {
        const Eigen::VectorXd Hy = H * yv;
        H += ((sy + yv.dot(Hy)) / (sy * sy)) * (sv * sv.transpose()) -
             (Hy * sv.transpose() + sv * Hy.transpose()) / sy;
      }
      const double rel = (J - Jn) / J;
      out.F = Fn;
      J = Jn;
      G = Gn;
      E = En;
      Y = Yn;
      ++it_total;
      const double r = progress || inside ? worst(family_radii(members, out.F)) : 0.0;
      if (progress) progress(it_total, J, r);
      if (inside) {
        if (r < best_r) {
          best_r = r;
          best = out.F;
          since_best = 0;
        } else if (++since_best >= 10) {
          out.F = best;
          break;
        }
        if (r < rho) break;
      }
      if (rel < tol) break;
    }
  };
  // the stages: the bound just beyond the worst member, so that its cost's growth there pushes
  // that member in, until every member is inside rho
  double r = worst(out.radii_start);
  for (int stage = 0; stage < 20 && !(r < rho) && it_total < max_iterations; ++stage) {
    out.staged = true;
    minimise(r * (1.0 + 1e-4), 1e-12, true);
    const double rn = worst(family_radii(members, out.F));
    if (!(rn < r - 0.02 * (r - rho)) && !(rn < rho))  // a stage that gains little: stuck
      throw Error(
          "no feedback found that holds every plant of the family inside the spectral "
          "radius bound " +
              std::to_string(rho) + " (the worst at " + std::to_string(rn) +
              "): soften the weights, or widen the bound",
          "design.robust");
    r = rn;
  }
  if (!(r < rho))
    throw Error(
        "no feedback found that holds every plant of the family inside the spectral "
        "radius bound " +
            std::to_string(rho) + " (the worst at " + std::to_string(r) + ")",
        "design.robust");
  // then the cost within rho itself
  minimise(rho, tolerance, false);
  out.iterations = it_total;
  out.radii = family_radii(members, out.F);
  out.cost = evaluate(members, S0, rho, out.F, nullptr, nullptr, nullptr);
  return out;
}

void lqr_design(const SampledLoop& loop, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                double rho, const std::vector<LqrMember>& family, Eigen::MatrixXd& A,
                Eigen::MatrixXd& B, Eigen::MatrixXd& K_I, FamilyLqr* report) {
  if (family.empty()) {
    K_I.resize(0, 0);
    if (w.integral_time > 0.0)
      lqr_structure(loop, A_h, w, rho, A, B, K_I);
    else
      lqr_structure(loop, A_h, w, rho, A, B);
    return;
  }
  const LqrProblem p = lqr_problem(loop, A_h, w);
  const Eigen::MatrixXd F0 = lqr_feedback(p.A, p.B, p.Q, p.R, rho);
  const FamilyLqr f = family_lqr(
      family, family_initial_covariance(p.d, p.integral ? p.outputs : 0, w, loop.dt), rho, F0);
  feedback_structure(loop, p, f.F, A, B, K_I);
  if (report) *report = f;
}

}  // namespace underact
