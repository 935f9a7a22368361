#pragma once
/// \file model/spline_trajectory.hpp
/// Splines of odd degree d = continuity + 1 (continuity C^(d-1) at every knot): through
/// waypoints, or fitted by least squares to a sampled reference (a planner's output), with the
/// fit's residuals reported (docs/trajectories.md). Exact derivatives to order 6.

#include <memory>
#include <string>
#include <vector>

#include "underact/model/trajectory.hpp"

namespace underact {

/// The highest continuity a spline here carries (degree 9).
inline constexpr int kMaxSplineContinuity = 8;

/// What a spline was fitted to, and how well.
struct SplineFit {
  int samples = 0;            ///< data points (waypoints or samples)
  int segments = 0;           ///< knot intervals
  int continuity = 0;         ///< C^continuity at every knot; degree continuity + 1
  int rest_order = 0;         ///< derivatives 1 .. rest_order zero at the first and the last knot
  double max_residual = 0.0;  ///< max |p(t_i) - y_i| (0 to round-off through waypoints)
  double max_residual_t = 0.0;
  double rms_residual = 0.0;
  std::string source;  ///< where the samples came from ("plan.csv, column x"; empty: inline)
};

/// A piecewise polynomial on knots tau_0 < ... < tau_n, held at its end values outside them.
class SplineTrajectory final : public Trajectory {
 public:
  /// coefficients[i] (degree + 1 each): segment i's polynomial in s = (t - tau_i)/(tau_i+1 - tau_i)
  SplineTrajectory(std::vector<double> knots, std::vector<std::vector<double>> coefficients,
                   SplineFit fit);
  Taylor expand(double t) const override;
  Taylor expand_left(double t) const override;
  std::vector<double> breakpoints() const override { return knots_; }
  const SplineFit& fit() const { return fit_; }
  const std::vector<double>& knots() const { return knots_; }

 private:
  Taylor segment(size_t i, double t) const;
  std::vector<double> knots_;
  std::vector<std::vector<double>> coef_;
  SplineFit fit_;
};

/// The spline of continuity `continuity` (1 .. kMaxSplineContinuity) on `knots` (strictly
/// increasing, at least two) nearest to the samples (t_i, y_i) in least squares, t_i within the
/// knots, with derivatives 1 .. rest_order (0 .. continuity) zero at both ends; exact through
/// the samples when there are as many conditions as coefficients. Throws underact::Error (field
/// "samples" or "knots") when the samples do not determine it.
std::shared_ptr<const SplineTrajectory> fit_spline(const std::vector<double>& t,
                                                   const std::vector<double>& y,
                                                   const std::vector<double>& knots, int continuity,
                                                   int rest_order, std::string source = {});

/// The interpolating spline through waypoints (times strictly increasing, at least two), at
/// rest at the first and the last to the order of its continuity (even, 2 ..
/// kMaxSplineContinuity): held before and after them, it is C^continuity everywhere, as the
/// rest-to-rest shapes c1 .. c8 are. For that, continuity/2 knots more than the waypoints are
/// spaced evenly inside the first and inside the last interval (docs/trajectories.md).
std::shared_ptr<const SplineTrajectory> waypoint_spline(const std::vector<double>& times,
                                                        const std::vector<double>& values,
                                                        int continuity);

/// Waypoint times from t0 at a mean speed: t_i+1 = t_i + |v_i+1 - v_i| / speed (speed > 0,
/// consecutive values distinct).
std::vector<double> waypoint_times(const std::vector<double>& values, double speed, double t0);

}  // namespace underact
