#include "underact/control/error_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "underact/core/error.hpp"

namespace underact {

double HalfStepEstimate::factor(int order) {
  const double two_p = std::ldexp(1.0, order);
  return two_p / (two_p - 1.0);
}

HalfStepEstimate::HalfStepEstimate(InverseDynamicsSolver& half, double tolerance)
    : half_(half), tolerance_(tolerance), factor_(factor(half.discretisation().order())) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw Error(
        "the error estimate's tolerance must be a positive number, got " + number_text(tolerance),
        "run.error_tolerance");
  const int l = half.model().l(), n = half.model().n();
  estimate_ = Eigen::VectorXd::Constant(l, std::numeric_limits<double>::quiet_NaN());
  qd_.resize(n);
  vd_.resize(n);
  report_.tolerance = tolerance;
}

void HalfStepEstimate::fail(Status status, double t, std::string reason) {
  running_ = false;
  report_.half_step_status = status;
  report_.half_step_failed_t = t;
  report_.half_step_reason = std::move(reason);
}

void HalfStepEstimate::initialise(double t0) {
  report_ = ErrorEstimateReport{};
  report_.tolerance = tolerance_;
  t_.clear();
  u_.clear();
  e_.clear();
  try {
    half_.initialise(t0);
    running_ = half_.report().status == Status::Ok;
    if (!running_) fail(half_.report().status, t0, describe_failure(half_, half_.report().status));
  } catch (const Error& e) {
    fail(Status::MaxIterations, t0, "its start failed: " + e.description());
  }
}

void HalfStepEstimate::observe(double t, const VecIn& u) {
  // the half-step run to t: its steps until its time reaches t
  const double h = half_.dt();
  while (running_ && half_.t() < t - 0.25 * h) {
    qd_ = half_.q_desired();
    vd_ = half_.v_desired();
    const Status st = half_.step(qd_, vd_);
    if (st != Status::Ok) fail(st, half_.t(), describe_failure(half_, st));
  }
  for (Eigen::Index i = 0; i < u.size(); ++i)
    estimate_[i] = running_ ? factor_ * std::abs(u[i] - half_.u()[i])
                            : std::numeric_limits<double>::quiet_NaN();
  t_.push_back(t);
  u_.insert(u_.end(), u.data(), u.data() + u.size());
  e_.insert(e_.end(), estimate_.data(), estimate_.data() + estimate_.size());
}

std::vector<bool> HalfStepEstimate::finish() {
  const size_t rows = t_.size(), l = static_cast<size_t>(estimate_.size());
  std::vector<bool> vouched(rows, true);
  std::vector<double> size(l, 0.0);
  // The verdicts use each estimate's envelope, its largest over the row and kWindow rows on
  // each side: two runs that are both wrong (ringing, round-off) agree by chance at single rows
  // where their curves cross, and a smooth error is changed by O(kWindow h) only.
  std::vector<double> env(e_.size());
  for (size_t k = 0; k < rows; ++k)
    for (size_t i = 0; i < l; ++i) {
      double m = 0.0;
      const size_t lo = k >= kWindow ? k - kWindow : 0, hi = std::min(rows - 1, k + kWindow);
      for (size_t j = lo; j <= hi; ++j) {
        const double e = e_[j * l + i];
        m = std::isnan(e) || std::isnan(m) ? std::numeric_limits<double>::quiet_NaN()
                                           : std::max(m, e);
      }
      env[k * l + i] = m;
    }
  // the inputs' sizes over the rows vouched for (or all rows), and the floor they set
  double floor = 0.0;
  auto measure = [&](bool all_rows) {
    std::fill(size.begin(), size.end(), 0.0);
    for (size_t k = 0; k < rows; ++k)
      if (all_rows || vouched[k])
        for (size_t i = 0; i < l; ++i) size[i] = std::max(size[i], std::abs(u_[k * l + i]));
    floor = l > 0 ? kSizeFloor * *std::max_element(size.begin(), size.end()) : 0.0;
  };
  auto ratio = [&](size_t k, size_t i) {
    const double scale = std::max(size[i], floor), e = env[k * l + i];
    if (std::isnan(e)) return std::numeric_limits<double>::quiet_NaN();
    return scale > 0.0 ? e / scale : (e > 0.0 ? INFINITY : 0.0);
  };
  // The sizes over the rows vouched for, and the rows vouched for under the sizes: from all
  // rows, unvouched rows removed until the verdicts no longer change. The sizes only shrink and
  // the rows only leave; a run that blows up by a factor g per step loses the rows within a
  // factor 1/tolerance of its peak in each round, so a few rounds settle it. After kMaxRounds
  // the verdicts stand as they are (the sizes then overstate, never understate, the errors'
  // measure on the remaining rows).
  constexpr size_t kMaxRounds = 64;
  if (l > 0) {
    for (size_t round = 0; round < kMaxRounds; ++round) {
      measure(false);
      bool changed = false;
      for (size_t k = 0; k < rows; ++k) {
        if (!vouched[k]) continue;
        for (size_t i = 0; i < l; ++i)
          if (!(ratio(k, i) <= tolerance_)) {
            vouched[k] = false;
            changed = true;
            break;
          }
      }
      if (!changed) break;
    }
  }
  // With no row vouched for the sizes are all zero: the report measures against all rows.
  if (std::all_of(vouched.begin(), vouched.end(), [](bool v) { return !v; })) measure(true);
  report_.rows = static_cast<long>(rows);
  report_.estimate_max = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(l));
  for (size_t k = 0; k < rows; ++k) {
    if (!vouched[k] && report_.rows_over++ == 0) report_.first_over_t = t_[k];
    for (size_t i = 0; i < l; ++i) {
      const double e = e_[k * l + i], r = ratio(k, i);
      const auto ii = static_cast<Eigen::Index>(i);
      if (e > report_.estimate_max[ii]) report_.estimate_max[ii] = e;
      if (r > report_.worst_ratio) {
        report_.worst_ratio = r;
        report_.worst_t = t_[k];
        report_.worst_input = static_cast<int>(i);
      }
    }
  }
  return vouched;
}

}  // namespace underact
