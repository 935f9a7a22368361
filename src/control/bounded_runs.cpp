// The runs of a bounded inverse (control/bounded_runs.hpp).
#include "underact/control/bounded_runs.hpp"

#include <Eigen/QR>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <random>

#include "run_rows.hpp"
#include "underact/control/error_estimate.hpp"
#include "underact/core/error.hpp"
#include "underact/core/names.hpp"

namespace underact {

using detail::append;
using detail::append_forces;
using detail::describe_inaccuracy;
using detail::InputStatistics;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void bounded_figures(const BoundedInverse& b, RunSummary& s) {
  s.bounded.used = true;
  s.bounded.horizon_start = b.t[0];
  s.bounded.horizon_end = b.t[b.t.size() - 1];
  s.bounded.moves_from = b.moves_from;
  s.bounded.outputs_from = b.outputs_from;
  s.bounded.outputs_until = b.outputs_until;
  s.bounded.moves_until = b.moves_until;
  s.bounded.eigenvalues = b.start.eigenvalues;
}
}  // namespace

RunSummary run_bounded_inverse(const Model& model, const BoundedInverse& b, const RunOptions& o,
                               const BoundedErrorEstimate& est) {
  const long N = static_cast<long>(b.t.size());
  const int l = model.l();
  // the estimates at every row, then the verdicts (the inverse is whole before its rows are)
  const BoundedInverse* half = est.half;
  std::vector<double> times, inputs, estimates;
  std::vector<bool> vouched(static_cast<size_t>(N), true);
  RunSummary s;
  if (half) {
    const double hh = half->dt;
    const double factor = HalfStepEstimate::factor(2);  // Richardson's, central differences
    for (long k = 0; k < N; ++k) {
      const long j = std::lround((b.t[k] - half->t[0]) / hh);
      if (j < 0 || j >= half->t.size() || std::abs(half->t[j] - b.t[k]) > 1e-6 * hh)
        throw Error("the error estimate's bounded inverse has no instant at t = " +
                        number_text(b.t[k]) + " s",
                    "run.error_estimate");
      times.push_back(b.t[k]);
      for (int i = 0; i < l; ++i) {
        inputs.push_back(b.u(k, i));
        estimates.push_back(factor * std::abs(b.u(k, i) - half->u(j, i)));
      }
    }
    s.error_estimate.tolerance = est.tolerance;
    const Eigen::VectorXd scale = est.scale.size() ? est.scale : Eigen::VectorXd::Zero(l);
    vouched = judge_error_estimates(times, inputs, estimates, scale, input_column_norms(model),
                                    est.tolerance, s.error_estimate);
  }
  if (o.rows) {
    std::vector<std::string> c = detail::inverse_columns(model);
    if (half) append(c, "uerr:", model.input_names());
    c.insert(c.end(), {"newton_iterations", "condition", "step_time_us"});
    o.rows->begin(c);
  }
  s.kind = RunKind::Inverse;
  InputStatistics inputs_seen(model, o.input_limits);
  std::vector<double> row;
  Eigen::VectorXd q(model.n()), v(model.n()), u(l);
  for (long k = 0; k < N; ++k) {
    q = b.q.row(k).transpose();
    v = b.v.row(k).transpose();
    u = b.u.row(k).transpose();
    inputs_seen.observe(b.t[k], u);
    if (!o.rows) continue;
    row.assign(1, b.t[k]);
    append(row, q);
    append(row, v);
    append(row, u);
    if (model.m() > 0) append(row, b.lambda.row(k).transpose());  // (a row of none: UB)
    append(row, b.p.row(k).transpose());
    append_forces(row, model, q, v);
    if (half) row.insert(row.end(), estimates.begin() + k * l, estimates.begin() + (k + 1) * l);
    row.insert(row.end(), {double(b.iterations), kNaN, kNaN});
    o.rows->row(row, vouched[size_t(k)] ? Status::Ok : Status::Inaccurate);
  }
  s.t_end = b.t[N - 1];
  s.steps = N - 1;
  s.newton_iterations_median = s.newton_iterations_max = b.iterations;
  inputs_seen.into(s);
  bounded_figures(b, s);
  if (half && s.error_estimate.rows_over > 0) {
    s.status = Status::Inaccurate;
    s.reason = describe_inaccuracy(s.error_estimate, model);
  }
  return s;
}

TrackingController::TrackingController(const Model& model, const BoundedInverse& b,
                                       const Gains& gains)
    : model_(model), b_(b), gains_(gains) {
  const int n = model.n(), l = model.l(), no = model.output_count();
  auto sized = [&](const Eigen::MatrixXd& K, Eigen::Index r, Eigen::Index c, const char* what) {
    if (K.size() && (K.rows() != r || K.cols() != c))
      throw Error(std::string(what) + " is " + std::to_string(K.rows()) + " x " +
                      std::to_string(K.cols()) + ", not " + std::to_string(r) + " x " +
                      std::to_string(c),
                  "gains");
  };
  sized(gains.K_P, n, n, "K_P");
  sized(gains.K_D, n, n, "K_D");
  sized(gains.A, l, n, "A");
  sized(gains.B, l, n, "B");
  sized(gains.K_I, l, no, "K_I");
  if (gains.along_path())
    throw Error(
        "gains along the path are designed about the causal inverse's motion; the bounded "
        "inverse's tracking takes gains of one rest",
        "gains");
  if (!gains.scheduled() && (gains.K_P.size() || gains.K_D.size())) {
    Eigen::MatrixXd H(n, l);
    pinv_.resize(b.t.size());
    for (Eigen::Index k = 0; k < b.t.size(); ++k) {
      model.input_matrix(b.q.row(k).transpose(), H);
      pinv_[k] = H.completeOrthogonalDecomposition().pseudoInverse();
    }
  }
  e_.resize(n);
  ed_.resize(n);
  f_.resize(n);
  h_.resize(no);
  iota_ = Eigen::VectorXd::Zero(no);
}

void TrackingController::reset() {
  iota_.setZero();
}

void TrackingController::inputs(long k, const VecIn& q, const VecIn& v, VecOut u) {
  e_ = b_.q.row(k).transpose() - q;
  ed_ = b_.v.row(k).transpose() - v;
  u = 0.5 * (b_.u.row(k) + b_.u.row(k + 1)).transpose();
  if (gains_.scheduled()) {
    u.noalias() += gains_.A * e_;
    u.noalias() += gains_.B * ed_;
  } else if (!pinv_.empty()) {
    f_.setZero();
    if (gains_.K_P.size()) f_.noalias() += gains_.K_P * e_;
    if (gains_.K_D.size()) f_.noalias() += gains_.K_D * ed_;
    u.noalias() += pinv_[k] * f_;
  }
  if (gains_.integral()) {
    model_.output_values(q, h_);
    const double h = b_.dt;
    for (Eigen::Index i = 0; i < iota_.size(); ++i) {
      iota_[i] += h * (b_.p(k, i) - h_[i]);
      if (gains_.integral_limit.size())
        iota_[i] = std::clamp(iota_[i], -gains_.integral_limit[i], gains_.integral_limit[i]);
    }
    u.noalias() += gains_.K_I * iota_;
  }
}

RunSummary run_tracking(const Model& model, const BoundedInverse& b, const Gains& gains,
                        Plant& plant, const VecIn& offset, const ClosedLoopSettings& loop,
                        const RunOptions& o) {
  const Model& pm = plant.model();
  const int n = model.n(), no = model.output_count();
  const long N = static_cast<long>(b.t.size());
  TrackingController ctrl(model, b, gains);
  const double t0 = b.t[0];
  plant.reset(b.q.row(0).transpose() + offset, b.v.row(0).transpose(), t0, true);
  if (o.rows) {
    std::vector<std::string> c = detail::loop_columns(model, pm);
    c.insert(c.end(), {"newton_iterations", "step_time_us"});
    o.rows->begin(c);
  }
  RunSummary s;
  s.kind = RunKind::Simulate;
  InputStatistics inputs(model, o.input_limits);
  Eigen::VectorXd e_max = Eigen::VectorXd::Zero(no), e_last = Eigen::VectorXd::Zero(no);
  Eigen::VectorXd phi(pm.m()), h(no), u(model.l()), u_next(model.l()), qm(n), vm(n), qd(n), vd(n),
      lam(model.m()), p(no);
  std::mt19937 rng(loop.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double t_last = b.t[N - 1] - 1.0 - 1e-9;
  std::vector<double> row, times;
  times.reserve(static_cast<std::size_t>(N));
  double us = 0.0;
  // the inputs of the first period: with a delay, the feedforward's own until the first
  // computed inputs apply
  u = b.u.row(0).transpose();
  auto emit = [&](long k, Status status) {
    const double t = b.t[k];
    pm.phi(plant.q(), t, phi);
    pm.output_values(plant.q(), h);
    p = b.p.row(k).transpose();
    inputs.observe(t, u);
    if (t >= t0 + 1.0 - 1e-9 && phi.size() > 0)
      s.constraint_violation_max = std::max(s.constraint_violation_max, phi.cwiseAbs().maxCoeff());
    for (int i = 0; i < no; ++i) {
      const double e = std::abs(h[i] - p[i]);
      e_max[i] = std::max(e_max[i], e);
      if (t >= t_last) e_last[i] = std::max(e_last[i], e);
    }
    if (!o.rows) return;
    qd = b.q.row(k).transpose();
    vd = b.v.row(k).transpose();
    if (model.m() > 0) lam = b.lambda.row(k).transpose();
    row.assign(1, t);
    for (const Eigen::VectorXd* x : std::initializer_list<const Eigen::VectorXd*>{
             &plant.q(), &plant.v(), &qd, &vd, &u, &lam, &phi, &h, &p})
      append(row, *x);
    append_forces(row, pm, plant.q(), plant.v());
    row.insert(row.end(), {0.0, us});
    o.rows->row(row, status);
  };
  Status status = Status::Ok;
  long k = 0;
  for (; k + 1 < N; ++k) {
    qm = plant.q();
    vm = plant.v();
    if (loop.position_noise > 0)
      for (int i = 0; i < n; ++i) qm[i] += loop.position_noise * gauss(rng);
    if (loop.velocity_noise > 0)
      for (int i = 0; i < n; ++i) vm[i] += loop.velocity_noise * gauss(rng);
    const auto start = std::chrono::steady_clock::now();
    ctrl.inputs(k, qm, vm, u_next);
    us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    times.push_back(us);  // reserved: the loop keeps one per step
    if (loop.delay_samples == 0) u = u_next;
    emit(k, Status::Ok);
    if ((b.q.row(k).transpose() - plant.q()).cwiseAbs().maxCoeff() > loop.divergence_limit) {
      status = Status::Diverged;
      s.reason = "the plant left the bounded inverse's positions by more than " +
                 number_text(loop.divergence_limit) + " m at t = " + number_text(b.t[k]) + " s";
      break;
    }
    const Status st = plant.advance_to(u, b.t[k + 1]);
    if (loop.delay_samples > 0) u = u_next;
    if (st != Status::Ok) {
      status = st;
      s.reason = std::string("the plant stopped (") + name_of(st) + ") on [" + number_text(b.t[k]) +
                 ", " + number_text(b.t[k + 1]) + "] s";
      break;
    }
    ++s.steps;
  }
  if (status == Status::Ok) emit(N - 1, Status::Ok);
  s.status = status;
  s.t_end = b.t[std::min(k, N - 1)];
  s.output_error_abs_max = e_max;
  s.output_error_abs_max_last_1s = e_last;
  if (!(s.t_end >= t0 + 1.0 - 1e-9)) s.constraint_violation_max = kNaN;
  s.step_time_median_us = detail::median(times);
  s.step_time_worst_us = detail::largest(times);
  inputs.into(s);
  bounded_figures(b, s);
  return s;
}

}  // namespace underact
