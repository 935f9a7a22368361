#pragma once
// Subcommands implemented outside main.cpp.
#include <string>

/// `underact closed-form SCENARIO -o DIR`; returns the exit code (0 ok, 1 run failed).
int cmd_closed_form(const std::string& scenario, const std::string& out_dir);

/// Runs a plotting script from scripts/ with /usr/bin/python3; prints a note and returns
/// false when the interpreter or matplotlib is missing (results are kept either way).
bool run_plot_script(const std::string& script, const std::string& args);

/// `underact simulate SCENARIO -o DIR` (closed loop).
int cmd_simulate(const std::string& scenario, const std::string& out_dir);
/// `underact inverse SCENARIO -o DIR` (feedforward only); overrides when > 0.
int cmd_inverse(const std::string& scenario, const std::string& out_dir, double dt, double t_end);
/// `underact stability SCENARIO [-o DIR]`.
int cmd_stability(const std::string& scenario, const std::string& out_dir);
