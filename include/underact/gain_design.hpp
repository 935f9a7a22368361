#pragma once
/// \file gain_design.hpp
/// PD gains of (33) designed from the model rather than by trial and error (docs/control.md,
/// "Gain design"). The gains keep the structure the controller accepts, K_P = H0 A and
/// K_D = H0 B with A, B free l x n: every input may act on every position and velocity error.
/// A and B minimise a linear-quadratic cost of the sampled closed loop under a bound on its
/// spectral radius at rest. The loop is linearised twice (sampled_loop.hpp): about a resting
/// reference, where the spectral radius is measured, and along the task (time-varying), where
/// the loop's sensitivity to errors and noise can be many times that at rest (the climber force
/// follows the second differences of the connector's forces: 9000 N/m of F_L per metre of
/// swinging-unit error during the Section 6 move, none at rest). With e the servo output
/// errors and du the inputs' deviation,
///   J = sum_k (e_k^T W_y e_k + du_k^T W_u du_k) over the rest loop scaled by 1/rho_max, for
///       initial plant errors of 1 cm, 1 cm/s (finite only if rho < rho_max)
///     + (1/K) sum_k E[e_k^T W_y e_k + du_k^T W_u du_k] along the task's K steps, from the
///       scenario's initial offset, with the measurement noise (position, velocity std)
///       weighted by w_n in the inputs' part.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "underact/inverse_dynamics.hpp"
#include "underact/sampled_loop.hpp"

namespace underact {

/// What the design asks for (a scenario's `design:` section; validate() throws
/// underact::Error naming the field).
struct GainDesignSettings {
  double spectral_radius = 0.99;   ///< the designed loop's spectral radius stays below this
  Eigen::VectorXd output_weights;  ///< W_y per servo output, 1/m^2 (empty: 1/(1 mm)^2 each)
  Eigen::VectorXd input_weights;   ///< W_u per input, 1/N^2 (empty: 1/(1 N)^2 each)
  double position_noise = 1e-4;    ///< measurement noise std, m
  double velocity_noise = 1e-3;    ///< measurement noise std, m/s
  double noise_weight = 1.0;       ///< w_n
  int iterations = 60;             ///< bound on quasi-Newton iterations per stage
  void validate() const;
};

/// Figures of a gain: of the linearised loop and of its noise response.
struct GainFigures {
  double spectral_radius = 0.0;
  double decay_rate = 0.0;  ///< -ln(rho)/dt, 1/s: the slowest mode's decay
  double lq_cost = 0.0;     ///< the first term of J (unscaled loop)
  /// Std of each input's response to the measurement noise at rest, N (the noise gain).
  Eigen::VectorXd input_noise_std;
  /// Its largest value along the task, N (where the loop is most sensitive).
  Eigen::VectorXd task_noise_std;
  double trajectory_cost = 0.0;  ///< the second term of J
  /// Gain margin: the loop stays stable for the gains scaled by kappa in (low, high).
  double gain_margin_low = 0.0, gain_margin_high = 0.0;
  /// Delay margin: the largest input delay in samples (0 .. 5) the loop stays stable with.
  int delay_margin = 0;
};

/// A designed gain with its figures.
struct GainDesign {
  Eigen::MatrixXd A, B;  ///< l x n
  Gains gains;           ///< K_P = H0 A, K_D = H0 B (n x n)
  GainFigures figures;
  int evaluations = 0;  ///< linearisations of the controller made
};

/// Designs and evaluates gains for one model, task, reference and plant. `make_controller`
/// builds a controller of the scenario's formulation for the given gains (which outlive it).
class GainDesigner {
 public:
  /// Builds a controller of the scenario's formulation for a task and gains (both outlive it).
  using ControllerFactory =
      std::function<std::unique_ptr<InverseDynamicsSolver>(const Task&, const Gains&)>;
  /// Linearises the plant once about the resting reference (`rest`: the task with constant
  /// outputs, the controller with `initial_gains` at t0) and along `task` from t0 to t_end
  /// (its feedforward, which no gain changes: the plant there is where the controller wants
  /// it); H0 = H(q_h0) is the input matrix the structure K = H0 A uses; `initial_offset` (n, m)
  /// is the plant's initial error of the trajectory cost.
  GainDesigner(const Model& model, ControllerFactory make_controller, Simulator& plant,
               const Task& rest, const Task& task, const VecIn& q_h0, const Gains& initial_gains,
               double dt, double t0, double t_end, const VecIn& initial_offset,
               const GainDesignSettings& settings);

  /// A and B of the gains `g` in the structure (least squares for gains not of that form).
  std::pair<Eigen::MatrixXd, Eigen::MatrixXd> structure_of(const Gains& g) const;
  /// The gains of A, B.
  Gains gains_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const;
  /// Figures of A, B (margins included when `margins`).
  GainFigures figures(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, bool margins) const;
  /// The design from A0, B0 (a stage per spectral radius bound, tightened from a little above
  /// the start's towards the settings'). `progress`, if set, gets (stage, iteration, J, rho).
  GainDesign design(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B0,
                    const std::function<void(int, int, double, double)>& progress = {}) const;

  const SampledLoop& loop() const { return loop_; }

 private:
  // J and rho of A, B for a spectral radius bound rho_max (J infinite at or beyond it)
  double cost(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double rho_max,
              double* rho = nullptr, GainFigures* figures = nullptr) const;
  SampledLoop with(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const;
  // the trajectory term of J for the gains g; also the peak of each input's noise std
  double trajectory_cost(const Gains& g, Eigen::VectorXd* peak_noise_std) const;

  const Model& model_;
  ControllerFactory make_;
  const Task& rest_;
  const Task& task_;
  // the task's feedforward: per step k the controller's memory and unknowns before and after,
  // the measured (= desired) state, and the plant's linearisation over the next period
  struct TrajectoryStep {
    double t0;  // the step starts at t0, ends at t0 + dt
    Eigen::VectorXd mem0, z1, q1, v1;
    Eigen::MatrixXd N1;      // tangent basis at the step's end (n x d)
    Eigen::MatrixXd Px, Pu;  // the plant from the step's end over one period
  };
  std::vector<TrajectoryStep> traj_;
  Eigen::VectorXd x0_;  // initial plant error, tangent coordinates (2d)
  double dt_, t0_;
  GainDesignSettings s_;
  Eigen::MatrixXd H0_, H0pinv_;
  SampledLoop loop_;
  Eigen::MatrixXd E_;  // output errors of the plant's tangent state (outputs x 2d)
  Eigen::VectorXd Wy_, Wu_;
  mutable int evaluations_ = 0;
};

/// Sums sum_k A^k Q (A^k)^T (the discrete Lyapunov equation X = A X A^T + Q) by doubling;
/// requires rho(A) < 1 (returns false when the sum does not converge).
bool lyapunov_sum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, Eigen::MatrixXd& X);

}  // namespace underact
