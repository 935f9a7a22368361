#pragma once
/// \file control/full_inverse_dynamics.hpp
/// The full formulation of the inverse dynamics: all of q, y = q', u, lambda unknown, with
/// phi(q) = 0 and h(q) - p(t) = 0 as algebraic equations (2n + l + m unknowns; with the minimal
/// extension l more); no closed-form q_c needed.

#include <vector>

#include "underact/control/inverse_dynamics.hpp"

namespace underact {

/// The full formulation: unknowns Z = [q, y, u, lambda] (and, with the minimal extension, the
/// accelerations a_c of the l coordinates it prescribes),
///   q - sum a_j q_{-j} - beta h y = 0,
///   M (y - sum a_j y_{-j})/(beta h) + Phi_q^T lambda - Q_g - H u + K_P (q - q_meas)
///     + K_D (y - v_meas) = 0,
///   phi(q) = 0,   h(q) - p(t) = 0;
/// with ServoConstraints::MinimalExtension the first rows of the l prescribed coordinates
/// become A y - p'(t) = 0, their accelerations in the second are a_c, and A a - p''(t) = 0
/// is added.
class FullInverseDynamics final : public InverseDynamicsSolver {
 public:
  FullInverseDynamics(const Model& model, const Task& task, const Gains& gains, double dt,
                      const NewtonSettings& settings = {}, const Discretisation& disc = {},
                      ServoConstraints servo = ServoConstraints::Position);
  /// A temporary model would dangle: refused at compile time.
  FullInverseDynamics(const Model&& model, const Task& task, const Gains& gains, double dt,
                      const NewtonSettings& settings = {}, const Discretisation& disc = {},
                      ServoConstraints servo = ServoConstraints::Position) = delete;
  void residual(const VecIn& z, VecOut F) override;
  void jacobian(const VecIn& z, MatOut J) override;
  void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const override;
  int input_offset() const override { return 2 * n_; }
  int memory_offset() const override { return 0; }
  ServoConstraints servo_constraints() const { return servo_; }
  /// The coordinates whose difference equations the minimal extension replaces (empty with
  /// ServoConstraints::Position).
  const std::vector<int>& prescribed_coordinates() const { return ic_; }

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
  std::vector<int> ic_;     ///< prescribed coordinates (minimal extension)
  std::vector<char> free_;  ///< per coordinate: 1 if its difference equations hold
  Eigen::VectorXd q_hist_, y_hist_, p_, pd_, pdd_, acc_;
  Eigen::MatrixXd Phi_q_, H_, K1_, K2_;
  Eigen::VectorXd phi_, hq_, tmp_n_, tmp_l_;
};

}  // namespace underact
