#include "underact/gain_design.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "underact/error.hpp"

namespace underact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPositionError0 = 0.01;  // m: the initial plant errors of the LQ cost
constexpr double kVelocityError0 = 0.01;  // m/s

double spectral_radius(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

void GainDesignSettings::validate() const {
  if (!(spectral_radius > 0.0 && spectral_radius <= 1.0))
    throw Error("must be in (0, 1]", "design.spectral_radius");
  for (int i = 0; i < output_weights.size(); ++i)
    if (!(output_weights[i] >= 0.0) || !std::isfinite(output_weights[i]))
      throw Error("weights must be finite and not negative", "design.output_weights");
  for (int i = 0; i < input_weights.size(); ++i)
    if (!(input_weights[i] > 0.0) || !std::isfinite(input_weights[i]))
      throw Error("weights must be positive and finite", "design.input_weights");
  if (!(position_noise >= 0.0) || !(velocity_noise >= 0.0) || !std::isfinite(position_noise) ||
      !std::isfinite(velocity_noise))
    throw Error("a standard deviation must be finite and not negative", "design.noise");
  if (!(noise_weight >= 0.0) || !std::isfinite(noise_weight))
    throw Error("must be finite and not negative", "design.noise.weight");
  if (iterations < 1 || iterations > 10000)
    throw Error("must be in [1, 10000]", "design.iterations");
}

bool lyapunov_sum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, Eigen::MatrixXd& X) {
  // X = Q + A Q A^T + A^2 Q A^2T + ...: after k doublings the first 2^k terms.
  X = Q;
  Eigen::MatrixXd Ak = A;
  for (int k = 0; k < 64; ++k) {
    X += Ak * X * Ak.transpose();
    Ak = Ak * Ak;
    const double a = Ak.cwiseAbs().maxCoeff();
    if (!std::isfinite(a) || a > 1e100) return false;
    if (a < 1e-16) return X.allFinite();
  }
  return false;
}

GainDesigner::GainDesigner(const Model& model, ControllerFactory make_controller, Simulator& plant,
                           const Task& rest, const Task& task, const VecIn& q_h0,
                           const Gains& initial_gains, double dt, double t0, double t_end,
                           const VecIn& initial_offset, const GainDesignSettings& settings)
    : model_(model),
      make_(std::move(make_controller)),
      rest_(rest),
      task_(task),
      dt_(dt),
      t0_(t0),
      s_(settings) {
  s_.validate();
  const int n = model.n(), l = model.l(), m = model.m(), no = model.output_count();
  H0_.resize(n, l);
  model.input_matrix(q_h0, H0_);
  H0pinv_ = H0_.completeOrthogonalDecomposition().pseudoInverse();
  {
    auto c = make_(rest_, initial_gains);
    loop_ = linearise_sampled_loop(*c, plant, dt, t0);
  }
  ++evaluations_;
  E_ = Eigen::MatrixXd::Zero(no, 2 * loop_.d);
  E_.leftCols(loop_.d) = model.output_matrix() * loop_.N;
  Wy_ = s_.output_weights.size() ? s_.output_weights : Eigen::VectorXd::Constant(no, 1e6);
  Wu_ = s_.input_weights.size() ? s_.input_weights : Eigen::VectorXd::Ones(l);
  if (Wy_.size() != no) throw Error("needs one weight per servo output", "design.output_weights");
  if (Wu_.size() != l) throw Error("needs one weight per input", "design.input_weights");

  // The task's feedforward (no gain changes it: measured = desired makes the PD terms vanish),
  // and the plant linearised over each period from where the controller wants it.
  const int d = loop_.d;
  auto tangent = [&](const Eigen::VectorXd& q, double t) {
    if (m == 0) return Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n));
    Eigen::MatrixXd J(m, n);
    model.constraint_jacobian(q, t, J);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    return Eigen::MatrixXd(svd.matrixV().rightCols(n - m));
  };
  const Gains zero{Eigen::MatrixXd::Zero(n, n), Eigen::MatrixXd::Zero(n, n)};
  auto ff = make_(task_, zero);
  ff->initialise(t0);
  const long K = std::lround((t_end - t0) / dt);
  for (long k = 0; k < K; ++k) {
    TrajectoryStep st;
    st.t0 = ff->t();
    st.mem0 = ff->memory();
    const Eigen::VectorXd q = ff->q_desired(), v = ff->v_desired();
    if (ff->step(q, v) != Status::Ok) break;  // the design covers the task where it is feasible
    st.z1 = ff->z();
    st.q1 = ff->q_desired();
    st.v1 = ff->v_desired();
    st.N1 = tangent(st.q1, ff->t());
    traj_.push_back(std::move(st));
  }
  const double eps = 1e-6;
  for (size_t k = 0; k + 1 < traj_.size(); ++k) {
    TrajectoryStep& st = traj_[k];
    const Eigen::MatrixXd& Nn = traj_[k + 1].N1;
    const double t = st.t0 + dt;
    Eigen::VectorXd u(l);
    u = st.z1.segment(ff->input_offset(), l);
    auto run = [&](const Eigen::VectorXd& dx, const Eigen::VectorXd& du) {
      plant.reset(st.q1 + st.N1 * dx.head(d), st.v1 + st.N1 * dx.tail(d), t, true);
      if (plant.advance(u + du, dt) != Status::Ok)
        throw Error("the plant's integration failed while linearising along the task", "plant");
      Eigen::VectorXd out(2 * d);
      out << Nn.transpose() * plant.q(), Nn.transpose() * plant.v();
      return out;
    };
    st.Px.resize(2 * d, 2 * d);
    st.Pu.resize(2 * d, l);
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(2 * d), du = Eigen::VectorXd::Zero(l);
    for (int j = 0; j < 2 * d; ++j) {
      dx[j] = eps;
      const Eigen::VectorXd fp = run(dx, du);
      dx[j] = -eps;
      st.Px.col(j) = (fp - run(dx, du)) / (2 * eps);
      dx[j] = 0.0;
    }
    for (int j = 0; j < l; ++j) {
      du[j] = eps;
      const Eigen::VectorXd fp = run(dx, du);
      du[j] = -eps;
      st.Pu.col(j) = (fp - run(dx, du)) / (2 * eps);
      du[j] = 0.0;
    }
  }
  if (!traj_.empty()) traj_.pop_back();  // the last period has no next basis
  x0_ = Eigen::VectorXd::Zero(2 * d);
  if (!traj_.empty()) x0_.head(d) = traj_.front().N1.transpose() * initial_offset;
}

double GainDesigner::trajectory_cost(const Gains& g, Eigen::VectorXd* peak_std) const {
  if (traj_.empty()) return 0.0;
  auto c = make_(task_, g);
  const int d = loop_.d, l = model_.l(), n = model_.n();
  const int M = static_cast<int>(traj_.front().mem0.size()), D = 2 * d + M;
  Eigen::VectorXd nd(2 * n);
  nd << Eigen::VectorXd::Constant(n, s_.position_noise * s_.position_noise),
      Eigen::VectorXd::Constant(n, s_.velocity_noise * s_.velocity_noise);
  // the deterministic response to the initial offset, and the noise's covariance
  Eigen::VectorXd x = Eigen::VectorXd::Zero(D);
  x.head(2 * d) = x0_;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(D, D), Cq, Cv, Cm, C(l + M, D), Cn(l + M, 2 * n);
  Eigen::MatrixXd Phi(D, D), G(D, 2 * n);
  double cost = 0.0;
  if (peak_std) *peak_std = Eigen::VectorXd::Zero(l);
  for (const TrajectoryStep& st : traj_) {
    c->set_memory(st.t0, st.mem0, st.z1);
    const Status status = c->step(st.q1, st.v1);
    if (status != Status::Ok && status != Status::SlackCable) return kInf;
    controller_linearisation(*c, Cq, Cv, Cm);
    C << Cq * st.N1, Cv * st.N1, Cm;
    Cn << Cq, Cv;
    const Eigen::MatrixXd Cu = C.topRows(l), Cnu = Cn.topRows(l);
    // the stage cost at this measurement
    const Eigen::VectorXd e = model_.output_matrix() * (st.N1 * x.head(d));
    const Eigen::VectorXd du = Cu * x;
    const Eigen::VectorXd var =
        (Cu * S * Cu.transpose() + Cnu * nd.asDiagonal() * Cnu.transpose()).diagonal();
    Eigen::MatrixXd Eo = model_.output_matrix() * st.N1;  // outputs of eta
    const double var_e = (Wy_.asDiagonal() * (Eo * S.topLeftCorner(d, d) * Eo.transpose())).trace();
    cost += e.dot(Wy_.cwiseProduct(e)) + du.dot(Wu_.cwiseProduct(du)) + var_e +
            s_.noise_weight * Wu_.dot(var);
    if (peak_std) *peak_std = peak_std->cwiseMax(var.cwiseMax(0.0).cwiseSqrt());
    // the loop over the period to the next measurement
    Phi.setZero();
    Phi.topLeftCorner(2 * d, 2 * d) = st.Px;
    Phi.topRows(2 * d) += st.Pu * Cu;
    Phi.bottomRows(M) = C.bottomRows(M);
    G.topRows(2 * d) = st.Pu * Cnu;
    G.bottomRows(M) = Cn.bottomRows(M);
    x = Phi * x;
    S = Phi * S * Phi.transpose() + G * nd.asDiagonal() * G.transpose();
    if (!x.allFinite() || !S.allFinite() || x.cwiseAbs().maxCoeff() > 1e6) return kInf;
  }
  return cost / static_cast<double>(traj_.size());
}

std::pair<Eigen::MatrixXd, Eigen::MatrixXd> GainDesigner::structure_of(const Gains& g) const {
  return {H0pinv_ * g.K_P, H0pinv_ * g.K_D};
}

Gains GainDesigner::gains_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const {
  return {H0_ * A, H0_ * B};
}

SampledLoop GainDesigner::with(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const {
  SampledLoop L = loop_;
  const Gains g = gains_of(A, B);  // outlives the controller, which keeps a reference
  auto c = make_(rest_, g);
  relinearise_controller(L, *c, t0_);
  ++evaluations_;
  return L;
}

double GainDesigner::cost(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rho_max,
                          double* rho_out, GainFigures* fig) const {
  SampledLoop L;
  try {
    L = with(A, B);
  } catch (const Error&) {
    return kInf;  // the controller step fails for these gains
  }
  const Eigen::MatrixXd Phi = L.map(0);
  const double rho = spectral_radius(Phi);
  if (rho_out) *rho_out = rho;
  if (!(rho < rho_max)) return kInf;
  const int d = L.d, D = L.state_size(0);
  const Eigen::MatrixXd Cu = L.input_of_state(0);
  Eigen::MatrixXd Qbar = Cu.transpose() * Wu_.asDiagonal() * Cu;
  Qbar.topLeftCorner(2 * d, 2 * d) += E_.transpose() * Wy_.asDiagonal() * E_;
  Eigen::MatrixXd X0 = Eigen::MatrixXd::Zero(D, D);
  X0.diagonal().head(d).setConstant(kPositionError0 * kPositionError0);
  X0.diagonal().segment(d, d).setConstant(kVelocityError0 * kVelocityError0);
  // the LQ term with the loop scaled by 1/rho_max: finite only below the bound (no bound: the
  // loop itself)
  const double scale = std::isfinite(rho_max) ? rho_max : 1.0;
  Eigen::MatrixXd X;
  if (!lyapunov_sum(Phi / scale, X0, X)) return kInf;
  const double lq = (Qbar * X).trace();
  // the noise term: the state's covariance under measurement noise, then the inputs'
  Eigen::VectorXd nd(2 * L.n);
  nd << Eigen::VectorXd::Constant(L.n, s_.position_noise * s_.position_noise),
      Eigen::VectorXd::Constant(L.n, s_.velocity_noise * s_.velocity_noise);
  const Eigen::MatrixXd G = L.noise_input(0), Cn = L.input_of_noise();
  Eigen::MatrixXd S;
  if (!lyapunov_sum(Phi / std::max(1.0, scale), G * nd.asDiagonal() * G.transpose(), S))
    return kInf;
  const Eigen::VectorXd var =
      (Cu * S * Cu.transpose() + Cn * nd.asDiagonal() * Cn.transpose()).diagonal();
  const double noise = s_.noise_weight * Wu_.dot(var);
  Eigen::VectorXd peak;
  const double traj = trajectory_cost(gains_of(A, B), fig ? &peak : nullptr);
  if (fig) {
    fig->trajectory_cost = traj;
    fig->task_noise_std = peak;
    fig->spectral_radius = rho;
    fig->decay_rate = -std::log(rho) / dt_;
    Eigen::MatrixXd X1;
    fig->lq_cost = lyapunov_sum(Phi, X0, X1) ? (Qbar * X1).trace() : kInf;
    fig->input_noise_std = var.cwiseMax(0.0).cwiseSqrt();
  }
  return lq + noise + traj;
}

GainFigures GainDesigner::figures(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  bool margins) const {
  GainFigures f;
  cost(A, B, kInf, nullptr, &f);
  if (f.input_noise_std.size() == 0) {  // unstable or failed: only the radius
    f.spectral_radius = spectral_radius(with(A, B).map(0));
    f.decay_rate = -std::log(f.spectral_radius) / dt_;
    return f;
  }
  if (!margins) return f;
  auto stable = [&](double kappa) {
    try {
      return spectral_radius(with(kappa * A, kappa * B).map(0)) < 1.0;
    } catch (const Error&) {
      return false;
    }
  };
  // upper: doubling until unstable (at most 64x), then bisection; lower: bisection in [0, 1]
  double lo = 1.0, hi = 1.0;
  while (hi < 64.0 && stable(2.0 * hi)) hi *= 2.0;
  if (hi >= 64.0) {
    f.gain_margin_high = 64.0;
  } else {
    double a = hi, b = 2.0 * hi;
    for (int i = 0; i < 12; ++i) (stable(0.5 * (a + b)) ? a : b) = 0.5 * (a + b);
    f.gain_margin_high = a;
  }
  if (stable(0.0)) {
    lo = 0.0;
  } else {
    double a = 0.0, b = 1.0;
    for (int i = 0; i < 12; ++i) (stable(0.5 * (a + b)) ? b : a) = 0.5 * (a + b);
    lo = b;
  }
  f.gain_margin_low = lo;
  const SampledLoop L = with(A, B);
  f.delay_margin = 0;
  for (int k = 1; k <= 5 && spectral_radius(L.map(k)) < 1.0; ++k) f.delay_margin = k;
  return f;
}

GainDesign GainDesigner::design(
    const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B0,
    const std::function<void(int, int, double, double)>& progress) const {
  const Eigen::Index l = A0.rows(), n = A0.cols(), P = 2 * l * n;
  auto unpack = [&](const Eigen::VectorXd& y, const Eigen::VectorXd& scale, Eigen::MatrixXd& A,
                    Eigen::MatrixXd& B) {
    const Eigen::VectorXd th = y.cwiseProduct(scale);
    A = Eigen::Map<const Eigen::MatrixXd>(th.data(), l, n);
    B = Eigen::Map<const Eigen::MatrixXd>(th.data() + l * n, l, n);
  };
  // scaled unknowns: each entry relative to the size of its matrix's entries at the start
  Eigen::VectorXd th0(P);
  th0 << Eigen::Map<const Eigen::VectorXd>(A0.data(), l * n),
      Eigen::Map<const Eigen::VectorXd>(B0.data(), l * n);
  const double sa = std::max(A0.cwiseAbs().maxCoeff(), 1.0),
               sb = std::max(B0.cwiseAbs().maxCoeff(), 0.1);
  Eigen::VectorXd scale(P);
  for (Eigen::Index i = 0; i < P; ++i)
    scale[i] = std::max(std::abs(th0[i]), 0.05 * (i < l * n ? sa : sb));
  Eigen::VectorXd y = th0.cwiseQuotient(scale);
  Eigen::MatrixXd A, B;
  auto f = [&](const Eigen::VectorXd& yy, double rho_max, double* rho) {
    unpack(yy, scale, A, B);
    return cost(A, B, rho_max, rho);
  };
  double rho = 0.0;
  f(y, kInf, &rho);
  const double target = s_.spectral_radius;
  // Stages: the bound a little above the current radius, so that the scaled LQ cost pushes the
  // radius down, until it is the settings' own.
  int stalled = 0;
  for (int stage = 0; stage < 40 && stalled < 2; ++stage) {
    const double rho_max = rho <= target ? target : rho + std::max(1e-4, 0.5 * (rho - target));
    const double rho_before = rho;
    double fy = f(y, rho_max, &rho);
    if (!std::isfinite(fy)) break;
    // BFGS on the scaled unknowns with forward-difference gradients (relative step 1e-4)
    Eigen::MatrixXd Hinv = Eigen::MatrixXd::Identity(P, P);
    auto gradient = [&](const Eigen::VectorXd& yy, double fyy) {
      Eigen::VectorXd g(P), yp = yy;
      for (Eigen::Index i = 0; i < P; ++i) {
        const double h = 1e-4 * std::max(1.0, std::abs(yy[i]));
        yp[i] = yy[i] + h;
        const double fp = f(yp, rho_max, nullptr);
        g[i] = std::isfinite(fp) ? (fp - fyy) / h : 1e6 * fyy / h;
        yp[i] = yy[i];
      }
      return g;
    };
    Eigen::VectorXd g = gradient(y, fy);
    for (int it = 0; it < s_.iterations; ++it) {
      Eigen::VectorXd dir = -Hinv * g;
      if (dir.dot(g) >= 0.0) {  // not a descent direction: restart from steepest descent
        Hinv.setIdentity();
        dir = -g;
      }
      // backtracking (Armijo) line search; steps bounded to 0.5 in the scaled unknowns
      double alpha = std::min(1.0, 0.5 / std::max(1e-12, dir.cwiseAbs().maxCoeff()));
      double f_new = kInf;
      Eigen::VectorXd y_new;
      for (int ls = 0; ls < 30; ++ls) {
        y_new = y + alpha * dir;
        f_new = f(y_new, rho_max, nullptr);
        if (f_new <= fy + 1e-4 * alpha * g.dot(dir)) break;
        alpha *= 0.5;
      }
      if (!(f_new < fy)) break;  // no decrease along the search direction
      const Eigen::VectorXd g_new = gradient(y_new, f_new);
      const Eigen::VectorXd s = y_new - y, q = g_new - g;
      const double sq = s.dot(q);
      if (sq > 1e-12 * s.norm() * q.norm()) {
        const Eigen::VectorXd Hq = Hinv * q;
        Hinv += ((sq + q.dot(Hq)) / (sq * sq)) * (s * s.transpose()) -
                (Hq * s.transpose() + s * Hq.transpose()) / sq;
      }
      const double rel = (fy - f_new) / std::max(std::abs(fy), 1e-300);
      y = y_new;
      fy = f_new;
      g = g_new;
      f(y, kInf, &rho);
      if (progress) progress(stage, it, fy, rho);
      if (rel < 1e-7) break;
    }
    f(y, kInf, &rho);
    if (rho_max == target) break;
    stalled = rho > rho_before - 1e-6 ? stalled + 1 : 0;
  }
  GainDesign out;
  unpack(y, scale, out.A, out.B);
  out.gains = gains_of(out.A, out.B);
  out.figures = figures(out.A, out.B, true);
  out.evaluations = evaluations_;
  return out;
}

}  // namespace underact
