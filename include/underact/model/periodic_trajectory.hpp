#pragma once
/// \file model/periodic_trajectory.hpp
/// Periodic motions with exact derivatives: Fourier series (a sine is one term), and the
/// smooth blend that starts such a motion from rest and ends it at rest (docs/trajectories.md).

#include <vector>

#include "underact/model/trajectory.hpp"

namespace underact {

/// p(t) = sum_k (cos[k-1] cos(k w (t - t0)) + sin[k-1] sin(k w (t - t0))), k = 1 .. K,
/// w = 2 pi frequency (frequency in Hz, > 0); no constant term (add one with affine). At most
/// limits::kMaxTrajectoryParts harmonics; cos and sin may differ in length.
TrajectoryPtr fourier_series(double frequency, std::vector<double> cos, std::vector<double> sin,
                             double t0 = 0.0);

/// p(t) = a(t) b(t), with its exact derivatives (Leibniz).
TrajectoryPtr product(TrajectoryPtr a, TrajectoryPtr b);

/// The envelope that blends a motion in and out: 0 up to t_on, rising to 1 over
/// [t_on, t_on + blend] as the rest-to-rest move of continuity `order` (1 .. 8), 1 until
/// t_off - blend, falling to 0 at t_off and 0 after it; without an end (t_off infinite) it stays
/// at 1. Requires blend > 0 and t_on + blend <= t_off - blend.
TrajectoryPtr blend_envelope(double t_on, double t_off, double blend, int order);

/// offset + envelope(t) * motion(t) (blend_envelope): a motion started from rest at t_on and
/// ended at rest at t_off, both with derivatives 1 .. order zero, whatever the motion's own
/// value and derivatives there. blend = 0: offset + motion(t) for all t (no start, no end).
TrajectoryPtr blended(TrajectoryPtr motion, double offset, double t_on, double t_off, double blend,
                      int order);

}  // namespace underact
