// underact inverse / simulate / stability: the computed-torque controller of Section 5.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/control/runs.hpp"
#include "underact/control/stability.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

// The summary.json of a run: what the scenario was, and the run's figures (runs.hpp).
json run_json(const io::ControlScenario& s, const RunSummary& r, double dt) {
  json j;
  j["status"] = r.status == Status::Ok ? std::string("ok") : r.reason;
  j["status_code"] = name_of(r.status);
  j["scenario"] = s.name;
  j["formulation"] = name_of(s.controller.formulation);
  j["discretisation"] = s.controller.discretisation.name();
  if (s.controller.formulation == Formulation::Full)
    j["servo_constraints"] = name_of(s.controller.servo());
  j["dt"] = dt;
  j["linear_solver"] = name_of(s.controller.newton.linear_solver);
  cli::add_record(j, run_figures(r, *s.model));
  return j;
}

// A note on stderr for each input that exceeded its limit (which, when first, how often, the peak
// and when); the figures are in the summary (run_figures).
void report_input_limits(const RunSummary& run, const Model& model) {
  for (const auto& r : run.input_limits) {
    const std::string& name = model.input_names()[r.bound.input];
    if (r.steps_over)
      std::cerr << "underact: note: input '" << name << "' exceeded its limit " << r.bound.limit
                << " at " << r.steps_over << " instants from t = " << r.first_over_t
                << " s; its peak |" << name << "| = " << r.peak << " at t = " << r.peak_t << " s\n";
  }
}

// summary.json and the line on stdout.
void finish(const std::string& dir, const io::CsvRowSink& rows, const RunSummary& r, json& j,
            const Model& model) {
  report_input_limits(r, model);
  cli::write_json((fs::path(dir) / "summary.json").string(), j);
  std::cout << "wrote " << rows.path() << " (" << rows.rows() << " rows)\n";
}

// The exit code; a stopped run's reason on stderr.
int stopped(const RunSummary& r) {
  if (r.status == Status::Ok) return int(cli::kOk);
  std::cerr << "underact: run stopped: " << r.reason << "\n";
  return int(cli::kRunFailed);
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
    io::make_output_directory(out_dir);
    io::CsvRowSink rows((fs::path(out_dir) / "timeseries.csv").string());
    std::optional<ClimberClosedForms> ref;
    if (s.reference.enabled) ref.emplace(s.reference, s.task, model);
    const RunSummary r = run_simulate(*ctrl, plant, s.t_start, s.initial_offset, s.loop,
                                      {ref ? &*ref : nullptr, s.input_limits, &rows});
    json j = run_json(s, r, s.dt);
    j["units"] = "SI: m, s, N; step times in microseconds (wall clock, this machine)";
    finish(out_dir, rows, r, j, model);
    cli::run_plot_script("plot_fig5.py", {rows.path()});
    return stopped(r);
  });
}

int cmd_inverse(const std::string& scenario, const std::string& out_dir,
                const InverseOverrides& over) {
  return located(scenario, [&] {
    io::ControlScenario s = io::load_control_scenario(scenario);
    if (!over.discretisation.empty()) {
      s.controller.discretisation =
          Discretisation::of(parse_name<DiscretisationKind>(over.discretisation, "--discretisation"));
      s.controller.servo_constraints.reset();  // the new discretisation's default
    }
    if (!over.servo.empty()) {
      s.controller.servo_constraints = parse_name<ServoConstraints>(over.servo, "--servo-constraints");
      if (s.controller.formulation != Formulation::Full)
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
    cli::checked_steps(s.t_start, t_end, dt, over.t_end_given ? "--t-end" : "run.t_end",
                       over.dt_given ? "--dt" : "controller.dt");
    // Feedforward only: measured = desired, so the PD terms of (33) vanish.
    auto ctrl = io::make_solver(s, s.task, zero_gains(model), dt);
    io::make_output_directory(out_dir);
    io::CsvRowSink rows((fs::path(out_dir) / "timeseries.csv").string());
    std::optional<ClimberClosedForms> ref;
    if (s.reference.enabled) ref.emplace(s.reference, s.task, model);
    const RunSummary r =
        run_inverse(*ctrl, s.t_start, t_end, {ref ? &*ref : nullptr, s.input_limits, &rows});
    json j = run_json(s, r, dt);
    finish(out_dir, rows, r, j, model);
    if (ref && ref->undefined_rows() > 0)
      std::cerr << "underact: note: the closed-form reference has no solution at "
                << ref->undefined_rows() << " of " << rows.rows()
                << " instants (a slack cable or an impossible geometry); its columns are empty "
                   "there\n";
    return stopped(r);
  });
}

int cmd_stability(const std::string& scenario, const std::string& out_dir) {
  return located(scenario, [&] {
    const io::ControlScenario s = io::load_control_scenario(scenario);
    const Model& model = *s.model;
    const StabilityResult r = io::scenario_stability(s);
    // how the dominant mode shows in the servo outputs
    std::cout << "sampled closed loop of '" << s.name << "' (dt = " << s.dt << " s, "
              << s.controller.discretisation.name() << "), linearised about the rest at";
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
    j["discretisation"] = s.controller.discretisation.name();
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
