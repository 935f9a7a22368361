// underact command-line tool: parse, load, call the library, write. All printing and exit
// codes live here; the library itself never prints and never exits.
//
// Exit codes (cli_support.hpp, docs/reliability.md): 0 success, 1 the run failed (slack cable,
// integrator failure, ...; partial results are written), 2 bad input (model, scenario, CSV
// file or command line), 3 results could not be written, 4 an unexpected failure.

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/control/discretisation.hpp"
#include "underact/core/error.hpp"
#include "underact/core/resource_limits.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/io/text_file.hpp"

using underact::Error;

namespace {

// A number option's check: the whole text a finite number in [lo, hi] (CLI11's Range lets NaN
// through).
CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        try {
          const double v = cli::parse_number(text, "");
          if (v >= lo && v <= hi) return "";
        } catch (const Error&) {
        }
        std::ostringstream o;
        o << "must be a finite number in [" << lo << ", " << hi << "] (got '"
          << underact::excerpt(text) << "')";
        return o.str();
      },
      "NUMBER");
}

// A text option's check: not empty (an empty value is a mistake, not "the scenario's").
const CLI::Validator kNotEmpty(
    [](std::string& text) -> std::string {
      return text.empty() ? "must not be empty (leave the option out for the scenario's)" : "";
    },
    "TEXT");

// The message of an error with every word longer than 1024 characters cut short: a 100 000-
// character value or file name is not echoed whole, while a file's path (however deep the
// directory) and the values the checks quoted already (cut to kMaxEcho) are kept.
std::string shortened(const std::string& what) {
  std::string out, word;
  auto flush = [&] {
    out += word.size() > 1024 ? underact::excerpt(word) : word;
    word.clear();
  };
  for (char c : what) {
    if (c == ' ' || c == '\n') {
      flush();
      out += c;
    } else {
      word += c;
    }
  }
  flush();
  return out;
}

// The value of an option that was given, unset otherwise.
template <class T>
std::optional<T> given(const CLI::Option* o, const T& v) {
  return o->count() > 0 ? std::optional<T>(v) : std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "underact: inverse dynamics and computed-torque control of under-actuated multibody "
      "systems in natural coordinates"};
  app.require_subcommand(1);
  app.fallthrough();  // the budget's options may follow the subcommand
  double max_rows = double(cli::budget().rows), max_work = cli::budget().work,
         max_values = cli::budget().values;
  app.add_option("--max-rows", max_rows, "the most rows a command may write to one table")
      ->capture_default_str()
      ->check(finite_in(1, 1e12));
  app.add_option("--max-work", max_work,
                 "the most work a command may do, in work units (one evaluation of the model's "
                 "dynamics or one controller step, about a microsecond)")
      ->capture_default_str()
      ->check(finite_in(1, 1e15));
  app.add_option("--max-values", max_values,
                 "the most values (rows x columns) a command may write to one table")
      ->capture_default_str()
      ->check(finite_in(1, 1e13));

  std::string model_path;
  auto* check = app.add_subcommand("check",
                                   "Validate a model file and print n, m, l, the "
                                   "degrees of freedom and the degree of under-actuation; on a "
                                   "control scenario, also whether its servo problem is served "
                                   "(the feedforward's own recursion along the task)");
  check->add_option("MODEL", model_path, "model file (YAML)")->required();

  std::string eq_csv;
  double eq_t_end = 2.0, eq_dt = 0.01;
  auto* equil = app.add_subcommand(
      "equilibrium",
      "Inputs that hold the initial configuration at rest, and the open-loop eigenvalues with "
      "them held constant; optionally write them as an input CSV for simulate-open");
  equil->add_option("MODEL", model_path, "model file (YAML)")->required();
  equil->add_option("-o,--output", eq_csv, "write a constant input CSV here");
  equil->add_option("--t-end", eq_t_end, "duration of the CSV, s")->capture_default_str();
  equil->add_option("--dt", eq_dt, "sampling period of the CSV, s")->capture_default_str();

  OpenLoopOptions ol;
  auto* sim = app.add_subcommand(
      "simulate-open",
      "Forward simulation under a given input time series (zero-order hold); writes "
      "timeseries.csv (t, q, q', u, lambda, phi, h) and summary.json");
  sim->add_option("MODEL", ol.model, "model file (YAML)")->required();
  sim->add_option("--inputs", ol.inputs, "input CSV: header t,<input names>")->required();
  sim->add_option("-o,--output", ol.out_dir, "output directory")->capture_default_str();
  sim->add_option("--integrator", ol.integrator, "rk4 (fixed step) or dopri45 (adaptive)")
      ->capture_default_str();
  sim->add_option("--substeps", ol.substeps, "RK4 steps per sampling period")
      ->capture_default_str();
  sim->add_option("--rtol", ol.rtol, "dopri45 relative tolerance")->capture_default_str();
  sim->add_option("--atol", ol.atol, "dopri45 absolute tolerance")->capture_default_str();
  sim->add_option("--alpha", ol.alpha, "Baumgarte alpha of (51), 1/s")->capture_default_str();
  sim->add_option("--beta", ol.beta, "Baumgarte beta of (51), 1/s")->capture_default_str();
  sim->add_option("--perturb", ol.perturb,
                  "COORD=DELTA added to the initial position before projection (repeatable)");

  std::string view_dir, view_model;
  auto* view = app.add_subcommand(
      "view",
      "Write view.html, the 3-D replay page, for a run folder (of simulate, inverse or "
      "simulate-open; those write it themselves); open it in a browser, offline");
  view->add_option("RUN_DIR", view_dir, "the run's output directory")->required();
  view->add_option("--model", view_model,
                   "the run's model or scenario file (only for a folder without scene.json)");

  std::string cf_scenario, cf_out = "out/closed_form";
  auto* cf = app.add_subcommand(
      "closed-form",
      "Closed-form inverse dynamics of the single and double pendulum models along a "
      "scenario's path (CSV, summary.json, plots); with open_loop, runs of a "
      "position-controlled double-pendulum plant fed by them");
  cf->add_option("SCENARIO", cf_scenario, "scenario file (YAML) with a closed_form section")
      ->required();
  cf->add_option("-o,--output", cf_out, "output directory")->capture_default_str();

  std::string sc, sc_out = "out/run";
  auto* simc = app.add_subcommand(
      "simulate",
      "Closed loop: the computed-torque controller (backward Euler inverse dynamics with PD) "
      "and the plant side by side; timeseries.csv, summary.json and the Fig. 5 plots");
  simc->add_option("SCENARIO", sc, "scenario file (YAML)")->required();
  simc->add_option("-o,--output", sc_out, "output directory")->capture_default_str();
  auto* inv = app.add_subcommand(
      "inverse",
      "Feedforward inverse dynamics only (measured = desired): desired q, q', u, "
      "lambda over the task; timeseries.csv and summary.json");
  inv->add_option("SCENARIO", sc, "scenario file (YAML)")->required();
  inv->add_option("-o,--output", sc_out, "output directory")->capture_default_str();
  // the overrides of the controller and the run, the same on both commands
  double o_dt = 0.0, o_t_end = 0.0;
  std::string o_disc, o_servo;
  std::vector<CLI::Option*> o_dts, o_t_ends, o_discs, o_servos;
  std::string st_out;
  auto* stab = app.add_subcommand(
      "stability",
      "Eigenvalues of the sampled closed loop linearised about a resting reference, the "
      "spectral radius and the dominant mode; or, with --along-path, along the task");
  std::string fe_out = "out/feasibility";
  double fe_speed = 1.0;
  auto* feas = app.add_subcommand(
      "feasibility",
      "The task's feedforward against the inputs' bounds (limits:): where, when and by how much "
      "each is left, and the fastest uniform time scaling of the task that keeps every input "
      "inside them; feasibility.json, the feedforwards' rows and a plot");
  feas->add_option("SCENARIO", sc, "scenario file (YAML)")->required();
  feas->add_option("-o,--output", fe_out, "output directory")->capture_default_str();
  feas->add_option("--speed", fe_speed,
                   "check the task played this many times as fast (default 1: as written)")
      ->check(finite_in(1e-6, 1e6));
  for (CLI::App* c : {simc, inv, stab, check, feas}) {
    o_dts.push_back(c->add_option("--dt", o_dt, "override the controller's sampling period, s")
                        ->check(finite_in(1e-9, 1e6)));
    o_t_ends.push_back(c->add_option("--t-end", o_t_end, "override the end time, s")
                           ->check(finite_in(-1e12, 1e12)));
    o_discs.push_back(c->add_option("--discretisation", o_disc,
                                    "override controller.discretisation: " +
                                        underact::name_choices<underact::DiscretisationKind>())
                          ->check(kNotEmpty));
    o_servos.push_back(c->add_option("--servo-constraints", o_servo,
                                     "override controller.servo_constraints (full formulation): " +
                                         underact::name_choices<underact::ServoConstraints>())
                           ->check(kNotEmpty));
  }
  stab->add_option("SCENARIO", sc, "scenario file (YAML)")->required();
  stab->add_option("-o,--output", st_out,
                   "also write stability.json here (along the path: stability_path.json, "
                   "stability_path.csv and its plot)");
  StabilityOptions st_opts;
  auto* along =
      stab->add_flag("--along-path", st_opts.along_path,
                     "linearise the loop at instants along the task (its motion, the scenario's "
                     "gains), not about a rest: the frozen spectral radius at each instant");
  stab->add_option("--every", st_opts.every,
                   "with --along-path: analyse every N-th sampling instant (default 1)")
      ->check(CLI::Range(1, 1000000))
      ->needs(along);  // about a rest there are no instants to skip: refused, not dropped

  std::string dg_out;
  auto* dgain = app.add_subcommand(
      "design-gains",
      "PD gains from the model, K_P = H0 A, K_D = H0 B, under a bound on the spectral radius "
      "at rest: the LQR of the sampled plant (method lqr, the default) or the minimisation of an "
      "LQ cost of closed-loop runs with and without noise (method runs); the scenario's design: "
      "section. Prints their figures beside the scenario's gains' and writes a gains file");
  dgain->add_option("SCENARIO", sc, "scenario file (YAML)")->required();
  dgain->add_option("-o,--output", dg_out,
                    "write the gains here (YAML; else to stdout) and their figures beside it "
                    "(.json)");
  DesignOverrides dover;
  std::string d_method, d_start;
  double d_input_weight = 0.0, d_noise_weight = 0.0, d_radius = 0.0;
  int d_iterations = 0;
  auto* d_method_opt = dgain->add_option("--method", d_method, "override design.method")
                           ->check(CLI::IsMember(underact::names_of<underact::GainMethod>()));
  auto* d_input_opt =
      dgain
          ->add_option("--input-weight", d_input_weight,
                       "override design.input_weights: W_u for every input, 1/N^2")
          ->check(finite_in(underact::limits::kMinInputWeight, underact::limits::kMaxInputWeight));
  auto* d_noise_opt =
      dgain->add_option("--noise-weight", d_noise_weight, "override design.noise.weight")
          ->check(finite_in(0.0, underact::limits::kMaxNoiseWeight));
  auto* d_radius_opt =
      dgain->add_option("--spectral-radius", d_radius, "override design.spectral_radius")
          ->check(finite_in(underact::limits::kMinSpectralRadius, 1.0));
  auto* d_iter_opt = dgain->add_option("--iterations", d_iterations, "override design.iterations")
                         ->check(CLI::Range(1, underact::limits::kMaxDesignIterations));
  auto* d_start_opt =
      dgain
          ->add_option("--start", d_start,
                       "start from these gains (a design-gains file) instead of the scenario's "
                       "(the method runs; implied)")
          ->check(kNotEmpty);
  dgain->add_flag("--robust", dover.robust,
                  "design for a family of plants (design.robust): the LQR for every corner of "
                  "design.family (else the sweep's parameters), method runs on its random draws");

  std::string sw_out = "out/sweep";
  int sw_runs = 0, sw_threads = 0;
  std::vector<std::string> sw_gains, sw_vary;
  bool sw_corners = false;
  auto* swc = app.add_subcommand(
      "sweep",
      "Robustness: closed-loop runs with sampled plant parameter errors, noise seeds and delays "
      "(the scenario's sweep: section), for the scenario's gains and each --gains file on the "
      "same draws; a table, runs_<gains>.csv, summary.json and histograms (sweep.png)");
  swc->add_option("SCENARIO", sc, "scenario file (YAML)")->required();
  swc->add_option("-o,--output", sw_out, "output directory")->capture_default_str();
  swc->add_option("--runs", sw_runs, "number of runs (default: sweep.runs)")
      ->check(CLI::Range(1, 1000000));
  swc->add_option("--threads", sw_threads, "threads (default: sweep.threads, 0 = all cores)")
      ->check(CLI::Range(1, 1024));
  swc->add_option("--gains", sw_gains, "a gains file (design-gains -o) to compare; repeatable");
  swc->add_option("--vary", sw_vary,
                  "NAME=W: vary the plant parameter NAME by +-W (relative, in [0, 1)) instead of "
                  "the sweep: section's parameters; repeatable");
  swc->add_flag(
      "--corners", sw_corners,
      "the parameters' corners (1 - W, 1, 1 + W each) with every delay, not random draws");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e) == 0 ? cli::kOk : cli::kBadInput;
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e) == 0 ? cli::kOk : cli::kBadInput;
  } catch (const CLI::ParseError& e) {
    // a value refused by its check ("--dt: must be ...") in the form of every other error
    std::string what = shortened(e.what());
    if (const auto colon = what.find(": ");
        colon != std::string::npos && what.rfind("--", 0) == 0 && what.find(' ') > colon)
      what = "field '" + what.substr(0, colon) + "'" + what.substr(colon);
    std::cerr << "underact: error: " << what << "\n"
              << "run 'underact --help' (or 'underact COMMAND --help') for the options\n";
    return cli::kBadInput;
  }
  for (const auto& [value, name] :
       {std::pair{max_rows, "--max-rows"}, {max_work, "--max-work"}, {max_values, "--max-values"}})
    if (value != std::floor(value)) {
      std::cerr << "underact: error: field '" << name << "': must be a whole number (got " << value
                << ")\n";
      return cli::kBadInput;
    }
  cli::budget().rows = static_cast<long>(max_rows);
  cli::budget().work = max_work;
  cli::budget().values = max_values;
  RunOverrides over;
  for (size_t i = 0; i < o_dts.size(); ++i) {
    if (!over.dt) over.dt = given(o_dts[i], o_dt);
    if (!over.t_end) over.t_end = given(o_t_ends[i], o_t_end);
    if (!over.discretisation) over.discretisation = given(o_discs[i], o_disc);
    if (!over.servo) over.servo = given(o_servos[i], o_servo);
  }
  dover.method = given(d_method_opt, d_method);
  dover.input_weight = given(d_input_opt, d_input_weight);
  dover.noise_weight = given(d_noise_opt, d_noise_weight);
  dover.spectral_radius = given(d_radius_opt, d_radius);
  dover.iterations = given(d_iter_opt, d_iterations);
  dover.start = given(d_start_opt, d_start);

  try {
    if (check->parsed()) return cmd_check(model_path, over);
    if (equil->parsed()) return cmd_equilibrium(model_path, eq_csv, eq_t_end, eq_dt);
    if (sim->parsed()) return cmd_simulate_open(ol);
    if (cf->parsed()) return cmd_closed_form(cf_scenario, cf_out);
    if (view->parsed()) return cmd_view(view_dir, view_model);
    if (simc->parsed()) return cmd_simulate(sc, sc_out, over);
    if (inv->parsed()) return cmd_inverse(sc, sc_out, over);
    if (stab->parsed()) return cmd_stability(sc, st_out, st_opts, over);
    if (feas->parsed()) return cmd_feasibility(sc, fe_out, fe_speed, over);
    if (dgain->parsed()) return cmd_design_gains(sc, dg_out, dover);
    if (swc->parsed())
      return cmd_sweep(sc, sw_out, sw_runs, sw_threads, sw_gains, sw_vary, sw_corners);
  } catch (const underact::io::OutputError& e) {
    std::cerr << "underact: error: cannot write the results: " << shortened(e.what()) << "\n";
    return cli::kOutputError;
  } catch (const underact::BudgetExceeded& e) {
    std::cerr << "underact: error: " << shortened(e.what())
              << "\n(raise the budget with --max-rows, --max-work or --max-values, before or "
                 "after the command)\n";
    return cli::kBadInput;
  } catch (const Error& e) {
    std::cerr << "underact: error: " << shortened(e.what()) << "\n";
    return cli::kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "underact: error: out of memory\n";
    return cli::kInternal;
  } catch (const std::exception& e) {
    std::cerr << "underact: internal error: " << shortened(e.what()) << "\n";
    return cli::kInternal;
  }
  return cli::kOk;
}
