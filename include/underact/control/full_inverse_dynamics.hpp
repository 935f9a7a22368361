#pragma once
/// \file control/full_inverse_dynamics.hpp
/// The full formulation of the inverse dynamics: all of q, y = q', u, lambda unknown, with
/// phi(q) = 0 and h(q) - p(t) = 0 as algebraic equations (2n + l + m unknowns; with the minimal
/// extension l more); no closed-form q_c needed.

#include <vector>

#include "underact/control/constraint_rates.hpp"
#include "underact/control/inverse_dynamics.hpp"
#include "underact/core/sparse_rows.hpp"

namespace underact {

/// The full formulation: unknowns Z = [q, y, u, lambda] (and, with the minimal extension, the
/// accelerations a_c of the l coordinates it prescribes),
///   q - sum a_j q_{-j} - beta h y = 0,
///   M (y - sum a_j y_{-j})/(beta h) + Phi_q^T lambda - Q_g - H u + K_P (q - q_meas)
///     + K_D (y - v_meas) = 0,
///   phi(q) = 0,   h(q) - p(t) = 0;
/// with ServoConstraints::MinimalExtension the first rows of the l prescribed coordinates
/// become A y - p'(t) = 0, their accelerations in the second are a_c, and A a - p''(t) = 0
/// is added. With ServoConstraints::FullExtension the geometric constraints join them: m + l
/// prescribed coordinates, whose first rows are Phi_q y + phi_t = 0 and A y - p' = 0, and
/// Phi_q a + gamma(q, y) = 0 with A a - p'' = 0 added (the Jacobian's blocks of Phi_q y, Phi_q a
/// and gamma by central differences in q and y, exact to round-off for the quadratic constraints
/// of natural coordinates).
class FullInverseDynamics final : public InverseDynamicsSolver {
 public:
  /// `prescribed`: the extension's prescribed coordinates (l, or m + l indices into q whose
  /// block of A_h, or of [Phi_q; A_h] at the initial positions, is invertible); empty: the
  /// column-pivoted QR's choice. Throws underact::Error (field "prescribed") otherwise.
  FullInverseDynamics(const Model& model, const Task& task, const Gains& gains, double dt,
                      const NewtonSettings& settings = {}, const Discretisation& disc = {},
                      ServoConstraints servo = ServoConstraints::Position,
                      const std::vector<int>& prescribed = {});
  /// A temporary model would dangle: refused at compile time.
  FullInverseDynamics(const Model&& model, const Task& task, const Gains& gains, double dt,
                      const NewtonSettings& settings = {}, const Discretisation& disc = {},
                      ServoConstraints servo = ServoConstraints::Position,
                      const std::vector<int>& prescribed = {}) = delete;
  void residual(const VecIn& z, VecOut F) override;
  void jacobian(const VecIn& z, MatOut J) override;
  void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const override;
  int input_offset() const override { return 2 * n_; }
  int memory_offset() const override { return 0; }
  void desired_selection(MatOut Sq, MatOut Sv) const override;
  ServoConstraints servo_constraints() const { return servo_; }
  /// The coordinates whose difference equations the minimal extension replaces (empty with
  /// ServoConstraints::Position; l of them with MinimalExtension, m + l with FullExtension:
  /// first one per row of phi, then one per servo output).
  const std::vector<int>& prescribed_coordinates() const { return ic_; }
  std::vector<int> prescribed() const override { return ic_; }
  double split_condition() const override;

 private:
  void start_at(double t0) override;
  void refresh_history() override;
  void refresh_step() override;
  void warm_start_positions() override;
  void take_solution() override;
  void jacobian_values(const VecIn& z, double* values) override;
  /// Phi_q, H, d(Phi_q^T lambda)/dq and d(Hu)/dq at the unknowns z (both matrix assemblies).
  void derivative_blocks(const VecIn& z);
  void build_sparse_pattern();
  ServoConstraints servo_;
  int N_;
  /// The central differences of the extension's constraint rows in q and y: Vq_ of
  /// Phi_q y + phi_t, Aq_ of Phi_q a + gamma(q, y) (q at fixed y, a), Gy_ of gamma in y.
  void extension_derivatives(const VecIn& z);
  /// acc_ at z: (y - history)/(beta h) on the free coordinates, a_c on the prescribed ones.
  void accelerations(const VecIn& z);
  std::vector<int> ic_;         ///< prescribed coordinates (minimal extension)
  int me_ = 0;                  ///< rows of phi in the extension (m with FullExtension, else 0)
  std::vector<char> free_;      ///< per coordinate: 1 if its difference equations hold
  std::vector<int> free_list_;  ///< ... the coordinates with 1, in order
  Eigen::VectorXd q_hist_, y_hist_, p_, pd_, pdd_, acc_;
  Eigen::MatrixXd Phi_q_, H_, K1_, K2_;
  Eigen::MatrixXd Kq_, Kv_;  ///< the force elements' dQ_e/dq and dQ_e/dy (with force elements)
  bool passive_ = false;     ///< the model has force elements
  Eigen::VectorXd phi_, hq_, tmp_n_, tmp_l_, fc_;  // fc_: the constraint forces
  // the extension's constraint rows: phi_t, gamma, the derivatives of Phi_q y + phi_t and
  // Phi_q a + gamma, perturbed states
  Eigen::MatrixXd Vq_, Aq_, Gy_;
  Eigen::VectorXd pt_, gam_, vm_, vp_;
  ConstraintRateWorkspace rates_;
  // the residual's constant matrices by their nonzeros: M, K_P, K_D, A_h
  SparseRows M_rows_, KP_rows_, KD_rows_, Ah_rows_;
};

}  // namespace underact
