// What both formulations share: construction, the step's frame (measurements, warm start,
// Newton), the discretisation's memory and its start, and the failure messages.
#include "underact/control/inverse_dynamics.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "consistent_start.hpp"
#include "sparse_newton.hpp"
#include "underact/core/error.hpp"

namespace underact {

double InverseDynamicsSolver::split_condition() const {
  return std::numeric_limits<double>::quiet_NaN();
}

double condition_number(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const Eigen::VectorXd& s = svd.singularValues();
  return s[s.size() - 1] > 0.0 ? s[0] / s[s.size() - 1] : std::numeric_limits<double>::infinity();
}

ServoConstraints default_servo_constraints(LinearSolver solver) {
  // measured on every full-formulation example (docs/control.md, "Which servo constraints are
  // best, measured"): the projected treatment is vouched for wherever any treatment is, for
  // every discretisation; the sparse solver serves only the position level and the minimal
  // extension, and the latter is the better of the two at every period measured
  return solver != LinearSolver::Sparse ? ServoConstraints::Projected
                                        : ServoConstraints::MinimalExtension;
}

InverseDynamicsSolver::InverseDynamicsSolver(const Model& model, const Task& task,
                                             const Gains& gains, double dt,
                                             const NewtonSettings& settings,
                                             const Discretisation& disc)
    : model_(model), task_(task), gains_(gains), h_(dt), settings_(settings), disc_(disc) {
  try {
    settings_.validate();
  } catch (const Error& e) {
    throw e.within("newton");
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("must be positive", "dt");
  hb_ = disc_.beta * h_;
  state_.h = h_;  // a state taken before the start is of this period too
  n_ = model.n();
  m_ = model.m();
  l_ = model.l();
  if (gains.K_P.rows() != n_ || gains.K_P.cols() != n_ || gains.K_D.rows() != n_ ||
      gains.K_D.cols() != n_)
    throw Error("gain matrices must be n x n", "gains");
  if (gains.A.size() > 0 || gains.B.size() > 0)
    if (gains.A.rows() != l_ || gains.A.cols() != n_ || gains.B.rows() != l_ ||
        gains.B.cols() != n_)
      throw Error("the scheduled gains' A and B must be l x n", "gains");
  const int no = model.output_count();
  if (const GainPath& p = gains.path; gains.along_path()) {
    const Eigen::Index K = p.samples();
    if (p.A.rows() != l_ || p.A.cols() != n_ * K || p.B.rows() != l_ || p.B.cols() != n_ * K ||
        (p.K_I.size() > 0 && (p.K_I.rows() != l_ || p.K_I.cols() != no * K)) ||
        (p.K_I.size() > 0) != gains.integral() || !gains.scheduled())
      throw Error(
          "the gains along the path must hold an l x n A and B (and an l x outputs K_I "
          "with integral action) for each of their " +
              std::to_string(K) + " instants",
          "gains.path");
    for (Eigen::Index i = 1; i < K; ++i)
      if (!(p.times[i] > p.times[i - 1]))
        throw Error("the instants' times must increase", "gains.path.times");
  }
  if (gains.integral()) {
    if (gains.K_I.rows() != l_ || gains.K_I.cols() != no)
      throw Error("the integral gain K_I must be l x outputs = " + std::to_string(l_) + " x " +
                      std::to_string(no),
                  "gains.K_I");
    if (gains.integral_limit.size() != 0 &&
        (gains.integral_limit.size() != no || !(gains.integral_limit.array() > 0.0).all()))
      throw Error("needs one positive bound (m s) per servo output", "gains.integral_limit");
  }
  state_.integral = Eigen::VectorXd::Zero(gains.integral() ? no : 0);
  p_integral_ = Eigen::VectorXd::Zero(no);
  state_.q_measured = state_.v_measured = state_.q_desired = state_.v_desired =
      Eigen::VectorXd::Zero(n_);
  state_.u = Eigen::VectorXd::Zero(l_);
  state_.lambda = Eigen::VectorXd::Zero(m_);
  wq_ = wv_ = Eigen::VectorXd::Zero(n_);
  wu_ = Eigen::VectorXd::Zero(l_);
  wl_ = Eigen::VectorXd::Zero(m_);
  h_check_ = p_check_ = Eigen::VectorXd::Zero(model.output_count());
}

bool InverseDynamicsSolver::begin_step(const VecIn& q_measured, const VecIn& v_measured) {
  state_.report.slack_input = -1;
  state_.report.unmet_output = -1;
  state_.report.unmet_constraint = -1;
  if (q_measured.size() != n_ || v_measured.size() != n_) {
    state_.report.status = Status::InvalidArgument;
    return false;
  }
  if (!q_measured.allFinite() || !v_measured.allFinite()) {
    state_.report.status = Status::NonFinite;
    return false;
  }
  state_.q_measured = q_measured;
  state_.v_measured = v_measured;
  const double t_before = state_.t;
  ++state_.steps;
  state_.t = state_.t_start + static_cast<double>(state_.steps) * h_;
  if (state_.governor.active) {
    governor_->advance(state_.governor, t_before);
    update_clock();
  }
  return true;
}

void InverseDynamicsSolver::update_clock() {
  off_schedule_ = state_.governor.active && !state_.governor.on_schedule();
  if (off_schedule_) clock_ = governor_->clock(state_.governor, state_.t);
}

void InverseDynamicsSolver::set_governor(std::shared_ptr<const PathGovernor> governor) {
  if (governor && !(std::abs(governor->period() - h_) <= 1e-12 * h_))
    throw Error("the governor's period (" + std::to_string(governor->period()) +
                    " s) is not the controller's (" + std::to_string(h_) + " s)",
                "governor");
  governor_ = std::move(governor);
  state_.governor = GovernorState{};
  off_schedule_ = false;
}

void InverseDynamicsSolver::desired_outputs(Eigen::VectorXd& p) const {
  if (off_schedule_)
    task_.desired_outputs_along(clock_, p);
  else
    task_.desired_outputs(state_.t, 0, p);
}

Status InverseDynamicsSolver::step(const VecIn& q_measured, const VecIn& v_measured) {
  ControllerState& s = state_;
  if (!begin_step(q_measured, v_measured)) return s.report.status;
  refresh_step();
  // warm start: the last two solutions extrapolated, positions from them by (40)
  extrapolate();
  warm_start_positions();
  solve();
  take_solution();
  add_scheduled_feedback();
  add_integral_action();
  hold_inputs();
  if (s.report.status == Status::Ok) {
    if (!solution_holds()) return s.report.status;
    check_tensions();
    push_memory();
  }
  return s.report.status;
}

void InverseDynamicsSolver::initialise(double t0) {
  // The quasi-static start is consistent with the motion but not with the scheme: the discrete
  // solution lags it by O(h), so the first steps correct a memory error of O(h) through
  // differences of differences, a transient of O(h^(1-k)) over a few steps (|F_L| 0.21 N at
  // 10 ms, 206 N at 1 ms, on the planar ACROBOTER). Started K steps early, the transient dies
  // before t0, where the scheme's own memory is left.
  const int K = settling_steps();
  state_.governor = GovernorState{};  // the settling runs the task as written
  update_clock();
  const bool gains = !gains_.K_P.isZero(0.0) || !gains_.K_D.isZero(0.0);
  bool settled = true;
  try {
    start_at(t0 - K * h_);
    settled = state_.report.status == Status::Ok;
  } catch (const Error&) {
    settled = false;
  }
  Eigen::VectorXd qm(n_), vm(n_);
  for (int k = 0; k < K && settled; ++k) {
    // The measurement is the step's own result, so that the gains play no part: with gains,
    // the step is taken once from the desired state carried forward, then again from there.
    qm = state_.q_desired + h_ * state_.v_desired;
    vm = state_.v_desired;
    if (gains) {
      const ControllerState before = state_;
      settled = step(qm, vm) == Status::Ok;
      qm = state_.q_desired;
      vm = state_.v_desired;
      restore(before);
    }
    settled = settled && step(qm, vm) == Status::Ok;
  }
  state_.integral.setZero();  // the integral action starts at the run's start
  if (!settled) {
    start_at(t0);  // the quasi-static start, transient and all (throws if it fails)
    start_governor();
    return;
  }
  // The grid restarts at t0: t = t0 + k h from here, as after a start there.
  state_.t = state_.t_start = t0;
  state_.steps = 0;
  state_.h = h_;
  state_.report = InverseDynamicsReport{};
  refresh_step();
  start_governor();
}

void InverseDynamicsSolver::start_governor() {
  // the path governed from t0, on schedule there: the settling before it ran the task as written
  state_.governor = GovernorState{};
  if (governor_) governor_->start(state_.governor);
  update_clock();
}

void InverseDynamicsSolver::add_scheduled_feedback() {
  // K_P = H(q^d) A, K_D = H(q^d) B: (33) reads H(q^d) (u - A e - B e') = ..., so the unknowns'
  // inputs w are the feedforward's and the applied ones u = w + A e + B e' (docs/control.md).
  if (!gains_.scheduled()) return;
  ControllerState& s = state_;
  wq_ = s.q_desired - s.q_measured;
  gains_.add_product(GainTerm::A, s.t, wq_, s.u, wu_);
  wq_ = s.v_desired - s.v_measured;
  gains_.add_product(GainTerm::B, s.t, wq_, s.u, wu_);
}

void InverseDynamicsSolver::add_integral_action() {
  if (!gains_.integral()) return;
  ControllerState& s = state_;
  model_.output_values(s.q_measured, h_check_);
  desired_outputs(p_integral_);
  const Eigen::VectorXd& bound = gains_.integral_limit;
  if (input_lower_.size() > 0) integral_before_ = s.integral;
  for (Eigen::Index k = 0; k < s.integral.size(); ++k) {
    double& z = s.integral[k];
    z += h_ * (p_integral_[k] - h_check_[k]);
    if (bound.size() > 0) z = std::clamp(z, -bound[k], bound[k]);  // anti-windup
  }
  gains_.add_product(GainTerm::K_I, s.t, s.integral, s.u, wu_);
}

void InverseDynamicsSolver::hold_inputs() {
  if (input_lower_.size() == 0) return;
  ControllerState& s = state_;
  int held = 0;
  for (int k = 0; k < l_; ++k)
    if (s.u[k] < input_lower_[k] || s.u[k] > input_upper_[k]) ++held;
  if (held > 0 && gains_.integral()) {
    // conditional integration: a step whose inputs the bounds hold leaves the integral where
    // it was, and its inputs without this step's increment
    integral_step_ = integral_before_ - s.integral;  // the increment, taken back
    gains_.add_product(GainTerm::K_I, s.t, integral_step_, s.u, wu_);
    s.integral = integral_before_;
  }
  for (int k = 0; k < l_; ++k) s.u[k] = std::clamp(s.u[k], input_lower_[k], input_upper_[k]);
  s.report.inputs_held = held;
}

void InverseDynamicsSolver::set_input_bounds(const Eigen::VectorXd& lower,
                                             const Eigen::VectorXd& upper) {
  if (lower.size() == 0 && upper.size() == 0) {
    input_lower_.resize(0);
    input_upper_.resize(0);
    return;
  }
  if (lower.size() != l_ || upper.size() != l_)
    throw Error("needs a lower and an upper bound per input (" + std::to_string(l_) + ")",
                "input_bounds");
  for (int k = 0; k < l_; ++k)
    if (!(lower[k] < upper[k]))
      throw Error("each lower bound must be below its upper bound", "input_bounds");
  input_lower_ = lower;
  input_upper_ = upper;
  integral_before_ = state_.integral;
  integral_step_ = state_.integral;
}

void InverseDynamicsSolver::begin_run() {
  state_.report = InverseDynamicsReport{};
  state_.newton.forget();  // a new run starts from a fresh Newton matrix
  state_.have_previous = false;
}

int InverseDynamicsSolver::unmet_output() {
  // h(q^d) - p(t) against 1e-6 max(1, |p|): a consistent q_c map meets the outputs to the
  // Newton tolerance (~1e-10 m); a wrong one misses by the size of a motion.
  model_.output_values(state_.q_desired, h_check_);
  for (int k = 0; k < p_check_.size(); ++k)
    if (!(std::abs(h_check_[k] - p_check_[k]) <= 1e-6 * std::max(1.0, std::abs(p_check_[k]))))
      return k;
  return -1;
}

void InverseDynamicsSolver::check_tensions() {
  if (const int k = model_.slack_input(state_.u); k >= 0) {
    state_.report.status = Status::SlackCable;
    state_.report.slack_input = k;
  }
}

std::string describe_failure(const InverseDynamicsSolver& c, Status status) {
  char at[64];
  std::snprintf(at, sizeof at, " at t = %.6g s", c.t());
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  const InverseDynamicsReport& r = c.report();
  if (status == Status::SlackCable && r.slack_input >= 0)
    return "cable '" + c.model().input_names()[r.slack_input] + "' would need tension " +
           num(c.u()[r.slack_input]) + " N <= 0" + at + ": cables only pull";
  if (status == Status::InvalidArgument)
    return "controller step given a measurement of the wrong size (q and q' need n = " +
           std::to_string(c.model().n()) + " entries each)" + at;
  if (status == Status::OutputMismatch && r.unmet_output >= 0)
    return "the controlled coordinates (task.controlled) do not meet servo output '" +
           c.model().outputs()[r.unmet_output].name + "'" + at +
           ": q_c must solve the servo constraints with phi = 0";
  if (status == Status::OutputMismatch && r.unmet_constraint >= 0)
    return "the controlled coordinates (task.controlled) do not satisfy geometric constraint '" +
           c.model().constraint_names()[r.unmet_constraint] + "'" + at +
           ", which they fix on their own";
  return std::string("controller step failed (") + name_of(status) + ", residual " +
         num(r.residual) + " after " + std::to_string(r.iterations) + " iterations)" + at;
}

void InverseDynamicsSolver::validate_task(const Model& model, bool partitioned) const {
  try {
    task_.validate(model, partitioned);
  } catch (const Error& e) {
    if (e.field().rfind("model.", 0) == 0) throw;  // the model's outputs
    throw e.within("task");
  }
}

void InverseDynamicsSolver::set_newton_settings(const NewtonSettings& settings) {
  try {
    settings.validate();
  } catch (const Error& e) {
    throw e.within("newton");
  }
  if (settings.linear_solver != settings_.linear_solver)
    throw Error("the linear solver is fixed when the solver is built", "newton.linear_solver");
  settings_ = settings;
}

void InverseDynamicsSolver::restore(const ControllerState& s) {
  const auto sized = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return a.size() == b.size();
  };
  const ControllerState& c = state_;
  if (!sized(s.z, c.z) || !sized(s.z_previous, c.z_previous) || !sized(s.memory, c.memory) ||
      !sized(s.q_measured, c.q_measured) || !sized(s.v_measured, c.v_measured) ||
      !sized(s.q_desired, c.q_desired) || !sized(s.v_desired, c.v_desired) || !sized(s.u, c.u) ||
      !sized(s.lambda, c.lambda) || !sized(s.integral, c.integral) ||
      !sized(s.newton.rs, c.newton.rs) || s.newton.Js.rows() != c.newton.Js.rows() ||
      s.newton.next_Js.rows() != c.newton.next_Js.rows() ||
      !sized(s.newton.z_solved, c.newton.z_solved) ||
      !sized(s.newton.sparse_values, c.newton.sparse_values) ||
      s.newton.lu_pattern.start.size() != c.newton.lu_pattern.start.size())
    throw Error("the state is not one of this controller (its sizes differ)", "state");
  if (s.h != h_)
    throw Error("the state is of a controller with a sampling period of " + number_text(s.h) +
                    " s, this one's is " + number_text(h_) + " s",
                "state");
  if (s.governor.active && !governor_)
    throw Error("the state follows a governed path and this controller has no governor", "state");
  state_ = s;
  ws_.factors_current = false;  // the factors are those of the held matrix again, if any
  update_clock();
  refresh_history();
  refresh_step();
}

Eigen::MatrixXd InverseDynamicsSolver::sparse_jacobian_dense(const VecIn& z) {
  if (!ws_.sparse)
    throw Error("the solver was not built with the sparse linear solver", "newton.linear_solver");
  jacobian_values(z, ws_.sparse->J.valuePtr());
  return Eigen::MatrixXd(ws_.sparse->J);
}

void InverseDynamicsSolver::extrapolate() {
  ControllerState& s = state_;
  if (!s.have_previous) {  // first step since initialise() or a failed step
    s.z_previous = s.z;
    s.have_previous = true;
    return;
  }
  z_tmp_ = s.z;
  s.z *= 2.0;
  s.z -= s.z_previous;
  s.z_previous = z_tmp_;
}

Status InverseDynamicsSolver::solve() {
  ControllerState& s = state_;
  s.report.status = solve_newton(s.z, *this, settings_, s.newton, ws_, s.report);
  if (s.report.status != Status::Ok) s.have_previous = false;  // no extrapolation from a failed z
  return s.report.status;
}

// ---- the discretisation's memory ----------------------------------------------------------

void InverseDynamicsSolver::size_newton(int N) {
  const bool dense = settings_.linear_solver != LinearSolver::Sparse;
  const bool ordered = settings_.linear_solver == LinearSolver::Ordered;
  ws_.resize(N, dense, ordered);
  state_.newton.resize(N, dense, ordered);
}

void InverseDynamicsSolver::size_memory(int block) {
  block_ = block;
  state_.memory = Eigen::VectorXd::Zero(disc_.steps * block);
}

void InverseDynamicsSolver::history(int offset, VecOut out) const {
  disc_.history(state_.memory, block_, offset, out);
}

void InverseDynamicsSolver::push_memory() {
  disc_.push(state_.memory, state_.z.segment(memory_offset(), block_));
  refresh_history();
}

void InverseDynamicsSolver::start_memory(const std::vector<Eigen::VectorXd>& Q, int centre) {
  disc_.start(Q, centre, h_, state_.memory);
  refresh_history();
}

Eigen::VectorXd InverseDynamicsSolver::start_from(const detail::StartProblem& problem, double t0,
                                                  const Eigen::VectorXd& guess, int positions) {
  // The memory's velocities as the discretisation would have left them had the previous steps
  // been quasi-static too: backward Euler's y = (q(t0) - q(t0 - h)) / h. Any other value makes
  // the second differences of the next steps (the climber's acceleration) spike: a 2 mm/s
  // mismatch gives tens of N.
  const int back = disc_.start_back();
  const auto W = detail::start_stencil(problem, t0, h_, guess, back);
  std::vector<Eigen::VectorXd> Q(W.size());
  for (size_t j = 0; j < W.size(); ++j) Q[j] = W[j].head(positions);
  start_memory(Q, back);
  return W[back];
}

}  // namespace underact
