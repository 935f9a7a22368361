#include "underact/dynamics/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact {

void SimulatorSettings::validate() const {
  if (substeps < 1 || substeps > limits::kMaxSubsteps)
    throw Error("must be in [1, " + std::to_string(limits::kMaxSubsteps) + "] (got " +
                    std::to_string(substeps) + "); for finer steps use integrator: dopri45",
                "substeps");
  // below round-off the error estimate cannot be met and the step shrinks without end
  if (!(rtol >= limits::kMinRelativeTolerance) || !std::isfinite(rtol))
    throw Error("must be finite and >= " + number_text(limits::kMinRelativeTolerance) +
                    ", near the round-off of the solution (got " + number_text(rtol) + ")",
                "rtol");
  if (!(atol >= limits::kMinAbsoluteTolerance) || !std::isfinite(atol))
    throw Error("must be finite and >= " + number_text(limits::kMinAbsoluteTolerance) +
                    " (m, m/s), near the round-off of the solution (got " + number_text(atol) + ")",
                "atol");
  if (!(min_step > 0.0) || !std::isfinite(min_step))
    throw Error("must be positive and finite", "min_step");
  if (max_steps < 1) throw Error("must be >= 1", "max_steps");
  if (!(alpha >= 0.0) || !std::isfinite(alpha))
    throw Error("Baumgarte gains must be finite and >= 0", "alpha");
  if (!(beta >= 0.0) || !std::isfinite(beta))
    throw Error("Baumgarte gains must be finite and >= 0", "beta");
}

double project_onto_constraints(const Model& model, double t, Eigen::VectorXd& q,
                                Eigen::VectorXd& v, double tolerance, int max_iterations) {
  const int n = model.n(), m = model.m();
  if (m == 0) return 0.0;
  Eigen::VectorXd phi(m), phit(m);
  Eigen::MatrixXd J(m, n);
  double err = 0.0;
  int it = 0;
  for (;; ++it) {
    model.phi(q, t, phi);
    err = phi.cwiseAbs().maxCoeff();
    if (!std::isfinite(err))
      throw Error("non-finite constraint residual while projecting", "initial");
    if (err <= tolerance) break;
    if (it >= max_iterations)
      throw Error("could not project the initial positions onto the constraints (|phi| = " +
                      std::to_string(err) + " after " + std::to_string(it) + " iterations)",
                  "initial");
    model.constraint_jacobian(q, t, J);
    const Eigen::MatrixXd JJt = J * J.transpose();
    Eigen::FullPivLU<Eigen::MatrixXd> lu(JJt);
    if (lu.rank() < m) throw Error("dependent constraints while projecting", "initial");
    q -= J.transpose() * lu.solve(phi);
    // Stop iterating once round-off dominates: no further progress possible.
    if (it > 5 && err < 1e3 * tolerance) {
      model.phi(q, t, phi);
      err = phi.cwiseAbs().maxCoeff();
      break;
    }
  }
  model.constraint_jacobian(q, t, J);
  model.phi_t(q, t, phit);
  const Eigen::MatrixXd JJt = J * J.transpose();
  v -= J.transpose() * JJt.fullPivLu().solve(J * v + phit);
  return err;
}

Simulator::Simulator(const Model& model, const SimulatorSettings& settings)
    : model_(model), settings_(settings), n_(model.n()), m_(model.m()) {
  settings_.validate();
  q_ = model.initial_positions();
  v_ = model.initial_velocities();
  lambda_ = Eigen::VectorXd::Zero(m_);
  qdd_ = Eigen::VectorXd::Zero(n_);
  kkt_ = Eigen::MatrixXd::Zero(n_ + m_, n_ + m_);
  Phi_q_ = Eigen::MatrixXd::Zero(m_, n_);
  rhs_ = Eigen::VectorXd::Zero(n_ + m_);
  sol_ = rhs_;
  phi_ = phit_ = gam_ = Eigen::VectorXd::Zero(m_);
  Hu_ = Eigen::VectorXd::Zero(n_);
  passive_ = model.has_passive_forces();
  lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(n_ + m_);
  y_ = y_new_ = y_tmp_ = err_ = Eigen::VectorXd::Zero(2 * n_);
  for (auto& k : k_) k = Eigen::VectorXd::Zero(2 * n_);
  // M constant and positive definite (every coordinate carries mass): its inverse once, well
  // conditioned enough that M^-1 f loses no more than the KKT solve would (a massless point
  // leaves M singular, and the KKT system with the constraint rows is solved instead)
  const Eigen::MatrixXd& M = model.mass_matrix();
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() == Eigen::Success) {
    const Eigen::VectorXd d = Eigen::MatrixXd(llt.matrixL()).diagonal();
    if (d.minCoeff() > 1e-6 * d.maxCoeff()) {  // condition of M below 1e12
      schur_ = true;
      Minv_ = llt.solve(Eigen::MatrixXd::Identity(n_, n_));
      // its nonzeros: M is block diagonal by body, and so is its inverse, exactly (the
      // factorisation and the substitutions of a zero block give zeros)
      for (int j = 0; j < n_; ++j)
        for (int i = 0; i < n_; ++i)
          if (Minv_(i, j) != 0.0) minv_nz_.push_back({i, j, Minv_(i, j)});
      W_ = Eigen::MatrixXd::Zero(n_, m_);
      S_ = Eigen::MatrixXd::Zero(m_, m_);
      a0_ = Eigen::VectorXd::Zero(n_);
      r_ = Eigen::VectorXd::Zero(m_);
    }
  }
}

void Simulator::reset(const VecIn& q, const VecIn& v, double t, bool project) {
  if (q.size() != n_ || v.size() != n_)
    throw Error("state has the wrong size (expected n = " + std::to_string(n_) + ")", "initial");
  if (!q.allFinite() || !v.allFinite() || !(q.cwiseAbs().maxCoeff() <= limits::kMaxPosition) ||
      !(v.cwiseAbs().maxCoeff() <= limits::kMaxPosition))
    throw Error("the state must be finite and within 1e6 m, 1e6 m/s", "initial");
  if (!(std::abs(t) <= limits::kMaxNumber)) throw Error("must be finite, |t| <= 1e12 s", "t");
  Eigen::VectorXd qq = q, vv = v;
  if (project) project_onto_constraints(model_, t, qq, vv);
  q_ = qq;
  v_ = vv;
  t_ = t;
  h_ = 0.0;
  refresh_lambda(Eigen::VectorXd::Zero(model_.l()));
}

bool Simulator::accelerations(double t, const VecIn& q, const VecIn& v, const VecIn& u, VecOut qdd,
                              VecOut lambda) {
  if (schur_) return accelerations_schur(t, q, v, u, qdd, lambda);
  kkt_.topLeftCorner(n_, n_) = model_.mass_matrix();
  model_.input_forces(q, u, Hu_);                      // H(q) u without forming H
  if (passive_) model_.add_passive_forces(q, v, Hu_);  // Q_e(q, q')
  rhs_.head(n_) = model_.gravity_force() + Hu_;
  if (m_ > 0) {
    model_.constraint_jacobian(q, t, Phi_q_);
    model_.phi(q, t, phi_);
    model_.phi_t(q, t, phit_);
    model_.gamma(q, v, t, gam_);
    kkt_.topRightCorner(n_, m_) = Phi_q_.transpose();
    kkt_.bottomLeftCorner(m_, n_) = Phi_q_;
    const double a = settings_.alpha, b = settings_.beta;
    gam_ += 2.0 * a * phit_ + b * b * phi_;
    rhs_.tail(m_) = -gam_;
    rhs_.tail(m_).noalias() -= (2.0 * a) * Phi_q_ * v;
  }
  lu_.compute(kkt_);
  sol_.noalias() = lu_.solve(rhs_);
  if (!sol_.allFinite()) return false;
  qdd = sol_.head(n_);
  lambda = sol_.tail(m_);
  return true;
}

bool Simulator::accelerations_schur(double t, const VecIn& q, const VecIn& v, const VecIn& u,
                                    VecOut qdd, VecOut lambda) {
  // M a + Phi_q^T lambda = f, Phi_q a = -g with g = gamma + 2 alpha (phi_t + Phi_q v)
  // + beta^2 phi (51): a = a0 - W lambda with a0 = M^-1 f, W = M^-1 Phi_q^T, and
  // S lambda = Phi_q a0 + g with S = Phi_q W (docs/performance.md, "The plant")
  // the sizes are a few dozen: M^-1 over its nonzeros, coefficient-wise products (lazyProduct)
  model_.input_forces(q, u, Hu_);
  if (passive_) model_.add_passive_forces(q, v, Hu_);  // Q_e(q, q')
  Hu_ += model_.gravity_force();
  a0_.setZero();
  for (const Nonzero& e : minv_nz_) a0_[e.row] += e.value * Hu_[e.col];
  if (m_ > 0) {
    model_.constraint_jacobian(q, t, Phi_q_);
    model_.phi(q, t, phi_);
    model_.phi_t(q, t, phit_);
    model_.gamma(q, v, t, gam_);
    const double a = settings_.alpha, b = settings_.beta;
    gam_ += 2.0 * a * phit_ + b * b * phi_;
    gam_.noalias() += (2.0 * a) * Phi_q_.lazyProduct(v);
    W_.setZero();
    for (int c = 0; c < m_; ++c)
      for (const Nonzero& e : minv_nz_) W_(e.row, c) += e.value * Phi_q_(c, e.col);
    S_.noalias() = Phi_q_.lazyProduct(W_);
    r_ = gam_;
    r_.noalias() += Phi_q_.lazyProduct(a0_);
    if (m_ == 1) {  // one constraint: S is a number
      if (!(S_(0, 0) > 0.0)) return false;
      r_[0] /= S_(0, 0);
    } else {  // Cholesky in place on S's own storage: no allocation, no factor kept
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S_);
      if (llt.info() != Eigen::Success) return false;
      llt.solveInPlace(r_);
    }
    a0_.noalias() -= W_.lazyProduct(r_);
  }
  if (!a0_.allFinite() || !r_.allFinite()) return false;
  qdd = a0_;
  lambda = r_;
  return true;
}

bool Simulator::rhs(double t, const Eigen::VectorXd& y, const VecIn& u, Eigen::VectorXd& dy) {
  dy.head(n_) = y.tail(n_);
  return accelerations(t, y.head(n_), y.tail(n_), u, dy.tail(n_), lambda_);
}

void Simulator::refresh_lambda(const VecIn& u) {
  if (!accelerations(t_, q_, v_, u, qdd_, lambda_)) {
    qdd_.setConstant(std::nan(""));
    lambda_.setConstant(std::nan(""));
  }
}

Status Simulator::advance(const VecIn& u, double dt) {
  return integrate(u, dt, t_ + dt);
}

Status Simulator::advance_to(const VecIn& u, double t_next) {
  return integrate(u, t_next - t_, t_next);
}

Status Simulator::integrate(const VecIn& u, double dt, double t_next) {
  report_ = SimulatorReport{};
  if (u.size() != model_.l()) {
    report_.status = Status::InvalidArgument;
    return report_.status;
  }
  if (!(dt > 0.0) || !std::isfinite(dt) || !u.allFinite()) {
    report_.status = Status::NonFinite;
    return report_.status;
  }
  if (const int k = model_.slack_input(u); k >= 0) {
    report_.status = Status::SlackCable;
    report_.slack_input = k;
    return report_.status;
  }
  const Status s =
      settings_.integrator == Integrator::RK4 ? rk4(u, dt, t_next) : dopri(u, dt, t_next);
  report_.status = s;
  if (s == Status::Ok) refresh_lambda(u);
  if (s == Status::Ok && !(q_.allFinite() && v_.allFinite() && lambda_.allFinite()))
    report_.status = Status::NonFinite;
  else if (s == Status::Ok && (q_.cwiseAbs().maxCoeff() > limits::kMaxPosition ||
                               v_.cwiseAbs().maxCoeff() > limits::kMaxPosition))
    report_.status = Status::Diverged;  // beyond the range any model of the tool has
  return report_.status;
}

Status Simulator::rk4(const VecIn& u, double dt, double t_end) {
  const int ns = settings_.substeps;
  const double h = dt / ns;
  y_.head(n_) = q_;
  y_.tail(n_) = v_;
  const double t0 = t_;
  for (int s = 0; s < ns; ++s) {
    const double t = t0 + s * h;
    if (!rhs(t, y_, u, k_[0])) return Status::SingularJacobian;
    y_tmp_ = y_ + 0.5 * h * k_[0];
    if (!rhs(t + 0.5 * h, y_tmp_, u, k_[1])) return Status::SingularJacobian;
    y_tmp_ = y_ + 0.5 * h * k_[1];
    if (!rhs(t + 0.5 * h, y_tmp_, u, k_[2])) return Status::SingularJacobian;
    y_tmp_ = y_ + h * k_[2];
    if (!rhs(t + h, y_tmp_, u, k_[3])) return Status::SingularJacobian;
    y_ += (h / 6.0) * (k_[0] + 2.0 * k_[1] + 2.0 * k_[2] + k_[3]);
    if (!y_.allFinite()) return Status::NonFinite;
  }
  q_ = y_.head(n_);
  v_ = y_.tail(n_);
  t_ = t_end;
  report_.steps = ns;
  report_.step = h;
  return Status::Ok;
}

// Dormand & Prince (1980) RK5(4)7M coefficients, with the 5th-order solution propagated.
Status Simulator::dopri(const VecIn& u, double dt, double t_end) {
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;

  y_.head(n_) = q_;
  y_.tail(n_) = v_;
  double t = t_;
  double h = h_ > 0.0 ? std::min(h_, dt) : std::min(dt, 1e-3);
  if (!rhs(t, y_, u, k_[0])) return Status::SingularJacobian;
  int steps = 0, rejected = 0;
  const auto too_small = [&] {  // the steps taken, reported
    report_.steps = steps;
    report_.rejected = rejected;
    return Status::StepSizeTooSmall;
  };
  while (t < t_end) {
    // the budget spent: stiff, or asked for tolerances it cannot meet
    if (steps + rejected >= settings_.max_steps) return too_small();
    bool last = false;
    if (t + h >= t_end - 1e-14 * std::max(1.0, std::abs(t_end))) {
      h = t_end - t;
      last = true;
    }
    y_tmp_ = y_ + h * a21 * k_[0];
    if (!rhs(t + c2 * h, y_tmp_, u, k_[1])) return Status::SingularJacobian;
    y_tmp_ = y_ + h * (a31 * k_[0] + a32 * k_[1]);
    if (!rhs(t + c3 * h, y_tmp_, u, k_[2])) return Status::SingularJacobian;
    y_tmp_ = y_ + h * (a41 * k_[0] + a42 * k_[1] + a43 * k_[2]);
    if (!rhs(t + c4 * h, y_tmp_, u, k_[3])) return Status::SingularJacobian;
    y_tmp_ = y_ + h * (a51 * k_[0] + a52 * k_[1] + a53 * k_[2] + a54 * k_[3]);
    if (!rhs(t + c5 * h, y_tmp_, u, k_[4])) return Status::SingularJacobian;
    y_tmp_ = y_ + h * (a61 * k_[0] + a62 * k_[1] + a63 * k_[2] + a64 * k_[3] + a65 * k_[4]);
    if (!rhs(t + h, y_tmp_, u, k_[5])) return Status::SingularJacobian;
    y_new_ = y_ + h * (b1 * k_[0] + b3 * k_[2] + b4 * k_[3] + b5 * k_[4] + b6 * k_[5]);
    if (!rhs(t + h, y_new_, u, k_[6])) return Status::SingularJacobian;
    err_ = h * (e1 * k_[0] + e3 * k_[2] + e4 * k_[3] + e5 * k_[4] + e6 * k_[5] + e7 * k_[6]);
    double sum = 0.0;
    for (int i = 0; i < 2 * n_; ++i) {
      const double sc =
          settings_.atol + settings_.rtol * std::max(std::abs(y_[i]), std::abs(y_new_[i]));
      const double r = err_[i] / sc;
      sum += r * r;
    }
    const double en = std::sqrt(sum / (2 * n_));
    if (!std::isfinite(en)) return Status::NonFinite;
    const double factor = std::clamp(0.9 * std::pow(std::max(en, 1e-10), -0.2), 0.2, 5.0);
    if (en <= 1.0) {
      t = last ? t_end : t + h;
      y_.swap(y_new_);
      k_[0].swap(k_[6]);  // first-same-as-last
      ++steps;
      report_.step = h;
      if (!last)
        h_ = h * factor;
      else if (h_ <= 0.0)
        h_ = h;
      h = h_ > 0.0 ? h_ : h * factor;
    } else {
      ++rejected;
      h *= std::max(factor, 0.2);
      if (h < settings_.min_step) return too_small();
    }
  }
  q_ = y_.head(n_);
  v_ = y_.tail(n_);
  t_ = t_end;
  report_.steps = steps;
  report_.rejected = rejected;
  return Status::Ok;
}

}  // namespace underact
