#include "underact/core/time_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "underact/core/error.hpp"

namespace underact {

long grid_steps(double t0, double t1, double dt, const std::string& end_field,
                const std::string& step_field) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  if (!std::isfinite(dt)) throw Error("the time step must be finite", step_field);
  if (!std::isfinite(t0) || !std::isfinite(t1))
    throw Error("the time grid must be finite (start " + num(t0) + " s, end " + num(t1) + " s)",
                end_field);
  if (!(dt > 0.0)) throw Error("the time step must be positive", step_field);
  if (!(t1 > t0)) throw Error("the end time must be after the start time", end_field);
  if (dt > t1 - t0)
    throw Error("the time step (" + num(dt) + " s) is longer than the run (" + num(t1 - t0) + " s)",
                step_field);
  const double t_max = std::max({1.0, std::abs(t0), std::abs(t1)});
  if (dt < 1e-11 * t_max)
    throw Error("the time step (" + num(dt) + " s) is not resolved at times of " + num(t_max) +
                    " s (a double resolves " + num(t_max * 2.2e-16) +
                    " s there): start the run near t = 0, or take a step of at least " +
                    num(1e-11 * t_max) + " s",
                step_field);
  return std::lround((t1 - t0) / dt);
}

}  // namespace underact
