#pragma once
/// \file core/window_peak.hpp
/// The elementwise peak of |values| over a window of a run (after a settling time, the last
/// second): NaN until the window holds a sample, so that a window the run never reached reports
/// its peak as absent, never as 0.

#include <Eigen/Core>
#include <limits>

namespace underact {

class WindowPeak {
 public:
  explicit WindowPeak(Eigen::Index size)
      : peak_(Eigen::VectorXd::Constant(size, std::numeric_limits<double>::quiet_NaN())) {}
  /// One sample of the window (its absolute values are taken).
  void observe(const Eigen::Ref<const Eigen::VectorXd>& values) {
    if (empty_) {
      peak_ = values.cwiseAbs();
      empty_ = false;
    } else {
      peak_ = peak_.cwiseMax(values.cwiseAbs());
    }
  }
  bool empty() const { return empty_; }
  /// The peak; NaN entries while the window is empty.
  const Eigen::VectorXd& value() const { return peak_; }

 private:
  Eigen::VectorXd peak_;
  bool empty_ = true;
};

}  // namespace underact
