#pragma once
/// \file control/actuator_limits.hpp
/// Limits on inputs (the fans' |F| <= 2 N, a motor's torque, a cable's least tension) checked at
/// every step of a run: what left its bounds, when first and last, how often, by how much at
/// worst, and how near each input came to them. The run goes on; a report says so: a run that
/// needs more than an input can give must say which input, when and how much.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace underact {

/// lower <= u_input <= upper (units of the input); a side without a bound is infinite.
struct InputLimit {
  int input = -1;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// |u_input| <= limit.
  static InputLimit symmetric(int input, double limit) { return {input, -limit, limit}; }
  bool is_symmetric() const { return lower == -upper; }
  /// How far inside the bounds u is: min(u - lower, upper - u); negative outside, by that much.
  double margin(double u) const { return std::min(u - lower, upper - u); }
};

/// What one limited input did over a run.
struct InputLimitReport {
  InputLimit bound;
  double peak = 0.0;    ///< largest |u| seen
  double peak_t = 0.0;  ///< when
  /// The least margin (InputLimit::margin) over the run and when: negative, the worst excess.
  double least_margin = std::numeric_limits<double>::infinity();
  double least_margin_t = std::numeric_limits<double>::quiet_NaN();
  long steps_over = 0;  ///< instants outside
  /// instants at or outside (margin <= 0): a bound active, as when the controller holds it
  long steps_active = 0;
  double first_over_t = std::numeric_limits<double>::quiet_NaN();  ///< the first such instant
  double last_over_t = std::numeric_limits<double>::quiet_NaN();   ///< the last
};

/// Watches the limited inputs over the instants of a run (no allocation after construction).
class InputLimitMonitor {
 public:
  explicit InputLimitMonitor(const std::vector<InputLimit>& limits) {
    for (const auto& l : limits) reports_.push_back({l});
  }
  void observe(double t, const Eigen::Ref<const Eigen::VectorXd>& u) {
    for (auto& r : reports_) {
      const double v = u[r.bound.input], a = std::abs(v), m = r.bound.margin(v);
      if (a > r.peak) {
        r.peak = a;
        r.peak_t = t;
      }
      if (m < r.least_margin) {
        r.least_margin = m;
        r.least_margin_t = t;
      }
      if (m <= 0.0) ++r.steps_active;
      if (m < 0.0) {
        if (r.steps_over++ == 0) r.first_over_t = t;
        r.last_over_t = t;
      }
    }
  }
  const std::vector<InputLimitReport>& reports() const { return reports_; }

 private:
  std::vector<InputLimitReport> reports_;
};

}  // namespace underact
