// underact check / equilibrium / simulate-open: a model on its own, without a scenario.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "replay_page.hpp"
#include "run_overrides.hpp"
#include "underact/control/internal_dynamics.hpp"
#include "underact/control/runs.hpp"
#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/spline_trajectory.hpp"
#include "underact/scenario/control_scenario.hpp"

namespace fs = std::filesystem;
using underact::Error;
using underact::Model;

namespace {

using cli::join;

// The first `count` names, then how many there are in all: a large model's listing stays short.
std::string list(const std::vector<std::string>& v, size_t count = 16) {
  if (v.size() <= count) return join(v);
  return join(std::vector<std::string>(v.begin(), v.begin() + static_cast<long>(count))) +
         ", ... (" + std::to_string(v.size()) + " in all)";
}

// What the running commands build before their first step and do at it: the governed path's
// table, the designed gains, the controllers, the plant (a MuJoCo model loaded) and the
// reference, within the budget. A line for each run's first period; false when one stopped.
bool check_first_steps(const underact::scenario::ControlScenario& s) {
  if (s.controller.governor) std::printf("  governed path: its table built\n");
  if (s.gains_source == underact::io::GainsSource::Lqr)
    std::printf("  gains: lqr designed (radius bound %g): %s\n", s.design.spectral_radius,
                s.gains_design.c_str());
  const underact::scenario::FirstSteps f = underact::scenario::first_steps(s, cli::budget());
  bool ok = true;
  for (const auto& [what, r] : {std::pair{"the feedforward (inverse)", &f.inverse},
                                {"the closed loop (simulate)", &f.simulate}}) {
    if (r->status == underact::Status::Ok) {
      std::printf("  first period of %s: ok\n", what);
    } else {
      std::printf("  first period of %s: stopped: %s\n", what, r->reason.c_str());
      ok = false;
    }
  }
  return ok;
}

// The internal dynamics of the servo outputs along the task (the model's, apart from the
// period): the worst kind at 9 rests, its eigenvalues and the coordinates their modes move.
void print_internal_dynamics(const underact::scenario::ControlScenario& s) {
  using namespace underact;
  InternalDynamicsAlong a;
  try {
    a = internal_dynamics_along(*s.model, s.task, s.t_start, s.loop.t_end, 9);
  } catch (const Error& e) {
    std::printf("internal dynamics of the servo outputs: not classified (%s)\n", e.what());
    return;
  }
  const ZeroDynamics& z = a.at[size_t(a.worst)];
  std::printf(
      "internal dynamics of the servo outputs along the task (their rests at %zu instants, "
      "t = %g .. %g s): %s\n",
      a.t.size(), a.t.front(), a.t.back(), internal_dynamics_name(a.kind));
  if (z.eigenvalues.size() == 0) {
    std::printf("  %d motions left by the held outputs, none dynamic: the inverse is algebraic\n",
                z.free_motions);
    return;
  }
  std::string ev, moves;
  for (Eigen::Index i = 0; i < z.eigenvalues.size(); ++i) {
    char buf[64];
    const std::complex<double> e = z.eigenvalues[i];
    if (std::abs(e.imag()) > 1e-9 * std::abs(e))
      std::snprintf(buf, sizeof buf, "%s%.4g%+.4gi", i ? ", " : "", e.real(), e.imag());
    else
      std::snprintf(buf, sizeof buf, "%s%.4g", i ? ", " : "", e.real());
    ev += buf;
  }
  // the coordinates the modes move (a tenth of the largest entry or more)
  for (int j = 0; j < s.model->n(); ++j) {
    double most = 0.0;
    for (Eigen::Index i = 0; i < z.modes.cols(); ++i)
      most = std::max(most, std::abs(z.modes(j, i)));
    if (z.modes.cols() && most >= 0.1)
      moves += (moves.empty() ? "" : ", ") + s.model->coordinate_names()[size_t(j)];
  }
  std::printf("  eigenvalues at t = %g s: %s 1/s (largest real part %.4g 1/s)%s%s\n",
              a.t[size_t(a.worst)], ev.c_str(), z.growth_rate(),
              moves.empty() ? "" : "; they move ", moves.c_str());
  if (a.kind == InternalDynamics::NonMinimumPhase)
    std::printf(
        "  the causal inverse diverges on these outputs; %s (docs/control.md, \"The bounded "
        "inverse\")\n",
        s.bounded ? "the runs use the bounded inverse"
                  : "controller.inverse: bounded (or auto) gives the bounded inverse");
}

// The verdict of the feedforward's error estimate over the whole run `r` (what `inverse`
// finds: each input against its own size): a line, and whether every row is vouched for.
bool report_error_estimate(const underact::scenario::ControlScenario& s,
                           const underact::RunSummary& r) {
  using namespace underact;
  if (!s.error_estimate.enabled) return true;
  const ErrorEstimateReport& e = r.error_estimate;
  if (r.status == Status::Ok) {
    const char* worst =
        e.worst_input >= 0 ? s.model->input_names()[size_t(e.worst_input)].c_str() : "-";
    std::printf(
        "  error estimate: every row vouched for (the largest estimate %.3g of %s's size, at t "
        "= %g s; tolerance %g)\n",
        e.worst_ratio, worst, e.worst_t, e.tolerance);
    return true;
  }
  std::printf("  error estimate: NOT VOUCHED FOR: %s\n", r.reason.c_str());
  return false;
}

// The feedforward over the whole run with its error estimate, as `inverse` runs it.
underact::RunSummary whole_feedforward(const underact::scenario::ControlScenario& s) {
  return underact::scenario::run_inverse(s, nullptr, cli::budget()).summary;
}

// The bounded inverse the runs use (one run of it, its estimate's beside): its horizon, when
// the robot moves before and after the outputs do, its inputs' peaks and its error estimate.
int check_bounded_inverse(const underact::scenario::ControlScenario& s) {
  const underact::RunSummary r = whole_feedforward(s);
  const underact::RunSummary::Bounded& b = r.bounded;
  std::printf(
      "bounded inverse (dt = %g s, central differences over t = %g .. %g s, %d Newton "
      "iterations):\n",
      s.dt, b.horizon_start, b.horizon_end, static_cast<int>(r.newton_iterations_max));
  std::printf("  the robot moves from t = %g s, %g s before the outputs (from t = %g s)\n",
              b.moves_from, b.outputs_from - b.moves_from, b.outputs_from);
  std::printf("  and settles at t = %g s, %g s after them (until t = %g s)\n", b.moves_until,
              b.moves_until - b.outputs_until, b.outputs_until);
  std::printf("  its inputs' peaks:");
  for (int i = 0; i < s.model->l(); ++i)
    std::printf(" |%s| %.4g", s.model->input_names()[size_t(i)].c_str(), r.input_abs_max[i]);
  std::printf("\n");
  return report_error_estimate(s, r) ? 0 : int(cli::kRunFailed);
}

// The task's splines: through how many waypoints, or fitted to which samples and how well.
void print_task_fits(const underact::scenario::ControlScenario& s) {
  const std::vector<std::string> names = s.model->output_names();
  for (size_t i = 0; i < s.task.outputs.size() && i < names.size(); ++i) {
    const auto* p = dynamic_cast<const underact::SplineTrajectory*>(s.task.outputs[i].get());
    if (!p) continue;
    const underact::SplineFit& f = p->fit();
    std::printf("task output '%s': a spline of degree %d (C%d) on %d knot intervals",
                names[i].c_str(), f.continuity + 1, f.continuity, f.segments);
    if (f.source.empty())
      std::printf(" through %d waypoints (largest residual %.3g)\n", f.samples, f.max_residual);
    else
      std::printf(
          " fitted to %d samples of %s: the largest residual %.3g at t = %g s, rms %.3g "
          "(the output's units)\n",
          f.samples, f.source.c_str(), f.max_residual, f.max_residual_t, f.rms_residual);
  }
}

// A control scenario: what its runs do before their first step, then its servo problem: the
// feedforward's own recursion along the task, every 50 ms (at least every step), from its start.
int check_servo_problem(const std::string& path, const RunOverrides& over) {
  const underact::scenario::ControlScenario s =
      with_run_overrides(underact::scenario::load_control_scenario(path, cli::budget()), over);
  std::printf("scenario '%s': its runs' first period (dt = %g s):\n", s.name.c_str(), s.dt);
  if (!check_first_steps(s)) {
    std::cerr << "underact: a run of '" << path << "' stops at its first period\n";
    return cli::kRunFailed;
  }
  print_task_fits(s);
  print_internal_dynamics(s);
  if (s.bounded) return check_bounded_inverse(s);
  const int every = std::max(1, static_cast<int>(std::lround(0.05 / s.dt)));
  const bool tty = isatty(2);
  const double span = s.loop.t_end - s.t_start;
  const underact::FeedforwardRecursion r =
      underact::scenario::feedforward_recursion(s, every, cli::budget(), [&](double t) {
        if (tty)
          std::fprintf(stderr, "\r  the feedforward: t = %.3f s (%d %%)", t,
                       static_cast<int>(100.0 * (t - s.t_start) / span));
      });
  if (tty) std::fprintf(stderr, "\n");
  std::printf(
      "servo problem of the task (dt = %g s, %s), the feedforward's own recursion every %d "
      "steps:\n",
      s.dt, s.controller.discretisation.name(), every);
  const underact::RecursionPoint* worst = r.worst();
  if (worst) {
    std::printf("  at the start (t = %.4f s): radius %.6f\n", r.points.front().t,
                r.points.front().radius);
    std::printf("  largest: radius %.6f at t = %.4f s, its mode moves most: %s\n", worst->radius,
                worst->t, worst->mode.c_str());
    std::printf(
        "  along the task an error of the feedforward grows by at most x%.4g (the product "
        "of the radii above 1)\n",
        r.amplification());
  }
  // what the method differences, and how well the split holds along the task
  double cond_start = NAN, cond_worst = NAN, cond_t = NAN;
  for (const underact::RecursionPoint& p : r.points) {
    if (std::isnan(p.split_condition)) continue;
    if (std::isnan(cond_start)) cond_start = p.split_condition;
    if (!(p.split_condition <= cond_worst)) {
      cond_worst = p.split_condition;
      cond_t = p.t;
    }
  }
  const underact::ServoConstraints servo = s.controller.servo();
  if (s.controller.formulation == underact::Formulation::Partitioned) {
    std::printf("  differenced: the coordinates the task does not control (task.controlled)\n");
  } else if (servo == underact::ServoConstraints::Projected) {
    std::printf(
        "  differenced: no coordinates chosen (projected: the directions the kinetic energy makes "
        "normal to the constraints)\n");
    if (!std::isnan(cond_start))
      std::printf(
          "  the constraints' rows [Phi_q; A_h]: condition %.3g at the start, largest "
          "%.3g at t = %.4f s\n",
          cond_start, cond_worst, cond_t);
  } else if (!r.prescribed.empty()) {
    std::printf(
        "  differenced: all but the prescribed %s (%s; controller.prescribed sets them)\n",
        join(r.prescribed).c_str(),
        s.controller.prescribed.empty() ? "chosen at the initial positions" : "the scenario's");
    if (!std::isnan(cond_start)) {
      std::printf("  their block of %s: condition %.3g at the start, largest %.3g at t = %.4f s\n",
                  servo == underact::ServoConstraints::FullExtension ? "[Phi_q; A_h]" : "A_h",
                  cond_start, cond_worst, cond_t);
      if (cond_worst > 1e4 * std::max(1.0, cond_start))
        std::printf(
            "  the choice degrades along the task (its condition grew %.3g-fold): choose other "
            "coordinates (controller.prescribed) or servo_constraints: projected, which chooses "
            "none\n",
            cond_worst / cond_start);
    }
  }
  if (r.status != underact::Status::Ok)
    std::printf("  the feedforward stopped: %s\n", r.reason.c_str());
  // Tenfold: an error that grows less along the whole task stays at the size the error
  // estimate measures; one that grows more (unbounded where the radius stays above 1) is not,
  // unless the whole run shows that it did not: the product of frozen radii bounds the growth of
  // a time-varying recursion from above only, and `inverse` judges the run by its error
  // estimate, so `check` gives that verdict (its line below) when the estimate vouches for every
  // row.
  const bool bound_exceeded = worst && !(r.amplification() <= 10.0);
  std::optional<underact::RunSummary> whole;
  if (bound_exceeded && s.error_estimate.enabled && r.status == underact::Status::Ok) {
    whole = whole_feedforward(s);
    if (whole->status == underact::Status::Ok)
      std::printf(
          "  the bound exceeds tenfold (a radius above 1 at %.4g s: %.4g a step), but the run's "
          "own error estimate vouches for every row: along this task the errors stay below the "
          "tolerance (measured, not bounded)\n",
          worst->t, worst->radius);
  }
  if (bound_exceeded && !(whole && whole->status == underact::Status::Ok)) {
    std::printf(
        "  UNSTABLE: the feedforward amplifies its own errors, by %.4g a step (%.3g 1/s) at the "
        "worst: the servo problem is singular or ill-conditioned at this period, and its inputs "
        "are not the exact ones (docs/control.md, \"Servo outputs the method can serve\")\n",
        worst->radius, std::log(worst->radius) / s.dt);
    if (!r.prescribed.empty())
      std::printf(
          "  the coordinates the method differences are a choice (above), and the recursion's "
          "stability depends on it: servo_constraints: projected chooses none\n");
    std::cerr << "underact: the servo outputs of '" << path << "' are not served at dt = " << s.dt
              << " s: the feedforward's own recursion is unstable at t = " << worst->t << " s\n";
    return cli::kRunFailed;
  }
  if (r.status != underact::Status::Ok) {
    std::cerr << "underact: the servo problem of '" << path
              << "' could not be followed to its end\n";
    return cli::kRunFailed;
  }
  if (bound_exceeded)
    std::printf("  served: the feedforward's errors stay within its error estimate's tolerance\n");
  else if (r.amplification() > 1.0)
    std::printf("  served: the feedforward's errors grow by less than tenfold along the task\n");
  else
    std::printf("  stable: the feedforward carries its errors forward without growth\n");
  // what `inverse` says at the same options: its error estimate's verdict over the whole run
  if (s.error_estimate.enabled &&
      !report_error_estimate(s, whole ? *whole : whole_feedforward(s))) {
    std::cerr << "underact: the feedforward of '" << path << "' at dt = " << s.dt
              << " s is not vouched for by its error estimate (as `inverse` finds it)\n";
    return cli::kRunFailed;
  }
  return 0;
}

}  // namespace

int cmd_check(const std::string& path, const RunOverrides& over) {
  const Model model = underact::io::load_model_file(path);
  const bool scenario = underact::io::is_control_scenario(path);
  if (!scenario) {
    // the overrides act on a scenario's servo problem: on a model alone they would be dropped
    for (const auto& [given, option] : {std::pair{over.dt.has_value(), "--dt"},
                                        {over.t_end.has_value(), "--t-end"},
                                        {over.discretisation.has_value(), "--discretisation"},
                                        {over.servo.has_value(), "--servo-constraints"}})
      if (given)
        throw Error("'" + path + "' has no task: (a model, not a control scenario): check uses " +
                        option + " on a scenario's servo problem only",
                    option);
  }
  std::cout << "model '" << model.name() << "' (" << path << "): valid\n"
            << "  dimension           " << model.dim()
            << (model.dim() == 2 ? " (x, z)" : " (x, y, z)") << "\n"
            << "  n (coordinates)     " << model.n() << ": " << list(model.coordinate_names())
            << "\n"
            << "  m (constraints)     " << model.m() << ": " << list(model.constraint_names())
            << "\n"
            << "  l (inputs)          " << model.l() << ": " << list(model.input_names()) << "\n"
            << "  degrees of freedom  " << model.dof() << " (n - m)\n"
            << "  under-actuation     " << model.underactuation() << " (n - m - l)\n";
  std::cout << "  servo outputs       " << model.output_count();
  for (int k = 0; k < std::min(model.output_count(), 16); ++k)
    std::cout << "\n    " << model.outputs()[k].name << " = "
              << underact::excerpt(model.outputs()[k].expression);
  if (model.output_count() > 16) std::cout << "\n    ...";
  std::vector<std::string> bodies;
  for (const auto& b : model.bodies()) {
    std::ostringstream t;
    t << b.name << " (" << underact::name_of(b.kind) << ", " << b.mass
      << (b.rotary_inertia() ? " kg m^2)" : " kg)");
    bodies.push_back(t.str());
  }
  std::cout << "\n  bodies              " << list(bodies, 8) << "\n";
  if (model.has_passive_forces())
    std::cout << "  force elements      " << model.forces().size() << ": "
              << list(model.force_names()) << "\n";
  if (model.output_count() != model.l())
    std::cout << "  note: " << model.output_count() << " servo outputs for " << model.l()
              << " inputs; computed-torque control needs as many outputs as inputs\n";
  if (!scenario) return 0;
  try {  // an error of the scenario's sections is placed at its field's line
    return check_servo_problem(path, over);
  } catch (...) {
    cli::rethrow_located(path);
  }
}

int cmd_equilibrium(const std::string& path, const std::string& out_csv, double t_end, double dt) {
  const Model model = underact::io::load_model_file(path);
  const underact::RestAnalysis rest = underact::analyse_initial_rest(model);
  const auto& eq = rest.equilibrium;
  if (!eq.holds) {
    // no input holds the configuration: the least-squares fit is not an equilibrium
    std::cerr << "underact: no static equilibrium at the initial configuration of '" << model.name()
              << "': ";
    if (eq.slack_input >= 0)
      std::cerr << "cable '" << model.input_names()[eq.slack_input] << "' would have to push ("
                << "tension " << eq.u[eq.slack_input] << " N); cables only pull\n";
    else
      std::cerr << "the inputs leave a residual force of " << eq.residual
                << " N (|Q_g + H u - Phi_q^T lambda| at its least): no input holds it at rest\n";
    return cli::kRunFailed;
  }
  std::cout << "static equilibrium at the initial configuration of '" << model.name() << "'\n";
  for (int k = 0; k < model.l(); ++k)
    std::cout << "  u:" << model.input_names()[k] << " = " << eq.u[k] << "\n";
  for (int k = 0; k < model.m(); ++k)
    std::cout << "  lambda:" << model.constraint_names()[k] << " = " << eq.lambda[k] << "\n";
  std::cout << "  residual |Q_g + H u - Phi_q^T lambda| = " << eq.residual << " N\n";
  if (eq.rank < model.l() + model.m())
    std::cout << "  note: the equilibrium inputs are not unique (rank " << eq.rank
              << " < l + m = " << model.l() + model.m()
              << "); the minimum-norm solution is shown\n";
  const auto& lin = rest.linearisation;
  std::cout << "open-loop eigenvalues with these inputs held constant (1/s):\n";
  for (int i = 0; i < lin.eigenvalues.size(); ++i)
    std::cout << "  " << lin.eigenvalues[i].real()
              << (lin.eigenvalues[i].imag() < 0 ? " - " : " + ")
              << std::abs(lin.eigenvalues[i].imag()) << "i\n";
  if (const int zeros = lin.round_off_zeros(); zeros > 0)
    std::cout << "  " << zeros << " of them zero within round-off (a repeated zero eigenvalue "
              << "split by round-off: a free motion, which drifts but does not grow "
                 "exponentially)\n";
  std::cout << "  largest real part " << lin.growth_rate()
            << (lin.growth_rate() > 1e-6 ? " (unstable)" : "")
            << (lin.round_off_zeros() > 0 ? " apart from those" : "") << "\n";
  if (!out_csv.empty()) {
    const long steps = cli::checked_steps(0.0, t_end, dt, "--t-end", "--dt");
    cli::budget().check_values(static_cast<double>(steps + 1), 1.0 + model.l(), "the input table",
                               "--t-end");
    std::vector<std::string> header{"t"};
    for (const auto& s : model.input_names()) header.push_back(s);
    if (const auto dir = fs::path(out_csv).parent_path(); !dir.empty())
      underact::io::make_output_directory(dir.string());
    underact::io::CsvWriter w(out_csv, header);
    for (long k = 0; k <= steps; ++k) {
      std::vector<double> row{k * dt};
      for (int i = 0; i < model.l(); ++i) row.push_back(eq.u[i]);
      w.row(row);
    }
    std::cout << "wrote " << out_csv << " (" << steps + 1 << " rows, dt = " << dt << " s)\n";
  }
  return 0;
}

int cmd_simulate_open(const OpenLoopOptions& o) {
  const Model model = underact::io::load_model_file(o.model);
  const auto series = underact::io::read_input_csv(o.inputs, model);
  underact::SimulatorSettings s;
  s.integrator = underact::parse_name<underact::Integrator>(o.integrator, "--integrator");
  s.substeps = o.substeps;
  s.rtol = o.rtol;
  s.atol = o.atol;
  s.alpha = o.alpha;
  s.beta = o.beta;
  try {  // the settings' fields are the options
    s.validate();
  } catch (const Error& e) {
    throw Error(e.description(), "--" + e.field());
  }
  // one row per input row, each a sampling period of the plant
  cli::budget().check(static_cast<double>(series.t.size()), s.work_per_period(),
                      "the open-loop run", "--inputs");
  underact::Simulator sim(model, s);

  Eigen::VectorXd q0 = model.initial_positions(), v0 = model.initial_velocities();
  for (const auto& p : o.perturb) {
    const auto eq = p.find('=');
    const std::string name = p.substr(0, eq);
    const int i = model.coordinate_index(name);
    if (eq == std::string::npos || i < 0)
      throw Error("expected COORDINATE=DELTA with a coordinate of the model (" +
                      join(model.coordinate_names()) + "), got '" + underact::excerpt(p) + "'",
                  "--perturb");
    const double d = cli::parse_number(p.substr(eq + 1), "--perturb " + name);
    if (std::abs(d) > underact::limits::kMaxPosition)
      throw Error("a displacement beyond 1e6 m", "--perturb " + name);
    q0[i] += d;
  }
  sim.reset(q0, v0, series.t.front(), true);

  underact::io::make_output_directory(o.out_dir);
  underact::io::CsvRowSink rows((fs::path(o.out_dir) / "timeseries.csv").string());
  underact::BudgetedRows sized(rows, cli::budget(), static_cast<double>(series.t.size()),
                               "the open-loop table", "--inputs");
  const underact::RunSummary r = underact::run_open_loop(sim, series, {{}, {}, &sized});
  const bool ok = r.status == underact::Status::Ok;
  nlohmann::json j;
  cli::add_record(j, underact::open_loop_record(r, model, s));
  cli::write_json((fs::path(o.out_dir) / "summary.json").string(), j);
  std::cout << "wrote " << rows.path() << " (" << rows.rows() << " rows)\n"
            << "  t_end = " << r.t_end << " s, max |phi| = " << r.constraint_violation_max << "\n";
  cli::write_replay_files(o.out_dir, model, {}, o.model);
  if (!ok) {
    std::cerr << "underact: run stopped: " << r.reason << "\n";
    return 1;
  }
  return 0;
}
