#pragma once
/// \file control/partitioned_inverse_dynamics.hpp
/// The paper's partitioned formulation (40)-(45) of the inverse dynamics: q = S_c q_c + S_u q_u,
/// q_c^d from the task in closed form; unknowns z = [q_u, y_u, u, lambda] (2n - l + m).
/// The controlled coordinates may also fix some geometric constraints on their own (every
/// coordinate of such a constraint controlled, as x4 with x3, z3, z4 of the planar swinging
/// unit): there are then l + k of them for k such constraints, whose rows leave (43) and are
/// checked at q_c instead, so that no coordinate they fix is differenced (docs/control.md,
/// "Constraints the task fixes").

#include <vector>

#include "underact/control/inverse_dynamics.hpp"
#include "underact/core/sparse_rows.hpp"

namespace underact {

/// The paper's partitioned formulation (40)-(45).
class PartitionedInverseDynamics final : public InverseDynamicsSolver {
 public:
  /// The model must outlive the solver; the task and the gains are copied. Throws
  /// underact::Error on inconsistent dimensions, a singular mass matrix, or bad settings.
  PartitionedInverseDynamics(const Model& model, const Task& task, const Gains& gains, double dt,
                             const NewtonSettings& settings = {}, const Discretisation& disc = {});
  /// A temporary model would dangle: refused at compile time.
  PartitionedInverseDynamics(const Model&& model, const Task& task, const Gains& gains, double dt,
                             const NewtonSettings& settings = {},
                             const Discretisation& disc = {}) = delete;
  void residual(const VecIn& z, VecOut F) override;
  void jacobian(const VecIn& z, MatOut J) override;
  void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const override;
  int input_offset() const override { return 2 * nu_; }
  int memory_offset() const override { return 0; }
  void desired_selection(MatOut Sq, MatOut Sv) const override;

 private:
  void start_at(double t0) override;
  void refresh_history() override;
  void refresh_step() override;
  void warm_start_positions() override;
  void take_solution() override;
  bool solution_holds() override;
  // q^d, y^d, u, lambda from z and the current q_c
  void assemble(const VecIn& z, Eigen::VectorXd& q, Eigen::VectorXd& v, Eigen::VectorXd& u,
                Eigen::VectorXd& lambda) const;
  /// The first geometric constraint the controlled coordinates fix alone and miss at the
  /// current q^d (|phi| above 1e-9 max(1, max |q^d|)^2), or -1.
  int unmet_constraint();
  int nc_, nu_, N_;
  std::vector<int> ic_, iu_;
  /// rows of phi that involve uncontrolled coordinates (solved by (43)), and those that the
  /// controlled coordinates fix on their own (checked)
  std::vector<int> open_rows_, closed_rows_;
  // history terms of (40), (41) and the controlled coordinates at the current time
  Eigen::VectorXd qu_hist_, yu_hist_, qc_, yc_, ac_;
  // workspace
  Eigen::MatrixXd Phi_q_, Pt_, H_, K1_, K2_, G_, AG_, MH_, MPt_, MKD_;
  /// the force elements (if any): dQ_e/dq, dQ_e/dy, dQ_e/dy's uncontrolled columns and M^-1 of
  /// them
  Eigen::MatrixXd Kq_, Kv_, Gv_, AGv_;
  bool passive_ = false, velocity_forces_ = false;
  Eigen::VectorXd R_, AR_, phi_, tmp_n_, tmp_m_;
  // the residual's parts that are constant within a step: K_P S_u, K_D S_u, and
  // Q_g + K_P (q - S_c q_c^d) + K_D (q' - S_c y_c^d); the gains by their nonzeros
  SparseRows KPu_, KDu_, KP_, KD_;
  Eigen::VectorXd c_step_;
  void refresh_step_constants();
  // the nonzeros of M^-1 (block diagonal by body): products by them cost O(nonzeros)
  struct Nonzero {
    int row, col;
    double value;
  };
  std::vector<Nonzero> minv_nz_;
  void minv_times(const Eigen::MatrixXd& in, Eigen::MatrixXd& out) const;  // out = M^-1 in
  void minv_times(const Eigen::VectorXd& in, Eigen::VectorXd& out) const;
};

}  // namespace underact
