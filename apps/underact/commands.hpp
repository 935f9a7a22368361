#pragma once
// Subcommands implemented outside main.cpp; each returns the exit code (cli_support.hpp).
#include <string>
#include <vector>

/// `underact check MODEL`.
int cmd_check(const std::string& model);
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

/// `underact closed-form SCENARIO -o DIR`.
int cmd_closed_form(const std::string& scenario, const std::string& out_dir);

/// `underact simulate SCENARIO -o DIR` (closed loop).
int cmd_simulate(const std::string& scenario, const std::string& out_dir);

/// Command-line overrides of `inverse`: used when given (and then checked).
struct InverseOverrides {
  double dt = 0.0, t_end = 0.0;
  bool dt_given = false, t_end_given = false;
  std::string discretisation;  ///< empty: the scenario's
  std::string servo;           ///< empty: the scenario's (or the discretisation's default)
};
/// `underact inverse SCENARIO -o DIR` (feedforward only).
int cmd_inverse(const std::string& scenario, const std::string& out_dir,
                const InverseOverrides& over);
/// `underact stability SCENARIO [-o DIR]`.
int cmd_stability(const std::string& scenario, const std::string& out_dir);
/// Command-line overrides of the scenario's design: section (negative or false: not given).
struct DesignOverrides {
  double noise_weight = -1.0, spectral_radius = -1.0;
  double input_weight = -1.0;  ///< every input's W_u (negative: the scenario's)
  std::string method;          ///< lqr or runs (empty: the scenario's)
  int iterations = -1;
  bool robust = false;
  std::string start;  ///< a gains file to start from (empty: the scenario's gains)
};
/// `underact design-gains SCENARIO [-o FILE]`.
int cmd_design_gains(const std::string& scenario, const std::string& out_file,
                     const DesignOverrides& over);
/// `underact sweep SCENARIO [--runs N] [--threads K] [--gains FILE]... -o DIR`.
int cmd_sweep(const std::string& scenario, const std::string& out_dir, int runs, int threads,
              const std::vector<std::string>& gains_files);
