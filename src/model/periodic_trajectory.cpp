#include "underact/model/periodic_trajectory.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "require_finite.hpp"
#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact {

using detail::require_finite;
namespace {

class Fourier final : public Trajectory {
 public:
  Fourier(double w, std::vector<double> c, std::vector<double> s, double t0)
      : w_(w), c_(std::move(c)), s_(std::move(s)), t0_(t0) {}
  Taylor expand(double t) const override {
    // d^j/dt^j of cos(k w tau) is (k w)^j cos(k w tau + j pi/2), of sin likewise
    Taylor r;
    const double tau = t - t0_;
    const size_t K = std::max(c_.size(), s_.size());
    for (size_t k = 1; k <= K; ++k) {
      const double a = k <= c_.size() ? c_[k - 1] : 0.0, b = k <= s_.size() ? s_[k - 1] : 0.0;
      if (a == 0.0 && b == 0.0) continue;
      const double kw = static_cast<double>(k) * w_, x = kw * tau;
      const double cx = std::cos(x), sx = std::sin(x);
      // derivative j of a cos x + b sin x cycles through (a cx + b sx), (-a sx + b cx), ...
      const double cycle[4] = {a * cx + b * sx, -a * sx + b * cx, -a * cx - b * sx,
                               a * sx - b * cx};
      double scale = 1.0;  // (k w)^j / j!
      for (int j = 0; j <= kMaxDerivative; ++j) {
        r.c[j] += scale * cycle[j % 4];
        scale *= kw / (j + 1);
      }
    }
    return r;
  }

 private:
  double w_;
  std::vector<double> c_, s_;
  double t0_;
};

class Product final : public Trajectory {
 public:
  Product(TrajectoryPtr a, TrajectoryPtr b) : a_(std::move(a)), b_(std::move(b)) {}
  Taylor expand(double t) const override { return a_->expand(t) * b_->expand(t); }
  Taylor expand_left(double t) const override { return a_->expand_left(t) * b_->expand_left(t); }
  Taylor along(const Taylor& s) const override { return a_->along(s) * b_->along(s); }
  std::vector<double> breakpoints() const override { return merged_breakpoints({a_, b_}); }
  TrajectoryPtr rebuilt_at_speed(double speed, double t0) const override {
    return std::make_shared<Product>(time_scaled(a_, speed, t0), time_scaled(b_, speed, t0));
  }

 private:
  TrajectoryPtr a_, b_;
};

}  // namespace

TrajectoryPtr fourier_series(double frequency, std::vector<double> cos, std::vector<double> sin,
                             double t0) {
  if (!(frequency > 0.0) || !std::isfinite(frequency))
    throw Error("must be positive and finite, Hz", "frequency");
  require_finite(t0, "t0");
  if (cos.size() > static_cast<size_t>(limits::kMaxTrajectoryParts) ||
      sin.size() > static_cast<size_t>(limits::kMaxTrajectoryParts))
    throw Error("more than " + std::to_string(limits::kMaxTrajectoryParts) + " harmonics",
                cos.size() > sin.size() ? "cos" : "sin");
  for (double v : cos) require_finite(v, "cos");
  for (double v : sin) require_finite(v, "sin");
  return std::make_shared<Fourier>(2.0 * std::numbers::pi * frequency, std::move(cos),
                                   std::move(sin), t0);
}

TrajectoryPtr product(TrajectoryPtr a, TrajectoryPtr b) {
  if (!a || !b) throw Error("null trajectory", "trajectory");
  return std::make_shared<Product>(std::move(a), std::move(b));
}

TrajectoryPtr blend_envelope(double t_on, double t_off, double blend, int order) {
  require_finite(t_on, "t0");
  if (!(blend > 0.0) || !std::isfinite(blend))
    throw Error("must be positive and finite, s", "blend");
  TrajectoryPtr rise = rest_to_rest(t_on, t_on + blend, 0.0, 1.0, order);
  if (t_off == std::numeric_limits<double>::infinity()) return rise;
  require_finite(t_off, "t1");
  if (!(t_on + blend <= t_off - blend))
    throw Error("the blend in (from t0) and the blend out (to t1) overlap: need t1 - t0 >= 2 blend",
                "blend");
  TrajectoryPtr fall = rest_to_rest(t_off - blend, t_off, 1.0, 0.0, order);
  return std::make_shared<Piecewise>(std::vector<double>{t_on, t_off - blend},
                                     std::vector<TrajectoryPtr>{rise, fall});
}

TrajectoryPtr blended(TrajectoryPtr motion, double offset, double t_on, double t_off, double blend,
                      int order) {
  if (!motion) throw Error("null trajectory", "trajectory");
  require_finite(offset, "offset");
  if (blend == 0.0) return affine(std::move(motion), 1.0, offset);
  return affine(product(blend_envelope(t_on, t_off, blend, order), std::move(motion)), 1.0, offset);
}

}  // namespace underact
