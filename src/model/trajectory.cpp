#include "underact/model/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "require_finite.hpp"
#include "underact/core/error.hpp"

namespace underact {

using detail::require_finite;

std::vector<double> merged_breakpoints(const std::vector<TrajectoryPtr>& parts) {
  std::vector<double> b;
  for (const auto& p : parts) {
    const auto v = p->breakpoints();
    b.insert(b.end(), v.begin(), v.end());
  }
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

namespace {

class Constant final : public Trajectory {
 public:
  explicit Constant(double v) : v_(v) {}
  Taylor expand(double) const override { return Taylor::constant(v_); }

 private:
  double v_;
};

class Polynomial final : public Trajectory {
 public:
  Polynomial(std::vector<double> c, double t0) : c_(std::move(c)), t0_(t0) {}
  Taylor expand(double t) const override {
    const double x0 = t - t0_;
    Taylor r;
    for (auto it = c_.rbegin(); it != c_.rend(); ++it) r = times_variable(r, x0) + *it;  // Horner
    return r;
  }

 private:
  std::vector<double> c_;
  double t0_;
};

class AtanStep final : public Trajectory {
 public:
  AtanStep(double a, double r, double c) : a_(a), r_(r), c_(c) {}
  Taylor expand(double t) const override {
    // atan(r (t - c + eps)): the argument's coefficients r (t - c) and r * 1 (the others zero)
    return (a_ * 2.0 / std::numbers::pi) * atan_of_linear(r_ * (t - c_), r_);
  }

 private:
  double a_, r_, c_;
};

class Sum final : public Trajectory {
 public:
  explicit Sum(std::vector<TrajectoryPtr> t) : terms_(std::move(t)) {}
  Taylor expand(double t) const override {
    Taylor r;
    for (const auto& p : terms_) r += p->expand(t);
    return r;
  }
  Taylor expand_left(double t) const override {
    Taylor r;
    for (const auto& p : terms_) r += p->expand_left(t);
    return r;
  }
  Taylor along(const Taylor& s) const override {
    Taylor r;
    for (const auto& p : terms_) r += p->along(s);
    return r;
  }
  std::vector<double> breakpoints() const override {
    std::vector<TrajectoryPtr> v(terms_.begin(), terms_.end());
    return merged_breakpoints(v);
  }
  TrajectoryPtr rebuilt_at_speed(double speed, double t0) const override {
    std::vector<TrajectoryPtr> t;
    for (const auto& p : terms_) t.push_back(time_scaled(p, speed, t0));
    return std::make_shared<Sum>(std::move(t));
  }

 private:
  std::vector<TrajectoryPtr> terms_;
};

class Affine final : public Trajectory {
 public:
  Affine(TrajectoryPtr p, double s, double o) : p_(std::move(p)), s_(s), o_(o) {}
  Taylor expand(double t) const override { return p_->expand(t) * s_ + o_; }
  Taylor expand_left(double t) const override { return p_->expand_left(t) * s_ + o_; }
  Taylor along(const Taylor& s) const override { return p_->along(s) * s_ + o_; }
  std::vector<double> breakpoints() const override { return p_->breakpoints(); }
  TrajectoryPtr rebuilt_at_speed(double speed, double t0) const override {
    return std::make_shared<Affine>(time_scaled(p_, speed, t0), s_, o_);
  }

 private:
  TrajectoryPtr p_;
  double s_, o_;
};

// p(t0 + speed (t - t0)): each Taylor coefficient c_k times speed^k
class TimeScaled final : public Trajectory {
 public:
  TimeScaled(TrajectoryPtr p, double speed, double t0) : p_(std::move(p)), v_(speed), t0_(t0) {}
  Taylor expand(double t) const override { return scaled(p_->expand(path_time(t))); }
  Taylor expand_left(double t) const override { return scaled(p_->expand_left(path_time(t))); }
  Taylor along(const Taylor& s) const override { return p_->along((s - t0_) * v_ + t0_); }
  std::vector<double> breakpoints() const override {
    std::vector<double> b = p_->breakpoints();
    for (double& x : b) x = t0_ + (x - t0_) / v_;
    return b;
  }

 private:
  double path_time(double t) const { return t0_ + v_ * (t - t0_); }
  Taylor scaled(Taylor a) const {
    double f = 1.0;
    for (double& c : a.c) {
      c *= f;
      f *= v_;
    }
    return a;
  }
  TrajectoryPtr p_;
  double v_, t0_;
};

}  // namespace

TrajectoryPtr time_scaled(TrajectoryPtr p, double speed, double t0) {
  if (!p) throw Error("null trajectory", "trajectory");
  if (!(speed > 0.0) || !std::isfinite(speed)) throw Error("must be positive and finite", "speed");
  require_finite(t0, "t0");
  if (TrajectoryPtr r = p->rebuilt_at_speed(speed, t0)) return r;
  return std::make_shared<TimeScaled>(std::move(p), speed, t0);
}

TrajectoryPtr constant(double value) {
  require_finite(value, "value");
  return std::make_shared<Constant>(value);
}

TrajectoryPtr ramp(double value, double slope, double t0) {
  require_finite(value, "value");
  require_finite(slope, "slope");
  require_finite(t0, "t0");
  return std::make_shared<Polynomial>(std::vector<double>{value, slope}, t0);
}

TrajectoryPtr atan_step(double amplitude, double rate, double centre) {
  require_finite(amplitude, "amplitude");
  require_finite(rate, "rate");
  require_finite(centre, "centre");
  return std::make_shared<AtanStep>(amplitude, rate, centre);
}

TrajectoryPtr polynomial(std::vector<double> coefficients, double t0) {
  if (coefficients.empty()) throw Error("needs at least one coefficient", "coefficients");
  for (double c : coefficients) require_finite(c, "coefficients");
  require_finite(t0, "t0");
  return std::make_shared<Polynomial>(std::move(coefficients), t0);
}

TrajectoryPtr sum(std::vector<TrajectoryPtr> terms) {
  for (const auto& t : terms)
    if (!t) throw Error("null trajectory", "terms");
  return std::make_shared<Sum>(std::move(terms));
}

TrajectoryPtr affine(TrajectoryPtr p, double scale, double offset) {
  if (!p) throw Error("null trajectory", "trajectory");
  require_finite(scale, "scale");
  require_finite(offset, "offset");
  return std::make_shared<Affine>(std::move(p), scale, offset);
}

Piecewise::Piecewise(std::vector<double> starts, std::vector<TrajectoryPtr> pieces)
    : starts_(std::move(starts)), pieces_(std::move(pieces)) {
  if (pieces_.empty() || starts_.size() != pieces_.size())
    throw Error("needs one start time per piece, and at least one piece", "pieces");
  for (size_t i = 0; i < pieces_.size(); ++i) {
    if (!pieces_[i]) throw Error("null trajectory", "pieces[" + std::to_string(i) + "]");
    require_finite(starts_[i], "starts");
    if (i > 0 && !(starts_[i] > starts_[i - 1]))
      throw Error("start times must increase strictly", "pieces[" + std::to_string(i) + "]");
  }
}

Taylor Piecewise::expand(double t) const {
  // the last piece whose start is <= t (the first before all starts)
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), t);
  const size_t i = it == starts_.begin() ? 0 : static_cast<size_t>(it - starts_.begin()) - 1;
  return pieces_[i]->expand(t);
}

Taylor Piecewise::expand_left(double t) const {
  // the last piece whose start is < t
  const auto it = std::lower_bound(starts_.begin(), starts_.end(), t);
  const size_t i = it == starts_.begin() ? 0 : static_cast<size_t>(it - starts_.begin()) - 1;
  return pieces_[i]->expand_left(t);
}

Taylor Piecewise::along(const Taylor& s) const {
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), s.c[0]);
  const size_t i = it == starts_.begin() ? 0 : static_cast<size_t>(it - starts_.begin()) - 1;
  return pieces_[i]->along(s);
}

std::vector<double> Piecewise::breakpoints() const {
  // joins, and each piece's own breakpoints inside the interval where it is used
  std::vector<double> b = joins();
  for (size_t i = 0; i < pieces_.size(); ++i) {
    const double lo = starts_[i];
    const double hi = i + 1 < pieces_.size() ? starts_[i + 1] : 1e300;
    for (double t : pieces_[i]->breakpoints())
      if ((t > lo || i == 0) && t < hi) b.push_back(t);
  }
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

int Trajectory::continuity_at(double t, double tolerance) const {
  return continuity_order(expand_left(t), expand(t), tolerance);
}

TrajectoryPtr Piecewise::rebuilt_at_speed(double speed, double t0) const {
  std::vector<double> starts;
  std::vector<TrajectoryPtr> pieces;
  for (size_t i = 0; i < pieces_.size(); ++i) {
    starts.push_back(t0 + (starts_[i] - t0) / speed);
    pieces.push_back(time_scaled(pieces_[i], speed, t0));
  }
  return std::make_shared<Piecewise>(std::move(starts), std::move(pieces));
}

std::vector<double> Piecewise::joins() const {
  return std::vector<double>(starts_.begin() + 1, starts_.end());
}

int Piecewise::continuity_at_join(size_t j, double tolerance) const {
  const double t = starts_.at(j + 1);
  return continuity_order(pieces_[j]->expand_left(t), pieces_[j + 1]->expand(t), tolerance);
}

int Piecewise::continuity(double tolerance) const {
  int k = kMaxDerivative;
  for (size_t j = 0; j + 1 < pieces_.size(); ++j) k = std::min(k, continuity_at_join(j, tolerance));
  return k;
}

int continuity_order(const Taylor& left, const Taylor& right, double tolerance) {
  for (int i = 0; i <= kMaxDerivative; ++i) {
    const double a = left.derivative(i), b = right.derivative(i);
    if (std::abs(a - b) > tolerance * std::max({1.0, std::abs(a), std::abs(b)})) return i - 1;
  }
  return kMaxDerivative;
}

}  // namespace underact
