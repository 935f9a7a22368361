// The bounded inverse of servo outputs with internal dynamics (control/bounded_inverse.hpp;
// docs/control.md, "The bounded inverse").
#include "underact/control/bounded_inverse.hpp"

#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "consistent_start.hpp"
#include "underact/control/task.hpp"
#include "underact/core/error.hpp"
#include "underact/core/names.hpp"

namespace underact {

namespace {

// A rest of the outputs at p(t): (q, u, lambda) of the quasi-static equations with no motion.
struct Rest {
  Eigen::VectorXd q, u, lambda;
};

Rest rest_at(const detail::StartProblem& problem, const Model& model, double t,
             const Eigen::VectorXd& guess) {
  const int n = model.n(), l = model.l(), m = model.m();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd w = problem.solve(t, guess, detail::Motion{zero, zero});
  return {w.head(n), w.segment(n, l), w.tail(m)};
}

// The boundary conditions at a rest: the rows C (conditions x 2n) with C [dq; dv] = 0 for the
// internal states made of the modes `keep` allows, [dq; dv] the deviation from the rest.
Eigen::MatrixXd conditions(const ZeroDynamics& z, bool keep_unstable, double tolerance) {
  const int r = z.free_motions, n = static_cast<int>(z.motions.rows());
  const Eigen::Index count = z.eigenvalues.size();
  std::vector<Eigen::VectorXd> kept;
  for (Eigen::Index i = 0; i < count; ++i) {
    const bool unstable = z.eigenvalues[i].real() > tolerance;
    if (unstable != keep_unstable) continue;
    kept.push_back(z.mode_states.col(i).real());
    kept.push_back(z.mode_states.col(i).imag());
  }
  // an orthonormal basis of the kept states' span, then its complement in the 2r internal states
  const int allowed = static_cast<int>(std::count_if(
      z.eigenvalues.data(), z.eigenvalues.data() + count,
      [&](const std::complex<double>& s) { return (s.real() > tolerance) == keep_unstable; }));
  Eigen::MatrixXd complement;
  if (kept.empty()) {
    complement = Eigen::MatrixXd::Identity(2 * r, 2 * r);
  } else {
    Eigen::MatrixXd Y(2 * r, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t j = 0; j < kept.size(); ++j) Y.col(static_cast<Eigen::Index>(j)) = kept[j];
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeFullU);
    complement = svd.matrixU().rightCols(2 * r - allowed);
  }
  // [zeta; zeta'] = [T^T dq; T^T dv] with T = z.motions (orthonormal)
  Eigen::MatrixXd C(complement.cols(), 2 * n);
  C.leftCols(n) = complement.topRows(r).transpose() * z.motions.transpose();
  C.rightCols(n) = complement.bottomRows(r).transpose() * z.motions.transpose();
  for (Eigen::Index i = 0; i < C.rows(); ++i)
    C.row(i) /= std::max(C.row(i).cwiseAbs().maxCoeff(), 1e-300);
  return C;
}

// The slowest decay rate of the modes on one side (unstable: the smallest positive real part;
// stable: the smallest |negative real part|); 0 without such modes.
double slowest_rate(const ZeroDynamics& z, bool unstable, double tolerance) {
  double rate = INFINITY;
  for (Eigen::Index i = 0; i < z.eigenvalues.size(); ++i) {
    const double re = z.eigenvalues[i].real();
    if (unstable && re > tolerance) rate = std::min(rate, re);
    if (!unstable && re < -tolerance) rate = std::min(rate, -re);
  }
  return std::isfinite(rate) ? rate : 0.0;
}

ZeroDynamics internal_dynamics_at(const Model& model, const Rest& rest, const char* where) {
  ZeroDynamics z = zero_dynamics(model, rest.q, rest.u, rest.lambda);
  if (z.free_motions > 0 && z.mode_states.cols() != 2 * z.free_motions)
    throw Error(std::string("the internal dynamics at the ") + where +
                    " rest have algebraic parts (their mass is singular): the bounded inverse "
                    "needs 2 x " +
                    std::to_string(z.free_motions) + " modes to split",
                "inverse");
  return z;
}

}  // namespace

BoundedInverse bounded_inverse(const Model& model, const Task& task, double t0, double t_end,
                               double dt, const BoundedInverseSettings& settings,
                               const std::function<void(long)>& horizon) {
  const int n = model.n(), m = model.m(), l = model.l();
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("must be a positive period", "dt");
  if (!(t_end > t0)) throw Error("must be after the task's start", "t_end");
  const double h = dt;
  const long steps = std::lround((t_end - t0) / h);
  const auto clamp = [&](double t) { return std::min(std::max(t, t0), t0 + steps * h); };

  // the rests at the ends of the task's outputs
  const detail::StartProblem problem = detail::full_start_problem(model, task);
  Eigen::VectorXd guess(n + l + m);
  guess << model.initial_positions(), Eigen::VectorXd::Zero(l + m);
  BoundedInverse b;
  b.dt = h;
  const Rest ra = rest_at(problem, model, t0, guess);
  guess << ra.q, ra.u, ra.lambda;
  const Rest rb = rest_at(problem, model, t0 + steps * h, guess);
  const double axis = 1e-6;  // 1/s: an eigenvalue this close to the axis is on it
  b.start = internal_dynamics_at(model, ra, "starting");
  b.end = internal_dynamics_at(model, rb, "final");

  // when the outputs move, on the run's grid
  Eigen::VectorXd p(l), p0(l), p1(l);
  task.desired_outputs(t0, 0, p0);
  task.desired_outputs(t0 + steps * h, 0, p1);
  long first = steps, last = 0;
  for (long k = 0; k <= steps; ++k) {
    task.desired_outputs(t0 + k * h, 0, p);
    const double scale = 1e-12 * (1.0 + p.cwiseAbs().maxCoeff());
    if ((p - p0).cwiseAbs().maxCoeff() > scale) first = std::min(first, std::max(0L, k - 1));
    if ((p - p1).cwiseAbs().maxCoeff() > scale) last = std::max(last, k + 1);
  }
  if (first > last) first = last = 0;  // the outputs never move
  b.outputs_from = t0 + first * h;
  b.outputs_until = t0 + last * h;

  // the horizon: long enough before and after the motion for the modes to decay by `decay`
  const double logs = std::log(1.0 / settings.decay);
  const double su = slowest_rate(b.start, true, axis), ss = slowest_rate(b.end, false, axis);
  const double pre = su > 0 ? std::min(logs / su, settings.max_extension) : 0.0;
  const double post = ss > 0 ? std::min(logs / ss, settings.max_extension) : 0.0;
  long before = std::max(0L, static_cast<long>(std::ceil((pre - (b.outputs_from - t0)) / h)));
  long after =
      std::max(0L, static_cast<long>(std::ceil((post - (t0 + steps * h - b.outputs_until)) / h)));
  if (std::isfinite(settings.horizon_start))
    before =
        std::max(before, static_cast<long>(std::ceil((t0 - settings.horizon_start) / h - 1e-6)));
  if (std::isfinite(settings.horizon_end))
    after = std::max(
        after, static_cast<long>(std::ceil((settings.horizon_end - (t0 + steps * h)) / h - 1e-6)));
  const long N = before + steps + after;
  if (horizon) horizon(N + 1);
  if (N < 3) throw Error("the bounded inverse needs at least 3 periods", "t_end");
  const double ta = t0 - before * h;
  auto time = [&](long k) { return ta + k * h; };

  const Eigen::MatrixXd Ca = conditions(b.start, true, axis);
  const Eigen::MatrixXd Cb = conditions(b.end, false, axis);
  b.start_conditions = static_cast<int>(Ca.rows());
  b.end_conditions = static_cast<int>(Cb.rows());
  if (b.start_conditions + b.end_conditions != 2 * b.start.free_motions ||
      b.start.free_motions != b.end.free_motions)
    throw Error("the internal dynamics at the task's two rests differ in size (" +
                    std::to_string(b.start.free_motions) + " and " +
                    std::to_string(b.end.free_motions) +
                    " motions): the boundary conditions do not close",
                "inverse");

  // unknowns: q_0, then [q_k, lambda_k, u_k] for k = 1 .. N-1, then q_N
  const int blk = n + m + l;
  const long unknowns = 2L * n + (N - 1) * blk;
  auto qi = [&](long k) -> long {
    if (k == 0) return 0;
    if (k == N) return n + (N - 1) * blk;
    return n + (k - 1) * blk;
  };
  // the initial guess: the rests of the outputs along the horizon
  Eigen::VectorXd x(unknowns);
  {
    Rest r = ra;
    double last_t = NAN;
    for (long k = 0; k <= N; ++k) {
      const double tk = clamp(time(k));
      if (tk != last_t) {
        guess << r.q, r.u, r.lambda;
        r = rest_at(problem, model, tk, guess);
        last_t = tk;
      }
      x.segment(qi(k), n) = r.q;
      if (k > 0 && k < N) {
        x.segment(qi(k) + n, m) = r.lambda;
        x.segment(qi(k) + n + m, l) = r.u;
      }
    }
  }

  // the equations: [phi, h - p, Ca] at 0, [R, phi, h - p] at k = 1..N-1, [phi, h - p, Cb] at N;
  // the dynamics scaled by h^2 (positions' units, as the other rows)
  Eigen::MatrixXd Pq(m, n), H(n, l), K1(n, n), K2(n, n), Kq(n, n), Kv(n, n);
  Eigen::VectorXd ph(m), hq(l), Qe(n), vk(n);
  const Eigen::MatrixXd& M = model.mass_matrix();
  const Eigen::MatrixXd& Ah = model.output_matrix();
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd F(unknowns);
  auto assemble = [&](const Eigen::VectorXd& z, bool jacobian) {
    trip.clear();
    long row = 0;
    auto block = [&](long r0, long c0, const Eigen::MatrixXd& B, double f) {
      for (Eigen::Index j = 0; j < B.cols(); ++j)
        for (Eigen::Index i = 0; i < B.rows(); ++i)
          if (B(i, j) != 0.0) trip.emplace_back(r0 + i, c0 + j, f * B(i, j));
    };
    auto q_of = [&](long k) { return z.segment(qi(k), n); };
    auto geometric = [&](long k) {  // phi and the outputs at instant k
      const double tk = clamp(time(k));
      const Eigen::VectorXd q = q_of(k);
      model.phi(q, tk, ph);
      model.output_values(q, hq);
      task.desired_outputs(tk, 0, p);
      F.segment(row, m) = ph;
      F.segment(row + m, l) = hq - p;
      if (jacobian) {
        model.constraint_jacobian(q, tk, Pq);
        block(row, qi(k), Pq, 1.0);
        block(row + m, qi(k), Ah, 1.0);
      }
      row += m + l;
    };
    auto boundary = [&](const Eigen::MatrixXd& C, const Rest& rest, long k, int dir) {
      // dv = dir (3 q_k - 4 q_(k+dir) + q_(k+2 dir)) / (2h), second order one-sided... with dir
      // -1 at the start (forward difference) and +1 at the end (backward difference)
      const Eigen::VectorXd dq = q_of(k) - rest.q;
      const Eigen::VectorXd dv =
          (3.0 * q_of(k) - 4.0 * q_of(k - dir) + q_of(k - 2 * dir)) * (dir / (2.0 * h));
      const Eigen::Index c = C.rows();
      F.segment(row, c) = C.leftCols(n) * dq + C.rightCols(n) * dv;
      if (jacobian) {
        block(row, qi(k), C.leftCols(n) + C.rightCols(n) * (3.0 * dir / (2.0 * h)), 1.0);
        block(row, qi(k - dir), C.rightCols(n), -4.0 * dir / (2.0 * h));
        block(row, qi(k - 2 * dir), C.rightCols(n), 1.0 * dir / (2.0 * h));
      }
      row += c;
    };
    geometric(0);
    boundary(Ca, ra, 0, -1);
    for (long k = 1; k < N; ++k) {
      const double tk = clamp(time(k));
      const Eigen::VectorXd q = q_of(k), lam = z.segment(qi(k) + n, m),
                            u = z.segment(qi(k) + n + m, l);
      vk = (q_of(k + 1) - q_of(k - 1)) / (2.0 * h);
      model.constraint_jacobian(q, tk, Pq);
      model.input_matrix(q, H);
      Qe.setZero();
      model.add_passive_forces(q, vk, Qe);
      F.segment(row, n) = M * (q_of(k + 1) - 2.0 * q + q_of(k - 1)) +
                          h * h * (Pq.transpose() * lam - model.gravity_force() - Qe - H * u);
      if (jacobian) {
        model.dPhiT_lambda_dq(q, tk, lam, K1);
        model.dHu_dq(q, u, K2);
        if (model.has_passive_forces()) {
          model.passive_force_derivatives(q, vk, Kq, Kv);
        } else {
          Kq.setZero();
          Kv.setZero();
        }
        block(row, qi(k + 1), M - 0.5 * h * Kv, 1.0);
        block(row, qi(k - 1), M + 0.5 * h * Kv, 1.0);
        block(row, qi(k), -2.0 * M + h * h * (K1 - K2 - Kq), 1.0);
        block(row, qi(k) + n, Pq.transpose(), h * h);
        block(row, qi(k) + n + m, H, -h * h);
      }
      row += n;
      geometric(k);
    }
    geometric(N);
    boundary(Cb, rb, N, 1);
  };

  Eigen::SparseMatrix<double> J(unknowns, unknowns);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  const double qscale = std::max(1.0, x.cwiseAbs().maxCoeff());
  for (b.iterations = 1; b.iterations <= settings.max_iterations; ++b.iterations) {
    assemble(x, true);
    J.setFromTriplets(trip.begin(), trip.end());
    lu.compute(J);  // the pattern may change (entries exactly zero at the guess)
    if (lu.info() != Eigen::Success)
      throw Error("the bounded inverse's Newton matrix is singular at iteration " +
                      std::to_string(b.iterations) + " (" + lu.lastErrorMessage() + ")",
                  "inverse");
    const Eigen::VectorXd dx = lu.solve(F);
    if (!dx.allFinite()) throw Error("the bounded inverse's Newton step is not finite", "inverse");
    // the natural monotonicity test (Deuflhard, Newton Methods for Nonlinear Problems, 2004,
    // Section 3.3): the simplified Newton step at the trial point, with the same factors, must
    // shrink; unlike the residual's norm it does not depend on how the rows are scaled
    const double d0 = dx.norm();
    double alpha = 1.0;
    Eigen::VectorXd trial = x - dx;
    for (int halving = 0; halving < 30; ++halving) {
      assemble(trial, false);
      if (F.allFinite()) {
        const Eigen::VectorXd d1 = lu.solve(F);
        if (d1.allFinite() && d1.norm() <= (1.0 - 0.25 * alpha) * d0) break;
      }
      alpha *= 0.5;
      trial = x - alpha * dx;
    }
    x = trial;
    b.last_change = 0.0;
    for (long k = 0; k <= N; ++k)
      b.last_change = std::max(b.last_change, alpha * dx.segment(qi(k), n).cwiseAbs().maxCoeff());
    if (b.last_change <= settings.tolerance * qscale) break;
  }
  if (b.iterations > settings.max_iterations)
    throw Error("the bounded inverse did not converge in " +
                    std::to_string(settings.max_iterations) + " Newton iterations (last change " +
                    number_text(b.last_change) + " m)",
                "inverse");

  // the rows: positions, velocities and the inputs and multipliers at every instant
  b.t.resize(N + 1);
  b.q.resize(N + 1, n);
  b.v.resize(N + 1, n);
  b.u.resize(N + 1, l);
  b.lambda.resize(N + 1, m);
  b.p.resize(N + 1, l);
  for (long k = 0; k <= N; ++k) {
    b.t[k] = time(k);
    b.q.row(k) = x.segment(qi(k), n).transpose();
    task.desired_outputs(clamp(time(k)), 0, p);
    b.p.row(k) = p.transpose();
    if (k > 0 && k < N) {
      if (m > 0) b.lambda.row(k) = x.segment(qi(k) + n, m).transpose();  // (a row of none: UB)
      b.u.row(k) = x.segment(qi(k) + n + m, l).transpose();
    }
  }
  for (long k = 1; k < N; ++k) b.v.row(k) = (b.q.row(k + 1) - b.q.row(k - 1)) / (2.0 * h);
  b.v.row(0) = (-3.0 * b.q.row(0) + 4.0 * b.q.row(1) - b.q.row(2)) / (2.0 * h);
  b.v.row(N) = (3.0 * b.q.row(N) - 4.0 * b.q.row(N - 1) + b.q.row(N - 2)) / (2.0 * h);
  // the ends' inputs and multipliers from their equations of motion, with one-sided
  // second-order accelerations (the least-squares solution of [H, -Phi_q^T] [u; lambda] = ...)
  for (const long k : {0L, N}) {
    const int dir = k == 0 ? 1 : -1;
    const Eigen::VectorXd q = b.q.row(k).transpose(), v = b.v.row(k).transpose();
    const Eigen::VectorXd a = (2.0 * b.q.row(k) - 5.0 * b.q.row(k + dir) +
                               4.0 * b.q.row(k + 2 * dir) - b.q.row(k + 3 * dir))
                                  .transpose() /
                              (h * h);
    const double tk = clamp(time(k));
    model.constraint_jacobian(q, tk, Pq);
    model.input_matrix(q, H);
    Qe.setZero();
    model.add_passive_forces(q, v, Qe);
    Eigen::MatrixXd G(n, l + m);
    G << H, -Pq.transpose();
    const Eigen::VectorXd ul =
        G.completeOrthogonalDecomposition().solve(M * a - model.gravity_force() - Qe);
    b.u.row(k) = ul.head(l).transpose();
    if (m > 0) b.lambda.row(k) = ul.tail(m).transpose();
  }

  // when the robot moves: 1e-3 of each coordinate's largest excursion from either rest
  const Eigen::VectorXd ea = (b.q.rowwise() - ra.q.transpose()).cwiseAbs().colwise().maxCoeff();
  const Eigen::VectorXd eb = (b.q.rowwise() - rb.q.transpose()).cwiseAbs().colwise().maxCoeff();
  long from = N, until = 0;
  for (long k = 0; k <= N; ++k)
    for (int j = 0; j < n; ++j) {
      if (std::abs(b.q(k, j) - ra.q[j]) > 1e-3 * ea[j] && ea[j] > 0) from = std::min(from, k);
      if (std::abs(b.q(k, j) - rb.q[j]) > 1e-3 * eb[j] && eb[j] > 0) until = std::max(until, k);
    }
  if (from > until) from = until = first;
  b.moves_from = time(from);
  b.moves_until = time(until);
  return b;
}

}  // namespace underact
