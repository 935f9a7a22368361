// The full formulation: all coordinates, their velocities, the inputs and the multipliers
// unknown, the servo constraints as algebraic equations, at position level or by the minimal
// extension (docs/control.md, "No round-off floor").
#include "underact/control/full_inverse_dynamics.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "consistent_start.hpp"
#include "sparse_newton.hpp"
#include "underact/core/error.hpp"

namespace underact {

FullInverseDynamics::FullInverseDynamics(const Model& model, const Task& task, const Gains& gains,
                                         double dt, const NewtonSettings& settings,
                                         const Discretisation& disc, ServoConstraints servo,
                                         const std::vector<int>& prescribed)
    : InverseDynamicsSolver(model, task, gains, dt, settings, disc), servo_(servo) {
  validate_task(model, false);
  free_.assign(n_, 1);
  if (servo_ == ServoConstraints::FullExtension) {
    me_ = m_;
    if (settings.linear_solver == LinearSolver::Sparse)
      throw Error("servo_constraints: full_extension works with the dense linear solver only",
                  "newton.linear_solver");
  }
  if (servo_ != ServoConstraints::Position && l_ + me_ > 0) {
    // The prescribed coordinates: l (+ m) columns of A (of [Phi_q; A] at the initial positions)
    // chosen by column-pivoted QR (the best conditioned block it finds greedily); the block
    // must be invertible, which independent outputs (and constraints) guarantee for some choice.
    Eigen::MatrixXd A(me_ + l_, n_);
    A.bottomRows(l_) = model.output_matrix();
    if (me_ > 0) {
      Eigen::MatrixXd Pq(m_, n_);
      model.constraint_jacobian(model.initial_positions(), 0.0, Pq);
      A.topRows(m_) = Pq;
    }
    if (!prescribed.empty()) {
      // the scenario's choice: m + l (or l) distinct coordinates whose block is invertible
      if (static_cast<int>(prescribed.size()) != me_ + l_)
        throw Error("the " + std::string(name_of(servo_)) + " prescribes " +
                        std::to_string(me_ + l_) + " coordinates (" + (me_ > 0 ? "m + l" : "l") +
                        "), " + std::to_string(prescribed.size()) + " given",
                    "prescribed");
      Eigen::MatrixXd block(me_ + l_, me_ + l_);
      for (int c = 0; c < me_ + l_; ++c) {
        const int i = prescribed[static_cast<size_t>(c)];
        if (i < 0 || i >= n_) throw Error("coordinate index out of range", "prescribed");
        if (!free_[i])
          throw Error("coordinate '" + model.coordinate_names()[i] + "' is given twice",
                      "prescribed");
        free_[i] = 0;
        ic_.push_back(i);
        block.col(c) = A.col(i);
      }
      const double cond = condition_number(block);
      if (!(cond < 1e12))
        throw Error("the prescribed coordinates' block of " +
                        std::string(me_ > 0 ? "[Phi_q; A_h]" : "A_h") +
                        " is singular at the initial positions (condition " + number_text(cond) +
                        "): the constraints and outputs do not fix these coordinates",
                    "prescribed");
    } else {
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
      if (qr.rank() < me_ + l_)
        throw Error(me_ > 0 ? "the full extension needs servo outputs independent of each other "
                              "and of the geometric constraints (rank of [Phi_q; A] " +
                                  std::to_string(qr.rank()) + " < m + l = " +
                                  std::to_string(me_ + l_) + " at the initial positions)"
                            : "the minimal extension needs independent servo outputs (rank of A " +
                                  std::to_string(qr.rank()) + " < l = " + std::to_string(l_) + ")",
                    "servo_constraints");
      for (int c = 0; c < me_ + l_; ++c) {
        ic_.push_back(qr.colsPermutation().indices()[c]);
        free_[ic_.back()] = 0;
      }
    }
  }
  for (int i = 0; i < n_; ++i)
    if (free_[i]) free_list_.push_back(i);
  Vq_ = Aq_ = Gy_ = Eigen::MatrixXd::Zero(me_, n_);
  pt_ = gam_ = vm_ = vp_ = Eigen::VectorXd::Zero(me_);
  rates_.resize(me_ > 0 ? n_ : 0, me_);
  const int ne = static_cast<int>(ic_.size());
  N_ = 2 * n_ + l_ + m_ + ne;
  q_hist_ = y_hist_ = tmp_n_ = fc_ = acc_ = Eigen::VectorXd::Zero(n_);
  state_.z = Eigen::VectorXd::Zero(N_);
  p_ = pd_ = pdd_ = hq_ = tmp_l_ = Eigen::VectorXd::Zero(l_);
  phi_ = Eigen::VectorXd::Zero(m_);
  Phi_q_ = Eigen::MatrixXd::Zero(m_, n_);
  H_ = Eigen::MatrixXd::Zero(n_, l_);
  K1_ = K2_ = Eigen::MatrixXd::Zero(n_, n_);
  passive_ = model.has_passive_forces();
  if (passive_) Kq_ = Kv_ = Eigen::MatrixXd::Zero(n_, n_);
  size_memory(2 * n_);
  size_newton(N_);
  state_.z_previous = z_tmp_ = Eigen::VectorXd::Zero(N_);
  M_rows_ = SparseRows(model.mass_matrix());
  KP_rows_ = SparseRows(gains.K_P);
  KD_rows_ = SparseRows(gains.K_D);
  Ah_rows_ = SparseRows(model.output_matrix());
  if (settings.linear_solver == LinearSolver::Sparse) build_sparse_pattern();
}

double FullInverseDynamics::split_condition() const {
  if (ic_.empty()) return std::numeric_limits<double>::quiet_NaN();
  const int r = static_cast<int>(ic_.size());
  Eigen::MatrixXd rows(r, n_), block(r, r);
  rows.bottomRows(l_) = model_.output_matrix();
  if (me_ > 0) {
    Eigen::MatrixXd Pq(m_, n_);
    model_.constraint_jacobian(state_.q_desired, state_.t, Pq);
    rows.topRows(m_) = Pq;
  }
  for (int c = 0; c < r; ++c) block.col(c) = rows.col(ic_[static_cast<size_t>(c)]);
  return condition_number(block);
}

void FullInverseDynamics::refresh_history() {
  history(0, q_hist_);
  history(n_, y_hist_);
}

void FullInverseDynamics::build_sparse_pattern() {
  // Structural nonzeros of the configuration-dependent blocks, from the union over a few
  // random configurations near the initial one with random multipliers and inputs (an entry
  // that vanishes at all of them is zero generically; the exact rest configuration is avoided,
  // where e.g. a vertical cable's projector has exact zeros).
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m_, n_), H = Eigen::MatrixXd::Zero(n_, l_),
                  K = Eigen::MatrixXd::Zero(n_, n_), KV = Eigen::MatrixXd::Zero(n_, n_);
  {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    Eigen::MatrixXd Pq(m_, n_), Hq(n_, l_), K1(n_, n_), K2(n_, n_);
    Eigen::VectorXd q(n_), lam(m_), u(l_);
    for (int probe = 0; probe < 3; ++probe) {
      for (int i = 0; i < n_; ++i) q[i] = model_.initial_positions()[i] + 0.05 * U(rng);
      for (int i = 0; i < m_; ++i) lam[i] = 1.0 + U(rng);
      for (int i = 0; i < l_; ++i) u[i] = 1.0 + U(rng);
      model_.constraint_jacobian(q, 0.0, Pq);
      model_.input_matrix(q, Hq);
      model_.dPhiT_lambda_dq(q, 0.0, lam, K1);
      model_.dHu_dq(q, u, K2);
      P += Pq.cwiseAbs();
      H += Hq.cwiseAbs();
      K += K1.cwiseAbs() + K2.cwiseAbs();
      if (passive_) model_.add_passive_force_pattern(q, K, KV);  // a slack cable's too
    }
  }
  const Eigen::MatrixXd& M = model_.mass_matrix();
  const Eigen::MatrixXd& A = model_.output_matrix();
  const int ne = static_cast<int>(ic_.size()), ca = 2 * n_ + l_ + m_;  // a_c's columns
  using Entry = SparseNewton::Entry;
  std::vector<Entry> entries;
  std::vector<Eigen::Triplet<double>> trip;
  auto add = [&](int r, int c, const Entry& e) {
    entries.push_back(e);
    trip.emplace_back(r, c, static_cast<double>(entries.size()));  // 1-based entry id
  };
  for (int i = 0; i < n_; ++i) {
    if (!free_[i]) continue;
    add(i, i, {1.0});        // dF1/dq = I
    add(i, n_ + i, {-hb_});  // dF1/dy = -beta h I
  }
  for (int c = 0; c < ne; ++c)  // A y - p' on the prescribed coordinates' rows
    for (int j = 0; j < n_; ++j)
      if (A(c, j) != 0.0) add(ic_[c], n_ + j, {A(c, j)});
  for (int i = 0; i < n_; ++i) {
    const int r = n_ + i;
    for (int j = 0; j < n_; ++j) {  // d(Phi_q^T lambda - H u)/dq + K_P
      if (K(i, j) != 0.0 || gains_.K_P(i, j) != 0.0)
        add(r, j, {gains_.K_P(i, j), K1_.data() + i + j * n_, 1.0, K2_.data() + i + j * n_, -1.0});
      const double c = (free_[j] ? M(i, j) / hb_ : 0.0) + gains_.K_D(i, j);  // M / (beta h) + K_D
      if (KV(i, j) != 0.0)
        add(r, n_ + j, {c, Kv_.data() + i + j * n_, -1.0});  // - dQ_e/dy
      else if (c != 0.0)
        add(r, n_ + j, {c});
    }
    for (int c = 0; c < l_; ++c)
      if (H(i, c) != 0.0) add(r, 2 * n_ + c, {0.0, H_.data() + i + c * n_, -1.0});
    for (int c = 0; c < m_; ++c)
      if (P(c, i) != 0.0) add(r, 2 * n_ + l_ + c, {0.0, Phi_q_.data() + c + i * m_, 1.0});
    for (int c = 0; c < ne; ++c)
      if (M(i, ic_[c]) != 0.0) add(r, ca + c, {M(i, ic_[c])});
  }
  for (int r = 0; r < m_; ++r)
    for (int j = 0; j < n_; ++j)
      if (P(r, j) != 0.0) add(2 * n_ + r, j, {0.0, Phi_q_.data() + r + j * m_, 1.0});
  for (int r = 0; r < l_; ++r)
    for (int j = 0; j < n_; ++j)
      if (A(r, j) != 0.0) add(2 * n_ + m_ + r, j, {A(r, j)});
  for (int r = 0; r < ne; ++r) {  // A a - p''
    for (int j = 0; j < n_; ++j)
      if (free_[j] && A(r, j) != 0.0) add(ca + r, n_ + j, {A(r, j) / hb_});
    for (int c = 0; c < ne; ++c)
      if (A(r, ic_[c]) != 0.0) add(ca + r, ca + c, {A(r, ic_[c])});
  }
  auto sp = std::make_unique<SparseNewton>();
  sp->J.resize(N_, N_);
  sp->J.setFromTriplets(trip.begin(), trip.end());  // positions unique: no sums
  sp->J.makeCompressed();
  sp->entries.resize(entries.size());
  for (Eigen::Index k = 0; k < sp->J.nonZeros(); ++k)
    sp->entries[k] = entries[static_cast<size_t>(sp->J.valuePtr()[k]) - 1];
  sp->Js = sp->J;
  sp->M = model_.mass_matrix().sparseView();
  sp->KP = gains_.K_P.sparseView();
  sp->KD = gains_.K_D.sparseView();
  state_.newton.sparse_values = Eigen::VectorXd::Zero(sp->J.nonZeros());
  ws_.sparse = std::move(sp);
}

void FullInverseDynamics::derivative_blocks(const VecIn& z) {
  wq_ = z.segment(0, n_);
  wu_ = z.segment(2 * n_, l_);
  wl_ = z.segment(2 * n_ + l_, m_);
  const double t = state_.t;
  model_.constraint_jacobian(wq_, t, Phi_q_);
  model_.input_matrix(wq_, H_);
  model_.dPhiT_lambda_dq(wq_, t, wl_, K1_);
  model_.dHu_dq(wq_, wu_, K2_);
  if (passive_) {
    // the force elements' dQ_e/dq joins d(H u)/dq (both enter with a minus sign); dQ_e/dy is
    // Kv_
    model_.passive_force_derivatives(wq_, z.segment(n_, n_), Kq_, Kv_);
    K2_ += Kq_;
  }
}

void FullInverseDynamics::jacobian_values(const VecIn& z, double* values) {
  derivative_blocks(z);
  const auto& entries = ws_.sparse->entries;
  for (size_t k = 0; k < entries.size(); ++k) {
    const auto& e = entries[k];
    double v = e.constant;
    if (e.a) v += e.ca * *e.a;
    if (e.b) v += e.cb * *e.b;
    values[k] = v;
  }
}

void FullInverseDynamics::residual(const VecIn& z, VecOut F) {
  const auto q = z.segment(0, n_), y = z.segment(n_, n_);
  const auto u = z.segment(2 * n_, l_), lam = z.segment(2 * n_ + l_, m_);
  const int ne = static_cast<int>(ic_.size()), ca = 2 * n_ + l_ + m_;
  const double t = state_.t;
  F.segment(0, n_) = q - q_hist_ - hb_ * y;
  accelerations(z);
  if (me_ > 0) {
    // the full extension: phi, Phi_q y, Phi_q a, gamma and Phi_q^T lambda from one call per
    // constraint
    model_.constraint_residual_terms(q, t, y, acc_, lam, phi_, vm_, F.segment(ca, me_), gam_, fc_);
    model_.phi_t(q, t, pt_);
  } else {
    model_.phi(q, t, phi_);
    model_.constraint_forces(q, t, lam, fc_);
  }
  if (ne > 0) {
    // the minimal extension: A y = p' (and Phi_q y = -phi_t) replaces the prescribed
    // coordinates' difference equation (40); their accelerations are the unknowns a_c
    Ah_rows_.product(y, tmp_l_);
    for (int e = 0; e < ne; ++e)
      F[ic_[e]] = e < me_ ? vm_[e] + pt_[e] : tmp_l_[e - me_] - pd_[e - me_];
  }
  auto G2 = F.segment(n_, n_);
  const SparseNewton* sp = ws_.sparse.get();  // sparse products for large models
  if (sp)
    G2.noalias() = sp->M * acc_;
  else
    M_rows_.product(acc_, G2);
  G2 += fc_;
  G2 -= model_.gravity_force();
  model_.input_forces(q, u, tmp_n_);
  G2 -= tmp_n_;
  if (passive_) {  // the force elements at the desired state
    model_.passive_forces(q, y, tmp_n_);
    G2 -= tmp_n_;
  }
  // the feedback terms K (x - x_measured), unless the gains are zero here (scheduled gains act
  // on the step's right-hand side instead): a product of zeros adds nothing
  const auto feedback = [&](const SparseRows& K, const Eigen::SparseMatrix<double>* K_sparse,
                            const auto& x, const Eigen::VectorXd& measured) {
    if (!K_sparse && K.nonzeros() == 0) return;
    tmp_n_ = x - measured;
    if (K_sparse)
      G2.noalias() += *K_sparse * tmp_n_;
    else
      K.add_product(tmp_n_, G2);
  };
  feedback(KP_rows_, sp ? &sp->KP : nullptr, q, state_.q_measured);
  feedback(KD_rows_, sp ? &sp->KD : nullptr, y, state_.v_measured);
  F.segment(2 * n_, m_) = phi_;
  // h(q) - p: A_h q by its nonzeros (as the coefficient-based product sums it), then + b_h
  Ah_rows_.product(q, hq_);
  const Eigen::VectorXd& b_h = model_.output_offset();
  for (int k = 0; k < l_; ++k) F[2 * n_ + m_ + k] = (hq_[k] + b_h[k]) - p_[k];
  if (ne > 0) {
    Ah_rows_.product(acc_, tmp_l_);
    F.segment(ca + me_, l_) = tmp_l_ - pdd_;
    if (me_ > 0) F.segment(ca, me_) += gam_;  // Phi_q a + gamma
  }
}

void FullInverseDynamics::accelerations(const VecIn& z) {
  // the free coordinates' by the difference equation, the prescribed ones' unknowns a_c
  const int ca = 2 * n_ + l_ + m_;
  const double* y = z.data() + n_;
  for (const int i : free_list_) acc_[i] = (y[i] - y_hist_[i]) / hb_;
  for (size_t e = 0; e < ic_.size(); ++e) acc_[ic_[e]] = z[ca + static_cast<int>(e)];
}

void FullInverseDynamics::extension_derivatives(const VecIn& z) {
  accelerations(z);
  constraint_rate_derivatives(model_, state_.t, z.segment(0, n_), z.segment(n_, n_), acc_, Vq_, Aq_,
                              Gy_, rates_);
}

void FullInverseDynamics::jacobian(const VecIn& z, MatOut J) {
  derivative_blocks(z);
  const Eigen::MatrixXd &M = model_.mass_matrix(), &A = model_.output_matrix();
  const int ne = static_cast<int>(ic_.size()), ca = 2 * n_ + l_ + m_;
  J.setZero();
  J.block(0, 0, n_, n_).setIdentity();
  J.block(0, n_, n_, n_).diagonal().setConstant(-hb_);
  J.block(n_, 0, n_, n_) = K1_ - K2_ + gains_.K_P;
  J.block(n_, n_, n_, n_) = M / hb_ + gains_.K_D;
  if (passive_) J.block(n_, n_, n_, n_) -= Kv_;
  J.block(n_, 2 * n_, n_, l_) = -H_;
  J.block(n_, 2 * n_ + l_, n_, m_) = Phi_q_.transpose();
  J.block(2 * n_, 0, m_, n_) = Phi_q_;
  J.block(2 * n_ + m_, 0, l_, n_) = A;
  if (me_ > 0) extension_derivatives(z);
  for (int c = 0; c < ne; ++c) {
    const int i = ic_[c];
    J.row(i).setZero();
    if (c < me_) {
      J.block(i, 0, 1, n_) = Vq_.row(c);
      J.block(i, n_, 1, n_) = Phi_q_.row(c);
    } else {
      J.block(i, n_, 1, n_) = A.row(c - me_);
    }
    J.block(n_, n_ + i, n_, 1) = gains_.K_D.col(i);
    if (passive_) J.block(n_, n_ + i, n_, 1) -= Kv_.col(i);
    J.block(n_, ca + c, n_, 1) = M.col(i);
  }
  for (int r = 0; r < ne; ++r) {
    const bool phi_row = r < me_;
    if (phi_row) {
      J.block(ca + r, 0, 1, n_) = Aq_.row(r);
      J.block(ca + r, n_, 1, n_) = Gy_.row(r);
    }
    for (int j = 0; j < n_; ++j)
      if (free_[j]) J(ca + r, n_ + j) += (phi_row ? Phi_q_(r, j) : A(r - me_, j)) / hb_;
    for (int c = 0; c < ne; ++c)
      J(ca + r, ca + c) = phi_row ? Phi_q_(r, ic_[c]) : A(r - me_, ic_[c]);
  }
}

void FullInverseDynamics::start_at(double t0) {
  // Quasi-static start (consistent_start.hpp): w = (q, u, lambda) from the equations of motion
  // with the accelerations given, phi = 0 and h(q) = p(t); n + m + l equations and unknowns.
  const detail::StartProblem problem = detail::full_start_problem(model_, task_);
  Eigen::VectorXd guess = Eigen::VectorXd::Zero(n_ + l_ + m_);
  guess.head(n_) = model_.initial_positions();
  const Eigen::VectorXd w = start_from(problem, t0, guess, n_);
  ControllerState& s = state_;
  s.t = s.t_start = t0;
  s.steps = 0;
  task_.desired_outputs(t0, 0, p_);
  s.z.head(2 * n_) = s.memory.head(2 * n_);
  s.z.segment(2 * n_, l_) = w.segment(n_, l_);
  s.z.segment(2 * n_ + l_, m_) = w.tail(m_);
  // a_c starts at p'' of the prescribed coordinates' own outputs where A_c is the identity;
  // in general Newton finds it in one update (the equations are linear in a_c)
  s.z.tail(ic_.size()).setZero();
  if (!ic_.empty()) {
    Eigen::VectorXd pdd(l_);
    task_.desired_outputs(t0, 2, pdd);
    const Eigen::MatrixXd& A = model_.output_matrix();
    for (int c = me_; c < static_cast<int>(ic_.size()); ++c)
      if (A(c - me_, ic_[c]) != 0.0) s.z[2 * n_ + l_ + m_ + c] = pdd[c - me_] / A(c - me_, ic_[c]);
  }
  s.q_desired = s.z.head(n_);
  s.v_desired = s.z.segment(n_, n_);
  s.u = w.segment(n_, l_);
  s.lambda = w.tail(m_);
  begin_run();
  check_tensions();
}

void FullInverseDynamics::warm_start_positions() {
  state_.z.head(n_) = q_hist_ + hb_ * state_.z.segment(n_, n_);
}

void FullInverseDynamics::take_solution() {
  ControllerState& s = state_;
  s.q_desired = s.z.head(n_);
  s.v_desired = s.z.segment(n_, n_);
  s.u = s.z.segment(2 * n_, l_);
  s.lambda = s.z.segment(2 * n_ + l_, m_);
}

void FullInverseDynamics::refresh_step() {
  if (off_schedule()) {
    // one composition per output for p, p' and p''
    task_.desired_outputs_along(clock_, p_, ic_.empty() ? nullptr : &pd_,
                                ic_.empty() ? nullptr : &pdd_);
    return;
  }
  // one expansion per output, as along the path
  task_.desired_outputs(state_.t, p_, ic_.empty() ? nullptr : &pd_, ic_.empty() ? nullptr : &pdd_);
}

void FullInverseDynamics::input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const {
  // q - sum a_j q_j - beta h y = 0 and M (y - sum a_j y_j)/(beta h) + ... + K_P (q - q_m)
  // + K_D (y - v_m) = 0 (and A (y - sum a_j y_j)/(beta h) on the free coordinates for the
  // minimal extension's acceleration rows)
  const Eigen::MatrixXd &M = model_.mass_matrix(), &A = model_.output_matrix();
  const int ne = static_cast<int>(ic_.size()), ca = 2 * n_ + l_ + m_;
  F_q.setZero();
  F_v.setZero();
  F_mem.setZero();
  F_q.middleRows(n_, n_) = -gains_.K_P;
  F_v.middleRows(n_, n_) = -gains_.K_D;
  Eigen::MatrixXd Pq(me_, n_);  // the full extension's Phi_q a rows, at the step's solution
  if (me_ > 0) model_.constraint_jacobian(state_.z.head(n_), state_.t, Pq);
  for (int b = 0; b < disc_.steps; ++b) {
    const double a = disc_.a[b];
    for (int j = 0; j < n_; ++j) {
      if (!free_[j]) continue;
      F_mem(j, b * block_ + j) = -a;
      F_mem.block(n_, b * block_ + n_ + j, n_, 1) = -a / hb_ * M.col(j);
      if (me_ > 0) F_mem.block(ca, b * block_ + n_ + j, me_, 1) = -a / hb_ * Pq.col(j);
      if (ne > 0) F_mem.block(ca + me_, b * block_ + n_ + j, l_, 1) = -a / hb_ * A.col(j);
    }
  }
}

void FullInverseDynamics::desired_selection(MatOut Sq, MatOut Sv) const {
  Sq.setZero();
  Sv.setZero();
  Sq.leftCols(n_).setIdentity();
  Sv.middleCols(n_, n_).setIdentity();
}

}  // namespace underact
