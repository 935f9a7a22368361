#include "underact/control/runs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>

#include "run_rows.hpp"

namespace underact {

using detail::append;
using detail::append_forces;
using detail::describe_inaccuracy;
using detail::InputStatistics;
using detail::largest;
using detail::median;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The reference's columns after the run's own.
void reference_columns(const RunReference* r, std::vector<std::string>& c) {
  if (!r) return;
  const std::vector<std::string> own = r->columns();
  c.insert(c.end(), own.begin(), own.end());
}

// The reference's values at an instant, appended to the row (or, without a row, observed only).
void reference_values(RunReference* r, double t, const Eigen::VectorXd& qd, bool compare,
                      std::vector<double>* row) {
  if (!r) return;
  if (!row) {
    r->observe(t, qd, compare, nullptr);
    return;
  }
  const size_t at = row->size();
  row->resize(at + r->columns().size());
  r->observe(t, qd, compare, row->data() + at);
}

// Newton's figures over the steps of a controller run.
struct NewtonStatistics {
  void observe(const InverseDynamicsReport& r, double us) {
    iterations.push_back(r.iterations);
    times.push_back(us);
    jacobians += r.jacobians;
    floor_steps += r.round_off_floor ? 1 : 0;
  }
  void into(RunSummary& s) const {
    s.newton_iterations_median = median(iterations);
    s.newton_iterations_max = largest(iterations);
    s.newton_matrices_per_step = iterations.empty() ? 0.0 : jacobians / double(iterations.size());
    s.round_off_floor_steps = floor_steps;
    s.step_time_median_us = median(times);
    s.step_time_worst_us = largest(times);
  }
  std::vector<double> iterations, times;
  double jacobians = 0.0;
  long floor_steps = 0;
};

}  // namespace

// the governed path's figures at the run's end
void governor_figures(const InverseDynamicsSolver& c, RunSummary& s) {
  if (!c.governor()) return;
  s.governor.governed = true;
  s.governor.path_time_end = c.path_time();
  s.governor.time_lost = c.t() - c.path_time();
  s.governor.least_rate = c.state().governor.least_rate;
}

Record run_figures(const RunSummary& r, const Model& model) {
  Record f;
  f.text("status", name_of(r.status));
  if (r.status != Status::Ok) f.text("reason", r.reason);
  const std::vector<std::string> outputs = model.output_names();
  f.number("t_end", r.t_end);
  f.integer("steps", r.steps);
  f.per_name("input_abs_max", r.input_abs_max, model.input_names());
  f.number("cable_tension_min", r.cable_tension_min);
  if (!r.input_limits.empty()) {
    Record& limits = f.nested("input_limits");
    for (const InputLimitReport& l : r.input_limits) {
      Record& x = limits.nested(model.input_names()[size_t(l.bound.input)]);
      if (l.bound.is_symmetric()) x.number("limit", l.bound.upper);
      x.number("lower", l.bound.lower)
          .number("upper", l.bound.upper)
          .number("peak", l.peak)
          .number("peak_t", l.peak_t)
          .number("least_margin", l.least_margin)
          .number("least_margin_t", l.least_margin_t)
          .integer("steps_over", l.steps_over)
          .integer("steps_active", l.steps_active)
          .number("first_over_t", l.first_over_t)
          .number("last_over_t", l.last_over_t);
    }
  }
  if (r.governor.governed)
    f.nested("governor")
        .number("path_time_end", r.governor.path_time_end)
        .number("time_lost", r.governor.time_lost)
        .number("least_rate", r.governor.least_rate);
  if (const RunSummary::Bounded& b = r.bounded; b.used) {
    Record& x = f.nested("bounded_inverse");
    x.number("horizon_start", b.horizon_start)
        .number("horizon_end", b.horizon_end)
        .number("moves_from", b.moves_from)
        .number("outputs_from", b.outputs_from)
        .number("outputs_until", b.outputs_until)
        .number("moves_until", b.moves_until)
        .number("pre_actuation", b.outputs_from - b.moves_from)
        .number("post_actuation", b.moves_until - b.outputs_until);
    std::vector<std::vector<double>> ev;
    for (Eigen::Index i = 0; i < b.eigenvalues.size(); ++i)
      ev.push_back({b.eigenvalues[i].real(), b.eigenvalues[i].imag()});
    x.rows("internal_eigenvalues", ev);  // 1/s, [real, imaginary]
  }
  if (r.kind == RunKind::OpenLoop) {
    f.number("constraint_violation_max", r.constraint_violation_max);
    return f;
  }
  if (r.kind == RunKind::Simulate) {
    f.number("constraint_violation_max_after_1s", r.constraint_violation_max);
    f.per_name("output_error_abs_max", r.output_error_abs_max, outputs);
    f.per_name("output_error_abs_max_last_1s", r.output_error_abs_max_last_1s, outputs);
  }
  f.number("newton_iterations_median", r.newton_iterations_median);
  f.number("newton_iterations_max", r.newton_iterations_max);
  f.number("newton_matrices_per_step", r.newton_matrices_per_step);
  f.integer("newton_round_off_floor_steps", r.round_off_floor_steps);
  if (r.kind == RunKind::Inverse && r.inputs_held_rows > 0) {
    f.integer("inputs_held_rows", r.inputs_held_rows);
    f.number("inputs_held_first_t", r.inputs_held_first_t);
  }
  f.number("step_time_median_us", r.step_time_median_us);
  f.number("step_time_worst_us", r.step_time_worst_us);
  if (r.kind == RunKind::Inverse) {
    f.number("newton_condition_estimate_max", r.condition_max);
    if (const ErrorEstimateReport& e = r.error_estimate; e.rows > 0) {
      Record& x = f.nested("error_estimate");
      x.number("tolerance", e.tolerance);
      x.per_name("input_max", e.estimate_max, model.input_names());
      x.integer("rows", e.rows);
      x.integer("rows_over", e.rows_over);
      x.number("first_over_t", e.first_over_t);
      x.number("worst_ratio", e.worst_ratio);
      x.number("worst_t", e.worst_t);
      if (e.worst_input >= 0) x.text("worst_input", model.input_names()[size_t(e.worst_input)]);
      x.text("half_step_status", name_of(e.half_step_status));
      if (e.half_step_status != Status::Ok) {
        x.number("half_step_failed_t", e.half_step_failed_t);
        x.text("half_step_reason", e.half_step_reason);
      }
    }
    for (const auto& e : r.reference_figures.entries()) {
      if (e.kind == Record::Kind::Integer)
        f.integer(e.name, e.count);
      else
        f.number(e.name, e.value);
    }
  }
  return f;
}

Record open_loop_record(const RunSummary& r, const Model& model, const SimulatorSettings& plant) {
  Record f;
  f.text("model", model.name());
  f.text("integrator", name_of(plant.integrator));
  f.update(run_figures(r, model));
  return f;
}

RunSummary run_inverse(InverseDynamicsSolver& ctrl, double t0, double t_end, const RunOptions& o) {
  const Model& model = ctrl.model();
  RunReference* R = o.reference;
  HalfStepEstimate* E = o.error_estimate;
  const long steps = std::lround((t_end - t0) / ctrl.dt());
  ctrl.initialise(t0);
  if (E) E->initialise(t0);
  if (o.rows) {
    std::vector<std::string> c = detail::inverse_columns(model);
    reference_columns(R, c);
    if (E) append(c, "uerr:", model.input_names());
    if (ctrl.governor()) c.push_back("path_time");
    c.insert(c.end(), {"newton_iterations", "condition", "step_time_us"});
    o.rows->begin(c);
  }
  RunSummary s;
  s.kind = RunKind::Inverse;
  if (R) R->begin();
  InputStatistics inputs(model, o.input_limits);
  NewtonStatistics newton;
  Eigen::VectorXd p(model.output_count());
  std::vector<double> row, held;
  std::vector<Status> held_status;
  double cond_max = 0.0;
  auto emit = [&](double us) {
    const double t = ctrl.t();
    // inputs held at the controller's bounds are not those the task needs
    const bool held_at_bounds = ctrl.report().inputs_held > 0;
    if (held_at_bounds && s.inputs_held_rows++ == 0) s.inputs_held_first_t = t;
    const Status row_status = held_at_bounds && ctrl.report().status == Status::Ok
                                  ? Status::Inaccurate
                                  : ctrl.report().status;
    inputs.observe(t, ctrl.u());
    s.t_end = t;
    if (E) E->observe(t, ctrl.u());
    if (!o.rows) {
      reference_values(R, t, ctrl.q_desired(), true, nullptr);
      return;
    }
    ctrl.desired_outputs(p);
    row.assign(1, t);
    append(row, ctrl.q_desired());
    append(row, ctrl.v_desired());
    append(row, ctrl.u());
    append(row, ctrl.lambda());
    append(row, p);
    append_forces(row, model, ctrl.q_desired(), ctrl.v_desired());
    reference_values(R, t, ctrl.q_desired(), true, &row);
    if (E) append(row, E->estimate());
    if (ctrl.governor()) row.push_back(ctrl.path_time());
    row.insert(row.end(), {double(ctrl.report().iterations), ctrl.report().condition, us});
    if (!E) {
      o.rows->row(row, row_status);
      return;
    }
    // held until the estimate can judge them (it needs the inputs' sizes over the run)
    held.insert(held.end(), row.begin(), row.end());
    held_status.push_back(row_status);
  };
  emit(0.0);
  Status code = ctrl.report().status;
  Eigen::VectorXd qd(model.n()), vd(model.n());
  for (long k = 0; k < steps && code == Status::Ok; ++k) {
    qd = ctrl.q_desired();
    vd = ctrl.v_desired();
    const auto start = std::chrono::steady_clock::now();
    code = ctrl.step(qd, vd);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    newton.observe(ctrl.report(), us);
    cond_max = std::max(cond_max, ctrl.report().condition);
    ++s.steps;
    emit(us);
  }
  s.status = code;
  if (code != Status::Ok) s.reason = describe_failure(ctrl, code);
  inputs.into(s);
  newton.into(s);
  // the sparse LU gives no estimate
  s.condition_max = ctrl.newton_settings().linear_solver == LinearSolver::Sparse ? kNaN : cond_max;
  governor_figures(ctrl, s);
  if (R) R->add_figures(s.reference_figures);
  if (E) {
    const std::vector<bool> vouched = E->finish();
    if (o.rows) {
      const size_t width = held_status.empty() ? 0 : held.size() / held_status.size();
      for (size_t k = 0; k < held_status.size(); ++k) {
        row.assign(held.begin() + long(k * width), held.begin() + long((k + 1) * width));
        const Status st = held_status[k];
        o.rows->row(row, st == Status::Ok && !vouched[k] ? Status::Inaccurate : st);
      }
    }
    s.error_estimate = E->report();
    if (s.status == Status::Ok && s.error_estimate.rows_over > 0) {
      s.status = Status::Inaccurate;
      s.reason = describe_inaccuracy(s.error_estimate, model);
    }
  }
  if (s.status == Status::Ok && s.inputs_held_rows > 0) {
    s.status = Status::Inaccurate;
    s.reason = std::to_string(s.inputs_held_rows) + " rows have inputs held at the controller's " +
               "bounds (set_input_bounds), the first at t = " + number_text(s.inputs_held_first_t) +
               " s: held inputs do not realise the task";
  }
  return s;
}

RunSummary run_simulate(InverseDynamicsSolver& ctrl, Plant& plant, double t0, const VecIn& offset,
                        const ClosedLoopSettings& loop, const RunOptions& o) {
  const Model& model = ctrl.model();
  const Task& task = ctrl.task();
  RunReference* R = o.reference;
  start_closed_loop(ctrl, plant, t0, offset);
  if (o.rows) {
    std::vector<std::string> c = detail::loop_columns(model, plant.model());
    reference_columns(R, c);
    if (ctrl.governor()) c.push_back("path_time");
    c.insert(c.end(), {"newton_iterations", "step_time_us"});
    o.rows->begin(c);
  }
  RunSummary s;
  s.kind = RunKind::Simulate;
  if (R) R->begin();
  InputStatistics inputs(model, o.input_limits);
  NewtonStatistics newton;
  const int no = model.output_count();
  Eigen::VectorXd e_max = Eigen::VectorXd::Zero(no), e_last = Eigen::VectorXd::Zero(no);
  const double t_last = loop.t_end - 1.0 - 1e-9;
  std::vector<double> row;
  auto sink = [&](const ClosedLoopSample& x) {
    inputs.observe(x.t, x.u);
    if (x.t >= t0 + 1.0 - 1e-9 && x.phi.size() > 0)
      s.constraint_violation_max =
          std::max(s.constraint_violation_max, x.phi.cwiseAbs().maxCoeff());
    for (int k = 0; k < no; ++k) {
      const double e = std::abs(x.h[k] - x.p[k]);
      e_max[k] = std::max(e_max[k], e);
      if (x.t >= t_last) e_last[k] = std::max(e_last[k], e);
    }
    if (x.t > t0) newton.observe(ctrl.report(), x.step_time_us);
    if (!o.rows) return;
    row.assign(1, x.t);
    for (const Eigen::VectorXd* v : std::initializer_list<const Eigen::VectorXd*>{
             &x.q, &x.v, &x.qd, &x.vd, &x.u, &x.lambda, &x.phi, &x.h, &x.p})
      append(row, *v);
    append_forces(row, plant.model(), x.q, x.v);
    reference_values(R, x.t, x.qd, false, &row);
    if (ctrl.governor()) row.push_back(ctrl.path_time());
    row.insert(row.end(), {double(x.iterations), x.step_time_us});
    o.rows->row(row, x.status);
  };
  const ClosedLoopOutcome out = run_closed_loop(ctrl, plant, task, ctrl.dt(), loop, sink);
  s.status = out.status;
  s.reason = out.reason;
  s.t_end = out.t;
  s.steps = out.steps;
  s.output_error_abs_max = e_max;
  s.output_error_abs_max_last_1s = e_last;
  governor_figures(ctrl, s);
  if (!(out.t >= t0 + 1.0 - 1e-9))  // the run ended within its first second: no figure
    s.constraint_violation_max = std::numeric_limits<double>::quiet_NaN();
  inputs.into(s);
  newton.into(s);
  return s;
}

RunSummary run_open_loop(Simulator& sim, const InputSeries& series, const RunOptions& o) {
  const Model& model = sim.model();
  if (o.rows) {
    const auto& cn = model.coordinate_names();
    std::vector<std::string> c{"t"};
    append(c, "q:", cn);
    append(c, "v:", cn);
    append(c, "u:", model.input_names());
    append(c, "lambda:", model.constraint_names());
    append(c, "phi:", model.constraint_names());
    append(c, "h:", model.output_names());
    append(c, "f:", model.force_names());
    o.rows->begin(c);
  }
  RunSummary s;
  s.kind = RunKind::OpenLoop;
  s.t_end = sim.t();
  InputStatistics inputs(model, o.input_limits);
  Eigen::VectorXd phi(model.m()), h(model.output_count()), u(model.l());
  std::vector<double> row;
  auto emit = [&](Eigen::Index k) {
    u = series.u.row(k).transpose();
    inputs.observe(sim.t(), u);
    model.phi(sim.q(), sim.t(), phi);
    if (model.m() > 0)
      s.constraint_violation_max = std::max(s.constraint_violation_max, phi.cwiseAbs().maxCoeff());
    s.t_end = sim.t();
    if (!o.rows) return;
    model.output_values(sim.q(), h);
    row.assign(1, sim.t());
    for (const Eigen::VectorXd* v : std::initializer_list<const Eigen::VectorXd*>{
             &sim.q(), &sim.v(), &u, &sim.lambda(), &phi, &h})
      append(row, *v);
    append_forces(row, model, sim.q(), sim.v());
    o.rows->row(row, Status::Ok);
  };
  const size_t N = series.t.size();
  const std::string from = series.source.empty() ? "input" : series.source + " data";
  for (size_t k = 0; k + 1 < N; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    if (k == 0) {
      sim.refresh(series.u.row(0).transpose());  // the multipliers at the start under u(t_0)
      emit(0);
    }
    const Status st = sim.advance_to(series.u.row(i).transpose(), series.t[k + 1]);
    if (st != Status::Ok) {
      s.status = st;
      if (st == Status::SlackCable) {
        const int c = sim.report().slack_input;
        s.reason = "cable '" + model.input_names()[c] + "' is given tension " +
                   std::to_string(series.u(i, c)) +
                   " N <= 0 at t = " + std::to_string(series.t[k]) + " s (" + from + " row " +
                   std::to_string(k + 1) + "): cables only pull";
      } else {
        s.reason = std::string("integration failed (") + name_of(st) + ") on [" +
                   std::to_string(series.t[k]) + ", " + std::to_string(series.t[k + 1]) + "] s";
      }
      break;
    }
    ++s.steps;
    emit(i + 1);
  }
  inputs.into(s);
  return s;
}

}  // namespace underact
