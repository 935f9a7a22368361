#pragma once
/// \file inverse_dynamics.hpp
/// Computed-torque inverse dynamics by backward Euler (paper Section 5).
///
/// Control law (33)-(34): M q''^d + Phi_q(q^d)^T lambda = Q_g + H(q^d) u - K_P (q^d - q)
/// - K_D (q'^d - q'), phi(q^d) = 0, with q, q' measured. Two formulations:
/// - PartitionedInverseDynamics: the paper's (40)-(45) with q = S_c q_c + S_u q_u, q_c^d from
///   the task in closed form; unknowns z = [q_u, y_u, u, lambda] (2n - l + m).
/// - FullInverseDynamics: all of q, y = q', u, lambda unknown, with phi(q) = 0 and
///   h(q) - p(t) = 0 as algebraic equations (2n + l + m unknowns); no closed-form q_c needed.
/// Both solve the step by Newton-Raphson with the analytic Jacobian assembled from the model's
/// element derivatives, with row and unknown scaling, an SVD fallback, warm start and a bounded
/// number of iterations. step() never throws and never allocates.

#include <Eigen/LU>
#include <Eigen/SVD>
#include <memory>
#include <string>

#include "underact/model.hpp"
#include "underact/status.hpp"
#include "underact/task.hpp"

namespace underact {

/// Linear algebra of the Newton steps.
enum class LinearSolver {
  Dense,  ///< partial-pivoting LU (SVD fallback); allocation-free
  /// Eigen's SparseLU (COLAMD ordering) on the full formulation's Newton matrix, whose pattern
  /// is fixed when the solver is built: for large models. No SVD fallback and no condition
  /// estimate; Eigen's factorisation and solve allocate.
  Sparse
};

/// Newton-Raphson settings (validate() throws underact::Error).
struct NewtonSettings {
  int max_iterations = 20;   ///< bound on iterations per step (worst-case time)
  double tolerance = 1e-10;  ///< on the row-scaled residual's max norm
  /// ... and on the last update, max |dz_i| / max(1, |z_i|): at least one update per step.
  double step_tolerance = 1e-6;
  /// Switch to the SVD when the scaled matrix's reciprocal condition estimate falls below this.
  double svd_rcond = 1e-14;
  /// SVD truncation: singular values below svd_truncation * sigma_max are dropped.
  double svd_truncation = 1e-13;
  bool scaling = true;  ///< row and unknown scaling (equilibration) before solving
  /// Newton matrix from central finite differences of the residual (step 1e-7 max(1, |z_j|))
  /// instead of the analytic (45): the baseline for benchmarks, 2N residual evaluations.
  bool finite_difference_jacobian = false;
  /// Simplified Newton: keep the factorised Newton matrix across iterations and steps, and
  /// evaluate and factorise a new one only when an update shrinks by less than
  /// reuse_contraction times the one before (off: full Newton, a new matrix every iteration).
  bool reuse_jacobian = true;
  double reuse_contraction = 0.2;  ///< in (0, 1)
  LinearSolver linear_solver = LinearSolver::Dense;
  void validate() const;
};

/// PD gains of (33), n x n each (units N/m and N s/m on position coordinates).
struct Gains {
  Eigen::MatrixXd K_P, K_D;
};

/// K_P = H0 diag(P) Ktilde, K_D = H0 diag(D) Ktilde (paper after (51); SPEC section 4), H0 the
/// input matrix at the configuration q0. P, D have l entries (a single entry is broadcast),
/// Ktilde is l x n.
Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Ktilde);

/// Per-step report.
struct InverseDynamicsReport {
  Status status = Status::Ok;
  int iterations = 0;      ///< Newton iterations (updates) of the last step
  int jacobians = 0;       ///< Newton matrices evaluated and factorised in the last step
  double residual = 0.0;   ///< final row-scaled residual max norm
  double condition = 0.0;  ///< 1/rcond estimate of the (scaled) Newton matrix
  bool used_svd = false;   ///< the SVD fallback was used in the last step
  /// The last step stopped at the round-off floor: residual within tolerance, updates no
  /// longer shrinking and within 100 step_tolerance (noise of ill-conditioned unknowns).
  bool round_off_floor = false;
  int slack_input = -1;   ///< index of a tension input <= 0 (Status::SlackCable)
  int unmet_output = -1;  ///< index of the servo output missed (Status::OutputMismatch)
};

struct SparseNewton;  // the sparse Newton matrix, its LU and assembly map (src/)

/// Workspace of the Newton-Raphson iteration (sized once, reused every step).
struct NewtonWorkspace {
  NewtonWorkspace();
  ~NewtonWorkspace();
  Eigen::MatrixXd J, Js;  ///< Newton matrix, and scaled
  Eigen::MatrixXd Jinv;   ///< inverse of Js from its LU: every reuse is then one product
  Eigen::VectorXd F, Fs, dz, rs, cs, fp, fm, zt;  ///< residuals, step, scales, FD scratch
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
  bool scaled = false;    ///< rs, cs hold the scales of an evaluated Newton matrix
  bool factored = false;  ///< lu (or svd, if use_svd) holds a factorisation to reuse
  bool use_svd = false;
  std::unique_ptr<SparseNewton> sparse;  ///< set for LinearSolver::Sparse
  /// Sizes everything for N unknowns (the dense matrices only if `dense`) and forgets any
  /// factorisation. Throws underact::Error when the dense matrices would exceed
  /// limits::kMaxWorkspaceBytes.
  void resize(int N, bool dense);
};

/// Common interface and state of the two formulations, as used by the closed loop.
class InverseDynamicsSolver {
 public:
  virtual ~InverseDynamicsSolver() = default;
  /// Consistent initial values at t0 (quasi-static: uncontrolled accelerations of minimum norm,
  /// velocities as backward Euler would hold them); throws underact::Error if it does not
  /// converge. Sets desired q, q', u, lambda at t0.
  virtual void initialise(double t0) = 0;
  /// One backward Euler step to t + dt with the measured q, q' (n each). No allocation.
  virtual Status step(const VecIn& q_measured, const VecIn& v_measured) = 0;
  /// Residual and Jacobian at any unknowns z, as used in the last step (same time, previous
  /// values and measurements); for tests.
  virtual void residual(const VecIn& z, VecOut F) = 0;
  virtual void jacobian(const VecIn& z, MatOut J) = 0;
  /// The Newton matrix at z as a sparse matrix (LinearSolver::Sparse only; else throws
  /// underact::Error); for tests.
  Eigen::MatrixXd sparse_jacobian_dense(const VecIn& z);
  /// The controller's memory between steps: [q_u, y_u] (partitioned) or [q, y] (full).
  virtual Eigen::VectorXd memory() const = 0;
  /// Restores time, memory and the Newton start point z (for the stability analysis).
  virtual void set_memory(double t, const VecIn& memory, const VecIn& z) = 0;
  /// Derivatives of the residual, at the last step, with respect to the measured positions and
  /// velocities (N x n each) and to the memory the step started from (N x memory size). With
  /// the Newton matrix J they give the step's linearisation dz = -J^{-1} (F_q dq + F_v dv +
  /// F_mem dmem) (sampled_loop.hpp); tested against finite differences of whole steps.
  virtual void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const = 0;
  /// Where the inputs and the next step's memory sit in z: u = z.segment(input_offset(), l),
  /// memory = z.segment(memory_offset(), memory size).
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
  const InverseDynamicsReport& report() const { return report_; }
  const NewtonSettings& newton_settings() const { return settings_; }
  /// The controller's model.
  const Model& model() const { return model_; }
  /// Replaces the Newton settings (validated; throws underact::Error) and forgets the held
  /// Newton matrix.
  void set_newton_settings(const NewtonSettings& settings);
  /// Size of the Newton system, and its current unknowns.
  int unknowns() const { return static_cast<int>(z_.size()); }
  const Eigen::VectorXd& z() const { return z_; }

 protected:
  /// Validates settings, dt and the gains' dimensions (throws underact::Error).
  InverseDynamicsSolver(const Model& model, const Task& task, const Gains& gains, double dt,
                        const NewtonSettings& settings);
  /// Sparse Newton matrix values at z, in the CSC order of the pattern the formulation gave
  /// ws_.sparse (LinearSolver::Sparse).
  virtual void jacobian_values(const VecIn& z, double* values);
  /// Shared start of step(): rejects non-finite measurements, stores them, advances t.
  bool begin_step(const VecIn& q_measured, const VecIn& v_measured);
  /// Warm start: z_ (the last solution) becomes the linear extrapolation of the last two
  /// solutions; the formulation then sets the positions consistently with (40).
  void extrapolate();
  /// Newton on z_ for the formulation's residual and Jacobian; sets report_.status.
  Status solve();
  /// The first servo output that the desired positions q^d miss (|h(q^d) - p| above
  /// 1e-6 max(1, |p|), p the desired outputs at t in p_check_), or -1: the partitioned
  /// formulation's check of its q_c map.
  int unmet_output();

  const Model& model_;
  const Task& task_;
  const Gains& gains_;
  double h_;
  NewtonSettings settings_;
  int n_, m_, l_;
  double t_ = 0.0;
  Eigen::VectorXd z_, qm_, vm_, qd_, vd_, u_, lambda_;
  Eigen::VectorXd z_last_, z_tmp_;     ///< previous step's solution (if have_last_), scratch
  Eigen::VectorXd h_check_, p_check_;  ///< h(q^d), and p(t) as set by the formulation
  bool have_last_ = false;
  NewtonWorkspace ws_;
  InverseDynamicsReport report_;
};

/// The paper's partitioned formulation (40)-(45).
class PartitionedInverseDynamics final : public InverseDynamicsSolver {
 public:
  /// The model, task and gains must outlive the solver. Throws underact::Error on inconsistent
  /// dimensions, a singular mass matrix, or bad settings.
  PartitionedInverseDynamics(const Model& model, const Task& task, const Gains& gains, double dt,
                             const NewtonSettings& settings = {});
  void initialise(double t0) override;
  Status step(const VecIn& q_measured, const VecIn& v_measured) override;
  void residual(const VecIn& z, VecOut F) override;
  void jacobian(const VecIn& z, MatOut J) override;
  Eigen::VectorXd memory() const override;
  void set_memory(double t, const VecIn& memory, const VecIn& z) override;
  void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const override;
  int input_offset() const override { return 2 * nu_; }
  int memory_offset() const override { return 0; }

 private:
  void assemble(const VecIn& z);  // qd_, vd_, u_, lambda_ from z and the current q_c
  int nc_, nu_, N_;
  std::vector<int> ic_, iu_;
  // controller memory and the controlled coordinates at the current time
  Eigen::VectorXd qu_prev_, yu_prev_, qc_, yc_, ac_;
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

/// The full formulation: unknowns Z = [q, y, u, lambda],
///   q - q_prev - h y = 0,
///   M (y - y_prev)/h + Phi_q^T lambda - Q_g - H u + K_P (q - q_meas) + K_D (y - v_meas) = 0,
///   phi(q) = 0,   h(q) - p(t) = 0.
class FullInverseDynamics final : public InverseDynamicsSolver {
 public:
  FullInverseDynamics(const Model& model, const Task& task, const Gains& gains, double dt,
                      const NewtonSettings& settings = {});
  void initialise(double t0) override;
  Status step(const VecIn& q_measured, const VecIn& v_measured) override;
  void residual(const VecIn& z, VecOut F) override;
  void jacobian(const VecIn& z, MatOut J) override;
  Eigen::VectorXd memory() const override;
  void set_memory(double t, const VecIn& memory, const VecIn& z) override;
  void input_derivatives(MatOut F_q, MatOut F_v, MatOut F_mem) const override;
  int input_offset() const override { return 2 * n_; }
  int memory_offset() const override { return 0; }

 private:
  void jacobian_values(const VecIn& z, double* values) override;
  /// Phi_q, H, d(Phi_q^T lambda)/dq and d(Hu)/dq at the unknowns z (both matrix assemblies).
  void derivative_blocks(const VecIn& z);
  void build_sparse_pattern();
  int N_;
  Eigen::VectorXd q_prev_, y_prev_, p_;
  Eigen::MatrixXd Phi_q_, H_, K1_, K2_;
  Eigen::VectorXd phi_, hq_, tmp_n_;
};

}  // namespace underact
