#include "underact/model/spline_trajectory.hpp"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <Eigen/SparseQR>
#include <algorithm>
#include <cmath>

#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"

namespace underact {
namespace {

// The B-spline basis of degree d on the clamped knot vector of `knots` (each end repeated
// d + 1 times): Cox - de Boor's recursion for the values and the derivatives of the d + 1
// functions that do not vanish on a span (Piegl & Tiller, The NURBS Book, A2.2 and A2.3).
class BSplineBasis {
 public:
  BSplineBasis(const std::vector<double>& knots, int d) : d_(d) {
    U_.assign(static_cast<size_t>(d), knots.front());
    U_.insert(U_.end(), knots.begin(), knots.end());
    U_.insert(U_.end(), static_cast<size_t>(d), knots.back());
    last_ = static_cast<int>(U_.size()) - d - 2;  // the last span with U[k] < U[k + 1]
  }
  /// k with U[k] <= t < U[k + 1] (the last span for t at the end)
  int span(double t) const {
    if (t >= U_[static_cast<size_t>(last_) + 1]) return last_;
    const auto it = std::upper_bound(U_.begin() + d_, U_.begin() + last_ + 1, t);
    return static_cast<int>(it - U_.begin()) - 1;
  }
  /// N_{k-d .. k}(t)
  void values(int k, double t, double* N) const {
    std::vector<double> left(static_cast<size_t>(d_ + 1)), right(static_cast<size_t>(d_ + 1));
    N[0] = 1.0;
    for (int j = 1; j <= d_; ++j) {
      left[static_cast<size_t>(j)] = t - U_[static_cast<size_t>(k + 1 - j)];
      right[static_cast<size_t>(j)] = U_[static_cast<size_t>(k + j)] - t;
      double saved = 0.0;
      for (int r = 0; r < j; ++r) {
        const double tmp =
            N[r] / (right[static_cast<size_t>(r + 1)] + left[static_cast<size_t>(j - r)]);
        N[r] = saved + right[static_cast<size_t>(r + 1)] * tmp;
        saved = left[static_cast<size_t>(j - r)] * tmp;
      }
      N[j] = saved;
    }
  }
  /// ders[j (d + 1) + r]: the j-th derivative of N_{k-d+r} at t, j = 0 .. d
  void derivatives(int k, double t, double* ders) const {
    const int d = d_, w = d + 1;
    std::vector<double> ndu(static_cast<size_t>(w * w)), left(static_cast<size_t>(w)),
        right(static_cast<size_t>(w)), a(static_cast<size_t>(2 * w));
    auto NDU = [&](int i, int j) -> double& { return ndu[static_cast<size_t>(i * w + j)]; };
    NDU(0, 0) = 1.0;
    for (int j = 1; j <= d; ++j) {
      left[static_cast<size_t>(j)] = t - U_[static_cast<size_t>(k + 1 - j)];
      right[static_cast<size_t>(j)] = U_[static_cast<size_t>(k + j)] - t;
      double saved = 0.0;
      for (int r = 0; r < j; ++r) {
        NDU(j, r) = right[static_cast<size_t>(r + 1)] + left[static_cast<size_t>(j - r)];
        const double tmp = NDU(r, j - 1) / NDU(j, r);
        NDU(r, j) = saved + right[static_cast<size_t>(r + 1)] * tmp;
        saved = left[static_cast<size_t>(j - r)] * tmp;
      }
      NDU(j, j) = saved;
    }
    for (int r = 0; r <= d; ++r) ders[r] = NDU(r, d);
    for (int r = 0; r <= d; ++r) {
      double* a0 = a.data();
      double* a1 = a.data() + w;
      std::fill(a.begin(), a.end(), 0.0);
      a0[0] = 1.0;
      for (int q = 1; q <= d; ++q) {
        double dv = 0.0;
        const int rk = r - q, pk = d - q;
        if (r >= q) {
          a1[0] = a0[0] / NDU(pk + 1, rk);
          dv = a1[0] * NDU(rk, pk);
        }
        const int j1 = rk >= -1 ? 1 : -rk;
        const int j2 = r - 1 <= pk ? q - 1 : d - r;
        for (int j = j1; j <= j2; ++j) {
          a1[j] = (a0[j] - a0[j - 1]) / NDU(pk + 1, rk + j);
          dv += a1[j] * NDU(rk + j, pk);
        }
        if (r <= pk) {
          a1[q] = -a0[q - 1] / NDU(pk + 1, r);
          dv += a1[q] * NDU(r, pk);
        }
        ders[q * w + r] = dv;
        std::swap(a0, a1);
      }
    }
    double f = d;  // times d! / (d - q)!
    for (int q = 1; q <= d; ++q) {
      for (int r = 0; r <= d; ++r) ders[q * w + r] *= f;
      f *= d - q;
    }
  }

 private:
  int d_;
  int last_ = 0;
  std::vector<double> U_;
};

void check_knots(const std::vector<double>& knots) {
  if (knots.size() < 2) throw Error("need at least two knots", "knots");
  if (knots.size() > static_cast<size_t>(limits::kMaxTrajectoryParts) + 1)
    throw Error("more than " + std::to_string(limits::kMaxTrajectoryParts) + " segments", "knots");
  for (size_t i = 0; i < knots.size(); ++i) {
    if (!std::isfinite(knots[i])) throw Error("must be finite", "knots");
    if (i > 0 && !(knots[i] > knots[i - 1]))
      throw Error("times must increase strictly (" + std::to_string(knots[i - 1]) + " then " +
                      std::to_string(knots[i]) + ")",
                  "knots");
  }
}

}  // namespace

SplineTrajectory::SplineTrajectory(std::vector<double> knots,
                                   std::vector<std::vector<double>> coefficients, SplineFit fit)
    : knots_(std::move(knots)), coef_(std::move(coefficients)), fit_(std::move(fit)) {
  check_knots(knots_);
  if (coef_.size() + 1 != knots_.size())
    throw Error("one coefficient row per segment", "coefficients");
}

Taylor SplineTrajectory::segment(size_t i, double t) const {
  const double H = knots_[i + 1] - knots_[i];
  Taylor s;
  s.c[0] = (t - knots_[i]) / H;
  s.c[1] = 1.0 / H;
  Taylor r;
  for (auto it = coef_[i].rbegin(); it != coef_[i].rend(); ++it) r = r * s + *it;  // Horner
  return r;
}

Taylor SplineTrajectory::expand(double t) const {
  const size_t n = coef_.size();
  if (t < knots_.front()) return Taylor::constant(segment(0, knots_.front()).c[0]);
  if (t >= knots_.back()) return Taylor::constant(segment(n - 1, knots_.back()).c[0]);
  const size_t i =
      static_cast<size_t>(std::upper_bound(knots_.begin(), knots_.end(), t) - knots_.begin()) - 1;
  return segment(std::min(i, n - 1), t);
}

Taylor SplineTrajectory::expand_left(double t) const {
  const size_t n = coef_.size();
  if (t <= knots_.front()) return Taylor::constant(segment(0, knots_.front()).c[0]);
  if (t > knots_.back()) return Taylor::constant(segment(n - 1, knots_.back()).c[0]);
  const size_t i =
      static_cast<size_t>(std::lower_bound(knots_.begin(), knots_.end(), t) - knots_.begin()) - 1;
  return segment(i, t);
}

std::shared_ptr<const SplineTrajectory> fit_spline(const std::vector<double>& t,
                                                   const std::vector<double>& y,
                                                   const std::vector<double>& knots, int continuity,
                                                   int rest_order, std::string source) {
  if (continuity < 1 || continuity > kMaxSplineContinuity)
    throw Error("must be 1 .. " + std::to_string(kMaxSplineContinuity), "continuity");
  if (rest_order < 0 || rest_order > continuity)
    throw Error("must be 0 .. the continuity", "rest_order");
  check_knots(knots);
  if (t.size() != y.size()) throw Error("as many times as values", "samples");
  for (size_t m = 0; m < t.size(); ++m) {
    if (!std::isfinite(t[m]) || !std::isfinite(y[m])) throw Error("must be finite", "samples");
    if (t[m] < knots.front() || t[m] > knots.back())
      throw Error("a sample at t = " + std::to_string(t[m]) + " s lies outside the knots [" +
                      std::to_string(knots.front()) + ", " + std::to_string(knots.back()) + "]",
                  "samples");
  }
  // B-splines of degree d on the clamped knot vector: continuity d - 1 at every knot by
  // construction; at rest to order r at an end when its first r + 1 control points are one
  const int d = continuity + 1, n = static_cast<int>(knots.size()) - 1;
  const BSplineBasis basis(knots, d);
  const int controls = n + d, r = rest_order;
  const int unknowns = controls - 2 * r;
  if (unknowns < 1)
    throw Error("too few knot intervals for the rest conditions at both ends", "knots");
  auto unknown_of = [&](int i) { return std::clamp(i - r, 0, unknowns - 1); };
  const int data = static_cast<int>(t.size());
  if (data < unknowns)
    throw Error(std::to_string(data) + " samples leave a spline of " + std::to_string(unknowns) +
                    " free coefficients undetermined: give more samples or fewer knots",
                "samples");
  std::vector<Eigen::Triplet<double>> A;
  std::vector<double> N(static_cast<size_t>(d + 1));
  for (int m = 0; m < data; ++m) {
    const int span = basis.span(t[static_cast<size_t>(m)]);
    basis.values(span, t[static_cast<size_t>(m)], N.data());
    for (int j = 0; j <= d; ++j)
      A.emplace_back(m, unknown_of(span - d + j), N[static_cast<size_t>(j)]);
  }
  Eigen::SparseMatrix<double> As(data, unknowns);
  As.setFromTriplets(A.begin(), A.end());  // duplicates (merged control points) are summed
  As.makeCompressed();
  Eigen::SparseQR<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> qr;
  qr.compute(As);
  Eigen::VectorXd yv(data);
  for (int m = 0; m < data; ++m) yv[m] = y[static_cast<size_t>(m)];
  Eigen::VectorXd x;
  if (qr.info() == Eigen::Success && qr.rank() == unknowns) x = qr.solve(yv);
  if (x.size() != unknowns || !x.allFinite())
    throw Error(
        "the samples do not determine the spline (a knot interval without enough of "
        "them): give more samples or fewer knots",
        "samples");
  // each segment's polynomial in s from the spline's derivatives at its left end
  std::vector<double> P(static_cast<size_t>(controls));
  for (int i = 0; i < controls; ++i) P[static_cast<size_t>(i)] = x[unknown_of(i)];
  std::vector<std::vector<double>> coef(static_cast<size_t>(n), std::vector<double>(d + 1));
  std::vector<double> ders(static_cast<size_t>((d + 1) * (d + 1)));
  for (int i = 0; i < n; ++i) {
    const int span = d + i;
    basis.derivatives(span, knots[static_cast<size_t>(i)], ders.data());
    const double H = knots[static_cast<size_t>(i) + 1] - knots[static_cast<size_t>(i)];
    double scale = 1.0;  // H^j / j!
    for (int j = 0; j <= d; ++j) {
      double v = 0.0;
      for (int q = 0; q <= d; ++q)
        v += ders[static_cast<size_t>(j * (d + 1) + q)] * P[static_cast<size_t>(span - d + q)];
      coef[static_cast<size_t>(i)][static_cast<size_t>(j)] = v * scale;
      scale *= H / (j + 1);
    }
  }
  SplineFit fit;
  fit.samples = data;
  fit.segments = n;
  fit.continuity = continuity;
  fit.rest_order = rest_order;
  fit.source = std::move(source);
  const SplineTrajectory spline(knots, coef, fit);
  double sum = 0.0;
  for (size_t m = 0; m < t.size(); ++m) {
    const double e = std::abs(spline.expand(t[m]).c[0] - y[m]);
    sum += e * e;
    if (e > fit.max_residual || e != e) {
      fit.max_residual = e;
      fit.max_residual_t = t[m];
    }
  }
  fit.rms_residual = std::sqrt(sum / data);
  return std::make_shared<SplineTrajectory>(knots, std::move(coef), std::move(fit));
}

std::shared_ptr<const SplineTrajectory> waypoint_spline(const std::vector<double>& times,
                                                        const std::vector<double>& values,
                                                        int continuity) {
  if (continuity < 2 || continuity > kMaxSplineContinuity || continuity % 2 != 0)
    throw Error(
        "must be even, 2 .. " + std::to_string(kMaxSplineContinuity) +
            " (a spline of odd degree continuity + 1 through waypoints at rest at both ends)",
        "continuity");
  if (times.size() != values.size())
    throw Error("as many values (" + std::to_string(values.size()) + ") as times (" +
                    std::to_string(times.size()) + ")",
                "values");
  check_knots(times);
  // continuity/2 more knots inside the first and the last interval (all of them inside the one
  // interval of two waypoints) make room for the rest conditions of orders above (d - 1)/2
  const int extra = continuity / 2;
  std::vector<double> knots;
  const size_t n = times.size() - 1;
  auto inside = [&](size_t i, int count) {
    for (int j = 1; j <= count; ++j)
      knots.push_back(times[i] + (times[i + 1] - times[i]) * j / (count + 1));
  };
  for (size_t i = 0; i < n; ++i) {
    knots.push_back(times[i]);
    if (n == 1)
      inside(i, 2 * extra);
    else if (i == 0 || i == n - 1)
      inside(i, extra);
  }
  knots.push_back(times.back());
  return fit_spline(times, values, knots, continuity, continuity);
}

std::vector<double> waypoint_times(const std::vector<double>& values, double speed, double t0) {
  if (!(speed > 0.0) || !std::isfinite(speed)) throw Error("must be positive and finite", "speed");
  if (!std::isfinite(t0)) throw Error("must be finite", "t0");
  std::vector<double> t{t0};
  for (size_t i = 1; i < values.size(); ++i) {
    const double d = std::abs(values[i] - values[i - 1]);
    if (!(d > 0.0))
      throw Error("consecutive values " + std::to_string(i - 1) + " and " + std::to_string(i) +
                      " are equal or not finite: give times instead of a speed",
                  "values");
    t.push_back(t.back() + d / speed);
  }
  return t;
}

}  // namespace underact
