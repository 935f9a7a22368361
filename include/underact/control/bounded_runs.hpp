#pragma once
/// \file control/bounded_runs.hpp
/// The runs of a bounded inverse (bounded_inverse.hpp): its rows as the feedforward's
/// (run_bounded_inverse, `underact inverse` on non-minimum-phase outputs), and the closed loop
/// that follows its precomputed positions, velocities and inputs with the scenario's feedback
/// (TrackingController, run_tracking; docs/control.md, "The bounded inverse").

#include <Eigen/Core>
#include <vector>

#include "underact/control/bounded_inverse.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/gains.hpp"
#include "underact/control/runs.hpp"
#include "underact/dynamics/plant.hpp"

namespace underact {

/// The error estimate of a bounded inverse: the same inverse at half the period on the same
/// horizon (BoundedInverseSettings::horizon_start, horizon_end), Richardson's e_i = |u_i(h) -
/// u_i(h/2)| 4/3 at the common instants (central differences: order 2), judged as the causal
/// feedforward's (judge_error_estimates: each input against its own size, or `scale`).
struct BoundedErrorEstimate {
  const BoundedInverse* half = nullptr;  ///< not owned
  double tolerance = 0.1;
  Eigen::VectorXd scale;  ///< per input, 0 or empty: its own peak
};

/// The feedforward's rows and figures from a bounded inverse: columns t, qd:*, vd:*, u:*,
/// lambda:*, p:*, f:*, [uerr:*], newton_iterations (the whole trajectory's), condition (NaN),
/// step_time_us (NaN: it is not stepped). Its input limits are checked at every instant. With
/// an estimate, a row it does not vouch for has status Inaccurate, and so has the run. Throws
/// underact::Error when the estimate's inverse is not on the same horizon at half the period.
RunSummary run_bounded_inverse(const Model& model, const BoundedInverse& b,
                               const RunOptions& options = {},
                               const BoundedErrorEstimate& estimate = {});

/// Follows a bounded inverse: at instant k with the measured q, q' (n each), the inputs
/// u = (u_k + u_(k+1)) / 2 + A e + B e' (scheduled gains) or + H(q^d_k)^+ (K_P e + K_D e')
/// (fixed gains), e = q^d_k - q, plus K_I iota with integral action (the outputs' integrated
/// errors, held within the integral limit): the law of (33) with the causal inverse's
/// solution replaced by the bounded one. The feedforward is the mean over the coming period,
/// whose zero-order hold then errs by O(h^2) rather than O(h). The step does not allocate.
class TrackingController {
 public:
  /// `model` and `b` must outlive it. Throws underact::Error (field "gains") on gains of the
  /// wrong size.
  TrackingController(const Model& model, const BoundedInverse& b, const Gains& gains);
  /// The inputs at instant k (0 .. instants - 2) for the measurement (q, v) into u (l).
  void inputs(long k, const VecIn& q, const VecIn& v, VecOut u);
  long instants() const { return static_cast<long>(b_.t.size()); }
  /// Forgets the integrated errors.
  void reset();

 private:
  const Model& model_;
  const BoundedInverse& b_;
  Gains gains_;
  std::vector<Eigen::MatrixXd> pinv_;  ///< H(q^d_k)^+ per instant (fixed gains only)
  Eigen::VectorXd e_, ed_, f_, iota_, h_;
};

/// The closed loop on a bounded inverse: the plant started at the inverse's first instant in its
/// state there moved by `offset`, then one sampling period after another to the inverse's last
/// instant, with the loop's divergence limit, measurement noise and delay (its t_end is the
/// inverse's). Columns as run_simulate's (qd, vd, lambda the inverse's; newton_iterations 0).
RunSummary run_tracking(const Model& model, const BoundedInverse& b, const Gains& gains,
                        Plant& plant, const VecIn& offset, const ClosedLoopSettings& loop,
                        const RunOptions& options = {});

}  // namespace underact
