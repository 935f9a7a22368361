// What both formulations share: construction, the step's frame (measurements, warm start,
// Newton), the discretisation's memory and its start, and the failure messages.
#include "underact/control/inverse_dynamics.hpp"

#include <cmath>
#include <cstdio>

#include "consistent_start.hpp"
#include "sparse_newton.hpp"
#include "underact/core/error.hpp"

namespace underact {

Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Kt) {
  const int n = model.n(), l = model.l();
  if (Kt.rows() != l || Kt.cols() != n)
    throw Error("Ktilde must be l x n = " + std::to_string(l) + " x " + std::to_string(n),
                "controller.gains.K_tilde");
  auto diag = [&](const Eigen::VectorXd& v, const char* f) {
    if (v.size() == 1) return Eigen::VectorXd(Eigen::VectorXd::Constant(l, v[0]));
    if (v.size() != l) throw Error("needs 1 or l = " + std::to_string(l) + " entries", f);
    return v;
  };
  Eigen::MatrixXd H0(n, l);
  model.input_matrix(q0, H0);
  Gains g;
  g.K_P = H0 * diag(P, "controller.gains.P").asDiagonal() * Kt;
  g.K_D = H0 * diag(D, "controller.gains.D").asDiagonal() * Kt;
  return g;
}

ServoConstraints default_servo_constraints(const Discretisation& d) {
  return d.kind == DiscretisationKind::BackwardEuler ? ServoConstraints::Position
                                                     : ServoConstraints::MinimalExtension;
}

InverseDynamicsSolver::InverseDynamicsSolver(const Model& model, const Task& task,
                                             const Gains& gains, double dt,
                                             const NewtonSettings& settings,
                                             const Discretisation& disc)
    : model_(model), task_(task), gains_(gains), h_(dt), settings_(settings), disc_(disc) {
  settings_.validate();
  if (!(dt > 0.0) || !std::isfinite(dt)) throw Error("must be positive", "controller.dt");
  hb_ = disc_.beta * h_;
  n_ = model.n();
  m_ = model.m();
  l_ = model.l();
  if (gains.K_P.rows() != n_ || gains.K_P.cols() != n_ || gains.K_D.rows() != n_ ||
      gains.K_D.cols() != n_)
    throw Error("gain matrices must be n x n", "controller.gains");
  qm_ = vm_ = qd_ = vd_ = Eigen::VectorXd::Zero(n_);
  u_ = Eigen::VectorXd::Zero(l_);
  lambda_ = Eigen::VectorXd::Zero(m_);
  h_check_ = p_check_ = Eigen::VectorXd::Zero(model.output_count());
}

bool InverseDynamicsSolver::begin_step(const VecIn& q_measured, const VecIn& v_measured) {
  report_.slack_input = -1;
  report_.unmet_output = -1;
  if (!q_measured.allFinite() || !v_measured.allFinite()) {
    report_.status = Status::NonFinite;
    return false;
  }
  qm_ = q_measured;
  vm_ = v_measured;
  t_ += h_;
  return true;
}

int InverseDynamicsSolver::unmet_output() {
  // h(q^d) - p(t) against 1e-6 max(1, |p|): a consistent q_c map meets the outputs to the
  // Newton tolerance (~1e-10 m); a wrong one misses by the size of a motion.
  model_.outputs(qd_, h_check_);
  for (int k = 0; k < p_check_.size(); ++k)
    if (!(std::abs(h_check_[k] - p_check_[k]) <= 1e-6 * std::max(1.0, std::abs(p_check_[k]))))
      return k;
  return -1;
}

void InverseDynamicsSolver::check_tensions() {
  if (const int k = model_.slack_input(u_); k >= 0) {
    report_.status = Status::SlackCable;
    report_.slack_input = k;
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
  if (status == Status::OutputMismatch && r.unmet_output >= 0)
    return "the controlled coordinates (task.controlled) do not meet servo output '" +
           c.model().outputs()[r.unmet_output].name + "'" + at +
           ": q_c must solve the servo constraints with phi = 0";
  return std::string("controller step failed (") + name_of(status) + ", residual " +
         num(r.residual) + " after " + std::to_string(r.iterations) + " iterations)" + at;
}

void InverseDynamicsSolver::set_newton_settings(const NewtonSettings& settings) {
  settings.validate();
  if (settings.linear_solver != settings_.linear_solver)
    throw Error("the linear solver is fixed when the solver is built",
                "controller.newton.linear_solver");
  settings_ = settings;
  ws_.scaled = ws_.factored = false;
}

Eigen::MatrixXd InverseDynamicsSolver::sparse_jacobian_dense(const VecIn& z) {
  if (!ws_.sparse)
    throw Error("the solver was not built with the sparse linear solver",
                "controller.newton.linear_solver");
  jacobian_values(z, ws_.sparse->J.valuePtr());
  return Eigen::MatrixXd(ws_.sparse->J);
}

void InverseDynamicsSolver::extrapolate() {
  if (!have_last_) {  // first step since initialise() or set_memory()
    z_last_ = z_;
    have_last_ = true;
    return;
  }
  z_tmp_ = z_;
  z_ *= 2.0;
  z_ -= z_last_;
  z_last_ = z_tmp_;
}

Status InverseDynamicsSolver::solve() {
  report_.status = solve_newton(z_, *this, settings_, ws_, report_);
  if (report_.status != Status::Ok) have_last_ = false;  // no extrapolation from a failed z
  return report_.status;
}

// ---- the discretisation's memory ----------------------------------------------------------

void InverseDynamicsSolver::size_memory(int block) {
  block_ = block;
  mem_ = Eigen::VectorXd::Zero(disc_.steps * block);
}

void InverseDynamicsSolver::history(int offset, VecOut out) const {
  disc_.history(mem_, block_, offset, out);
}

void InverseDynamicsSolver::push_memory() {
  disc_.push(mem_, z_.segment(memory_offset(), block_));
  refresh_history();
}

void InverseDynamicsSolver::start_memory(const std::vector<Eigen::VectorXd>& Q, int centre) {
  disc_.start(Q, centre, h_, mem_);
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

void InverseDynamicsSolver::set_memory(double t, const VecIn& memory, const VecIn& z) {
  t_ = t;
  ws_.scaled = ws_.factored = false;
  have_last_ = false;
  mem_ = memory;
  z_ = z;
  refresh_history();
}

}  // namespace underact
