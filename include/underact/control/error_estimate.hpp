#pragma once
/// \file control/error_estimate.hpp
/// The feedforward's own error estimate (docs/control.md, "Error estimate"): the same controller
/// run beside it at half the step, two of its steps to each of the run's. At each common instant
/// each input's error is estimated by Richardson's formula,
///   e_i = |u_i(h) - u_i(h/2)| 2^p / (2^p - 1),   p the discretisation's order.
/// A row is vouched for when every input's estimate, at the row and the two rows on each side
/// (two wrong runs agree by chance where their curves cross), is within `tolerance` times the
/// input's size. Each input is judged in its own units: its size is the scale the scenario gives
/// it, else its own largest |u_i| over the rows vouched for (the smallest such sizes, found by
/// removing unvouched rows until none is left to remove, so that a run that blows up cannot lend
/// its wrong peaks as the measure of its errors), at least its round-off floor: the input whose
/// generalised force is 1e-9 of the largest input's (an input that is zero but for round-off).
/// Where the half-step run has failed, nothing is vouched for. No exact solution is needed, and
/// round-off, a start-up transient or a discrete instability, which do not shrink like h^p, make
/// the two runs disagree and are flagged.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "underact/control/inverse_dynamics.hpp"

namespace underact {

/// Whether the feedforward estimates its error, and how much it tolerates.
struct ErrorEstimateSettings {
  bool enabled = true;
  /// a row is vouched for when every input's estimate is at most this fraction of its size
  double tolerance = 0.1;
  /// per input (l, units of the input; `run.error_scale`): the size its errors are judged
  /// against; 0 or empty: its own peak over the rows vouched for
  Eigen::VectorXd scale;
};

/// What the estimate found over a run.
struct ErrorEstimateReport {
  double tolerance = 0.0;        ///< as set
  Eigen::VectorXd estimate_max;  ///< each input's largest estimate, units of the input
  long rows = 0;                 ///< rows compared (the half-step run's failures included)
  long rows_over = 0;            ///< rows not vouched for
  double first_over_t = std::numeric_limits<double>::quiet_NaN();
  /// the row with the largest estimate relative to its input's size: when, which input, ratio
  double worst_t = std::numeric_limits<double>::quiet_NaN();
  int worst_input = -1;
  double worst_ratio = 0.0;
  /// the half-step run's failure (Ok while it keeps up) and when
  Status half_step_status = Status::Ok;
  double half_step_failed_t = std::numeric_limits<double>::quiet_NaN();
  std::string half_step_reason;
};

/// The half-step controller of a feedforward and the comparison of the feedforward's rows with
/// it. The rows' verdicts need the whole run (the inputs' sizes): observe() keeps each row's
/// inputs and estimates, finish() judges them.
class HalfStepEstimate {
 public:
  /// `half`: a controller of the run's model, task and settings at half its step (not owned).
  /// `scale`: ErrorEstimateSettings::scale. Throws underact::Error (field run.error_tolerance)
  /// unless 0 < tolerance < infinity, or (run.error_scale) on a scale of the wrong size or not
  /// finite and non-negative.
  HalfStepEstimate(InverseDynamicsSolver& half, double tolerance,
                   const Eigen::VectorXd& scale = {});
  /// Starts the half-step run at t0 (a failed start leaves every row unvouched) and forgets the
  /// rows of an earlier run.
  void initialise(double t0);
  /// The run's inputs u at its instant t (t0 + k h): the half-step run advanced to t (two steps
  /// per step of the run), then each input's estimate, kept with u.
  void observe(double t, const VecIn& u);
  /// Each input's estimate at the last observed row (NaN where the half-step run has failed).
  const Eigen::VectorXd& estimate() const { return estimate_; }
  /// After the run's last row: whether each observed row is vouched for, in the order
  /// observed; fills report().
  std::vector<bool> finish();
  const ErrorEstimateReport& report() const { return report_; }
  /// Richardson's factor 2^p / (2^p - 1) of an order p.
  static double factor(int order);
  /// An input's size is at least the input whose generalised force (|H_i(q0)| |u_i|, the column's
  /// largest entry) is this fraction of the largest input's: its round-off floor.
  static constexpr double kRoundOffFloor = 1e-9;
  /// A row's verdict takes each estimate's largest over this many rows on each side.
  static constexpr size_t kWindow = 2;

 private:
  void fail(Status status, double t, std::string reason);
  InverseDynamicsSolver& half_;
  double tolerance_, factor_;
  bool running_ = false;
  Eigen::VectorXd estimate_, qd_, vd_;
  Eigen::VectorXd scale_;          ///< the given sizes (0: own peak)
  Eigen::VectorXd column_;         ///< each input's column norm of H at the initial positions
  std::vector<double> t_, u_, e_;  ///< the rows' times, inputs and estimates (l per row)
  ErrorEstimateReport report_;
};

/// The verdicts of HalfStepEstimate::finish on any rows: times t (rows), inputs u and estimates e
/// (rows x l each, row-major), each input's given size `scale` (0: its own peak) and its column
/// norm of H (l); fills `report` (whose tolerance it keeps) and returns whether each row is
/// vouched for.
std::vector<bool> judge_error_estimates(const std::vector<double>& t, const std::vector<double>& u,
                                        const std::vector<double>& e, const Eigen::VectorXd& scale,
                                        const Eigen::VectorXd& column, double tolerance,
                                        ErrorEstimateReport& report);
/// Each input's column norm of H at the model's initial positions (the round-off floor's
/// measure of an input's generalised force).
Eigen::VectorXd input_column_norms(const Model& model);

}  // namespace underact
