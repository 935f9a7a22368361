#pragma once
/// \file control/inverse_dynamics.hpp
/// Computed-torque inverse dynamics (paper Section 5), by backward Euler or BDF2/BDF3
/// (discretisation.hpp).
///
/// Control law (33)-(34): M q''^d + Phi_q(q^d)^T lambda = Q_g + H(q^d) u - K_P (q^d - q)
/// - K_D (q'^d - q'), phi(q^d) = 0, with q, q' measured. Two formulations:
/// - PartitionedInverseDynamics: the paper's (40)-(45) with q = S_c q_c + S_u q_u, q_c^d from
///   the task in closed form; unknowns z = [q_u, y_u, u, lambda] (2n - l + m).
/// - FullInverseDynamics: all of q, y = q', u, lambda unknown, with phi(q) = 0 and
///   h(q) - p(t) = 0 as algebraic equations (2n + l + m unknowns); no closed-form q_c needed.
/// Both solve the step by Newton-Raphson (newton.hpp) with the analytic Jacobian assembled from
/// the model's element derivatives, and a warm start. step() never throws and never allocates.
/// Their difference equations, memory and start-up come from one Discretisation.

#include <string>
#include <vector>

#include "underact/control/discretisation.hpp"
#include "underact/model/model.hpp"
#include "underact/control/newton.hpp"
#include "underact/core/status.hpp"
#include "underact/control/task.hpp"

namespace underact {

namespace detail {
struct StartProblem;  // src/consistent_start.hpp
}

/// PD gains of (33), n x n each (units N/m and N s/m on position coordinates).
struct Gains {
  Eigen::MatrixXd K_P, K_D;
};

/// K_P = H0 diag(P) Ktilde, K_D = H0 diag(D) Ktilde (paper after (51); SPEC section 4), H0 the
/// input matrix at the configuration q0. P, D have l entries (a single entry is broadcast),
/// Ktilde is l x n.
Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Ktilde);

/// Per-step report: Newton's figures and what the step found.
struct InverseDynamicsReport : NewtonReport {
  Status status = Status::Ok;
  int slack_input = -1;   ///< index of a tension input <= 0 (Status::SlackCable)
  int unmet_output = -1;  ///< index of the servo output missed (Status::OutputMismatch)
};

/// How the full formulation imposes the servo constraints h(q) = A q = p(t).
enum class ServoConstraints {
  /// At position level only, as (43) does: the inputs then follow from differences of
  /// differences of the positions, and round-off grows like eps / h^k (k up to 4 on the crane).
  Position,
  /// Minimal extension (docs/control.md, "No round-off floor"): also A y = p' and A a = p''
  /// with the task's exact derivatives, on l coordinates (a well-conditioned column set of A)
  /// whose difference equations they replace; their accelerations become unknowns.
  MinimalExtension
};

template <>
struct NameTable<ServoConstraints> {
  static constexpr std::pair<ServoConstraints, const char*> entries[] = {
      {ServoConstraints::Position, "position"},
      {ServoConstraints::MinimalExtension, "minimal_extension"}};
};

/// The default servo-constraint treatment of a discretisation: Position for backward Euler
/// (the position-level (43), as before the discretisations existed), MinimalExtension for BDF2
/// and BDF3.
ServoConstraints default_servo_constraints(const Discretisation& d);

/// Common interface and state of the two formulations, as used by the closed loop.
class InverseDynamicsSolver : public NewtonSystem {
 public:
  /// Consistent initial values at t0 (quasi-static: uncontrolled accelerations of minimum norm,
  /// the memory's velocities as the discretisation would have made them from the quasi-static
  /// positions); throws underact::Error if it does not converge. Sets desired q, q', u, lambda
  /// at t0.
  virtual void initialise(double t0) = 0;
  /// One step to t + dt with the measured q, q' (n each). No allocation.
  virtual Status step(const VecIn& q_measured, const VecIn& v_measured) = 0;
  /// Residual and Jacobian at any unknowns z, as used in the last step (same time, previous
  /// values and measurements); for tests.
  void residual(const VecIn& z, VecOut F) override = 0;
  void jacobian(const VecIn& z, MatOut J) override = 0;
  /// The Newton matrix at z as a sparse matrix (LinearSolver::Sparse only; else throws
  /// underact::Error); for tests.
  Eigen::MatrixXd sparse_jacobian_dense(const VecIn& z);
  /// The controller's memory between steps: the discretisation's k last states, newest first,
  /// each a block of memory_block() values: [q_u, y_u] (partitioned) or [q, y] (full).
  const Eigen::VectorXd& memory() const { return mem_; }
  int memory_block() const { return block_; }
  /// Restores time, memory and the Newton start point z (for the stability analysis).
  void set_memory(double t, const VecIn& memory, const VecIn& z);
  /// Derivatives of the residual, at the last step, with respect to the measured positions and
  /// velocities (N x n each) and to the memory the step started from (N x memory size). With
  /// the Newton matrix J they give the step's linearisation dz = -J^{-1} (F_q dq + F_v dv +
  /// F_mem dmem) (sampled_loop.hpp); tested against finite differences of whole steps.
  virtual void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const = 0;
  /// Where the inputs and the newest memory block sit in z: u = z.segment(input_offset(), l),
  /// the next step's newest block = z.segment(memory_offset(), memory_block()); the older
  /// blocks shift down by one.
  virtual int input_offset() const = 0;
  virtual int memory_offset() const = 0;

  /// Desired positions and velocities (n), inputs (l), multipliers (m) at t().
  const Eigen::VectorXd& q_desired() const { return qd_; }
  const Eigen::VectorXd& v_desired() const { return vd_; }
  const Eigen::VectorXd& u() const { return u_; }
  const Eigen::VectorXd& lambda() const { return lambda_; }
  double t() const { return t_; }
  /// The time step h.
  double dt() const { return h_; }
  const Discretisation& discretisation() const { return disc_; }
  const InverseDynamicsReport& report() const { return report_; }
  const NewtonSettings& newton_settings() const { return settings_; }
  /// The controller's model.
  const Model& model() const { return model_; }
  /// The controller's own copy of its task.
  const Task& task() const { return task_; }
  /// Replaces the Newton settings (validated; throws underact::Error) and forgets the held
  /// Newton matrix.
  void set_newton_settings(const NewtonSettings& settings);
  /// Size of the Newton system, and its current unknowns.
  int unknowns() const { return static_cast<int>(z_.size()); }
  const Eigen::VectorXd& z() const { return z_; }

 protected:
  /// Validates settings, dt and the gains' dimensions (throws underact::Error).
  InverseDynamicsSolver(const Model& model, const Task& task, const Gains& gains, double dt,
                        const NewtonSettings& settings, const Discretisation& disc);
  /// Shared start of step(): rejects non-finite measurements, stores them, advances t.
  bool begin_step(const VecIn& q_measured, const VecIn& v_measured);
  /// Warm start: z_ (the last solution) becomes the linear extrapolation of the last two
  /// solutions; the formulation then sets the positions consistently with the difference
  /// equation (40).
  void extrapolate();
  /// Newton on z_ for the formulation's residual and Jacobian; sets report_.status.
  Status solve();
  /// The first servo output that the desired positions q^d miss (|h(q^d) - p| above
  /// 1e-6 max(1, |p|), p the desired outputs at t in p_check_), or -1: the partitioned
  /// formulation's check of its q_c map.
  int unmet_output();
  /// Sets report_.status to SlackCable (and slack_input) when u_ asks a cable to push.
  void check_tensions();

  // ---- the discretisation's memory -------------------------------------------------------
  /// Sizes the memory for blocks of `block` values ([positions, velocities], half each).
  void size_memory(int block);
  /// The discretisation's history term at `offset` of the memory's blocks (Discretisation).
  void history(int offset, VecOut out) const;
  /// After a converged step: the memory shifted, the newest block from z.
  void push_memory();
  /// The memory of a start at t0 from the formulation's block positions Q[j] at
  /// t0 + (j - centre) h: each block's velocities by the discretisation's own formula, so that
  /// the first steps' second differences are those of the quasi-static motion.
  void start_memory(const std::vector<Eigen::VectorXd>& Q, int centre);
  /// The consistent start (consistent_start.hpp): the quasi-static stencil of `problem` from
  /// `guess`, reaching back as far as the discretisation needs; the memory from the stencil's
  /// first `positions` values of each solution (start_memory). Returns the solution at t0.
  Eigen::VectorXd start_from(const detail::StartProblem& problem, double t0,
                             const Eigen::VectorXd& guess, int positions);
  /// The formulation's history terms from mem_ (after it changed).
  virtual void refresh_history() = 0;

  const Model& model_;
  const Task task_;    ///< the solver's own copy: a temporary task cannot dangle
  const Gains gains_;  ///< likewise (gains_from_ktilde(...) passed straight in)
  double h_;
  NewtonSettings settings_;
  Discretisation disc_;
  double hb_;  ///< beta h: the step of the difference equations
  int n_, m_, l_;
  double t_ = 0.0;
  Eigen::VectorXd z_, qm_, vm_, qd_, vd_, u_, lambda_;
  Eigen::VectorXd z_last_, z_tmp_;     ///< previous step's solution (if have_last_), scratch
  Eigen::VectorXd h_check_, p_check_;  ///< h(q^d), and p(t) as set by the formulation
  Eigen::VectorXd mem_;                ///< the memory (k blocks, newest first)
  int block_ = 0;
  bool have_last_ = false;
  NewtonWorkspace ws_;
  InverseDynamicsReport report_;
};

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
  void initialise(double t0) override;
  Status step(const VecIn& q_measured, const VecIn& v_measured) override;
  void residual(const VecIn& z, VecOut F) override;
  void jacobian(const VecIn& z, MatOut J) override;
  void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const override;
  int input_offset() const override { return 2 * nu_; }
  int memory_offset() const override { return 0; }

 private:
  void refresh_history() override;
  void assemble(const VecIn& z);  // qd_, vd_, u_, lambda_ from z and the current q_c
  int nc_, nu_, N_;
  std::vector<int> ic_, iu_;
  // history terms of (40), (41) and the controlled coordinates at the current time
  Eigen::VectorXd qu_hist_, yu_hist_, qc_, yc_, ac_;
  // workspace
  Eigen::MatrixXd Phi_q_, Pt_, H_, K1_, K2_, G_, AG_, MH_, MPt_, MKD_;
  Eigen::VectorXd R_, AR_, phi_, tmp_n_, tmp_m_;
  // the residual's parts that are constant within a step: K_P S_u, K_D S_u, and
  // Q_g + K_P (q - S_c q_c^d) + K_D (q' - S_c y_c^d)
  Eigen::MatrixXd KPu_, KDu_;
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

/// Why the controller's last step (or its start) ended with `status`, in words, at its time t():
/// the cable that would have to push and the tension asked of it, the servo output its
/// controlled coordinates miss, or Newton's status with the residual and the iterations.
std::string describe_failure(const InverseDynamicsSolver& controller, Status status);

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
  void initialise(double t0) override;
  Status step(const VecIn& q_measured, const VecIn& v_measured) override;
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
  void refresh_history() override;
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
