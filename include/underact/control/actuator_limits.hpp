#pragma once
/// \file control/actuator_limits.hpp
/// Limits on inputs (the fans' |F| <= 2 N, a motor's torque) checked at every step of a run:
/// what exceeded its limit, when first, how often and by how much at worst. The run goes on; a
/// report says so: a run that needs more than an input can give must say which input, when and
/// how much.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

namespace underact {

/// |u_input| <= limit (units of the input).
struct InputLimit {
  int input = -1;
  double limit = 0.0;
};

/// What one limited input did over a run.
struct InputLimitReport {
  InputLimit bound;
  double peak = 0.0;                                               ///< largest |u| seen
  double peak_t = 0.0;                                             ///< when
  long steps_over = 0;                                             ///< instants with |u| > limit
  double first_over_t = std::numeric_limits<double>::quiet_NaN();  ///< first such instant
};

/// Watches the limited inputs over the instants of a run (no allocation after construction).
class InputLimitMonitor {
 public:
  explicit InputLimitMonitor(const std::vector<InputLimit>& limits) {
    for (const auto& l : limits) reports_.push_back({l});
  }
  void observe(double t, const Eigen::Ref<const Eigen::VectorXd>& u) {
    for (auto& r : reports_) {
      const double a = std::abs(u[r.bound.input]);
      if (a > r.peak) {
        r.peak = a;
        r.peak_t = t;
      }
      if (a > r.bound.limit) {
        if (r.steps_over++ == 0) r.first_over_t = t;
      }
    }
  }
  const std::vector<InputLimitReport>& reports() const { return reports_; }

 private:
  std::vector<InputLimitReport> reports_;
};

}  // namespace underact
