#pragma once
/// \file dynamics/simulator.hpp
/// Forward dynamics of a Model: the Baumgarte-stabilised index-1 form (51)
///   [M  Phi_q^T] [q'' ]   [ Q_g + H(q) u                                    ]
///   [Phi_q   0 ] [lam ] = [ -gamma - 2 alpha (Phi_q q' + phi_t) - beta^2 phi ]
/// integrated with fixed-step RK4 or adaptive Dormand-Prince 5(4), inputs held constant over
/// each call to advance() (zero-order hold over one sampling period).

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <string>
#include <vector>

#include "underact/core/resource_limits.hpp"
#include "underact/core/status.hpp"
#include "underact/dynamics/plant.hpp"
#include "underact/model/model.hpp"

namespace underact {

/// Integration scheme.
enum class Integrator {
  RK4,              ///< classical 4th-order Runge-Kutta, `substeps` equal steps per period
  DormandPrince45,  ///< embedded 5(4) pair with error control (rtol, atol)
};
template <>
struct NameTable<Integrator> {
  static constexpr std::pair<Integrator, const char*> entries[] = {
      {Integrator::RK4, "rk4"}, {Integrator::DormandPrince45, "dopri45"}};
};

/// Settings of the forward simulator (plain struct; validate() throws underact::Error).
struct SimulatorSettings {
  Integrator integrator = Integrator::RK4;
  int substeps = 10;        ///< RK4 steps per sampling period, >= 1
  double rtol = 1e-9;       ///< adaptive: relative tolerance, >= limits::kMinRelativeTolerance
  double atol = 1e-12;      ///< adaptive: absolute tolerance (m, m/s), >= kMinAbsoluteTolerance
  double min_step = 1e-12;  ///< adaptive: smallest step before StepSizeTooSmall, s
  /// adaptive: step budget of one advance() call (StepSizeTooSmall beyond it)
  int max_steps = limits::kDefaultMaxAdaptiveSteps;
  double alpha = 10.0;  ///< Baumgarte velocity gain of (51), 1/s
  double beta = 10.0;   ///< Baumgarte position gain of (51), 1/s
  void validate() const;
  /// The work of one sampling period in the units of core/budget.hpp (evaluations of the
  /// dynamics): four per RK4 substep; 60 for the adaptive integrator (ten steps of six, what
  /// it takes on the shipped models at their periods).
  double work_per_period() const { return integrator == Integrator::RK4 ? 4.0 * substeps : 60.0; }
};

/// Per-advance report.
struct SimulatorReport {
  Status status = Status::Ok;
  int steps = 0;         ///< accepted integration steps in the last advance()
  int rejected = 0;      ///< rejected adaptive steps in the last advance()
  double step = 0.0;     ///< last step size, s
  int slack_input = -1;  ///< index of the offending tension input for Status::SlackCable
};

/// Newton projection of positions onto phi(q, t) = 0 (minimum-norm corrections
/// dq = -Phi_q^T (Phi_q Phi_q^T)^-1 phi) and of velocities onto Phi_q v + phi_t = 0.
/// Returns the final max |phi|; throws underact::Error if it does not converge.
double project_onto_constraints(const Model& model, double t, Eigen::VectorXd& q,
                                Eigen::VectorXd& v, double tolerance = 1e-13,
                                int max_iterations = 50);

/// Forward simulator of one Model, the library's plant; owns its workspace (one per thread).
class Simulator final : public Plant {
 public:
  /// The model must outlive the simulator.
  explicit Simulator(const Model& model, const SimulatorSettings& settings = {});
  /// A temporary model would dangle: refused at compile time.
  explicit Simulator(const Model&& model, const SimulatorSettings& settings = {}) = delete;

  /// Sets the state at time t; with `project`, positions and velocities are first projected
  /// onto the constraint manifold (project_onto_constraints).
  void reset(const VecIn& q, const VecIn& v, double t = 0.0, bool project = true) override;

  /// Integrates over [t, t + dt] with u (l) held constant. Tension-only inputs must be > 0
  /// (else Status::SlackCable and the state is left unchanged); u of another size is
  /// Status::InvalidArgument, a non-finite u or dt Status::NonFinite. A state that leaves the
  /// model's range (a position or velocity beyond limits::kMaxPosition) is Status::Diverged.
  /// No allocation.
  Status advance(const VecIn& u, double dt);
  /// The same to the time t_next (> t): the plant's time is t_next exactly afterwards, so that
  /// a run's times are its grid's t0 + k dt, not sums of rounded increments.
  Status advance_to(const VecIn& u, double t_next) override;

  /// Recomputes qdd() and lambda() at the current state under the input u (l), e.g. to report
  /// the multipliers at the initial instant. No allocation.
  void refresh(const VecIn& u) { refresh_lambda(u); }

  /// Accelerations q'' (n) and multipliers lambda (m) of (51) at (t, q, v) under u.
  /// Returns false if the KKT matrix is singular. No allocation.
  bool accelerations(double t, const VecIn& q, const VecIn& v, const VecIn& u, VecOut qdd,
                     VecOut lambda);

  const Eigen::VectorXd& q() const override { return q_; }
  const Eigen::VectorXd& v() const override { return v_; }
  double t() const override { return t_; }
  /// Multipliers lambda (m) at the current state under the input of the last advance()
  /// (zero input before the first).
  const Eigen::VectorXd& lambda() const { return lambda_; }
  /// Accelerations at the current state, as lambda().
  const Eigen::VectorXd& qdd() const { return qdd_; }
  const SimulatorReport& report() const { return report_; }
  const SimulatorSettings& settings() const { return settings_; }
  const Model& model() const override { return model_; }

 private:
  bool rhs(double t, const Eigen::VectorXd& y, const VecIn& u, Eigen::VectorXd& dy);
  bool accelerations_schur(double t, const VecIn& q, const VecIn& v, const VecIn& u, VecOut qdd,
                           VecOut lambda);
  // [t, t_end] of length dt (t_end - t as given, or dt as given: advance() integrates by its dt)
  Status integrate(const VecIn& u, double dt, double t_end);
  Status rk4(const VecIn& u, double dt, double t_end);
  Status dopri(const VecIn& u, double dt, double t_end);
  void refresh_lambda(const VecIn& u);

  const Model& model_;
  SimulatorSettings settings_;
  int n_, m_;
  double t_ = 0.0;
  Eigen::VectorXd q_, v_, lambda_, qdd_;
  // workspace
  Eigen::MatrixXd kkt_, Phi_q_;
  Eigen::VectorXd rhs_, sol_, phi_, phit_, gam_, Hu_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  // With a positive definite mass matrix (constant in natural coordinates) its inverse is
  // formed once and each evaluation solves the constraint forces from the m x m Schur
  // complement S = Phi_q M^-1 Phi_q^T instead of the (n + m) x (n + m) KKT system.
  bool schur_ = false;
  bool passive_ = false;          // the model has force elements (Q_e added to the right-hand side)
  Eigen::MatrixXd Minv_, W_, S_;  // M^-1, M^-1 Phi_q^T (n x m), S (m x m)
  Eigen::VectorXd a0_, r_;        // M^-1 f, S lambda's right-hand side
  struct Nonzero {
    int row, col;
    double value;
  };
  std::vector<Nonzero> minv_nz_;  // M^-1's nonzero entries
  Eigen::VectorXd y_, y_new_, y_tmp_, err_;
  Eigen::VectorXd k_[7];
  double h_ = 0.0;  // adaptive step carried across periods
  SimulatorReport report_;
};

}  // namespace underact
