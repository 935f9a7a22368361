#pragma once
/// \file design/gain_design.hpp
/// PD gains of (33) designed from the model rather than by trial and error (docs/control.md,
/// "Gain design"). The gains keep the structure the controller accepts, K_P = H0 A and
/// K_D = H0 B with A, B free l x n: every input may act on every position and velocity error.
///
/// A and B minimise
///   J = J_run(initial offset) + w_n * mean over noise seeds of J_run(noise, delay)
///       + a penalty that keeps the spectral radius at rest below its bound,
/// where J_run = (1/K) sum_k (e_k^T W_y e_k + du_k^T W_u du_k) over the K steps of a closed-loop
/// run of the model along the scenario's task (e the servo output errors, du the inputs'
/// deviation from the feedforward). The spectral radius, its dominant mode, the noise gain at
/// rest and the margins come from the linearised sampled loop about the resting reference
/// (sampled_loop.hpp). The runs are there because that linearisation does not see the task:
/// during the Section 6 move the climber force reacts with 9000 N/m to the swinging unit's
/// error, at rest with none, and gains designed at rest alone (radius 0.979) slackened a cable
/// 4.6 s into the run.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "underact/control/closed_loop_problem.hpp"
#include "underact/control/inverse_dynamics.hpp"
#include "underact/control/sampled_loop.hpp"
#include "underact/core/record.hpp"
#include "underact/design/family_lqr.hpp"
#include "underact/design/lqr.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

/// How the gains are designed: the LQR of the sampled plant at rest (lqr.hpp; seconds), or
/// the minimisation of the closed-loop runs' cost below (minutes).
enum class GainMethod { Lqr, Runs };
template <>
struct NameTable<GainMethod> {
  static constexpr std::pair<GainMethod, const char*> entries[] = {{GainMethod::Lqr, "lqr"},
                                                                   {GainMethod::Runs, "runs"}};
};

/// What the design asks for (a scenario's `design:` section; validate() throws
/// underact::Error naming the field).
struct GainDesignSettings {
  GainMethod method = GainMethod::Lqr;
  double spectral_radius = 0.99;  ///< the designed loop's spectral radius at rest stays below
  /// W_y per servo output, 1/m^2; an entry NaN (or none at all): Bryson's 1/tol^2, tol the
  /// output_tolerance below
  Eigen::VectorXd output_weights;
  /// W_u per input, in 1/(the input's unit)^2; an entry NaN (or none at all): Bryson's
  /// 1/u_max^2, u_max the input's scale below
  Eigen::VectorXd input_weights;
  double output_tolerance = 1e-3;  ///< m: the output error worth one unit of cost (Bryson)
  /// Each input's scale u_max for Bryson's rule, in its own unit (N, N m), with where it came
  /// from ("limit", "feedforward peak", ...): the scenario sets them (its limits, else the
  /// feedforward's peak over the task); empty: 1 each.
  Eigen::VectorXd input_scale;
  std::vector<std::string> input_scale_source;
  double position_noise = 1e-4;  ///< measurement noise std of the noisy runs, m
  double velocity_noise = 1e-3;  ///< m/s
  int delay_samples = 1;         ///< input delay of the noisy runs (0 or 1)
  int noise_runs = 4;            ///< noisy runs per evaluation (seeds 1 .. noise_runs)
  /// Gains designed for a family of plants, not one: for method runs the noisy runs' plants
  /// carry the parameter errors of random draws of the family (the first noise_runs of them);
  /// the LQR weighs the family's corners (lqr_family). The family: family_parameters, else the
  /// scenario's `sweep:` parameters and delays.
  bool robust = false;
  /// `design.family`: parameters of the plant with their relative errors, and the input delays
  /// (0 or 1 sample) each plant of the family is taken with
  std::vector<std::pair<std::string, double>> family_parameters;
  std::vector<int> family_delays = {0, 1};
  double noise_weight = 1.0;  ///< w_n
  /// The LQR's own weights (`design.lqr`; empty: output_weights and input_weights above).
  Eigen::VectorXd lqr_output_weights, lqr_input_weights;
  double rate_time = 0.1;  ///< LQR: the outputs' rates weighted as W_y T^2, T in s
  /// LQR: T_I, s; positive, the design has integral action (K_I) and weighs the outputs'
  /// integrated errors as W_y / T_I^2 (lqr.hpp)
  double integral_time = 0.0;
  double regularisation = 1e-4;  ///< LQR: the internal coordinates' weight relative to W_y
  /// LQR: designed along the whole task (the finite-horizon recursion on the plant linearised
  /// along the nominal motion, design/path_lqr.hpp), else about one rest (stability.outputs)
  bool along_path = true;
  double path_spacing = 0.05;  ///< LQR along the path: s between the instants linearised
  int iterations = 40;         ///< bound on quasi-Newton iterations
  double settle_time = 3.0;    ///< s: the figures' output error peak counts from t0 + this
  int threads = 0;             ///< runs in parallel (0: all cores)
  void validate() const;
  /// The runs' W_y for a model of `outputs` servo outputs and W_u for `inputs` inputs: the
  /// given weights, Bryson's rule for those not given (1/output_tolerance^2, 1/input_scale^2).
  Eigen::VectorXd run_output_weights(int outputs) const;
  Eigen::VectorXd run_input_weights(int inputs) const;
  /// The LQR's weights: design.lqr's where given, else the runs' above (per entry); rate_time,
  /// regularisation.
  LqrWeights lqr_weights(int outputs, int inputs) const;
};

/// Figures of a gain: of the linearised loop at rest, and of its runs along the task.
struct GainFigures {
  double spectral_radius = 0.0;
  double decay_rate = 0.0;    ///< -ln(rho)/dt, 1/s: the slowest mode's decay
  std::string dominant_mode;  ///< the coordinates the slowest mode moves most (describe_mode)
  /// Std of each input's response to the measurement noise at rest, N (the noise gain).
  Eigen::VectorXd input_noise_std;
  /// Gain margin: the loop stays stable for the gains scaled by kappa in (low, high).
  double gain_margin_low = 0.0, gain_margin_high = 0.0;
  /// Delay margin: the largest input delay in samples (0 .. 5) the loop stays stable with.
  int delay_margin = 0;
  /// J_run of the run from the initial offset; a run that fails is charged 1e4 for each step it
  /// did not reach (see run_failure)
  double run_cost = 0.0;
  double noise_cost = 0.0;  ///< mean J_run of the noisy runs
  std::string run_failure;  ///< why a run failed (empty: all ran)
  /// The run from the initial offset: each output's largest |error| from t0 + settle_time, m,
  /// and each input's smallest and largest value, N.
  Eigen::VectorXd output_error_peak, input_min, input_max;
  /// The noisy runs: each input's largest |u| and the RMS of its deviation from the
  /// feedforward (the noise gain along the task), N.
  Eigen::VectorXd noisy_input_peak, noisy_input_rms;
};

/// A designed gain with its figures.
struct GainDesign {
  Eigen::MatrixXd A, B;  ///< l x n
  Eigen::MatrixXd K_I;   ///< l x outputs with integral action, else empty
  Gains gains;           ///< K_P = H0 A, K_D = H0 B (n x n), and K_I
  GainFigures figures;
  int evaluations = 0;  ///< gains evaluated
  /// The LQR over a family of plants (design.robust): its figures and the plants' labels
  /// (empty labels: the LQR of the model's plant alone).
  FamilyLqr family;
  std::vector<std::string> family_labels;
};

/// A gain's figures under their names (the CLI's JSON, the Python module's dict); `model` names
/// the outputs and inputs.
Record gain_figures_record(const GainFigures& figures, const Model& model);

/// Designs and evaluates gains for one closed-loop problem. Thread-safe to evaluate: every run
/// builds its own controller and plant.
class GainDesigner {
 public:
  /// The problem's controller model, with its plant settings, is the plant of the runs and of
  /// the linearisation (the design knows no other); its task, period, start, run bounds and
  /// initial offset make the runs. `rest` is the task with constant outputs about which the
  /// loop is linearised at t_start (with `initial_gains`); H0 = H(q_h0), or H(q^d) at every step
  /// when `schedule` is GainSchedule::Desired. `noisy_plants`, if not
  /// empty, are the plants of the noisy runs (one per run: the robust design), else the model
  /// itself. It copies the problem and the task.
  GainDesigner(const ClosedLoopProblem& problem, const Task& rest, const VecIn& q_h0,
               GainSchedule schedule, const Gains& initial_gains,
               const GainDesignSettings& settings,
               std::vector<std::shared_ptr<const Model>> noisy_plants = {});

  /// A and B of the gains `g` in the structure (least squares for gains not of that form).
  std::pair<Eigen::MatrixXd, Eigen::MatrixXd> structure_of(const Gains& g) const;
  /// The gains of A, B (scheduled, or mapped through H0), with the integral gain K_I (l x
  /// outputs; empty: none).
  Gains gains_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                 const Eigen::MatrixXd& K_I = {}) const;
  /// K_P = H0 A, K_D = H0 B whatever the schedule (what a gains file holds beside A and B).
  Gains fixed_gains_of(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const {
    return fixed_gains(H0_ * A, H0_ * B);
  }
  /// Figures of A, B and the integral gain K_I (margins included when `margins`; the gain
  /// margin scales all three).
  GainFigures figures(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, bool margins,
                      const Eigen::MatrixXd& K_I = {}) const;
  /// The spectral radius at rest of A, B (and K_I).
  double spectral_radius(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& K_I = {}) const;
  /// The LQR design (method Lqr): the gain of the sampled plant at rest for the weights W_y,
  /// W_u with every mode inside the spectral radius bound, in the controller's structure
  /// (lqr_structure), with its figures; with integral_time, the integral action's too. Over the
  /// plants of `family` when it is not empty (lqr_design).
  GainDesign design_lqr(const std::vector<LqrMember>& family = {}) const;
  /// The design from A0, B0 (if they do not stabilise the loop at rest, the radius alone is
  /// lowered first). `progress`, if set, gets (iteration, J, rho) after each iteration
  /// (iteration -1, J infinite: the stabilising stage).
  GainDesign design(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& B0,
                    const std::function<void(int, double, double)>& progress = {}) const;

  const SampledLoop& loop() const { return loop_; }
  int threads() const { return threads_; }

 private:
  struct RunFigures;
  // J_run of one run (noise seed 0: none, from the initial offset); figures if asked
  double run_cost(const Gains& g, unsigned seed, RunFigures* f) const;
  // J of A, B and its spectral radius (the runs in parallel when `parallel`)
  double cost(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double* rho, bool parallel) const;
  SampledLoop with(const Gains& gains) const;

  ClosedLoopProblem p_;
  const Model& model_;  ///< *p_.model
  Task rest_;
  GainDesignSettings s_;
  int threads_ = 1;
  Eigen::MatrixXd H0_, H0pinv_;
  GainSchedule schedule_;
  SampledLoop loop_;
  std::vector<Eigen::VectorXd> feedforward_;  // the task's inputs at each step
  std::vector<std::shared_ptr<const Model>> noisy_plants_;
  Eigen::VectorXd Wy_, Wu_;
  mutable std::atomic<int> evaluations_{0};
};

/// Sums sum_k A^k Q (A^k)^T (the discrete Lyapunov equation X = A X A^T + Q) by doubling;
/// requires rho(A) < 1 (returns false when the sum does not converge).
bool lyapunov_sum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q, Eigen::MatrixXd& X);

}  // namespace underact
