#pragma once
/// \file design/sweep.hpp
/// Robustness sweeps (Monte Carlo): closed-loop runs whose plant differs from the controller's
/// model by sampled parameter errors, with measurement noise of its own seed and a sampled
/// input delay; the runs are independent and go in parallel. The same samples serve every gain
/// compared (common random numbers), so that differences between gains are not sampling noise.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "underact/control/closed_loop_problem.hpp"
#include "underact/control/inverse_dynamics.hpp"
#include "underact/core/record.hpp"
#include "underact/core/table.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/model/parametric_model.hpp"

namespace underact {

/// What a sweep samples (a scenario's `sweep:` section).
struct SweepSettings {
  int runs = 100;
  unsigned seed = 1;  ///< of the sampling (each run's noise has a seed drawn from it)
  /// Parameters of the plant model and the relative half-width of their uniform errors: the
  /// plant's value is the nominal times 1 + r, r uniform in [-w, w].
  std::vector<std::pair<std::string, double>> parameters;
  double position_noise = 1e-4;      ///< measurement noise std, m
  double velocity_noise = 1e-3;      ///< m/s
  std::vector<int> delays = {0, 1};  ///< input delay in samples, drawn uniformly from these
  double settle_time = 3.0;          ///< s: output error peaks count from t_start + this
  int threads = 0;                   ///< 0: all cores
  /// The corners instead of random draws: every parameter at 1 - w, 1 and 1 + w (3^k plants),
  /// each with every delay; runs must then be corner_runs().
  bool corners = false;
  int corner_runs() const;
  void validate() const;
};

/// One run's draw.
struct SweepSample {
  std::vector<double> factors;  ///< per SweepSettings::parameters: 1 + r
  unsigned noise_seed = 1;
  int delay = 0;
};

/// The parameter errors in words, e.g. "m_SU +-20 %, L34 +-5 %" ("none").
std::string describe_parameter_errors(const SweepSettings& settings);

/// The draws of a sweep: deterministic in settings.seed (with corners, the corners in order, the
/// first parameter fastest, each plant with every delay; noise seeds drawn as for random draws).
std::vector<SweepSample> sample_sweep(const SweepSettings& settings);

/// One run's outcome.
struct SweepRun {
  Status status = Status::Ok;
  double t = 0.0;      ///< time reached, s
  std::string reason;  ///< why it stopped (empty: ok)
  /// Each output's largest |error| from t_start + settle_time, m; each input's largest |u|, N;
  /// the smallest tension of the tension-only inputs, N (infinite without any).
  Eigen::VectorXd output_error_peak, input_peak;
  double tension_min = 0.0;
  /// Against the problem's input limits: the instants an input was outside its bounds (summed
  /// over the bounds) and the least margin over them all (NaN without limits; negative: the
  /// worst excess).
  long limit_steps_over = 0;
  double limit_least_margin = std::numeric_limits<double>::quiet_NaN();
};

/// The runs of one sweep of a closed-loop problem: each draw's plant is `plants` built with the
/// settings' parameters multiplied by the draw's factors (the problem's plant model itself when
/// the settings name no parameter). It copies the problem, the plants and the settings.
class Sweep {
 public:
  Sweep(const ClosedLoopProblem& problem, ParametricModel plants, const SweepSettings& settings);
  /// The draw's plant model.
  std::shared_ptr<const Model> plant_of(const SweepSample& sample) const;
  /// The runs of the draws with these gains, in parallel (settings.threads). `progress`, if set,
  /// is called after each run with the number done (from the calling thread or a worker;
  /// serialised).
  std::vector<SweepRun> run(const Gains& gains, const std::vector<SweepSample>& samples,
                            const std::function<void(int)>& progress = {}) const;
  const SweepSettings& settings() const { return s_; }

 private:
  SweepRun one(const Gains& gains, const SweepSample& sample) const;
  ClosedLoopProblem p_;
  ParametricModel plants_;
  SweepSettings s_;
};

/// The runs as a table, one row per draw: run, factor:<parameter>..., noise_seed,
/// delay_samples, ok, t, error_peak:<output>..., input_peak:<input>..., tension_min (NaN without
/// a tension-only input), limit_steps_over, limit_least_margin (SweepRun's), and each run's
/// status.
/// Its columns.
std::vector<std::string> sweep_table_columns(const SweepSettings& settings, const Model& model);
void sweep_table(const SweepSettings& settings, const std::vector<SweepSample>& samples,
                 const std::vector<SweepRun>& runs, const Model& model, RowSink& rows);

/// Statistics of a sweep: the share of runs that ran to the end, and over those the median,
/// 95th percentile and maximum of each figure.
struct SweepStatistics {
  int runs = 0, succeeded = 0;
  struct Quantiles {
    double median = 0.0, p95 = 0.0, max = 0.0;
  };
  std::vector<Quantiles> output_error_peak, input_peak;
  Quantiles tension_min;   ///< the lower quantiles: median, 5th percentile (in p95), minimum
  int outside_limits = 0;  ///< runs (all, ended or not) with an input outside its bounds
};
SweepStatistics sweep_statistics(const std::vector<SweepRun>& runs);
/// A sweep's figures for one set of gains under their names: succeeded, success_rate, the
/// quantiles of each output's error peak and each input's peak ({median, p95, max}), of the
/// least tension ({median, p5, min}), the failures counted by status, and with input limits the
/// runs that left them (runs_outside_limits).
Record sweep_record(const SweepStatistics& statistics, const std::vector<SweepRun>& runs,
                    const Model& model);

}  // namespace underact
