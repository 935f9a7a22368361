#include "underact/control/runs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>

#include "underact/studies/closed_form.hpp"
#include "underact/studies/feedforward.hpp"

namespace underact {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}
double largest(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

void append(std::vector<std::string>& a, const char* prefix, const std::vector<std::string>& b) {
  for (const auto& s : b) a.push_back(prefix + s);
}
void append(std::vector<double>& a, const Eigen::VectorXd& b) {
  a.insert(a.end(), b.data(), b.data() + b.size());
}

// The cf: columns of a reference, and their values.
void reference_columns(const ClimberReference& r, const Model& m, std::vector<std::string>& c) {
  if (!r.enabled) return;
  const auto& cn = m.coordinate_names();
  c.push_back("cf:" + cn[r.climber] + "_single");
  c.push_back("cf:" + cn[r.climber] + "_double");
  if (r.climber_y >= 0) {
    c.push_back("cf:" + cn[r.climber_y] + "_single");
    c.push_back("cf:" + cn[r.climber_y] + "_double");
  }
}
void reference_values(const ClimberReference& r, const ClimberClosedForm& c,
                      std::vector<double>& row) {
  row.push_back(c.single_x);
  row.push_back(c.double_x);
  if (r.climber_y >= 0) {
    row.push_back(c.single_y);
    row.push_back(c.double_y);
  }
}

// The statistics every run keeps: input peaks, least tension, input limits.
struct InputStatistics {
  InputStatistics(const Model& m, const std::vector<InputLimit>& limits)
      : model(m), u_max(Eigen::VectorXd::Zero(m.l())), monitor(limits) {}
  void observe(double t, const Eigen::VectorXd& u) {
    monitor.observe(t, u);
    for (int k = 0; k < model.l(); ++k) {
      u_max[k] = std::max(u_max[k], std::abs(u[k]));
      if (model.inputs()[k]->tension_only()) tension_min = std::min(tension_min, u[k]);
    }
  }
  void into(RunSummary& s) const {
    s.input_abs_max = u_max;
    s.cable_tension_min = std::isfinite(tension_min) ? tension_min : kNaN;
    s.input_limits = monitor.reports();
  }
  const Model& model;
  Eigen::VectorXd u_max;
  double tension_min = INFINITY;
  InputLimitMonitor monitor;
};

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

std::vector<SummaryFigure> summary_figures(const RunSummary& r, const Model& model) {
  std::vector<SummaryFigure> f;
  auto add = [&](const char* name, double v) { f.push_back({name, v, {}, false}); };
  auto count = [&](const char* name, long v) { f.push_back({name, double(v), {}, true}); };
  auto named = [&](const char* name, const Eigen::VectorXd& v,
                   const std::vector<std::string>& names) {
    SummaryFigure x{name, kNaN, {}, false};
    for (Eigen::Index k = 0; k < v.size(); ++k) x.by_name.emplace_back(names[size_t(k)], v[k]);
    f.push_back(std::move(x));
  };
  const std::vector<std::string> outputs = model.output_names();
  add("t_end", r.t_end);
  count("steps", r.steps);
  named("input_abs_max", r.input_abs_max, model.input_names());
  add("cable_tension_min", r.cable_tension_min);
  if (r.kind == RunKind::OpenLoop) {
    add("constraint_violation_max", r.constraint_violation_max);
    return f;
  }
  if (r.kind == RunKind::Simulate) {
    add("constraint_violation_max_after_1s", r.constraint_violation_max);
    named("output_error_abs_max", r.output_error_abs_max, outputs);
    named("output_error_abs_max_last_1s", r.output_error_abs_max_last_1s, outputs);
  }
  add("newton_iterations_median", r.newton_iterations_median);
  add("newton_iterations_max", r.newton_iterations_max);
  add("newton_matrices_per_step", r.newton_matrices_per_step);
  count("newton_round_off_floor_steps", r.round_off_floor_steps);
  add("step_time_median_us", r.step_time_median_us);
  add("step_time_worst_us", r.step_time_worst_us);
  if (r.kind == RunKind::Inverse) {
    add("newton_condition_estimate_max", r.condition_max);
    if (r.reference) {
      add("climber_vs_single_pendulum_closed_form_abs_max", r.climber_vs_single);
      add("climber_vs_double_pendulum_closed_form_abs_max", r.climber_vs_double);
      count("climber_closed_form_undefined_rows", r.closed_form_undefined_rows);
    }
  }
  return f;
}

bool climber_closed_form(const ClimberReference& r, const Task& task, double t,
                         ClimberClosedForm& c) {
  c = ClimberClosedForm{};
  const PendulumPath p = climber_path(task, r.x, r.y, r.z, r.h_cc, t);
  SinglePendulumSolution a;
  DoublePendulumSolution d;
  if (solve_single_pendulum(p, r.m_su, r.g, a) != Status::Ok ||
      solve_double_pendulum(p, r.m_su, r.m_cc, r.g, d) != Status::Ok)
    return false;
  c = {a.x_cu.c[0], d.x_cu.c[0], a.y_cu.c[0], d.y_cu.c[0]};
  return true;
}

RunSummary run_inverse(InverseDynamicsSolver& ctrl, double t0, double t_end, const RunOptions& o) {
  const Model& model = ctrl.model();
  const Task& task = ctrl.task();
  const ClimberReference& R = o.reference;
  const long steps = std::lround((t_end - t0) / ctrl.dt());
  ctrl.initialise(t0);
  if (o.rows) {
    std::vector<std::string> c{"t"};
    append(c, "qd:", model.coordinate_names());
    append(c, "vd:", model.coordinate_names());
    append(c, "u:", model.input_names());
    append(c, "lambda:", model.constraint_names());
    append(c, "p:", model.output_names());
    reference_columns(R, model, c);
    c.insert(c.end(), {"newton_iterations", "condition", "step_time_us"});
    o.rows->begin(c);
  }
  RunSummary s;
  s.kind = RunKind::Inverse;
  s.reference = R.enabled;
  InputStatistics inputs(model, o.input_limits);
  NewtonStatistics newton;
  Eigen::VectorXd p(model.output_count());
  std::vector<double> row;
  double cf_single = 0.0, cf_double = 0.0, cond_max = 0.0;
  auto emit = [&](double us) {
    const double t = ctrl.t();
    inputs.observe(t, ctrl.u());
    ClimberClosedForm c;
    if (R.enabled) {
      if (climber_closed_form(R, task, t, c)) {
        // the climber's distance from the closed form (in the ceiling plane if spatial)
        const Eigen::VectorXd& qd = ctrl.q_desired();
        const double ey_s = R.climber_y >= 0 ? qd[R.climber_y] - c.single_y : 0.0;
        const double ey_d = R.climber_y >= 0 ? qd[R.climber_y] - c.double_y : 0.0;
        cf_single = std::max(cf_single, std::hypot(qd[R.climber] - c.single_x, ey_s));
        cf_double = std::max(cf_double, std::hypot(qd[R.climber] - c.double_x, ey_d));
      } else {
        ++s.closed_form_undefined_rows;
      }
    }
    s.t_end = t;
    if (!o.rows) return;
    task.desired_outputs(t, 0, p);
    row.assign(1, t);
    append(row, ctrl.q_desired());
    append(row, ctrl.v_desired());
    append(row, ctrl.u());
    append(row, ctrl.lambda());
    append(row, p);
    if (R.enabled) reference_values(R, c, row);
    row.insert(row.end(), {double(ctrl.report().iterations), ctrl.report().condition, us});
    o.rows->row(row, ctrl.report().status);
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
  if (R.enabled && s.closed_form_undefined_rows < s.steps + 1) {
    s.climber_vs_single = cf_single;
    s.climber_vs_double = cf_double;
  }
  return s;
}

RunSummary run_simulate(InverseDynamicsSolver& ctrl, Simulator& plant, double t0,
                        const VecIn& offset, const ClosedLoopSettings& loop, const RunOptions& o) {
  const Model& model = ctrl.model();
  const Task& task = ctrl.task();
  const ClimberReference& R = o.reference;
  start_closed_loop(ctrl, plant, t0, offset);
  if (o.rows) {
    const auto& cn = model.coordinate_names();
    std::vector<std::string> c{"t"};
    for (const char* prefix : {"q:", "v:", "qd:", "vd:"}) append(c, prefix, cn);
    append(c, "u:", model.input_names());
    append(c, "lambda:", model.constraint_names());
    append(c, "phi:", model.constraint_names());
    append(c, "h:", model.output_names());
    append(c, "p:", model.output_names());
    reference_columns(R, model, c);
    c.insert(c.end(), {"newton_iterations", "step_time_us"});
    o.rows->begin(c);
  }
  RunSummary s;
  s.kind = RunKind::Simulate;
  s.reference = R.enabled;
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
    if (R.enabled) {
      ClimberClosedForm c;
      climber_closed_form(R, task, x.t, c);
      reference_values(R, c, row);
    }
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
    model.outputs(sim.q(), h);
    row.assign(1, sim.t());
    for (const Eigen::VectorXd* v : std::initializer_list<const Eigen::VectorXd*>{
             &sim.q(), &sim.v(), &u, &sim.lambda(), &phi, &h})
      append(row, *v);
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
    const Status st = sim.advance(series.u.row(i).transpose(), series.t[k + 1] - series.t[k]);
    if (st != Status::Ok) {
      s.status = st;
      if (st == Status::SlackCable) {
        const int c = sim.report().slack_input;
        s.reason = "cable '" + model.input_names()[c] + "' is given tension " +
                   std::to_string(series.u(i, c)) +
                   " N <= 0 at t = " + std::to_string(series.t[k]) + " s (" + from + " row " +
                   std::to_string(k + 1) + "): cables only pull";
      } else {
        s.reason = std::string("integration failed (") + to_string(st) + ") on [" +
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
