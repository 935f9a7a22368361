#pragma once
/// \file control/path_governor.hpp
/// A governed path (docs/control.md, "A governed path"): the task followed through a path time
/// s(t) instead of t, p(s(t)), so that the robot slows down where its inputs could not follow
/// the task as written. The rate r = s' is commanded each step from a table of the rates at
/// which the feedforward stays within the inputs' bounds along the path, the least of them over
/// a preview ahead, and reaches r through four first-order lags: s is then four times
/// continuously differentiable, which the inverse dynamics of an under-actuated robot need
/// (its inputs depend on the outputs' fourth derivatives). The rate law depends on the path
/// time alone, so the governed run's length is known before it starts (completion()).

#include <array>
#include <vector>

#include "underact/model/taylor.hpp"

namespace underact {

/// How the path is governed (`controller.governor`).
struct GovernorSettings {
  bool enabled = false;
  double bandwidth = 10.0;  ///< omega of each of the four lags the rate passes, rad/s
  /// Path time looked ahead for the least admissible rate, s; 0: 12 / bandwidth, the lags'
  /// settling time (the rate is within 0.23 % of a step of its command 12 / omega after it).
  double preview = 0.0;
  /// Fraction of each bound kept clear when the table is made (a bound b is taken as
  /// b - margin |b| inside), for the feedback's share of the inputs.
  double margin = 0.05;
  double min_rate = 1.0 / 16.0;  ///< the slowest rate the table may hold, 1/64 .. 1
  double max_rate = 1.0;         ///< the fastest, 1 .. 16 (above 1: the path may catch up)
  /// Throws underact::Error naming the field (bandwidth, preview, margin, min_rate, max_rate).
  void validate() const;
  /// The preview in effect, s.
  double preview_time() const { return preview > 0.0 ? preview : 12.0 / bandwidth; }
};

/// The governor's state between steps, part of the controller's (ControllerState).
struct GovernorState {
  bool active = false;  ///< governing (from the controller's start at t0)
  /// x = (d, y4, y3, y2, y1): d = s - t (minus the time lost so far), then the four lags'
  /// outputs as deviations of the rate from 1, the last lag's first (y4 = r - 1 = d').
  std::array<double, 5> x{};
  double command = 1.0;     ///< the rate commanded over the last step
  double least_rate = 1.0;  ///< the least rate reached since the start
  /// s(t) = t exactly: every deviation zero, the path followed as written.
  bool on_schedule() const {
    for (double v : x)
      if (v != 0.0) return false;
    return true;
  }
};

/// The rate law of a governed path at the controller's period.
class PathGovernor {
 public:
  /// `rates[i]`: the largest rate at which the task can be followed within its bounds at path
  /// time t0 + i ds (the table, scenario/governor.hpp makes it); h: the controller's period,
  /// s. Throws underact::Error on an empty table, a rate outside [min_rate, max_rate], or a
  /// step or period that is not positive (the field named).
  PathGovernor(double t0, double ds, std::vector<double> rates, double h,
               const GovernorSettings& settings);
  /// The table's rate at path time s (linear between its points, its ends held outside).
  double admissible(double s) const;
  /// The rate commanded at path time s: the least admissible rate over [s, s + preview],
  /// linear between the table's points; max_rate beyond the table's end.
  double command(double s) const;
  /// The state of a start at t0: active, on schedule.
  void start(GovernorState& g) const;
  /// One period from time t: the command at the path time reached, t + d, held over the
  /// period, through the lags (their exact discretisation). No allocation.
  void advance(GovernorState& g, double t) const;
  /// s(t + tau) about tau = 0 at the state's time t (its Taylor coefficients: t + d, 1 + d',
  /// d''/2, ...), the command of the last period held. Orders up to 4 are continuous across
  /// periods.
  Taylor clock(const GovernorState& g, double t) const;
  /// The time at which the path time, from t0 on schedule, first reaches s_end, on the grid
  /// t0 + k h; NaN when it would take more than max_steps periods.
  double completion(double t0, double s_end, double max_steps) const;
  double period() const { return h_; }
  const GovernorSettings& settings() const { return settings_; }
  /// The table (rates at t0 + i ds).
  const std::vector<double>& rates() const { return rates_; }
  double table_start() const { return t0_; }
  double table_step() const { return ds_; }

 private:
  double interpolate(const std::vector<double>& v, double s) const;
  double t0_, ds_, h_;
  std::vector<double> rates_, window_;  ///< the table and its least over the preview
  GovernorSettings settings_;
  /// x' = A x + b (command - 1) and its exact discretisation over h: x+ = Phi x + Gamma u
  std::array<std::array<double, 5>, 5> A_{}, Phi_{};
  std::array<double, 5> b_{}, Gamma_{};
};

}  // namespace underact
