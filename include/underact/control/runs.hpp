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

#include "underact/control/actuator_limits.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/error_estimate.hpp"
#include "underact/control/inverse_dynamics.hpp"
#include "underact/core/record.hpp"
#include "underact/core/table.hpp"
#include "underact/dynamics/simulator.hpp"

namespace underact {

/// A reference computed beside a run: columns of its own in the run's rows and figures of its
/// own in its summary (the climber's pendulum closed forms, studies/climber_reference.hpp).
class RunReference {
 public:
  virtual ~RunReference() = default;
  /// The names of its columns, written after the run's p:* columns.
  virtual std::vector<std::string> columns() const = 0;
  /// A run begins: forget what earlier runs observed.
  virtual void begin() = 0;
  /// At the run's instant t with the controller's desired positions (n): its values
  /// (columns().size() of them, NaN where it is undefined) into `values` unless that is null.
  /// `compare`: the run is the feedforward, whose desired positions are its result, to be
  /// compared with the reference in its figures.
  virtual void observe(double t, const Eigen::VectorXd& q_desired, bool compare,
                       double* values) = 0;
  /// Its figures, added to the feedforward's summary.
  virtual void add_figures(Record& figures) const = 0;
};

/// What a run records besides its statistics.
struct RunOptions {
  RunReference* reference = nullptr;     ///< adds its columns and figures; not owned
  std::vector<InputLimit> input_limits;  ///< checked at every instant (the run goes on)
  RowSink* rows = nullptr;               ///< not owned; may be null
  /// the feedforward's error estimate (run_inverse only): adds uerr:* columns, flags the rows
  /// it cannot vouch for and makes a run with such rows Inaccurate; not owned; may be null
  HalfStepEstimate* error_estimate = nullptr;
};

/// Which run a summary is of.
enum class RunKind { Inverse, Simulate, OpenLoop };

/// A run's figures (SI units: m, s, N; step times in microseconds of wall clock). Fields that a
/// kind of run does not measure keep their defaults (NaN, empty).
struct RunSummary {
  RunKind kind = RunKind::Simulate;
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
  /// the feedforward of a controller with input bounds: the rows whose inputs the bounds held
  /// (they do not realise the task: the run is Inaccurate) and the first one's time
  long inputs_held_rows = 0;
  double inputs_held_first_t = std::numeric_limits<double>::quiet_NaN();
  double condition_max = std::numeric_limits<double>::quiet_NaN();
  double step_time_median_us = 0.0, step_time_worst_us = 0.0;
  /// the feedforward with a reference: the reference's figures (RunReference::add_figures)
  Record reference_figures;
  std::vector<InputLimitReport> input_limits;
  /// the feedforward with an error estimate: what it found (rows == 0 without one)
  ErrorEstimateReport error_estimate;
  /// A governed path (InverseDynamicsSolver::set_governor): the path time reached at t_end,
  /// the time lost to the governor (t_end - path time), the least rate; governed false and
  /// the figures NaN without a governor.
  struct Governed {
    bool governed = false;
    double path_time_end = std::numeric_limits<double>::quiet_NaN();
    double time_lost = std::numeric_limits<double>::quiet_NaN();
    double least_rate = std::numeric_limits<double>::quiet_NaN();
  } governor;
  /// A run on a bounded inverse (bounded_runs.hpp): its horizon, from when to when the robot
  /// moves and the outputs do (s; the pre-actuation is outputs_from - moves_from), and the
  /// internal dynamics' eigenvalues at the starting rest (1/s); used false without one.
  struct Bounded {
    bool used = false;
    double horizon_start = std::numeric_limits<double>::quiet_NaN();
    double horizon_end = std::numeric_limits<double>::quiet_NaN();
    double moves_from = std::numeric_limits<double>::quiet_NaN();
    double outputs_from = std::numeric_limits<double>::quiet_NaN();
    double outputs_until = std::numeric_limits<double>::quiet_NaN();
    double moves_until = std::numeric_limits<double>::quiet_NaN();
    Eigen::VectorXcd eigenvalues;
  } bounded;
};

/// The figures a run of its kind measures, named as the CLI's summary.json and the Python
/// module's summary dict name them: `status` ("ok" or the status's name), `reason` (why it
/// stopped, if it did), then the figures; `model` gives the input and output names.
Record run_figures(const RunSummary& summary, const Model& model);
/// The summary of an open-loop run (`simulate-open`): the status, the model's name, the
/// integrator, then the run's figures.
Record open_loop_record(const RunSummary& summary, const Model& model,
                        const SimulatorSettings& plant);

/// The feedforward from t0 to t_end (steps: round((t_end - t0) / dt)): the controller
/// initialised at t0 (throws underact::Error if that fails) and stepped with the measurement
/// equal to its desired state, so that its gains play no part. Columns: t, qd:*, vd:*, u:*,
/// lambda:*, p:*, [cf:*], [uerr:*], [path_time], newton_iterations, condition, step_time_us
/// (path_time with a governor, and p then the outputs along the governed path). With an error
/// estimate (options.error_estimate), a converged row it cannot vouch for has status
/// Inaccurate, and so has the run that reaches its end with such rows (its reason says where);
/// its rows are then handed on when the run ends, failed or not, since the verdicts need the
/// inputs' sizes over the whole run.
RunSummary run_inverse(InverseDynamicsSolver& controller, double t0, double t_end,
                       const RunOptions& options = {});

/// The closed loop: the controller initialised at t0 and the plant started at its desired state
/// moved by `offset` (start_closed_loop), then ClosedLoop to loop.t_end. Columns: t, q:*, v:*,
/// qd:*, vd:*, u:*, lambda:*, phi:*, h:*, p:*, [cf:*], [path_time], newton_iterations,
/// step_time_us.
RunSummary run_simulate(InverseDynamicsSolver& controller, Plant& plant, double t0,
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
