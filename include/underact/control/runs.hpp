#pragma once
/// \file control/runs.hpp
/// The three runs of the tool as library calls, each with its statistics and an optional sink
/// for its rows: the feedforward (run_inverse, `underact inverse`), the closed loop
/// (run_simulate, `underact simulate`) and the open loop under a given input series
/// (run_open_loop, `underact simulate-open`). The CLI writes the rows to CSV and the statistics
/// to summary.json; the Python module returns them as arrays and dicts. The runs never print
/// and never exit; they stop at the first failure and say why in the summary.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "underact/control/closed_loop.hpp"
#include "underact/control/actuator_limits.hpp"
#include "underact/control/inverse_dynamics.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

/// Closed-form reference of the climber coordinate (paper Fig. 5a): the single and double
/// pendulum models (closed_form.hpp) along the task's x, (y,) z, h_cc outputs. A spatial model's
/// climber has two coordinates (x and y) and the task a y output.
struct ClimberReference {
  bool enabled = false;
  int climber = -1;               ///< coordinate index (x)
  int climber_y = -1;             ///< coordinate index of the climber's y (-1: planar)
  int x = -1, z = -1, h_cc = -1;  ///< output indices
  int y = -1;                     ///< output index of y (-1: planar)
  double m_su = 0.0, m_cc = 0.0, g = 9.81;
};

/// The climber positions of both closed forms at t (NaN where a model has no solution: a
/// slack cable, an impossible geometry).
struct ClimberClosedForm {
  double single_x = std::numeric_limits<double>::quiet_NaN(), double_x = single_x,
         single_y = single_x, double_y = single_x;
};
/// Evaluates both closed forms of `r` along `task` at t; false (and NaNs) where either has none.
bool climber_closed_form(const ClimberReference& r, const Task& task, double t,
                         ClimberClosedForm& out);

/// Receives a run's table: the column names once, then one row per sampling instant with the
/// status of that instant (the CLI's CSV has it as its last column, `status`).
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;
  virtual void row(const std::vector<double>& values, Status status) = 0;
};

/// What a run records besides its statistics.
struct RunOptions {
  ClimberReference reference;            ///< adds the cf:<climber>_single/_double columns
  std::vector<InputLimit> input_limits;  ///< checked at every instant (the run goes on)
  RowSink* rows = nullptr;               ///< not owned; may be null
};

/// Which run a summary is of.
enum class RunKind { Inverse, Simulate, OpenLoop };

/// A run's figures (SI units: m, s, N; step times in microseconds of wall clock). Fields that a
/// kind of run does not measure keep their defaults (NaN, empty).
struct RunSummary {
  RunKind kind = RunKind::Simulate;
  bool reference = false;  ///< the climber's closed-form reference was evaluated
  Status status = Status::Ok;
  std::string reason;             ///< why the run stopped (empty: it reached its end)
  double t_end = 0.0;             ///< time reached, s
  long steps = 0;                 ///< steps taken (rows - 1)
  Eigen::VectorXd input_abs_max;  ///< each input's largest |u| (l)
  /// the least tension of the tension-only inputs, N (NaN without any)
  double cable_tension_min = std::numeric_limits<double>::quiet_NaN();
  /// max |phi| of the plant: after the first second (closed loop), over the run (open loop)
  double constraint_violation_max = 0.0;
  /// closed loop: each servo output's largest |h - p|, over the run and over its last second
  Eigen::VectorXd output_error_abs_max, output_error_abs_max_last_1s;
  /// Newton (controller runs): iterations per step, matrices per step (mean), steps accepted at
  /// the round-off floor, the largest condition estimate (inverse; NaN with the sparse LU)
  double newton_iterations_median = 0.0, newton_iterations_max = 0.0;
  double newton_matrices_per_step = 0.0;
  long round_off_floor_steps = 0;
  double condition_max = std::numeric_limits<double>::quiet_NaN();
  double step_time_median_us = 0.0, step_time_worst_us = 0.0;
  /// inverse with a reference: the climber's largest distance from each closed form (NaN if
  /// the closed form was defined nowhere) and the instants where it was not defined
  double climber_vs_single = std::numeric_limits<double>::quiet_NaN();
  double climber_vs_double = std::numeric_limits<double>::quiet_NaN();
  long closed_form_undefined_rows = 0;
  std::vector<InputLimitReport> input_limits;
};

/// One figure of a summary under its name in the CLI's summary.json (and the Python module's
/// summary dict): a number (NaN where it is undefined: null, None), or one number per input or
/// output name.
struct SummaryFigure {
  std::string name;
  double value = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<std::string, double>> by_name;  ///< non-empty: a figure per name
  bool count = false;                                   ///< an integer (steps, rows)
};
/// The figures a run of its kind measures, named; `model` gives the input and output names.
std::vector<SummaryFigure> summary_figures(const RunSummary& summary, const Model& model);

/// The feedforward from t0 to t_end (steps: round((t_end - t0) / dt)): the controller
/// initialised at t0 (throws underact::Error if that fails) and stepped with the measurement
/// equal to its desired state, so that its gains play no part. Columns: t, qd:*, vd:*, u:*,
/// lambda:*, p:*, [cf:*], newton_iterations, condition, step_time_us.
RunSummary run_inverse(InverseDynamicsSolver& controller, double t0, double t_end,
                       const RunOptions& options = {});

/// The closed loop: the controller initialised at t0 and the plant started at its desired state
/// moved by `offset` (start_closed_loop), then ClosedLoop to loop.t_end. Columns: t, q:*, v:*,
/// qd:*, vd:*, u:*, lambda:*, phi:*, h:*, p:*, [cf:*], newton_iterations, step_time_us.
RunSummary run_simulate(InverseDynamicsSolver& controller, Simulator& plant, double t0,
                        const VecIn& offset, const ClosedLoopSettings& loop,
                        const RunOptions& options = {});

/// Input time series: row k holds u(t_k), held constant until t_{k+1}.
struct InputSeries {
  std::vector<double> t;  ///< strictly increasing sample times, s
  Eigen::MatrixXd u;      ///< rows = samples, columns = the model's inputs in model order
  std::string source;     ///< where it came from, for messages (a file name; may be empty)
};

/// The plant from its current state (set it with reset() at series.t[0]) under the series,
/// zero-order hold. Stops at a slack cable (naming it, the time and the series' row) or a
/// failed integration. Columns: t, q:*, v:*, u:*, lambda:*, phi:*, h:*.
RunSummary run_open_loop(Simulator& plant, const InputSeries& series,
                         const RunOptions& options = {});

}  // namespace underact
