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

#include <memory>
#include <string>
#include <vector>

#include "underact/control/controller_state.hpp"
#include "underact/control/discretisation.hpp"
#include "underact/control/gains.hpp"
#include "underact/control/newton.hpp"
#include "underact/control/task.hpp"
#include "underact/core/status.hpp"
#include "underact/model/model.hpp"

namespace underact {

namespace detail {
struct StartProblem;  // src/control/consistent_start.hpp
}

/// How the full formulation imposes the servo constraints h(q) = A q = p(t).
enum class ServoConstraints {
  /// At position level only, as (43) does: the inputs then follow from differences of
  /// differences of the positions, and round-off grows like eps / h^k (k up to 4 on the crane).
  Position,
  /// Minimal extension (docs/control.md, "No round-off floor"): also A y = p' and A a = p''
  /// with the task's exact derivatives, on l coordinates (a well-conditioned column set of A)
  /// whose difference equations they replace; their accelerations become unknowns.
  MinimalExtension,
  /// The minimal extension of the servo and the geometric constraints together
  /// (docs/control.md, "No round-off floor"): also Phi_q y + phi_t = 0 and Phi_q a + gamma = 0,
  /// on m + l coordinates, so that no coordinate the outputs and phi determine is differenced.
  FullExtension,
  /// The constraints at position, velocity and acceleration level as with the full extension,
  /// the difference equations projected onto the directions the kinetic energy makes normal to
  /// the constraints (ProjectedInverseDynamics, docs/control.md): no coordinates chosen, the
  /// same inputs for any layout of the robot's points.
  Projected
};

template <>
struct NameTable<ServoConstraints> {
  static constexpr std::pair<ServoConstraints, const char*> entries[] = {
      {ServoConstraints::Position, "position"},
      {ServoConstraints::MinimalExtension, "minimal_extension"},
      {ServoConstraints::FullExtension, "full_extension"},
      {ServoConstraints::Projected, "projected"}};
};

/// The default servo-constraint treatment, the same for every discretisation: Projected with the
/// dense linear solver (measured the best or within a few per cent of it on every
/// full-formulation example, and vouched for wherever any treatment is; docs/control.md, "Which
/// servo constraints are best, measured"), MinimalExtension with the sparse one (which serves
/// neither the projected treatment nor the full extension).
ServoConstraints default_servo_constraints(LinearSolver solver = LinearSolver::Dense);

/// Common interface of the two formulations, as used by the closed loop. Each is made of its
/// settings (the model, referred to and never changed; its own copies of the task and the gains;
/// the period, the discretisation and Newton's settings), its state (ControllerState, a value
/// that state() copies and restore() sets) and its workspace (scratch that every call may
/// overwrite: residual() and jacobian() write there, never into the state).
class InverseDynamicsSolver : public NewtonSystem {
 public:
  /// Consistent initial values at t0: the quasi-static start (start_at) at t0 - K h, K =
  /// settling_steps(), then K steps of the controller's own scheme with its desired state as the
  /// measurement, so that the scheme's start-up transient (a few steps that ring like eps / h^k)
  /// dies before t0 and the memory at t0 is the scheme's own (docs/control.md,
  /// "Initialisation"). Falls back on the quasi-static start at t0 when a settling step fails.
  /// Throws underact::Error if the start does not converge. Sets desired q, q', u, lambda at t0.
  void initialise(double t0);
  /// The steps initialise() runs before t0: 8 per step of the discretisation's memory.
  int settling_steps() const { return 8 * disc_.steps; }
  /// One step to t + dt with the measured q, q' (n each): the task at the new time, the warm
  /// start, Newton, and the solution checked and taken into the state. No allocation.
  Status step(const VecIn& q_measured, const VecIn& v_measured);
  /// Residual and Jacobian at any unknowns z, at the last step's time and measurements; they
  /// write the workspace only. The memory has taken the last step's solution by then, so the
  /// residual's history terms are the next step's: to evaluate the last step's problem itself,
  /// restore the state it started from (state()) and step again.
  void residual(const VecIn& z, VecOut F) override = 0;
  void jacobian(const VecIn& z, MatOut J) override = 0;
  /// The Newton matrix at z as a sparse matrix (LinearSolver::Sparse only; else throws
  /// underact::Error); for tests.
  Eigen::MatrixXd sparse_jacobian_dense(const VecIn& z);
  /// The state between steps: a copy restores this controller where it was.
  const ControllerState& state() const { return state_; }
  /// Goes on from `state`, a state of this controller (or of one built with the same model,
  /// task and settings) with its memory or measurement perhaps changed: the next step is what it
  /// would have been from there. Throws underact::Error when its sizes are not this
  /// controller's.
  void restore(const ControllerState& state);
  /// The controller's memory between steps: the discretisation's k last states, newest first,
  /// each a block of memory_block() values: [q_u, y_u] (partitioned) or [q, y] (full).
  const Eigen::VectorXd& memory() const { return state_.memory; }
  int memory_block() const { return block_; }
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
  /// The desired positions' and velocities' derivatives by z (n x N each; constant 0/1
  /// selections): with scheduled gains the applied inputs depend on them (sampled_loop.hpp).
  virtual void desired_selection(MatOut Sq, MatOut Sv) const = 0;
  /// The coordinates whose difference equations the formulation replaces by the constraints'
  /// derivatives, chosen once (the minimal and full extensions' prescribed coordinates); empty
  /// when it chooses none (position level, the projected servo constraints, the partitioned
  /// formulation, whose controlled coordinates are the task's).
  virtual std::vector<int> prescribed() const { return {}; }
  /// The condition number (2-norm) at the desired positions of what splits the coordinates into
  /// the differenced and the prescribed: the extension's chosen block of A_h or [Phi_q; A_h];
  /// for the projected servo constraints, [Phi_q; A_h] itself (no choice: only the constraints'
  /// own conditioning); NaN where nothing is split. Allocates: for analyses, not for the step.
  virtual double split_condition() const;

  /// Desired positions and velocities (n), inputs (l), multipliers (m) at t().
  const Eigen::VectorXd& q_desired() const { return state_.q_desired; }
  const Eigen::VectorXd& v_desired() const { return state_.v_desired; }
  const Eigen::VectorXd& u() const { return state_.u; }
  const Eigen::VectorXd& lambda() const { return state_.lambda; }
  double t() const { return state_.t; }
  /// The time step h.
  double dt() const { return h_; }
  const Discretisation& discretisation() const { return disc_; }
  const InverseDynamicsReport& report() const { return state_.report; }
  const NewtonSettings& newton_settings() const { return settings_; }
  /// The controller's model.
  const Model& model() const { return model_; }
  /// The controller's own copy of its task.
  const Task& task() const { return task_; }
  /// The controller's own copy of its gains.
  const Gains& gains() const { return gains_; }
  /// Replaces the Newton settings (validated; throws underact::Error) and forgets the held
  /// Newton matrix.
  void set_newton_settings(const NewtonSettings& settings);
  /// Bounds on the applied inputs (docs/control.md, "Saturation and anti-windup"): each step's
  /// u held within [lower, upper] (l each; infinite for a side without a bound), and with
  /// integral action a step whose inputs are held does not advance the integral (conditional
  /// integration). Empty vectors: none (the default, the step unchanged). Throws
  /// underact::Error (field "input_bounds") on wrong sizes or a lower bound not below its upper.
  void set_input_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  /// Follows the task along a governed path from the next initialise() on (docs/control.md,
  /// "A governed path"): each step the governor advances the path time s, and the task is
  /// evaluated at s(t) (Task::controlled_state_along); null: the task as written. Throws
  /// underact::Error (field "governor") when its period is not the controller's.
  void set_governor(std::shared_ptr<const PathGovernor> governor);
  const PathGovernor* governor() const { return governor_.get(); }
  /// The path time reached at t(): t itself without a governor, s(t) with one.
  double path_time() const {
    return state_.governor.active ? state_.t + state_.governor.x[0] : state_.t;
  }
  /// The desired servo outputs at t() (l): p(t), or p(s(t)) on a governed path.
  void desired_outputs(Eigen::VectorXd& p) const;
  /// Size of the Newton system, and its current unknowns.
  int unknowns() const { return static_cast<int>(state_.z.size()); }
  const Eigen::VectorXd& z() const { return state_.z; }

 protected:
  /// Validates settings, dt and the gains' dimensions (throws underact::Error).
  InverseDynamicsSolver(const Model& model, const Task& task, const Gains& gains, double dt,
                        const NewtonSettings& settings, const Discretisation& disc);
  /// Task::validate with the task's fields as the solver's (`task.controlled`).
  void validate_task(const Model& model, bool partitioned) const;
  /// Shared start of step(): rejects non-finite measurements, stores them, advances t.
  bool begin_step(const VecIn& q_measured, const VecIn& v_measured);
  /// Warm start: z (the last solution) becomes the linear extrapolation of the last two
  /// solutions; the formulation then sets the positions consistently with the difference
  /// equation (40).
  void extrapolate();
  /// Newton on z for the formulation's residual and Jacobian; sets the report's status.
  Status solve();
  /// The first servo output that the desired positions q^d miss (|h(q^d) - p| above
  /// 1e-6 max(1, |p|), p the desired outputs at t in p_check_), or -1: the partitioned
  /// formulation's check of its q_c map.
  int unmet_output();
  /// Scheduled gains (Gains::scheduled): u += A (q^d - q) + B (q'^d - q') after the solve.
  void add_scheduled_feedback();
  /// Integral action (Gains::integral): the integrated output errors advanced by the step's
  /// measurement and held within their limits, then u += K_I iota.
  void add_integral_action();
  void hold_inputs();  // the inputs' bounds, with conditional integration
  /// Sets the report's status to SlackCable (and slack_input) when u asks a cable to push.
  void check_tensions();
  /// The start of a run: the report cleared, no Newton matrix and no previous solution.
  void begin_run();
  /// After the governor's state changed: its clock at the state's time, and whether the path
  /// is off schedule (then the task is evaluated along the clock; on schedule, as written, bit
  /// for bit).
  void update_clock();
  /// The governor's start at the state's time (initialise()).
  void start_governor();
  /// Whether this step's task is evaluated along the governed clock (clock_).
  bool off_schedule() const { return off_schedule_; }

  /// Sizes the Newton workspace and the held matrix for N unknowns and the settings' linear
  /// solver: dense storage unless LinearSolver::Sparse, the sparse LU's pattern with Ordered.
  void size_newton(int N);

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
  /// The quasi-static start at t0 (consistent_start.hpp: uncontrolled accelerations from a
  /// stencil of quasi-static solutions, the memory's velocities as the discretisation would
  /// have made them from the stencil's positions); throws underact::Error if it does not
  /// converge.
  virtual void start_at(double t0) = 0;
  /// The formulation's history terms from the memory (after it changed).
  virtual void refresh_history() = 0;
  /// The warm start's positions from its velocities by the difference equation (40).
  virtual void warm_start_positions() = 0;
  /// The desired state, inputs and multipliers of the state's z into the state.
  virtual void take_solution() = 0;
  /// A converged solution's own check (the partitioned formulation's q_c map): false, with the
  /// report's status set, when it fails.
  virtual bool solution_holds() { return true; }
  /// After restore(): the formulation's terms of the step at the state's time (the task's values
  /// there, the measurement's terms), as the step that made the state had them.
  virtual void refresh_step() = 0;

  // ---- settings (fixed when the controller is built) ---------------------------------------
  const Model& model_;
  const Task task_;    ///< the solver's own copy: a temporary task cannot dangle
  const Gains gains_;  ///< likewise (gains_from_ktilde(...) passed straight in)
  double h_;
  NewtonSettings settings_;
  Discretisation disc_;
  double hb_;  ///< beta h: the step of the difference equations
  int n_, m_, l_;
  int block_ = 0;  ///< values per memory block
  // ---- state -------------------------------------------------------------------------------
  ControllerState state_;
  // ---- workspace ---------------------------------------------------------------------------
  Eigen::VectorXd z_tmp_;
  Eigen::VectorXd h_check_, p_check_;  ///< h(q^d), and p(t) as set by the formulation
  Eigen::VectorXd p_integral_;         ///< p(t) of the integral action
  /// the inputs' bounds (set_input_bounds; empty: none), the integral before the step's update
  Eigen::VectorXd input_lower_, input_upper_, integral_before_, integral_step_;
  /// the desired state, inputs and multipliers of the unknowns a residual or Jacobian is at
  Eigen::VectorXd wq_, wv_, wu_, wl_;
  NewtonWorkspace ws_;
  std::shared_ptr<const PathGovernor> governor_;  ///< a setting; its state is state_.governor
  Taylor clock_;               ///< s(t + tau) about the state's time (governed, off schedule)
  bool off_schedule_ = false;  ///< clock_ differs from t itself
};

/// sigma_max / sigma_min of A (2-norm; infinite when singular, NaN when empty).
double condition_number(const Eigen::MatrixXd& A);

/// Why the controller's last step (or its start) ended with `status`, in words, at its time t():
/// the cable that would have to push and the tension asked of it, the servo output its
/// controlled coordinates miss, or Newton's status with the residual and the iterations.
std::string describe_failure(const InverseDynamicsSolver& controller, Status status);

}  // namespace underact
