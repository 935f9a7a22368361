#pragma once
/// \file control/projected_inverse_dynamics.hpp
/// The full formulation with the servo and geometric constraints imposed at position, velocity
/// and acceleration level and the discretisation's difference equations projected onto the
/// complement the kinetic energy makes normal to them (docs/control.md, "Servo constraints
/// without a choice of coordinates"). What the constraints fix comes from the task exactly;
/// only the motion the dynamics determine is differenced, in directions that follow from the
/// mass matrix and the constraints alone: no coordinates are chosen, and the inputs are the
/// same, to round-off and Newton's tolerance, for any placement, order or naming of the points
/// that describe the same robot.

#include "underact/control/constraint_rates.hpp"
#include "underact/control/inverse_dynamics.hpp"
#include "underact/core/sparse_rows.hpp"

namespace underact {

/// Unknowns Z = [q, y, u, lambda, a, mu, nu] (3n + l + m + 2(m + l)), with R(q) = [Phi_q; A_h]
/// the constraints' rows (m + l), the history terms of the discretisation (q_h, y_h) and its step
/// beta h:
///   M (q - q_h - beta h y) + R^T mu = 0,
///   M (y - y_h - beta h a) + R^T nu = 0,
///   M a + Phi_q^T lambda - Q_g - Q_e(q, y) - H u + K_P (q - q_meas) + K_D (y - v_meas) = 0,
///   phi(q) = 0,           A_h q + b_h - p(t) = 0,
///   Phi_q y + phi_t = 0,  A_h y - p'(t) = 0,
///   Phi_q a + gamma = 0,  A_h a - p''(t) = 0.
/// mu and nu are the multipliers of the difference equations' projection: M times the
/// difference equations' residuals lies in the range of R^T, so the residuals vanish in every
/// direction the kinetic energy makes normal to the constraints' normals. Under a linear change
/// of coordinates q = T q' (another placement of a body's points) M, R and the difference
/// equations transform together and the solution is the same motion.
class ProjectedInverseDynamics final : public InverseDynamicsSolver {
 public:
  ProjectedInverseDynamics(const Model& model, const Task& task, const Gains& gains, double dt,
                           const NewtonSettings& settings = {}, const Discretisation& disc = {});
  /// A temporary model would dangle: refused at compile time.
  ProjectedInverseDynamics(const Model&& model, const Task& task, const Gains& gains, double dt,
                           const NewtonSettings& settings = {},
                           const Discretisation& disc = {}) = delete;
  void residual(const VecIn& z, VecOut F) override;
  void jacobian(const VecIn& z, MatOut J) override;
  void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const override;
  int input_offset() const override { return 2 * n_; }
  int memory_offset() const override { return 0; }
  void desired_selection(MatOut Sq, MatOut Sv) const override;
  double split_condition() const override;

 private:
  void start_at(double t0) override;
  void refresh_history() override;
  void refresh_step() override;
  void warm_start_positions() override;
  void take_solution() override;
  int r_;               ///< constraint rows, m + l
  int ca_, cmu_, cnu_;  ///< where a, mu and nu start in z
  Eigen::VectorXd q_hist_, y_hist_, p_, pd_, pdd_;
  Eigen::MatrixXd Phi_q_, H_, K1_, K2_, Kmu_, Knu_, Kq_, Kv_, Vq_, Aq_, Gy_;
  bool passive_ = false;
  Eigen::VectorXd phi_, jv_, ja_, gam_, pt_, fc_, tmp_n_, tmp_l_, dq_, mu_f_;
  ConstraintRateWorkspace rates_;
  SparseRows M_rows_, KP_rows_, KD_rows_, Ah_rows_, AhT_rows_;
};

}  // namespace underact
