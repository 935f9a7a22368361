// underact inverse / simulate / stability: the computed-torque controller of Section 5.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/closed_form.hpp"
#include "underact/closed_loop.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/stability.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// The Newton figures of summary.json, shared by simulate and inverse: iterations per step,
// Newton matrices per step (mean), steps accepted at the round-off floor, the linear solver.
void newton_summary(json& j, const io::ControlScenario& s, const std::vector<double>& iters,
                    double jacobians, long floor_steps) {
  j["newton_iterations_median"] = median(iters);
  j["newton_iterations_max"] = iters.empty() ? 0.0 : *std::max_element(iters.begin(), iters.end());
  j["newton_matrices_per_step"] = iters.empty() ? 0.0 : jacobians / double(iters.size());
  j["linear_solver"] = s.newton.linear_solver == LinearSolver::Sparse ? "sparse" : "dense";
  j["newton_round_off_floor_steps"] = floor_steps;
}

void append(std::vector<std::string>& a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
}
void append(std::vector<double>& a, const Eigen::VectorXd& b) {
  a.insert(a.end(), b.data(), b.data() + b.size());
}

// The closed-form climber positions of the single and the double pendulum along the task's
// outputs at t: x (and y for a spatial model); false where either has no solution.
struct ClimberClosedForm {
  double single_x = NAN, double_x = NAN, single_y = NAN, double_y = NAN;
};
bool closed_form_climber(const io::ControlScenario& s, double t, ClimberClosedForm& c) {
  const auto& R = s.reference;
  const PendulumPath p{s.task.outputs[R.x]->expand(t),
                       R.y >= 0 ? s.task.outputs[R.y]->expand(t) : Taylor::constant(0.0),
                       s.task.outputs[R.z]->expand(t), s.task.outputs[R.h_cc]->expand(t)};
  SinglePendulumSolution a;
  DoublePendulumSolution d;
  if (solve_single_pendulum(p, R.m_su, R.g, a) != Status::Ok ||
      solve_double_pendulum(p, R.m_su, R.m_cc, R.g, d) != Status::Ok)
    return false;
  c = {a.x_cu.c[0], d.x_cu.c[0], a.y_cu.c[0], d.y_cu.c[0]};
  return true;
}

// The CSV columns of the closed-form reference.
std::vector<std::string> closed_form_columns(const io::ControlScenario& s,
                                             const std::vector<std::string>& cn) {
  const auto& R = s.reference;
  std::vector<std::string> v{"cf:" + cn[R.climber] + "_single", "cf:" + cn[R.climber] + "_double"};
  if (R.climber_y >= 0)
    append(v, {"cf:" + cn[R.climber_y] + "_single", "cf:" + cn[R.climber_y] + "_double"});
  return v;
}

void append_closed_form(const io::ControlScenario& s, const ClimberClosedForm& c,
                        std::vector<double>& row) {
  row.push_back(c.single_x);
  row.push_back(c.double_x);
  if (s.reference.climber_y >= 0) {
    row.push_back(c.single_y);
    row.push_back(c.double_y);
  }
}

// The input limits' figures into the summary, and a note on stderr for each that was exceeded
// (which input, when first, how often, the peak and when).
void report_input_limits(const InputLimitMonitor& m, const Model& model, json& j) {
  for (const auto& r : m.reports()) {
    const std::string& name = model.input_names()[r.bound.input];
    json e;
    e["limit"] = r.bound.limit;
    e["peak"] = r.peak;
    e["peak_t"] = r.peak_t;
    e["steps_over"] = r.steps_over;
    e["first_over_t"] = r.steps_over ? json(r.first_over_t) : json(nullptr);
    j["input_limits"][name] = e;
    if (r.steps_over)
      std::cerr << "underact: note: input '" << name << "' exceeded its limit " << r.bound.limit
                << " at " << r.steps_over << " instants from t = " << r.first_over_t
                << " s; its peak |" << name << "| = " << r.peak << " at t = " << r.peak_t << " s\n";
  }
}

std::vector<std::string> prefixed(const char* prefix, const std::vector<std::string>& names) {
  std::vector<std::string> v;
  for (const auto& n : names) v.push_back(prefix + n);
  return v;
}

std::vector<std::string> output_names(const Model& m) {
  std::vector<std::string> v;
  for (const auto& o : m.outputs()) v.push_back(o.name);
  return v;
}

void write_summary(const std::string& dir, const json& j) {
  cli::write_json((fs::path(dir) / "summary.json").string(), j);
}

// Runs a command's body; an error it raises after loading (a solver's settings, the
// initialisation, the linearisation) names a scenario field: it is placed at that field's line.
template <class Body>
int located(const std::string& scenario, Body&& body) {
  try {
    return body();
  } catch (const io::OutputError&) {
    throw;
  } catch (const Error& e) {
    throw io::locate_in_file(e, scenario);
  }
}

}  // namespace

int cmd_simulate(const std::string& scenario, const std::string& out_dir) {
  return located(scenario, [&] {
    const io::ControlScenario s = io::load_control_scenario(scenario);
    const Model& model = *s.model;
    cli::checked_steps(s.t_start, s.loop.t_end, s.dt, "run.t_end", "controller.dt");
    auto ctrl = io::make_solver(s, s.task, s.gains, s.dt);
    Simulator plant(*s.plant_model, s.plant);
    start_closed_loop(*ctrl, plant, s.t_start, s.initial_offset);

    io::make_output_directory(out_dir);
    const std::string csv = (fs::path(out_dir) / "timeseries.csv").string();
    const auto& cn = model.coordinate_names();
    std::vector<std::string> header{"t"};
    append(header, prefixed("q:", cn));
    append(header, prefixed("v:", cn));
    append(header, prefixed("qd:", cn));
    append(header, prefixed("vd:", cn));
    append(header, prefixed("u:", model.input_names()));
    append(header, prefixed("lambda:", model.constraint_names()));
    append(header, prefixed("phi:", model.constraint_names()));
    append(header, prefixed("h:", output_names(model)));
    append(header, prefixed("p:", output_names(model)));
    if (s.reference.enabled) append(header, closed_form_columns(s, cn));
    append(header, {"newton_iterations", "step_time_us", "status"});
    io::CsvWriter w(csv, header);

    const int l = model.l(), no = model.output_count();
    double phi_after_1s = 0.0, tension_min = INFINITY;
    Eigen::VectorXd u_max = Eigen::VectorXd::Zero(l), e_max = Eigen::VectorXd::Zero(no),
                    e_last = Eigen::VectorXd::Zero(no);
    std::vector<double> iters, times;
    double jacobians = 0.0;
    long floor_steps = 0;  // steps accepted at the round-off floor
    const double t_last = s.loop.t_end - 1.0 - 1e-9;
    std::vector<double> row;
    InputLimitMonitor limits(s.input_limits);
    auto sink = [&](const ClosedLoopSample& x) {
      limits.observe(x.t, x.u);
      row.clear();
      row.push_back(x.t);
      append(row, x.q);
      append(row, x.v);
      append(row, x.qd);
      append(row, x.vd);
      append(row, x.u);
      append(row, x.lambda);
      append(row, x.phi);
      append(row, x.h);
      append(row, x.p);
      if (s.reference.enabled) {
        ClimberClosedForm c;
        closed_form_climber(s, x.t, c);
        append_closed_form(s, c, row);
      }
      row.push_back(x.iterations);
      row.push_back(x.step_time_us);
      w.row(row, to_string(x.status));
      if (x.t >= 1.0 - 1e-9 && x.phi.size() > 0)
        phi_after_1s = std::max(phi_after_1s, x.phi.cwiseAbs().maxCoeff());
      for (int k = 0; k < l; ++k) {
        u_max[k] = std::max(u_max[k], std::abs(x.u[k]));
        if (model.inputs()[k]->tension_only()) tension_min = std::min(tension_min, x.u[k]);
      }
      const Eigen::VectorXd e = (x.h - x.p).cwiseAbs();
      e_max = e_max.cwiseMax(e);
      if (x.t >= t_last) e_last = e_last.cwiseMax(e);
      if (x.t > s.t_start) {
        iters.push_back(x.iterations);
        times.push_back(x.step_time_us);
        jacobians += ctrl->report().jacobians;
        floor_steps += ctrl->report().round_off_floor ? 1 : 0;
      }
    };
    const ClosedLoopOutcome out = run_closed_loop(*ctrl, plant, s.task, s.dt, s.loop, sink);

    json j;
    j["status"] = out.status == Status::Ok ? std::string("ok") : out.reason;
    j["status_code"] = to_string(out.status);
    j["scenario"] = s.name;
    j["formulation"] = s.formulation;
    j["discretisation"] = s.discretisation.name();
    if (s.formulation == "full")
      j["servo_constraints"] =
          s.servo_constraints == ServoConstraints::Position ? "position" : "minimal_extension";
    j["dt"] = s.dt;
    j["t_end"] = out.t;
    j["steps"] = out.steps;
    j["constraint_violation_max_after_1s"] = phi_after_1s;
    j["cable_tension_min"] = std::isfinite(tension_min) ? json(tension_min) : json(nullptr);
    json um, em, el;
    for (int k = 0; k < l; ++k) um[model.input_names()[k]] = u_max[k];
    for (int k = 0; k < no; ++k) {
      em[model.outputs()[k].name] = e_max[k];
      el[model.outputs()[k].name] = e_last[k];
    }
    j["input_abs_max"] = um;
    j["output_error_abs_max"] = em;
    j["output_error_abs_max_last_1s"] = el;
    newton_summary(j, s, iters, jacobians, floor_steps);
    j["step_time_median_us"] = median(times);
    j["step_time_worst_us"] = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
    j["units"] = "SI: m, s, N; step times in microseconds (wall clock, this machine)";
    report_input_limits(limits, model, j);
    write_summary(out_dir, j);
    std::cout << "wrote " << csv << " (" << out.steps + 1 << " rows)\n";
    cli::run_plot_script("plot_fig5.py", {csv});
    if (out.status != Status::Ok) {
      std::cerr << "underact: run stopped: " << out.reason << "\n";
      return int(cli::kRunFailed);
    }
    return int(cli::kOk);
  });
}

int cmd_inverse(const std::string& scenario, const std::string& out_dir,
                const InverseOverrides& over) {
  return located(scenario, [&] {
    io::ControlScenario s = io::load_control_scenario(scenario);
    if (!over.discretisation.empty()) {
      s.discretisation = Discretisation::parse(over.discretisation, "--discretisation");
      s.servo_constraints = default_servo_constraints(s.discretisation);
    }
    if (!over.servo.empty()) {
      s.servo_constraints = parse_servo_constraints(over.servo, "--servo-constraints");
      if (s.formulation != "full")
        throw Error("applies to formulation: full", "--servo-constraints");
    }
    const Model& model = *s.model;
    const double dt = over.dt_given ? over.dt : s.dt;
    const double t_end = over.t_end_given ? over.t_end : s.loop.t_end;
    if (over.dt_given && !(std::isfinite(dt) && dt > 0.0))
      throw Error("must be a positive number of seconds (got " + std::to_string(dt) + ")", "--dt");
    if (over.t_end_given && !(std::isfinite(t_end) && t_end > s.t_start))
      throw Error("must be a finite time after the scenario's t_start = " +
                      std::to_string(s.t_start) + " s (got " + std::to_string(t_end) + ")",
                  "--t-end");
    const long steps =
        cli::checked_steps(s.t_start, t_end, dt, over.t_end_given ? "--t-end" : "run.t_end",
                           over.dt_given ? "--dt" : "controller.dt");
    // Feedforward only: measured = desired, so the PD terms of (33) vanish.
    Gains zero{Eigen::MatrixXd::Zero(model.n(), model.n()),
               Eigen::MatrixXd::Zero(model.n(), model.n())};
    auto ctrl = io::make_solver(s, s.task, zero, dt);
    ctrl->initialise(s.t_start);
    io::make_output_directory(out_dir);
    const std::string csv = (fs::path(out_dir) / "timeseries.csv").string();
    const auto& cn = model.coordinate_names();
    std::vector<std::string> header{"t"};
    append(header, prefixed("qd:", cn));
    append(header, prefixed("vd:", cn));
    append(header, prefixed("u:", model.input_names()));
    append(header, prefixed("lambda:", model.constraint_names()));
    append(header, prefixed("p:", output_names(model)));
    if (s.reference.enabled) append(header, closed_form_columns(s, cn));
    append(header, {"newton_iterations", "condition", "step_time_us", "status"});
    io::CsvWriter w(csv, header);
    const int l = model.l();
    Eigen::VectorXd p(model.output_count()), u_max = Eigen::VectorXd::Zero(l);
    double cf_single = 0.0, cf_double = 0.0, cond_max = 0.0, tension_min = INFINITY;
    long cf_undefined = 0;  // instants where the closed form has no solution (slack, geometry)
    std::vector<double> iters, times, row;
    double jacobians = 0.0;
    long floor_steps = 0;  // steps accepted at the round-off floor
    std::string status = "ok";
    Status code = ctrl->report().status;
    double t_reached = s.t_start;
    InputLimitMonitor limits(s.input_limits);
    auto emit = [&](double us) {
      const double t = ctrl->t();
      limits.observe(t, ctrl->u());
      s.task.desired_outputs(t, 0, p);
      row.clear();
      row.push_back(t);
      append(row, ctrl->q_desired());
      append(row, ctrl->v_desired());
      append(row, ctrl->u());
      append(row, ctrl->lambda());
      append(row, p);
      if (s.reference.enabled) {
        ClimberClosedForm c;
        if (closed_form_climber(s, t, c)) {
          // the climber's distance from the closed form (in the ceiling plane for a spatial
          // model)
          const auto& R = s.reference;
          const Eigen::VectorXd& qd = ctrl->q_desired();
          const double ey_s = R.climber_y >= 0 ? qd[R.climber_y] - c.single_y : 0.0;
          const double ey_d = R.climber_y >= 0 ? qd[R.climber_y] - c.double_y : 0.0;
          cf_single = std::max(cf_single, std::hypot(qd[R.climber] - c.single_x, ey_s));
          cf_double = std::max(cf_double, std::hypot(qd[R.climber] - c.double_x, ey_d));
        } else {
          ++cf_undefined;
        }
        append_closed_form(s, c, row);
      }
      row.push_back(ctrl->report().iterations);
      row.push_back(ctrl->report().condition);
      row.push_back(us);
      w.row(row, to_string(ctrl->report().status));
      for (int k = 0; k < l; ++k) {
        u_max[k] = std::max(u_max[k], std::abs(ctrl->u()[k]));
        if (model.inputs()[k]->tension_only()) tension_min = std::min(tension_min, ctrl->u()[k]);
      }
      t_reached = t;
    };
    emit(0.0);
    long done = 0;
    for (long k = 0; k < steps && code == Status::Ok; ++k) {
      const Eigen::VectorXd qd = ctrl->q_desired(), vd = ctrl->v_desired();
      const auto t0 = std::chrono::steady_clock::now();
      code = ctrl->step(qd, vd);
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      iters.push_back(ctrl->report().iterations);
      times.push_back(us);
      cond_max = std::max(cond_max, ctrl->report().condition);
      jacobians += ctrl->report().jacobians;
      floor_steps += ctrl->report().round_off_floor ? 1 : 0;
      emit(us);
      ++done;
    }
    if (code != Status::Ok) status = describe_failure(*ctrl, code);
    json j;
    j["status"] = status;
    j["status_code"] = to_string(code);
    j["scenario"] = s.name;
    j["formulation"] = s.formulation;
    j["discretisation"] = s.discretisation.name();
    if (s.formulation == "full")
      j["servo_constraints"] =
          s.servo_constraints == ServoConstraints::Position ? "position" : "minimal_extension";
    j["dt"] = dt;
    j["t_end"] = t_reached;
    j["steps"] = done;
    json um;
    for (int k = 0; k < l; ++k) um[model.input_names()[k]] = u_max[k];
    j["input_abs_max"] = um;
    j["cable_tension_min"] = std::isfinite(tension_min) ? json(tension_min) : json(nullptr);
    newton_summary(j, s, iters, jacobians, floor_steps);
    // SparseLU gives no estimate
    j["newton_condition_estimate_max"] =
        s.newton.linear_solver == LinearSolver::Sparse ? json(nullptr) : json(cond_max);
    j["step_time_median_us"] = median(times);
    j["step_time_worst_us"] = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
    if (s.reference.enabled) {
      // null where the closed form was defined nowhere: no figure rather than a false 0
      const bool any = cf_undefined < done + 1;
      j["climber_vs_single_pendulum_closed_form_abs_max"] = any ? json(cf_single) : json(nullptr);
      j["climber_vs_double_pendulum_closed_form_abs_max"] = any ? json(cf_double) : json(nullptr);
      j["climber_closed_form_undefined_rows"] = cf_undefined;
    }
    report_input_limits(limits, model, j);
    write_summary(out_dir, j);
    std::cout << "wrote " << csv << " (" << done + 1 << " rows)\n";
    if (cf_undefined > 0)
      std::cerr << "underact: note: the closed-form reference has no solution at " << cf_undefined
                << " of " << done + 1 << " instants (a slack cable or an impossible geometry); "
                << "its columns are empty there\n";
    if (status != "ok") {
      std::cerr << "underact: run stopped: " << status << "\n";
      return int(cli::kRunFailed);
    }
    return int(cli::kOk);
  });
}

int cmd_stability(const std::string& scenario, const std::string& out_dir) {
  return located(scenario, [&] {
    const io::ControlScenario s = io::load_control_scenario(scenario);
    const Model& model = *s.model;
    const Task rest = io::resting_task(s);
    auto ctrl = io::make_solver(s, rest, s.gains, s.dt);
    Simulator plant(*s.plant_model, s.plant);
    const StabilityResult r = analyse_stability(*ctrl, plant, s.dt, s.t_start);
    // how the dominant mode shows in the servo outputs
    std::cout << "sampled closed loop of '" << s.name << "' (dt = " << s.dt << " s, "
              << s.discretisation.name() << "), linearised about the rest at";
    for (int k = 0; k < model.output_count(); ++k)
      std::cout << " " << model.outputs()[k].name << " = " << s.stability_outputs[k];
    std::cout
        << "\n  state dimension " << r.state_dimension
        << " (plant positions and velocities on the constraint manifold, controller memory)\n";
    std::vector<int> order(r.eigenvalues.size());
    for (int i = 0; i < static_cast<int>(order.size()); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::abs(r.eigenvalues[a]) > std::abs(r.eigenvalues[b]);
    });
    std::cout << "  largest eigenvalues (modulus, growth rate ln|mu|/dt in 1/s):\n";
    for (int i = 0; i < std::min<int>(8, static_cast<int>(order.size())); ++i) {
      const auto mu = r.eigenvalues[order[i]];
      std::printf("    %+.6f %+.6fi   |mu| = %.6f   %+.3f 1/s\n", mu.real(), mu.imag(),
                  std::abs(mu), std::log(std::abs(mu)) / s.dt);
    }
    const bool stable = r.spectral_radius < 1.0;
    std::printf("  spectral radius %.6f: %s\n", r.spectral_radius,
                stable ? "asymptotically stable" : "UNSTABLE");
    std::cout << "  dominant mode (growth " << r.growth_rate << " 1/s, frequency " << r.frequency
              << " rad/s) moves most: " << describe_mode(r.dominant_mode) << "\n";
    // the dominant mode's effect on the servo outputs (real part of A_h x shape)
    json j;
    j["scenario"] = s.name;
    j["dt"] = s.dt;
    j["discretisation"] = s.discretisation.name();
    j["spectral_radius"] = r.spectral_radius;
    j["stable"] = stable;
    j["dominant_growth_rate"] = r.growth_rate;
    j["dominant_frequency"] = r.frequency;
    json mode = json::array();
    for (const auto& c : r.dominant_mode)
      mode.push_back(
          {{"coordinate", c.coordinate}, {"magnitude", c.magnitude}, {"phase_deg", c.phase_deg}});
    j["dominant_mode"] = mode;
    json ev = json::array();
    for (int i : order) ev.push_back({r.eigenvalues[i].real(), r.eigenvalues[i].imag()});
    j["eigenvalues"] = ev;
    if (!out_dir.empty()) {
      io::make_output_directory(out_dir);
      cli::write_json((fs::path(out_dir) / "stability.json").string(), j);
    }
    return int(cli::kOk);
  });
}
