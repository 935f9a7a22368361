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

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/control/discretisation.hpp"
#include "underact/core/error.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/io/text_file.hpp"

using underact::Error;

int main(int argc, char** argv) {
  CLI::App app{
      "underact: inverse dynamics and computed-torque control of under-actuated multibody "
      "systems in natural coordinates"};
  app.require_subcommand(1);
  app.fallthrough();  // --max-rows may follow the subcommand
  double max_rows = double(cli::max_rows());
  app.add_option("--max-rows", max_rows, "the most rows a command may write to one CSV file")
      ->capture_default_str();

  std::string model_path;
  auto* check = app.add_subcommand("check",
                                   "Validate a model file and print n, m, l, the "
                                   "degrees of freedom and the degree of under-actuation");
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
  InverseOverrides over;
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
  auto* dt_opt = inv->add_option("--dt", over.dt, "override the controller's sampling period, s");
  auto* te_opt = inv->add_option("--t-end", over.t_end, "override the end time, s");
  inv->add_option("--discretisation", over.discretisation,
                  "override controller.discretisation: " +
                      underact::name_choices<underact::DiscretisationKind>());
  inv->add_option("--servo-constraints", over.servo,
                  "override controller.servo_constraints (full formulation): position or "
                  "minimal_extension");
  std::string st_out;
  auto* stab = app.add_subcommand(
      "stability",
      "Eigenvalues of the sampled closed loop linearised about a resting reference, the "
      "spectral radius and the dominant mode");
  stab->add_option("SCENARIO", sc, "scenario file (YAML)")->required();
  stab->add_option("-o,--output", st_out, "also write stability.json here");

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
  dgain->add_option("--method", dover.method, "override design.method")
      ->check(CLI::IsMember(underact::names_of<underact::GainMethod>()));
  dgain
      ->add_option("--input-weight", dover.input_weight,
                   "override design.input_weights: W_u for every input, 1/N^2")
      ->check(CLI::Range(1e-12, 1e12));
  dgain->add_option("--noise-weight", dover.noise_weight, "override design.noise.weight")
      ->check(CLI::Range(0.0, 1e12));
  dgain->add_option("--spectral-radius", dover.spectral_radius, "override design.spectral_radius")
      ->check(CLI::Range(1e-6, 1.0));
  dgain->add_option("--iterations", dover.iterations, "override design.iterations")
      ->check(CLI::Range(1, 10000));
  dgain->add_option(
      "--start", dover.start,
      "start from these gains (a design-gains file) instead of the scenario's (the method "
      "runs; implied)");
  dgain->add_flag("--robust", dover.robust,
                  "design for the plants of the sweep: section's draws (design.robust)");

  std::string sw_out = "out/sweep";
  int sw_runs = 0, sw_threads = 0;
  std::vector<std::string> sw_gains;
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help (rc 0) or the usage error
    return rc == 0 ? cli::kOk : cli::kBadInput;
  }
  if (!(max_rows >= 1.0 && max_rows <= 1e12) || max_rows != std::floor(max_rows)) {
    std::cerr << "underact: error: field '--max-rows': a whole number in [1, 1e12] (got "
              << max_rows << ")\n";
    return cli::kBadInput;
  }
  cli::max_rows() = static_cast<long>(max_rows);
  over.dt_given = dt_opt->count() > 0;
  over.t_end_given = te_opt->count() > 0;

  try {
    if (check->parsed()) return cmd_check(model_path);
    if (equil->parsed()) return cmd_equilibrium(model_path, eq_csv, eq_t_end, eq_dt);
    if (sim->parsed()) return cmd_simulate_open(ol);
    if (cf->parsed()) return cmd_closed_form(cf_scenario, cf_out);
    if (simc->parsed()) return cmd_simulate(sc, sc_out);
    if (inv->parsed()) return cmd_inverse(sc, sc_out, over);
    if (stab->parsed()) return cmd_stability(sc, st_out);
    if (dgain->parsed()) return cmd_design_gains(sc, dg_out, dover);
    if (swc->parsed()) return cmd_sweep(sc, sw_out, sw_runs, sw_threads, sw_gains);
  } catch (const underact::io::OutputError& e) {
    std::cerr << "underact: error: cannot write the results: " << e.what() << "\n";
    return cli::kOutputError;
  } catch (const Error& e) {
    std::cerr << "underact: error: " << e.what() << "\n";
    return cli::kBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "underact: error: out of memory\n";
    return cli::kInternal;
  } catch (const std::exception& e) {
    std::cerr << "underact: internal error: " << e.what() << "\n";
    return cli::kInternal;
  }
  return cli::kOk;
}
