#include "underact/control/error_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "underact/core/error.hpp"

namespace underact {

Eigen::VectorXd input_column_norms(const Model& model) {
  Eigen::MatrixXd H(model.n(), model.l());
  model.input_matrix(model.initial_positions(), H);
  return H.cwiseAbs().colwise().maxCoeff().transpose();
}

double HalfStepEstimate::factor(int order) {
  const double two_p = std::ldexp(1.0, order);
  return two_p / (two_p - 1.0);
}

HalfStepEstimate::HalfStepEstimate(InverseDynamicsSolver& half, double tolerance,
                                   const Eigen::VectorXd& scale)
    : half_(half), tolerance_(tolerance), factor_(factor(half.discretisation().order())) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw Error(
        "the error estimate's tolerance must be a positive number, got " + number_text(tolerance),
        "run.error_tolerance");
  const int l = half.model().l(), n = half.model().n();
  if (scale.size() != 0 && scale.size() != l)
    throw Error(
        "has " + std::to_string(scale.size()) + " sizes for " + std::to_string(l) + " inputs",
        "run.error_scale");
  if (scale.size() && !(scale.array() >= 0.0).all())
    throw Error("the sizes must be finite and not negative", "run.error_scale");
  scale_ = scale.size() ? scale : Eigen::VectorXd::Zero(l);
  column_ = input_column_norms(half.model());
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

std::vector<bool> judge_error_estimates(const std::vector<double>& times,
                                        const std::vector<double>& inputs,
                                        const std::vector<double>& estimates,
                                        const Eigen::VectorXd& given, const Eigen::VectorXd& column,
                                        double tolerance, ErrorEstimateReport& report) {
  constexpr size_t kWindow = HalfStepEstimate::kWindow;
  constexpr double kRoundOffFloor = HalfStepEstimate::kRoundOffFloor;
  const size_t rows = times.size(), l = static_cast<size_t>(column.size());
  std::vector<bool> vouched(rows, true);
  std::vector<double> size(l, 0.0);
  // The verdicts use each estimate's envelope, its largest over the row and kWindow rows on
  // each side: two runs that are both wrong (ringing, round-off) agree by chance at single rows
  // where their curves cross, and a smooth error is changed by O(kWindow h) only.
  std::vector<double> env(estimates.size());
  for (size_t k = 0; k < rows; ++k)
    for (size_t i = 0; i < l; ++i) {
      double m = 0.0;
      const size_t lo = k >= kWindow ? k - kWindow : 0, hi = std::min(rows - 1, k + kWindow);
      for (size_t j = lo; j <= hi; ++j) {
        const double e = estimates[j * l + i];
        m = std::isnan(e) || std::isnan(m) ? std::numeric_limits<double>::quiet_NaN()
                                           : std::max(m, e);
      }
      env[k * l + i] = m;
    }
  // the inputs' sizes over the rows vouched for (or all rows): each its given scale, else its own
  // peak, at least its round-off floor (the input whose generalised force is kRoundOffFloor of
  // the largest input's)
  auto measure = [&](bool all_rows) {
    std::fill(size.begin(), size.end(), 0.0);
    for (size_t k = 0; k < rows; ++k)
      if (all_rows || vouched[k])
        for (size_t i = 0; i < l; ++i) size[i] = std::max(size[i], std::abs(inputs[k * l + i]));
    double force = 0.0;
    for (size_t i = 0; i < l; ++i) force = std::max(force, column[Eigen::Index(i)] * size[i]);
    for (size_t i = 0; i < l; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      if (given[ii] > 0.0)
        size[i] = given[ii];
      else if (column[ii] > 0.0)
        size[i] = std::max(size[i], kRoundOffFloor * force / column[ii]);
    }
  };
  auto ratio = [&](size_t k, size_t i) {
    const double scale = size[i], e = env[k * l + i];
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
          if (!(ratio(k, i) <= tolerance)) {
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
  report.rows = static_cast<long>(rows);
  report.estimate_max = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(l));
  for (size_t k = 0; k < rows; ++k) {
    if (!vouched[k] && report.rows_over++ == 0) report.first_over_t = times[k];
    for (size_t i = 0; i < l; ++i) {
      const double e = estimates[k * l + i], r = ratio(k, i);
      const auto ii = static_cast<Eigen::Index>(i);
      if (e > report.estimate_max[ii]) report.estimate_max[ii] = e;
      if (r > report.worst_ratio) {
        report.worst_ratio = r;
        report.worst_t = times[k];
        report.worst_input = static_cast<int>(i);
      }
    }
  }
  return vouched;
}

std::vector<bool> HalfStepEstimate::finish() {
  return judge_error_estimates(t_, u_, e_, scale_, column_, tolerance_, report_);
}

}  // namespace underact
