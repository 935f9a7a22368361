#include "underact/control/path_governor.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "underact/core/error.hpp"

namespace underact {

void GovernorSettings::validate() const {
  if (!(bandwidth > 0.0) || !std::isfinite(bandwidth))
    throw Error("must be positive and finite, rad/s", "bandwidth");
  if (!(preview >= 0.0) || !std::isfinite(preview))
    throw Error("must be finite and not negative, s (0: 12 / bandwidth)", "preview");
  if (!(margin >= 0.0) || !(margin < 1.0)) throw Error("must be in [0, 1)", "margin");
  if (!(min_rate >= 1.0 / 64.0) || !(min_rate <= 1.0))
    throw Error("must be in [1/64, 1]: the path slowed to this rate at most", "min_rate");
  if (!(max_rate >= 1.0) || !(max_rate <= 16.0))
    throw Error("must be in [1, 16]: the path sped up to this rate at most", "max_rate");
}

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;

// exp(M) by scaling and squaring of its Taylor series (M small after scaling: 20 terms are
// beyond double precision for |M| <= 1/4)
Mat6 exponential(Mat6 M) {
  const double norm = M.cwiseAbs().colwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.25) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.25)));
  M /= std::ldexp(1.0, squarings);
  Mat6 E = Mat6::Identity(), term = Mat6::Identity();
  for (int k = 1; k <= 20; ++k) {
    term = term * M / static_cast<double>(k);
    E += term;
  }
  for (int i = 0; i < squarings; ++i) E = E * E;
  return E;
}

}  // namespace

PathGovernor::PathGovernor(double t0, double ds, std::vector<double> rates, double h,
                           const GovernorSettings& settings)
    : t0_(t0), ds_(ds), h_(h), rates_(std::move(rates)), settings_(settings) {
  settings_.validate();
  if (!std::isfinite(t0)) throw Error("must be finite", "t0");
  if (!(ds > 0.0) || !std::isfinite(ds)) throw Error("must be positive", "ds");
  if (!(h > 0.0) || !std::isfinite(h)) throw Error("must be positive", "dt");
  if (rates_.empty()) throw Error("the table holds no rate", "rates");
  for (double r : rates_)
    if (!(r >= settings_.min_rate * (1 - 1e-12)) || !(r <= settings_.max_rate * (1 + 1e-12)))
      throw Error("a rate of the table is outside [min_rate, max_rate]", "rates");
  // the least rate over [s_i, s_i + preview]: a sliding minimum (indices of increasing rates)
  const size_t w = static_cast<size_t>(std::ceil(settings_.preview_time() / ds_ - 1e-9));
  window_.assign(rates_.size(), 0.0);
  std::deque<size_t> q;
  for (size_t j = rates_.size(); j-- > 0;) {
    while (!q.empty() && rates_[q.back()] >= rates_[j]) q.pop_back();
    q.push_back(j);
    while (q.front() > j + w) q.pop_front();
    window_[j] = rates_[q.front()];
  }
  // four lags in a chain, y1' = w (u - y1), y_k' = w (y_{k-1} - y_k), and d' = y4: the state
  // x = (d, y4, y3, y2, y1)
  const double om = settings_.bandwidth;
  A_[0][1] = 1.0;
  for (int k = 1; k <= 4; ++k) {
    A_[k][k] = -om;
    if (k < 4) A_[k][k + 1] = om;
  }
  b_[4] = om;
  // exact discretisation over h: exp([A b; 0 0] h) = [Phi Gamma; 0 1]
  Mat6 M = Mat6::Zero();
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) M(i, j) = A_[i][j] * h_;
    M(i, 5) = b_[i] * h_;
  }
  const Mat6 E = exponential(M);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) Phi_[i][j] = E(i, j);
    Gamma_[i] = E(i, 5);
  }
}

double PathGovernor::interpolate(const std::vector<double>& v, double s) const {
  const double x = (s - t0_) / ds_;
  if (!(x > 0.0)) return v.front();
  const double last = static_cast<double>(v.size() - 1);
  if (x >= last) return v.back();
  const auto i = static_cast<size_t>(x);
  const double f = x - static_cast<double>(i);
  return v[i] + f * (v[i + 1] - v[i]);
}

double PathGovernor::admissible(double s) const {
  return interpolate(rates_, s);
}

double PathGovernor::command(double s) const {
  if (s > t0_ + static_cast<double>(rates_.size() - 1) * ds_) return settings_.max_rate;
  return std::clamp(interpolate(window_, s), settings_.min_rate, settings_.max_rate);
}

void PathGovernor::start(GovernorState& g) const {
  g = GovernorState{};
  g.active = true;
}

void PathGovernor::advance(GovernorState& g, double t) const {
  const double c = command(t + g.x[0]);
  const double u = c - 1.0;
  std::array<double, 5> x{};
  for (int i = 0; i < 5; ++i) {
    double v = Gamma_[i] * u;
    for (int j = 0; j < 5; ++j) v += Phi_[i][j] * g.x[j];
    x[i] = v;
  }
  g.x = x;
  g.command = c;
  g.least_rate = std::min(g.least_rate, 1.0 + x[1]);
}

Taylor PathGovernor::clock(const GovernorState& g, double t) const {
  // x' = A x + b u with u held: x^(1) = A x + b u, x^(k) = A x^(k-1); s^(k) = d^(k) = x^(k)[0]
  const double u = g.command - 1.0;
  std::array<double, 5> d{}, next{};
  for (int i = 0; i < 5; ++i) {
    double v = b_[i] * u;
    for (int j = 0; j < 5; ++j) v += A_[i][j] * g.x[j];
    d[i] = v;
  }
  Taylor s;
  s.c[0] = t + g.x[0];
  s.c[1] = 1.0 + d[0];
  double factorial = 1.0;
  for (int k = 2; k <= kMaxDerivative; ++k) {
    for (int i = 0; i < 5; ++i) {
      double v = 0.0;
      for (int j = 0; j < 5; ++j) v += A_[i][j] * d[j];
      next[i] = v;
    }
    d = next;
    factorial *= k;
    s.c[k] = d[0] / factorial;
  }
  return s;
}

double PathGovernor::completion(double t0, double s_end, double max_steps) const {
  GovernorState g;
  start(g);
  double t = t0;
  for (long k = 0; t + g.x[0] < s_end - 1e-9 * h_; ++k) {
    if (static_cast<double>(k) >= max_steps) return std::numeric_limits<double>::quiet_NaN();
    advance(g, t);
    t = t0 + static_cast<double>(k + 1) * h_;
  }
  return t;
}

}  // namespace underact
