// underact inverse / simulate: the computed-torque controller of Section 5.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "replay_page.hpp"
#include "run_overrides.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

// A note on stderr for each input that left its bounds (which, when first, how often, the worst
// excess and when); the figures are in the summary (run_figures).
void report_input_limits(const RunSummary& run, const Model& model) {
  for (const auto& r : run.input_limits) {
    const std::string& name = model.input_names()[r.bound.input];
    if (!r.steps_over) continue;
    std::cerr << "underact: note: input '" << name << "' ";
    if (r.bound.is_symmetric())
      std::cerr << "exceeded its limit " << r.bound.upper;
    else
      std::cerr << "left its bounds " << cli::bounds_text(r.bound);
    std::cerr << " at " << r.steps_over << " instants from t = " << r.first_over_t
              << " s; its peak |" << name << "| = " << r.peak << " at t = " << r.peak_t
              << " s, the worst " << -r.least_margin << " beyond at t = " << r.least_margin_t
              << " s\n";
  }
}

// The governed path's line: the path's end reached when, the time lost, the least rate.
void report_governor(const RunSummary& run, const scenario::ControlScenario& s) {
  if (!run.governor.governed) return;
  std::cout << "governed path: "
            << (run.governor.path_time_end >= s.task_end() - 1e-9 ? "completed" : "not completed")
            << " at t = " << run.t_end << " s (path time " << run.governor.path_time_end << " s of "
            << s.task_end() << " s), time lost " << run.governor.time_lost << " s, least rate "
            << run.governor.least_rate << "\n";
}

// The bounded inverse's line: its horizon and its pre- and post-actuation.
void report_bounded(const RunSummary& run) {
  const RunSummary::Bounded& b = run.bounded;
  if (!b.used) return;
  double rate = 0.0;
  for (Eigen::Index i = 0; i < b.eigenvalues.size(); ++i)
    rate = std::max(rate, b.eigenvalues[i].real());
  std::cout << "bounded inverse (non-minimum-phase outputs, internal dynamics growing at " << rate
            << " 1/s): over t = " << b.horizon_start << " .. " << b.horizon_end
            << " s; the robot moves from t = " << b.moves_from << " s, "
            << b.outputs_from - b.moves_from
            << " s before the outputs, and settles at t = " << b.moves_until << " s, "
            << b.moves_until - b.outputs_until << " s after them\n";
}

// summary.json and the line on stdout.
void finish(const std::string& dir, const io::CsvRowSink& rows, const scenario::ControlScenario& s,
            const RunSummary& r) {
  report_input_limits(r, *s.model);
  report_governor(r, s);
  report_bounded(r);
  json j;
  cli::add_record(j, scenario::run_record(s, r));
  cli::write_json((fs::path(dir) / "summary.json").string(), j);
  std::cout << "wrote " << rows.path() << " (" << rows.rows() << " rows)\n";
}

// The exit code; a stopped run's reason on stderr.
int stopped(const RunSummary& r) {
  if (r.status == Status::Ok) return int(cli::kOk);
  // a feedforward that reached its end but whose rows its error estimate does not vouch for
  if (r.status == Status::Inaccurate)
    std::cerr << "underact: the feedforward reached its end, but " << r.reason << "\n";
  else
    std::cerr << "underact: run stopped: " << r.reason << "\n";
  return int(cli::kRunFailed);
}

// Runs a command's body; an error it raises after loading (a solver's settings, the
// initialisation, the linearisation) names a scenario field: it is placed at that field's line.
template <class Body>
int located(const std::string& scenario, Body&& body) {
  try {
    return body();
  } catch (...) {
    cli::rethrow_located(scenario);
  }
}

}  // namespace

// The scenario with the command line's overrides applied; an option found wrong is named as
// typed. The run's rows are checked against the budget here, blamed on the option when given.
scenario::ControlScenario with_run_overrides(const scenario::ControlScenario& base,
                                             const RunOverrides& over) {
  const scenario::RunOptions o =
      scenario::run_options(over.dt, over.t_end, over.discretisation, over.servo,
                            "--discretisation", "--servo-constraints");
  scenario::ControlScenario s;
  try {
    s = scenario::with_options(base, o, cli::budget());
  } catch (const Error& e) {
    for (const auto& [field, option] : {std::pair{"dt", "--dt"},
                                        {"t_end", "--t-end"},
                                        {"servo_constraints", "--servo-constraints"}})
      if (e.field() == field) throw Error(e.description(), option);
    throw;
  }
  cli::checked_steps(s.t_start, s.loop.t_end, s.dt, over.t_end ? "--t-end" : "run.t_end",
                     over.dt ? "--dt" : "controller.dt");
  if (over.dt && base.gains_source == io::GainsSource::Lqr)
    std::cout << "gains: lqr designed for dt = " << s.dt << " s (radius bound "
              << s.design.spectral_radius << ", the scenario's decay rate "
              << -std::log(s.design.spectral_radius) / s.dt << " 1/s): " << s.gains_design << "\n";
  return s;
}

int cmd_simulate(const std::string& file, const std::string& out_dir, const RunOverrides& over) {
  return located(file, [&] {
    const scenario::ControlScenario s =
        with_run_overrides(scenario::load_control_scenario(file, cli::budget()), over);
    io::make_output_directory(out_dir);
    io::CsvRowSink rows((fs::path(out_dir) / "timeseries.csv").string());
    const RunSummary r = scenario::run_simulate(s, &rows, cli::budget()).summary;
    finish(out_dir, rows, s, r);
    cli::write_replay_files(out_dir, *s.model, s.input_limits, file);  // the plots read scene.json
    // the plane: the paper's Fig. 5 layout; space: the 3-D paths and the inputs and errors
    // (scripts/spatial.sh adds the animation)
    if (s.model->dim() == 3)
      cli::run_plot_script("plot_spatial.py", {out_dir, "--no-animation"});
    else
      cli::run_plot_script("plot_fig5.py", {rows.path()});
    if (r.governor.governed)  // the rate, the time lost and the bounded inputs
      cli::run_plot_script("plot_governor.py",
                           {(fs::path(out_dir) / "summary.json").string(), rows.path()});
    return stopped(r);
  });
}

int cmd_inverse(const std::string& file, const std::string& out_dir, const RunOverrides& over) {
  return located(file, [&] {
    const scenario::ControlScenario s =
        with_run_overrides(scenario::load_control_scenario(file, cli::budget()), over);
    io::make_output_directory(out_dir);
    io::CsvRowSink rows((fs::path(out_dir) / "timeseries.csv").string());
    const scenario::ScenarioRun run = scenario::run_inverse(s, &rows, cli::budget());
    finish(out_dir, rows, s, run.summary);
    if (run.reference_undefined_rows > 0)
      std::cerr << "underact: note: the closed-form reference has no solution at "
                << run.reference_undefined_rows << " of " << rows.rows()
                << " instants (a slack cable or an impossible geometry); its columns are empty "
                   "there\n";
    cli::write_replay_files(out_dir, *s.model, s.input_limits, file);
    return stopped(run.summary);
  });
}
