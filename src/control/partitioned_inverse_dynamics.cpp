// The paper's partitioned formulation (40)-(45): unknowns [q_u, y_u, u, lambda], the controlled
// coordinates q_c and their derivatives from the task in closed form.
#include "underact/control/partitioned_inverse_dynamics.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <random>

#include "consistent_start.hpp"
#include "underact/core/error.hpp"

namespace underact {

PartitionedInverseDynamics::PartitionedInverseDynamics(const Model& model, const Task& task,
                                                       const Gains& gains, double dt,
                                                       const NewtonSettings& settings,
                                                       const Discretisation& disc)
    : InverseDynamicsSolver(model, task, gains, dt, settings, disc) {
  validate_task(model, true);
  if (settings.linear_solver == LinearSolver::Sparse)
    throw Error(
        "the sparse linear solver works on the full formulation's Newton matrix (the "
        "partitioned one is dense through M^-1): use formulation: full",
        "newton.linear_solver");
  nc_ = static_cast<int>(task.controlled.size());
  nu_ = n_ - nc_;
  ic_ = task.controlled;
  iu_ = task.uncontrolled(n_);
  // Which constraints involve an uncontrolled coordinate: the union of Phi_q's uncontrolled
  // entries over a few random configurations near the initial one (an entry zero at all of them
  // is zero generically; the rest configuration itself may have exact zeros).
  {
    std::mt19937 rng(20111);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    Eigen::MatrixXd Pq(m_, n_), P = Eigen::MatrixXd::Zero(m_, n_);
    Eigen::VectorXd q(n_);
    for (int probe = 0; probe < 3; ++probe) {
      for (int i = 0; i < n_; ++i) q[i] = model.initial_positions()[i] + 0.05 * U(rng);
      model.constraint_jacobian(q, 0.0, Pq);
      P += Pq.cwiseAbs();
    }
    for (int r = 0; r < m_; ++r) {
      bool open = false;
      for (int j : iu_) open = open || P(r, j) != 0.0;
      (open ? open_rows_ : closed_rows_).push_back(r);
    }
  }
  const int k = static_cast<int>(closed_rows_.size());
  if (nc_ != l_ + k)
    throw Error("the partitioned formulation needs as many controlled coordinates as inputs (" +
                    std::to_string(l_) +
                    ") plus the geometric constraints they fix on their own (" + std::to_string(k) +
                    "): " + std::to_string(l_ + k) + ", got " + std::to_string(nc_),
                "task.controlled");
  N_ = 2 * nu_ + nc_ + static_cast<int>(open_rows_.size());
  Eigen::FullPivLU<Eigen::MatrixXd> mlu(model.mass_matrix());
  if (!mlu.isInvertible())
    throw Error(
        "the partitioned formulation needs an invertible mass matrix (use the full "
        "formulation)",
        "formulation");
  const Eigen::MatrixXd Minv = mlu.inverse();
  // Exact zeros of M^-1 follow from M's block structure (one block per body); entries at
  // round-off level of the largest are treated as zero too.
  const double minv_max = Minv.cwiseAbs().maxCoeff();
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i)
      if (std::abs(Minv(i, j)) > 1e-14 * minv_max) minv_nz_.push_back({i, j, Minv(i, j)});
  qu_hist_ = yu_hist_ = Eigen::VectorXd::Zero(nu_);
  size_memory(2 * nu_);
  state_.z = Eigen::VectorXd::Zero(N_);
  qc_ = yc_ = ac_ = Eigen::VectorXd::Zero(nc_);
  Phi_q_ = Eigen::MatrixXd::Zero(m_, n_);
  H_ = Eigen::MatrixXd::Zero(n_, l_);
  K1_ = K2_ = Eigen::MatrixXd::Zero(n_, n_);
  G_ = AG_ = Eigen::MatrixXd::Zero(n_, nu_);
  R_ = AR_ = tmp_n_ = Eigen::VectorXd::Zero(n_);
  phi_ = tmp_m_ = Eigen::VectorXd::Zero(m_);
  size_newton(N_);
  state_.z_previous = z_tmp_ = Eigen::VectorXd::Zero(N_);
  MH_ = Eigen::MatrixXd::Zero(n_, l_);
  MPt_ = Pt_ = Eigen::MatrixXd::Zero(n_, m_);
  MKD_ = Minv * gains.K_D;
  Eigen::MatrixXd KPu(n_, nu_), KDu(n_, nu_);
  for (int j = 0; j < nu_; ++j) {
    KPu.col(j) = gains.K_P.col(iu_[j]);
    KDu.col(j) = gains.K_D.col(iu_[j]);
  }
  KPu_ = SparseRows(KPu);
  KDu_ = SparseRows(KDu);
  KP_ = SparseRows(gains.K_P);
  KD_ = SparseRows(gains.K_D);
  c_step_ = Eigen::VectorXd::Zero(n_);
  passive_ = model.has_passive_forces();
  velocity_forces_ = model.has_velocity_forces();
  if (passive_) {
    Kq_ = Kv_ = Eigen::MatrixXd::Zero(n_, n_);
    Gv_ = AGv_ = Eigen::MatrixXd::Zero(n_, nu_);
  }
}

void PartitionedInverseDynamics::minv_times(const Eigen::MatrixXd& in, Eigen::MatrixXd& out) const {
  out.setZero();
  for (Eigen::Index c = 0; c < in.cols(); ++c) {
    const double* x = in.col(c).data();
    double* y = out.col(c).data();
    for (const auto& e : minv_nz_) y[e.row] += e.value * x[e.col];
  }
}

void PartitionedInverseDynamics::minv_times(const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
  out.setZero();
  for (const auto& e : minv_nz_) out[e.row] += e.value * in[e.col];
}

void PartitionedInverseDynamics::refresh_step_constants() {
  // -K_P (q^d - q) = K_P (q - S_c q_c^d) - K_P S_u q_u^d, likewise for K_D
  c_step_ = model_.gravity_force();
  tmp_n_ = state_.q_measured;
  for (int i = 0; i < nc_; ++i) tmp_n_[ic_[i]] -= qc_[i];
  KP_.add_product(tmp_n_, c_step_);
  tmp_n_ = state_.v_measured;
  for (int i = 0; i < nc_; ++i) tmp_n_[ic_[i]] -= yc_[i];
  KD_.add_product(tmp_n_, c_step_);
}

void PartitionedInverseDynamics::assemble(const VecIn& z, Eigen::VectorXd& q, Eigen::VectorXd& v,
                                          Eigen::VectorXd& u, Eigen::VectorXd& lambda) const {
  for (int i = 0; i < nc_; ++i) {
    q[ic_[i]] = qc_[i];
    v[ic_[i]] = yc_[i];
  }
  for (int j = 0; j < nu_; ++j) {
    q[iu_[j]] = z[j];
    v[iu_[j]] = z[nu_ + j];
  }
  u = z.segment(2 * nu_, l_);
  lambda = z.segment(2 * nu_ + l_, m_);
}

void PartitionedInverseDynamics::residual(const VecIn& z, VecOut F) {
  // the configuration, inputs and multipliers of z (the residual needs no velocities: they
  // enter through the step's constants and K_D S_u)
  for (int i = 0; i < nc_; ++i) wq_[ic_[i]] = qc_[i];
  for (int j = 0; j < nu_; ++j) wq_[iu_[j]] = z[j];
  wu_ = z.segment(2 * nu_, l_);
  wl_ = z.segment(2 * nu_ + l_, m_);
  const double t = state_.t;
  if (!open_rows_.empty()) model_.phi(wq_, t, phi_);  // (43) only
  // R = -Phi_q^T lambda + Q_g + H u - K_P (q^d - q) - K_D (y^d - q')    (41), (42)
  // matrix-free force products; the gains by their nonzeros
  R_ = c_step_;
  model_.constraint_forces(wq_, t, wl_, tmp_n_);
  R_ -= tmp_n_;
  model_.input_forces(wq_, wu_, tmp_n_);
  R_ += tmp_n_;
  if (passive_) {
    // the force elements at the desired state: q^d, and y^d from the task and z
    for (int i = 0; i < nc_; ++i) wv_[ic_[i]] = yc_[i];
    for (int j = 0; j < nu_; ++j) wv_[iu_[j]] = z[nu_ + j];
    model_.add_passive_forces(wq_, wv_, R_);
  }
  KPu_.subtract_product(z.head(nu_), R_);
  KDu_.subtract_product(z.segment(nu_, nu_), R_);
  minv_times(R_, AR_);
  for (int j = 0; j < nu_; ++j) {
    F[j] = z[j] - qu_hist_[j] - hb_ * z[nu_ + j];               // (40)
    F[nu_ + j] = z[nu_ + j] - yu_hist_[j] - hb_ * AR_[iu_[j]];  // (41)
  }
  for (int i = 0; i < nc_; ++i) F[2 * nu_ + i] = ac_[i] - AR_[ic_[i]];  // (42), S_c
  for (size_t r = 0; r < open_rows_.size(); ++r)                        // (43)
    F[2 * nu_ + nc_ + static_cast<int>(r)] = phi_[open_rows_[r]];
}

void PartitionedInverseDynamics::jacobian(const VecIn& z, MatOut J) {
  assemble(z, wq_, wv_, wu_, wl_);
  const double t = state_.t;
  model_.constraint_jacobian(wq_, t, Phi_q_);
  model_.input_matrix(wq_, H_);
  model_.dPhiT_lambda_dq(wq_, t, wl_, K1_);
  model_.dHu_dq(wq_, wu_, K2_);
  if (passive_) {
    // dQ_e/dq joins d(H u)/dq (both enter R with a plus sign); dQ_e/dy acts like -K_D
    model_.passive_force_derivatives(wq_, wv_, Kq_, Kv_);
    K2_ += Kq_;
    for (int k = 0; k < nu_; ++k) Gv_.col(k) = Kv_.col(iu_[k]);
    minv_times(Gv_, AGv_);
  }
  // G = (d(Phi_q^T lambda - H u)/dq + K_P) S_u: (45) needs only the uncontrolled columns
  for (int k = 0; k < nu_; ++k)
    G_.col(k) = K1_.col(iu_[k]) - K2_.col(iu_[k]) + gains_.K_P.col(iu_[k]);
  minv_times(G_, AG_);
  minv_times(H_, MH_);
  Pt_ = Phi_q_.transpose();
  minv_times(Pt_, MPt_);
  J.setZero();
  const int cu = 2 * nu_, cl = 2 * nu_ + l_;
  for (int j = 0; j < nu_; ++j) {
    J(j, j) = 1.0;
    J(j, nu_ + j) = -hb_;
    const int r = nu_ + j, a = iu_[j];
    for (int k = 0; k < nu_; ++k) {
      J(r, k) = hb_ * AG_(a, k);
      J(r, nu_ + k) = (j == k ? 1.0 : 0.0) + hb_ * MKD_(a, iu_[k]);
      if (velocity_forces_) J(r, nu_ + k) -= hb_ * AGv_(a, k);
    }
    for (int c = 0; c < l_; ++c) J(r, cu + c) = -hb_ * MH_(a, c);
    for (int c = 0; c < m_; ++c) J(r, cl + c) = hb_ * MPt_(a, c);
  }
  for (int i = 0; i < nc_; ++i) {
    const int r = 2 * nu_ + i, a = ic_[i];
    for (int k = 0; k < nu_; ++k) {
      J(r, k) = AG_(a, k);
      J(r, nu_ + k) = MKD_(a, iu_[k]);
      if (velocity_forces_) J(r, nu_ + k) -= AGv_(a, k);
    }
    for (int c = 0; c < l_; ++c) J(r, cu + c) = -MH_(a, c);
    for (int c = 0; c < m_; ++c) J(r, cl + c) = MPt_(a, c);
  }
  for (size_t r = 0; r < open_rows_.size(); ++r)
    for (int k = 0; k < nu_; ++k)
      J(2 * nu_ + nc_ + static_cast<int>(r), k) = Phi_q_(open_rows_[r], iu_[k]);
}

void PartitionedInverseDynamics::start_at(double t0) {
  // Quasi-static start (consistent_start.hpp): M a + Phi_q^T lambda - Q_g - H u = 0 and phi = 0
  // determine w = (q_u, u, lambda), n + m equations in n_u + l + m = n + m unknowns, for given
  // accelerations a; q_c from the task.
  auto config = [&](double t, const Eigen::VectorXd& w) {
    Eigen::VectorXd q(n_), qc(nc_);
    task_.controlled_coordinates(t, 0, qc);
    for (int i = 0; i < nc_; ++i) q[ic_[i]] = qc[i];
    for (int j = 0; j < nu_; ++j) q[iu_[j]] = w[j];
    return q;
  };
  // The uncontrolled columns of Phi_q, which the least-change corrections act on.
  auto uncontrolled = [&](const Eigen::MatrixXd& Pq) {
    Eigen::MatrixXd Au(m_, nu_);
    for (int j = 0; j < nu_; ++j) Au.col(j) = Pq.col(iu_[j]);
    return Au;
  };
  detail::StartProblem problem;
  problem.positions = config;
  problem.consistent = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v_est,
                           const Eigen::VectorXd& a_est) {
    Eigen::VectorXd yc(nc_), ac(nc_), v = v_est, a = a_est, pt(m_), gam(m_);
    task_.controlled_coordinates(t, 1, yc);
    task_.controlled_coordinates(t, 2, ac);
    Eigen::MatrixXd Pq(m_, n_);
    model_.constraint_jacobian(q, t, Pq);
    model_.phi_t(q, t, pt);
    const Eigen::MatrixXd Au = uncontrolled(Pq);
    for (int i = 0; i < nc_; ++i) v[ic_[i]] = yc[i];
    const Eigen::VectorXd dv = detail::min_norm_correction(Au, -pt - Pq * v);
    for (int j = 0; j < nu_; ++j) v[iu_[j]] += dv[j];
    model_.gamma(q, v, t, gam);
    for (int i = 0; i < nc_; ++i) a[ic_[i]] = ac[i];
    const Eigen::VectorXd da = detail::min_norm_correction(Au, -gam - Pq * a);
    for (int j = 0; j < nu_; ++j) a[iu_[j]] += da[j];
    return detail::Motion{v, a};
  };
  problem.solve = [&](double t, const Eigen::VectorXd& w, const detail::Motion& motion) {
    const Eigen::VectorXd Ma = model_.mass_matrix() * motion.a;
    return detail::solve_start_system(
        w,
        [&](const Eigen::VectorXd& ww, Eigen::VectorXd& F, Eigen::MatrixXd& J) {
          const Eigen::VectorXd q = config(t, ww);
          const Eigen::VectorXd u = ww.segment(nu_, l_), lam = ww.segment(nu_ + l_, m_);
          Eigen::MatrixXd Pq(m_, n_), H(n_, l_), K1(n_, n_), K2(n_, n_);
          Eigen::VectorXd ph(m_);
          model_.constraint_jacobian(q, t, Pq);
          model_.input_matrix(q, H);
          model_.phi(q, t, ph);
          model_.dPhiT_lambda_dq(q, t, lam, K1);
          model_.dHu_dq(q, u, K2);
          const int mo = static_cast<int>(open_rows_.size());
          F.resize(n_ + mo);
          F.head(n_) = Ma + Pq.transpose() * lam - model_.gravity_force() - H * u;
          detail::subtract_passive_forces(model_, q, motion.v, F, K2);
          for (int r = 0; r < mo; ++r) F[n_ + r] = ph[open_rows_[r]];
          J = Eigen::MatrixXd::Zero(n_ + mo, nu_ + l_ + m_);
          const Eigen::MatrixXd K = K1 - K2;
          for (int j = 0; j < nu_; ++j) {
            J.block(0, j, n_, 1) = K.col(iu_[j]);
            for (int r = 0; r < mo; ++r) J(n_ + r, j) = Pq(open_rows_[r], iu_[j]);
          }
          J.block(0, nu_, n_, l_) = -H;
          J.block(0, nu_ + l_, n_, m_) = Pq.transpose();
        },
        "partitioned");
  };
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(nu_ + l_ + m_);
  for (int j = 0; j < nu_; ++j) guess[j] = model_.initial_positions()[iu_[j]];
  const Eigen::VectorXd w0 = start_from(problem, t0, guess, nu_);
  ControllerState& s = state_;
  s.t = s.t_start = t0;
  s.steps = 0;
  task_.controlled_state(t0, qc_, yc_, ac_, &p_check_);
  refresh_step_constants();
  s.z.segment(0, 2 * nu_) = s.memory.head(2 * nu_);
  s.z.segment(2 * nu_, l_) = w0.segment(nu_, l_);
  s.z.segment(2 * nu_ + l_, m_) = w0.segment(nu_ + l_, m_);
  assemble(s.z, s.q_desired, s.v_desired, s.u, s.lambda);
  begin_run();
  if (const int k = unmet_output(); k >= 0)
    throw Error("the controlled coordinates do not meet servo output '" + model_.outputs()[k].name +
                    "' at t = " + std::to_string(t0) +
                    " s: h(q^d) - p = " + std::to_string(h_check_[k] - p_check_[k]) +
                    " (q_c must solve the servo constraints together with phi = 0)",
                "task.controlled");
  if (const int r = unmet_constraint(); r >= 0)
    throw Error("the controlled coordinates do not satisfy geometric constraint '" +
                    model_.constraint_names()[r] + "' at t = " + std::to_string(t0) +
                    " s, which they fix on their own (q_c must solve the servo constraints "
                    "together with phi = 0)",
                "task.controlled");
  check_tensions();
}

void PartitionedInverseDynamics::warm_start_positions() {
  state_.z.head(nu_) = qu_hist_ + hb_ * state_.z.segment(nu_, nu_);
}

void PartitionedInverseDynamics::take_solution() {
  ControllerState& s = state_;
  assemble(s.z, s.q_desired, s.v_desired, s.u, s.lambda);
}

int PartitionedInverseDynamics::unmet_constraint() {
  // The closed rows depend on q_c alone. A consistent q_c map meets them to round-off, a wrong
  // one misses by a motion's size; phi is in m or m^2, hence the scale of the positions.
  if (closed_rows_.empty()) return -1;
  model_.phi(state_.q_desired, state_.t, tmp_m_);
  const double scale = std::max(1.0, state_.q_desired.cwiseAbs().maxCoeff());
  for (int r : closed_rows_)
    if (!(std::abs(tmp_m_[r]) <= 1e-9 * scale * scale)) return r;
  return -1;
}

bool PartitionedInverseDynamics::solution_holds() {
  ControllerState& s = state_;
  s.report.unmet_output = unmet_output();
  if (s.report.unmet_output < 0) s.report.unmet_constraint = unmet_constraint();
  if (s.report.unmet_output < 0 && s.report.unmet_constraint < 0) return true;
  s.report.status = Status::OutputMismatch;
  s.have_previous = false;
  return false;
}

void PartitionedInverseDynamics::refresh_step() {
  if (off_schedule())
    task_.controlled_state_along(clock_, qc_, yc_, ac_, &p_check_);
  else
    task_.controlled_state(state_.t, qc_, yc_, ac_, &p_check_);
  refresh_step_constants();
}

void PartitionedInverseDynamics::input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const {
  // R depends on the measurement through K_P q + K_D q' (refresh_step_constants): the rows (41)
  // carry -beta h M^-1 of it on the uncontrolled coordinates, the rows (42) -M^-1 on the
  // controlled; memory block j enters (40) and (41) with -a_j I.
  Eigen::MatrixXd MK(n_, n_), K = gains_.K_P;
  F_q.setZero();
  F_v.setZero();
  F_mem.setZero();
  for (int pass = 0; pass < 2; ++pass) {
    minv_times(K, MK);
    MatOut F = pass == 0 ? F_q : F_v;
    for (int j = 0; j < nu_; ++j) F.row(nu_ + j) = -hb_ * MK.row(iu_[j]);
    for (int i = 0; i < nc_; ++i) F.row(2 * nu_ + i) = -MK.row(ic_[i]);
    K = gains_.K_D;
  }
  for (int b = 0; b < disc_.steps; ++b)
    for (int j = 0; j < 2 * nu_; ++j) F_mem(j, b * block_ + j) = -disc_.a[b];
}

void PartitionedInverseDynamics::refresh_history() {
  history(0, qu_hist_);
  history(nu_, yu_hist_);
}

void PartitionedInverseDynamics::desired_selection(MatOut Sq, MatOut Sv) const {
  // q_c^d, y_c^d come from the task, not from z
  Sq.setZero();
  Sv.setZero();
  for (int j = 0; j < nu_; ++j) {
    Sq(iu_[j], j) = 1.0;
    Sv(iu_[j], nu_ + j) = 1.0;
  }
}

}  // namespace underact
