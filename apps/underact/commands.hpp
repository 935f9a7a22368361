#pragma once
// Subcommands implemented outside main.cpp; each returns the exit code (cli_support.hpp).
#include <optional>
#include <string>
#include <vector>

/// `underact equilibrium MODEL [-o CSV --t-end T --dt DT]`.
int cmd_equilibrium(const std::string& model, const std::string& out_csv, double t_end, double dt);
/// Options of `simulate-open`.
struct OpenLoopOptions {
  std::string model, inputs, out_dir = "out", integrator = "rk4";
  int substeps = 10;
  double rtol = 1e-9, atol = 1e-12, alpha = 10.0, beta = 10.0;
  std::vector<std::string> perturb;
};
/// `underact simulate-open MODEL --inputs CSV -o DIR`.
int cmd_simulate_open(const OpenLoopOptions& o);

/// `underact view RUN_DIR [--model FILE]`: view.html for a run folder.
int cmd_view(const std::string& dir, const std::string& model_file);

/// `underact closed-form SCENARIO -o DIR`.
int cmd_closed_form(const std::string& scenario, const std::string& out_dir);

/// Command-line overrides of a scenario's controller and run (`inverse`, `simulate`): each one
/// given replaces the scenario's (and is checked).
struct RunOverrides {
  std::optional<double> dt, t_end;
  std::optional<std::string> discretisation;  ///< the scenario's servo constraints, or its default
  std::optional<std::string> servo;           ///< full formulation only
};
/// `underact check MODEL`: the model's figures; on a control scenario also its servo problem
/// (the feedforward's own recursion along the task), with the run overrides applied.
int cmd_check(const std::string& model, const RunOverrides& over);
/// `underact simulate SCENARIO -o DIR` (closed loop).
int cmd_simulate(const std::string& scenario, const std::string& out_dir, const RunOverrides& over);
/// `underact inverse SCENARIO -o DIR` (feedforward only).
int cmd_inverse(const std::string& scenario, const std::string& out_dir, const RunOverrides& over);
/// What `stability` analyses: the rest (the default), or the loop along the task.
struct StabilityOptions {
  bool along_path = false;
  int every = 1;  ///< sampling periods between the instants analysed along the path
};
/// `underact stability SCENARIO [-o DIR] [--along-path [--every N]]`.
int cmd_stability(const std::string& scenario, const std::string& out_dir,
                  const StabilityOptions& options, const RunOverrides& over);
/// underact feasibility SCENARIO: the task's feedforward at `speed` x its pace against the
/// scenario's limits, and the fastest uniform time scaling that keeps them (exit 1: not
/// feasible at `speed`; the results are written either way).
int cmd_feasibility(const std::string& scenario, const std::string& out_dir, double speed,
                    const RunOverrides& over);
/// Command-line overrides of the scenario's design: section (each unset: the scenario's).
struct DesignOverrides {
  std::optional<double> noise_weight, spectral_radius;
  std::optional<double> input_weight;  ///< every input's W_u
  std::optional<std::string> method;   ///< lqr or runs
  std::optional<int> iterations;
  bool robust = false;
  std::optional<std::string> start;  ///< a gains file to start from
};
/// `underact design-gains SCENARIO [-o FILE]`.
int cmd_design_gains(const std::string& scenario, const std::string& out_file,
                     const DesignOverrides& over);
/// `underact sweep SCENARIO [--runs N] [--threads K] [--gains FILE]... [--vary NAME=W]...
/// [--corners] -o DIR`.
int cmd_sweep(const std::string& scenario, const std::string& out_dir, int runs, int threads,
              const std::vector<std::string>& gains_files, const std::vector<std::string>& vary,
              bool corners);
