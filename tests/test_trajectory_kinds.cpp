// The trajectories users have (docs/trajectories.md): periodic motions blended in and out of
// rest, splines through waypoints, splines fitted to sampled references. Exact derivatives
// against finite differences, against hand values, and the fits against what they fit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "trajectory_fd.hpp"
#include "underact/core/error.hpp"
#include "underact/model/periodic_trajectory.hpp"
#include "underact/model/spline_trajectory.hpp"

using namespace underact;

namespace {

const double kPi = std::numbers::pi;

// Checks every derivative against differences on each interval between break points (a
// derivative beyond the continuity jumps at them), 0.02 s clear of them.
void check_fd_between(const Trajectory& p, std::vector<double> b, unsigned seed) {
  for (size_t i = 0; i + 1 < b.size(); ++i)
    if (b[i + 1] - b[i] > 0.05) test::check_fd(p, b[i] + 0.02, b[i + 1] - 0.02, seed + i);
}

}  // namespace

TEST(Trajectory, FourierSeriesMatchesHandDerivatives) {
  // p = 0.3 cos(w t') + 0.5 sin(2 w t'), t' = t - 1, w = 2 pi 0.25
  const double f = 0.25, w = 2 * kPi * f;
  const auto p = fourier_series(f, {0.3}, {0.0, 0.5}, 1.0);
  for (double t : {1.0, 1.7, 3.2}) {
    const double x = t - 1.0;
    EXPECT_NEAR(p->value(t), 0.3 * std::cos(w * x) + 0.5 * std::sin(2 * w * x), 1e-15);
    EXPECT_NEAR(p->derivative(t, 1), -0.3 * w * std::sin(w * x) + w * std::cos(2 * w * x), 1e-14);
    EXPECT_NEAR(p->derivative(t, 2),
                -0.3 * w * w * std::cos(w * x) - 2 * w * w * std::sin(2 * w * x), 1e-13);
    // the 6th derivative: -(w^6) 0.3 cos - (2w)^6 0.5 sin
    EXPECT_NEAR(
        p->derivative(t, 6),
        -std::pow(w, 6) * 0.3 * std::cos(w * x) - std::pow(2 * w, 6) * 0.5 * std::sin(2 * w * x),
        1e-11);
  }
  test::check_fd(*p, -3.0, 5.0, 11);
}

TEST(Trajectory, BlendedSineStartsAndEndsAtRest) {
  // offset 0.2 + envelope * sin: the offset before t0 and after t1, the sine itself between
  // the blends, and derivatives 1 .. k zero where it starts and ends (continuity k there)
  const int k = 8;
  const auto motion = fourier_series(0.5, {}, {0.4}, 1.0);
  const auto p = blended(motion, 0.2, 1.0, 13.0, 4.0, k);
  EXPECT_EQ(p->value(0.5), 0.2);
  EXPECT_EQ(p->value(13.5), 0.2);
  for (double t : {5.0, 7.5, 9.0}) EXPECT_NEAR(p->value(t), 0.2 + motion->value(t), 1e-15);
  for (double t : {1.0, 13.0}) {
    EXPECT_GE(p->continuity_at(t), 6) << t;  // C6 or smoother: the highest order carried
    const Taylor e = p->expand(t);
    for (int j = 1; j <= kMaxDerivative; ++j) EXPECT_NEAR(e.derivative(j), 0.0, 1e-12) << j;
  }
  // (the differences' truncation, h^4/30 times the 10th derivative, fits the tolerance with
  // blends of 4 s; a 2 s c8 blend's 10th derivative is 2^10 times larger)
  check_fd_between(*p, {0.0, 1.0, 5.0, 9.0, 13.0, 14.0}, 21);
  // without an end: blended in only
  const auto q = blended(motion, 0.0, 1.0, std::numeric_limits<double>::infinity(), 2.0, 4);
  EXPECT_NEAR(q->value(50.25), motion->value(50.25), 1e-15);
  EXPECT_THROW(blended(motion, 0.0, 1.0, 4.0, 2.0, 4), Error);  // the blends overlap
  EXPECT_THROW(fourier_series(0.0, {1.0}, {}), Error);
}

TEST(Trajectory, WaypointSplineIsSmoothAtEveryKnotAndAtRestAtTheEnds) {
  const std::vector<double> times = {0.0, 1.5, 2.5, 4.0, 6.0}, values = {0.0, 1.0, 0.5, -0.2, 0.3};
  for (const int c : {2, 4, 6, 8}) {
    const auto p = waypoint_spline(times, values, c);
    for (size_t i = 0; i < times.size(); ++i)
      EXPECT_NEAR(p->value(times[i]), values[i], 1e-12) << "C" << c << " waypoint " << i;
    EXPECT_LE(p->fit().max_residual, 1e-12);
    for (double b : p->breakpoints()) EXPECT_GE(p->continuity_at(b, 1e-7), std::min(c, 6)) << b;
    // held at the end values, at rest to order c (to the order carried, 6)
    EXPECT_NEAR(p->value(-1.0), 0.0, 1e-15);
    EXPECT_NEAR(p->value(7.0), 0.3, 1e-12);
    check_fd_between(*p, p->breakpoints(), 31 + static_cast<unsigned>(c));
  }
  // two waypoints: a rest-to-rest move, antisymmetric about its middle as its knots are
  const auto m = waypoint_spline({1.0, 3.0}, {0.0, 2.0}, 6);
  for (double x : {0.1, 0.45, 0.9})
    EXPECT_NEAR(m->value(2.0 + x) - 1.0, 1.0 - m->value(2.0 - x), 1e-12);
  EXPECT_GE(m->continuity_at(1.0, 1e-7), 6);
  EXPECT_THROW(waypoint_spline(times, values, 3), Error);                     // odd
  EXPECT_THROW(waypoint_spline({0.0, 2.0, 1.0}, {0.0, 1.0, 2.0}, 6), Error);  // not increasing
  EXPECT_THROW(waypoint_spline({0.0, 2.0}, {0.0, 1.0, 2.0}, 6), Error);       // counts
  EXPECT_EQ(waypoint_times({0.0, 1.0, 0.5}, 0.5, 2.0), (std::vector<double>{2.0, 4.0, 5.0}));
  EXPECT_THROW(waypoint_times({0.0, 0.0}, 1.0, 0.0), Error);
}

TEST(Trajectory, FittedSplineReproducesWhatItCanAndReportsItsResiduals) {
  // samples of a polynomial of degree 5 at 201 points, fitted with C4 (degree 5) on 10 knot
  // intervals: the polynomial is in the spline's space, so the least squares give it back to
  // round-off, residuals and derivatives
  auto poly = polynomial({0.1, -0.4, 0.3, 0.2, -0.05, 0.01});
  std::vector<double> t, y, knots;
  for (int i = 0; i <= 200; ++i) {
    t.push_back(0.05 * i);
    y.push_back(poly->value(t.back()));
  }
  for (int i = 0; i <= 10; ++i) knots.push_back(1.0 * i);
  const auto p = fit_spline(t, y, knots, 4, 0, "test");
  EXPECT_LT(p->fit().max_residual, 1e-10);
  for (double s : {0.3, 4.7, 9.9})
    for (int j = 0; j <= 5; ++j)
      EXPECT_NEAR(p->derivative(s, j), poly->derivative(s, j),
                  1e-7 * (1 + std::abs(poly->derivative(s, j))))
          << "t " << s << " order " << j;
  // a sine sampled with noise: the reported residuals are the fit's own
  std::vector<double> yn;
  for (size_t i = 0; i < t.size(); ++i)
    yn.push_back(std::sin(t[i]) + 1e-3 * (static_cast<int>((i * 7919) % 13) - 6) / 6.0);
  const auto q = fit_spline(t, yn, knots, 6, 0);
  double worst = 0.0, sum = 0.0;
  for (size_t i = 0; i < t.size(); ++i) {
    const double r = std::abs(q->value(t[i]) - yn[i]);
    worst = std::max(worst, r);
    sum += r * r;
  }
  EXPECT_DOUBLE_EQ(q->fit().max_residual, worst);
  EXPECT_NEAR(q->fit().rms_residual, std::sqrt(sum / t.size()), 1e-15);
  EXPECT_LT(worst, 2e-3);  // the noise (1e-3) and the fit of a sine on 1 s intervals
  EXPECT_GT(worst, 1e-4);  // not interpolated: noise is left in the residuals
  for (double b : q->breakpoints())
    if (b > 0.0 && b < 10.0) {
      EXPECT_GE(q->continuity_at(b, 1e-7), 6);
    }
  check_fd_between(*q, q->breakpoints(), 41);
  // fewer samples than the spline's coefficients need
  EXPECT_THROW(fit_spline({0.0, 5.0, 10.0}, {0.0, 1.0, 0.0}, knots, 6, 0), Error);
}
