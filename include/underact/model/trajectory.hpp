#pragma once
/// \file model/trajectory.hpp
/// Scalar trajectories p(t) with exact time derivatives up to order 6, built from primitives
/// (constant, ramp, atan step, polynomial, rest-to-rest segments of continuity C^k) and
/// combined into piecewise sequences, sums and offsets. Immutable; share them freely.

#include <memory>
#include <string>
#include <vector>

#include "underact/model/taylor.hpp"

namespace underact {

/// A scalar function of time (units of the quantity it describes, e.g. m), with exact
/// derivatives of order 0..6.
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Taylor coefficients about t (c_k = p^(k)(t)/k!); at a break point, the right limit.
  virtual Taylor expand(double t) const = 0;
  /// The left limit at t (differs from expand(t) only at break points of piecewise forms).
  virtual Taylor expand_left(double t) const { return expand(t); }
  /// p(s(t)) about t, for a path time s(t) given by its coefficients about t (s.c[0] the path
  /// time reached, s.c[1] the rate it advances at): the trajectory followed along a governed
  /// path (control/path_governor.hpp). The default composes expand(s.c[0]) with s (compose);
  /// a trajectory built from others follows them along s, so that a closed form of the path's
  /// derivatives is evaluated on the governed path's.
  virtual Taylor along(const Taylor& s) const { return compose(expand(s.c[0]), s); }
  /// Times where the definition changes (joins of pieces, ends of rest-to-rest moves), sorted.
  virtual std::vector<double> breakpoints() const { return {}; }
  /// Continuity order at time t: continuity_order(expand_left(t), expand(t)).
  int continuity_at(double t, double tolerance = 1e-9) const;
  /// p^(k)(t), k = 0..6.
  double derivative(double t, int k) const { return expand(t).derivative(k); }
  /// p(t).
  double value(double t) const { return expand(t).c[0]; }
  /// This trajectory played `speed` times as fast from t0, for trajectories built from others
  /// (time_scaled below): rebuilt from the others' scaled, which a closed form of their
  /// derivatives (a climber that balances the path's accelerations) needs; nullptr, the
  /// default: p(t0 + speed (t - t0)) is it.
  virtual std::shared_ptr<const Trajectory> rebuilt_at_speed(double speed, double t0) const {
    (void)speed;
    (void)t0;
    return nullptr;
  }
};

using TrajectoryPtr = std::shared_ptr<const Trajectory>;

/// The break points of all of `parts`, sorted, each once (for trajectories built from others).
std::vector<double> merged_breakpoints(const std::vector<TrajectoryPtr>& parts);

/// p = value.
TrajectoryPtr constant(double value);
/// p = value + slope (t - t0).
TrajectoryPtr ramp(double value, double slope, double t0 = 0.0);
/// p = amplitude (2/pi) atan(rate (t - centre)); amplitude in the quantity's units, rate 1/s.
/// The paper's x^d = 0.25 (2/pi) atan(2.5 (t - 6)) is atan_step(0.25, 2.5, 6).
TrajectoryPtr atan_step(double amplitude, double rate, double centre);
/// p = sum_i coefficients[i] (t - t0)^i.
TrajectoryPtr polynomial(std::vector<double> coefficients, double t0 = 0.0);

/// The highest continuity order of a rest-to-rest move (its expansions carry derivatives up to
/// kMaxDerivative; the orders above it make the derivatives beyond continuous too, which a
/// second-order scheme needs of a model whose inputs take the sixth: docs/closed_forms.md).
inline constexpr int kMaxRestToRestOrder = 8;

/// Rest-to-rest move from p0 at t0 to p1 at t1 with derivatives 1..k zero at both ends:
/// p0 for t <= t0, p1 for t >= t1, and between them the unique polynomial of degree 2k + 1
/// in s = (t - t0)/(t1 - t0) (k = 2: the quintic 10 s^3 - 15 s^4 + 6 s^5, continuity C2;
/// k = 4: degree 9, continuity C4). Requires t1 > t0 and 1 <= k <= kMaxRestToRestOrder.
TrajectoryPtr rest_to_rest(double t0, double t1, double p0, double p1, int order);

/// The paper's sixth-degree rest-to-rest segment (Section 7, Fig. 3): a polynomial of degree 6
/// in s = (t - t0)/(t1 - t0) meeting the six rest conditions p = p0, p' = p'' = 0 at t0 and
/// p = p1, p' = p'' = 0 at t1, its one remaining coefficient (of s^3 (1 - s)^3) fitted by least
/// squares to the data points (crosses) `data`, given as pairs (s_i, f_i) of normalised time
/// and normalised position (p = p0 + f (p1 - p0)). Continuity C2 at both ends. Held constant
/// outside [t0, t1]. Symmetric data (f(1 - s) = 1 - f(s)) give the C2 quintic exactly.
TrajectoryPtr sixth_degree_fit(double t0, double t1, double p0, double p1,
                               const std::vector<std::pair<double, double>>& data);

/// The sum of trajectories.
TrajectoryPtr sum(std::vector<TrajectoryPtr> terms);
/// scale * p(t) + offset.
TrajectoryPtr affine(TrajectoryPtr p, double scale, double offset);
/// p played `speed` times as fast from t0: p(t0 + speed (t - t0)), its k-th derivative
/// speed^k p^(k) (speed > 0; 2: the same path in half the time); a trajectory built from
/// others is rebuilt from them scaled (Trajectory::rebuilt_at_speed).
TrajectoryPtr time_scaled(TrajectoryPtr p, double speed, double t0);

/// A piecewise sequence: piece i is used for t in [starts[i], starts[i+1]); the first piece
/// also before starts[0], the last one after its start. Pieces are evaluated in absolute time.
class Piecewise final : public Trajectory {
 public:
  /// starts strictly increasing, one per piece; throws underact::Error otherwise.
  Piecewise(std::vector<double> starts, std::vector<TrajectoryPtr> pieces);
  Taylor expand(double t) const override;
  Taylor expand_left(double t) const override;
  Taylor along(const Taylor& s) const override;
  std::vector<double> breakpoints() const override;
  std::shared_ptr<const Trajectory> rebuilt_at_speed(double speed, double t0) const override;
  /// Join times (starts[1..]).
  std::vector<double> joins() const;
  /// Continuity order at join j (between pieces j and j+1): the largest k <= 6 such that the
  /// derivatives of order 0..k agree from both sides; -1 for a jump in value; 6 means C6 or
  /// smoother (the highest order carried).
  int continuity_at_join(size_t j, double tolerance = 1e-9) const;
  /// The smallest continuity order over all joins (6 if there are none).
  int continuity(double tolerance = 1e-9) const;

 private:
  std::vector<double> starts_;
  std::vector<TrajectoryPtr> pieces_;
};

/// Continuity order between a left and a right limit: the largest k <= 6 with
/// |left^(i) - right^(i)| <= tolerance * max(1, |left^(i)|, |right^(i)|) for all i <= k, or -1
/// if the values differ.
int continuity_order(const Taylor& left, const Taylor& right, double tolerance = 1e-9);

/// Coefficients a_0..a_{2k+1} (in s in [0, 1]) of the rest-to-rest polynomial of order k:
/// p(0) = 0, p(1) = 1, derivatives 1..k zero at s = 0 and s = 1.
std::vector<double> rest_to_rest_coefficients(int order);

}  // namespace underact
