#pragma once
/// \file core/time_grid.hpp
/// A run's time grid t_k = t0 + k dt, k = 0 .. steps: every run, table and series of the tool is
/// one, its times computed from whole step counts (no sums of rounded increments).

#include <string>

namespace underact {

/// The number of steps of the grid from t0 to t1 with step dt, round((t1 - t0) / dt), checked:
/// the times finite, dt > 0, t1 > t0, dt no longer than the span, and dt resolved at the
/// grid's largest time T: dt >= 1e-11 T, so that rounding t0 + k dt to a double (2.2e-16 T)
/// moves a step by less than 2.2e-5 of itself (at t = 1e12 s a step of 1e-4 s would be rounded
/// to 1.2e-4 s). Throws underact::Error naming `step_field`
/// when the step is the odd one out, else `end_field`.
long grid_steps(double t0, double t1, double dt, const std::string& end_field,
                const std::string& step_field);

/// The grid's k-th time.
inline double grid_time(double t0, long k, double dt) {
  return t0 + static_cast<double>(k) * dt;
}

}  // namespace underact
