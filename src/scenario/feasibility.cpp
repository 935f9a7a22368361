#include "underact/scenario/feasibility.hpp"

#include <cmath>

#include "underact/core/error.hpp"

namespace underact::scenario {

ControlScenario time_scaled(const ControlScenario& s, double speed) {
  if (!(speed > 0.0) || !std::isfinite(speed)) throw Error("must be positive and finite", "speed");
  ControlScenario c = s;
  c.task = time_scaled(s.task, speed, s.t_start);
  // the scaled task's end on the sampling grid, at or after it; played uniformly, ungoverned
  const double periods = (s.task_end() - s.t_start) / (speed * s.dt);
  const double K = std::max(1.0, std::ceil(periods - 1e-9));
  c.loop.t_end = c.path_end = s.t_start + K * s.dt;
  c.controller.governor = nullptr;
  c.governor.enabled = false;
  // what refers to the task's own timing: the climber's closed form, the error estimate
  c.reference.enabled = false;
  c.error_estimate.enabled = false;
  return c;
}

bool FeasibilityRun::feasible() const {
  if (summary.status != Status::Ok) return false;
  for (const InputLimitReport& r : summary.input_limits)
    if (r.steps_over > 0) return false;
  return true;
}

void require_limits(const ControlScenario& s) {
  if (s.input_limits.empty())
    throw Error(
        "bounds no input: a limits: section (or run.input_limits) gives the bounds the task is "
        "checked against",
        "limits");
}

FeasibilityRun feasibility(const ControlScenario& s, double speed, RowSink* rows,
                           const Budget& budget) {
  require_limits(s);
  FeasibilityRun r;
  r.speed = speed;
  r.summary = run_inverse(time_scaled(s, speed), rows, budget).summary;
  return r;
}

TimeScaling fastest_time_scaling(const ControlScenario& s, const Budget& budget,
                                 const std::function<void(double, bool)>& progress) {
  TimeScaling out;
  auto ok = [&](double v) {
    const bool f = feasibility(s, v, nullptr, budget).feasible();
    ++out.runs;
    if (progress) progress(v, f);
    return f;
  };
  const double factor = std::pow(2.0, 0.25), fastest = 16.0 * (1.0 + 1e-9),
               slowest = (1.0 - 1e-9) / 16.0;
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = out.faster;
  if (ok(1.0)) {
    lo = 1.0;
    for (double v = factor; v <= fastest; v *= factor) {
      if (!ok(v)) {
        hi = v;
        break;
      }
      lo = v;
    }
  } else {
    hi = 1.0;
    for (double v = 1.0 / factor; v >= slowest; v /= factor) {
      if (ok(v)) {
        lo = v;
        break;
      }
      hi = v;
    }
  }
  if (std::isnan(lo) || std::isinf(hi)) {
    out.speed = lo;
    out.faster = hi;
    return out;
  }
  while (hi / lo > 1.0 + 1e-3) {
    const double mid = std::sqrt(lo * hi);
    (ok(mid) ? lo : hi) = mid;
  }
  out.speed = lo;
  out.faster = hi;
  return out;
}

Record feasibility_record(const ControlScenario& s, const FeasibilityRun& at,
                          const TimeScaling& scaling) {
  Record j;
  const Model& model = *s.model;
  j.text("scenario", s.name);
  j.number("dt", s.dt);
  j.number("speed", at.speed);
  j.flag("feasible", at.feasible());
  j.text("status", name_of(at.summary.status));
  if (at.summary.status != Status::Ok) j.text("reason", at.summary.reason);
  j.number("t_end", at.summary.t_end);
  Record& limits = j.nested("limits");
  for (const InputLimitReport& r : at.summary.input_limits)
    limits.nested(model.input_names()[size_t(r.bound.input)])
        .number("lower", r.bound.lower)
        .number("upper", r.bound.upper)
        .number("least_margin", r.least_margin)
        .number("least_margin_t", r.least_margin_t)
        .integer("steps_outside", r.steps_over)
        .number("time_outside", static_cast<double>(r.steps_over) * s.dt)
        .number("first_outside_t", r.first_over_t)
        .number("last_outside_t", r.last_over_t)
        .number("peak", r.peak)
        .number("peak_t", r.peak_t);
  // the task's own duration: a governed scenario's run is longer (its allowance to slow down)
  const double duration = s.task_end() - s.t_start;
  j.nested("time_scaling")
      .number("speed", scaling.speed)
      .number("faster_infeasible", scaling.faster)
      .number("duration", duration / scaling.speed)
      .number("scenario_duration", duration)
      .integer("runs", scaling.runs);
  j.text("units",
         "SI: the inputs' units (N, N m), s; speed: the task played that many times as fast");
  return j;
}

}  // namespace underact::scenario
