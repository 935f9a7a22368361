// The projected servo constraints: the constraints at position, velocity and acceleration level,
// the difference equations in the directions the kinetic energy makes normal to them
// (docs/control.md, "Servo constraints without a choice of coordinates").
#include "underact/control/projected_inverse_dynamics.hpp"

#include "consistent_start.hpp"
#include "underact/core/error.hpp"

namespace underact {

ProjectedInverseDynamics::ProjectedInverseDynamics(const Model& model, const Task& task,
                                                   const Gains& gains, double dt,
                                                   const NewtonSettings& settings,
                                                   const Discretisation& disc)
    : InverseDynamicsSolver(model, task, gains, dt, settings, disc) {
  validate_task(model, false);
  if (settings.linear_solver == LinearSolver::Sparse)
    throw Error("servo_constraints: projected works with the dense linear solver only",
                "newton.linear_solver");
  r_ = m_ + l_;
  ca_ = 2 * n_ + r_;
  cmu_ = 3 * n_ + r_;
  cnu_ = 3 * n_ + 2 * r_;
  const int N = 3 * n_ + 3 * r_;
  q_hist_ = y_hist_ = tmp_n_ = fc_ = dq_ = mu_f_ = Eigen::VectorXd::Zero(n_);
  p_ = pd_ = pdd_ = tmp_l_ = Eigen::VectorXd::Zero(l_);
  phi_ = jv_ = ja_ = gam_ = pt_ = Eigen::VectorXd::Zero(m_);
  Phi_q_ = Vq_ = Aq_ = Gy_ = Eigen::MatrixXd::Zero(m_, n_);
  H_ = Eigen::MatrixXd::Zero(n_, l_);
  K1_ = K2_ = Kmu_ = Knu_ = Eigen::MatrixXd::Zero(n_, n_);
  passive_ = model.has_passive_forces();
  if (passive_) Kq_ = Kv_ = Eigen::MatrixXd::Zero(n_, n_);
  rates_.resize(n_, m_);
  size_memory(2 * n_);
  state_.z = Eigen::VectorXd::Zero(N);
  size_newton(N);
  state_.z_previous = z_tmp_ = Eigen::VectorXd::Zero(N);
  M_rows_ = SparseRows(model.mass_matrix());
  KP_rows_ = SparseRows(gains.K_P);
  KD_rows_ = SparseRows(gains.K_D);
  Ah_rows_ = SparseRows(model.output_matrix());
  AhT_rows_ = SparseRows(model.output_matrix().transpose());
}

void ProjectedInverseDynamics::refresh_history() {
  history(0, q_hist_);
  history(n_, y_hist_);
}

void ProjectedInverseDynamics::residual(const VecIn& z, VecOut F) {
  const auto q = z.segment(0, n_), y = z.segment(n_, n_), a = z.segment(ca_, n_);
  const auto u = z.segment(2 * n_, l_), lam = z.segment(2 * n_ + l_, m_);
  const auto mu = z.segment(cmu_, r_), nu = z.segment(cnu_, r_);
  const double t = state_.t;
  // phi, Phi_q y, Phi_q a, gamma(q, y) and Phi_q^T lambda from one call per constraint
  model_.constraint_residual_terms(q, t, y, a, lam, phi_, jv_, ja_, gam_, fc_);
  model_.phi_t(q, t, pt_);
  // M (q - q_h - beta h y) + R^T mu and M (y - y_h - beta h a) + R^T nu
  auto F1 = F.segment(0, n_), F2 = F.segment(n_, n_), F3 = F.segment(2 * n_, n_);
  dq_ = q - q_hist_ - hb_ * y;
  M_rows_.product(dq_, F1);
  model_.constraint_forces(q, t, mu.head(m_), mu_f_);
  F1 += mu_f_;
  AhT_rows_.add_product(mu.tail(l_), F1);
  dq_ = y - y_hist_ - hb_ * a;
  M_rows_.product(dq_, F2);
  model_.constraint_forces(q, t, nu.head(m_), mu_f_);
  F2 += mu_f_;
  AhT_rows_.add_product(nu.tail(l_), F2);
  // the equations of motion at the desired state, with the feedback
  M_rows_.product(a, F3);
  F3 += fc_;
  F3 -= model_.gravity_force();
  model_.input_forces(q, u, tmp_n_);
  F3 -= tmp_n_;
  if (passive_) {
    model_.passive_forces(q, y, tmp_n_);
    F3 -= tmp_n_;
  }
  if (KP_rows_.nonzeros() > 0) {
    tmp_n_ = q - state_.q_measured;
    KP_rows_.add_product(tmp_n_, F3);
  }
  if (KD_rows_.nonzeros() > 0) {
    tmp_n_ = y - state_.v_measured;
    KD_rows_.add_product(tmp_n_, F3);
  }
  // the constraints at position, velocity and acceleration level
  const int c4 = 3 * n_, c5 = 3 * n_ + r_, c6 = 3 * n_ + 2 * r_;
  const Eigen::VectorXd& b_h = model_.output_offset();
  F.segment(c4, m_) = phi_;
  Ah_rows_.product(q, tmp_l_);
  for (int k = 0; k < l_; ++k) F[c4 + m_ + k] = (tmp_l_[k] + b_h[k]) - p_[k];
  F.segment(c5, m_) = jv_ + pt_;
  Ah_rows_.product(y, tmp_l_);
  for (int k = 0; k < l_; ++k) F[c5 + m_ + k] = tmp_l_[k] - pd_[k];
  F.segment(c6, m_) = ja_ + gam_;
  Ah_rows_.product(a, tmp_l_);
  for (int k = 0; k < l_; ++k) F[c6 + m_ + k] = tmp_l_[k] - pdd_[k];
}

void ProjectedInverseDynamics::jacobian(const VecIn& z, MatOut J) {
  const auto q = z.segment(0, n_), y = z.segment(n_, n_), a = z.segment(ca_, n_);
  wq_ = q;
  wu_ = z.segment(2 * n_, l_);
  wl_ = z.segment(2 * n_ + l_, m_);
  const double t = state_.t;
  model_.constraint_jacobian(wq_, t, Phi_q_);
  model_.input_matrix(wq_, H_);
  model_.dPhiT_lambda_dq(wq_, t, wl_, K1_);
  model_.dHu_dq(wq_, wu_, K2_);
  model_.dPhiT_lambda_dq(wq_, t, z.segment(cmu_, m_), Kmu_);
  model_.dPhiT_lambda_dq(wq_, t, z.segment(cnu_, m_), Knu_);
  if (passive_) {
    model_.passive_force_derivatives(wq_, y, Kq_, Kv_);
    K2_ += Kq_;
  }
  if (m_ > 0) constraint_rate_derivatives(model_, t, q, y, a, Vq_, Aq_, Gy_, rates_);
  const Eigen::MatrixXd &M = model_.mass_matrix(), &A = model_.output_matrix();
  const int c4 = 3 * n_, c5 = 3 * n_ + r_, c6 = 3 * n_ + 2 * r_;
  J.setZero();
  // M (q - q_h - beta h y) + R^T mu
  J.block(0, 0, n_, n_) = M + Kmu_;
  J.block(0, n_, n_, n_) = -hb_ * M;
  J.block(0, cmu_, n_, m_) = Phi_q_.transpose();
  J.block(0, cmu_ + m_, n_, l_) = A.transpose();
  // M (y - y_h - beta h a) + R^T nu
  J.block(n_, 0, n_, n_) = Knu_;
  J.block(n_, n_, n_, n_) = M;
  J.block(n_, ca_, n_, n_) = -hb_ * M;
  J.block(n_, cnu_, n_, m_) = Phi_q_.transpose();
  J.block(n_, cnu_ + m_, n_, l_) = A.transpose();
  // the equations of motion
  J.block(2 * n_, 0, n_, n_) = K1_ - K2_ + gains_.K_P;
  J.block(2 * n_, n_, n_, n_) = gains_.K_D;
  if (passive_) J.block(2 * n_, n_, n_, n_) -= Kv_;
  J.block(2 * n_, 2 * n_, n_, l_) = -H_;
  J.block(2 * n_, 2 * n_ + l_, n_, m_) = Phi_q_.transpose();
  J.block(2 * n_, ca_, n_, n_) = M;
  // the constraints
  J.block(c4, 0, m_, n_) = Phi_q_;
  J.block(c4 + m_, 0, l_, n_) = A;
  J.block(c5, 0, m_, n_) = Vq_;
  J.block(c5, n_, m_, n_) = Phi_q_;
  J.block(c5 + m_, n_, l_, n_) = A;
  J.block(c6, 0, m_, n_) = Aq_;
  J.block(c6, n_, m_, n_) = Gy_;
  J.block(c6, ca_, m_, n_) = Phi_q_;
  J.block(c6 + m_, ca_, l_, n_) = A;
}

void ProjectedInverseDynamics::start_at(double t0) {
  // the full formulation's quasi-static start (consistent_start.hpp)
  const detail::StartProblem problem = detail::full_start_problem(model_, task_);
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n_ + l_ + m_);
  guess.head(n_) = model_.initial_positions();
  const Eigen::VectorXd w = start_from(problem, t0, guess, n_);
  ControllerState& s = state_;
  s.t = s.t_start = t0;
  s.steps = 0;
  task_.desired_outputs(t0, p_, &pd_, &pdd_);
  s.z.setZero();  // the accelerations and the projection's multipliers: Newton's first update
  s.z.head(2 * n_) = s.memory.head(2 * n_);
  s.z.segment(2 * n_, l_) = w.segment(n_, l_);
  s.z.segment(2 * n_ + l_, m_) = w.tail(m_);
  s.q_desired = s.z.head(n_);
  s.v_desired = s.z.segment(n_, n_);
  s.u = w.segment(n_, l_);
  s.lambda = w.tail(m_);
  begin_run();
  check_tensions();
}

void ProjectedInverseDynamics::warm_start_positions() {
  state_.z.head(n_) = q_hist_ + hb_ * state_.z.segment(n_, n_);
}

void ProjectedInverseDynamics::take_solution() {
  ControllerState& s = state_;
  s.q_desired = s.z.head(n_);
  s.v_desired = s.z.segment(n_, n_);
  s.u = s.z.segment(2 * n_, l_);
  s.lambda = s.z.segment(2 * n_ + l_, m_);
}

void ProjectedInverseDynamics::refresh_step() {
  if (off_schedule())
    task_.desired_outputs_along(clock_, p_, &pd_, &pdd_);
  else
    task_.desired_outputs(state_.t, p_, &pd_, &pdd_);
}

void ProjectedInverseDynamics::input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const {
  // K_P (q - q_m) + K_D (y - v_m) in the equations of motion; memory block j enters the
  // history terms q_h and y_h with a_j, through -M
  const Eigen::MatrixXd& M = model_.mass_matrix();
  F_q.setZero();
  F_v.setZero();
  F_mem.setZero();
  F_q.middleRows(2 * n_, n_) = -gains_.K_P;
  F_v.middleRows(2 * n_, n_) = -gains_.K_D;
  for (int b = 0; b < disc_.steps; ++b) {
    F_mem.block(0, b * block_, n_, n_) = -disc_.a[b] * M;
    F_mem.block(n_, b * block_ + n_, n_, n_) = -disc_.a[b] * M;
  }
}

double ProjectedInverseDynamics::split_condition() const {
  Eigen::MatrixXd rows(r_, n_), Pq(m_, n_);
  model_.constraint_jacobian(state_.q_desired, state_.t, Pq);
  rows << Pq, model_.output_matrix();
  return condition_number(rows);
}

void ProjectedInverseDynamics::desired_selection(MatOut Sq, MatOut Sv) const {
  Sq.setZero();
  Sv.setZero();
  Sq.leftCols(n_).setIdentity();
  Sv.middleCols(n_, n_).setIdentity();
}

}  // namespace underact
