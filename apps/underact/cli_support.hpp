#pragma once
// What every subcommand of the command-line tool shares: the bound on rows written, checked
// writing of summaries, plots drawn by a child process, and the reading of numbers from the
// command line.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "underact/control/runs.hpp"
#include "underact/core/budget.hpp"

namespace cli {

/// Exit codes of the tool (docs/reliability.md).
enum ExitCode {
  kOk = 0,           ///< success
  kRunFailed = 1,    ///< the run failed physically (slack cable, divergence, ...); rows kept
  kBadInput = 2,     ///< a model, scenario, trajectory or CSV file, or the command line
  kOutputError = 3,  ///< results could not be written (full disk, not a directory, ...)
  kInternal = 4,     ///< an unexpected failure (out of memory, a bug)
};

/// The budget of the command (`--max-rows`, `--max-work`; core/budget.hpp).
underact::Budget& budget();

/// The steps of the time grid from t0 to t1 with step dt (underact::grid_steps), and at most the
/// budget's rows: else underact::BudgetExceeded, naming `step_field` when the step is below
/// 0.1 ms in a grid too long, else `end_field`.
long checked_steps(double t0, double t1, double dt, const std::string& end_field,
                   const std::string& step_field);

/// A record's figures into a JSON object: NaN as null, integers as integers, nested records as
/// objects, lists of records as arrays.
void add_record(nlohmann::json& j, const underact::Record& r);

/// Writes a JSON object to `path` (checked: io::OutputError) and says so on stdout.
void write_json(const std::string& path, const nlohmann::json& j);

/// Runs a plotting script from scripts/ with /usr/bin/python3 and these arguments, as a child
/// process started without a shell (no argument is ever interpreted) and stopped after
/// kPlotTimeoutSeconds. A missing interpreter or matplotlib, a failure or a timeout cost the
/// pictures, never the results: a note is printed (a failure's with the last lines the script
/// wrote on stderr, its own words) and false returned. UNDERACT_NO_PLOTS=1 skips them;
/// UNDERACT_SCRIPTS_DIR takes the scripts from another folder.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args);
inline constexpr int kPlotTimeoutSeconds = 300;

/// A finite number from a command-line value (the whole text must be the number); throws
/// underact::Error naming `option`.
double parse_number(const std::string& text, const std::string& option);

/// "a, b, c"
std::string join(const std::vector<std::string>& v);

/// An input's bounds in words: "[-2, 2]", ">= 5", "<= 3".
std::string bounds_text(const underact::InputLimit& l);

/// Called in a `catch (...)`: rethrows the exception being handled, an underact::Error placed at
/// its field's line of `file` (io::locate_in_file; a BudgetExceeded stays one), an
/// io::OutputError and any other exception as they are.
[[noreturn]] void rethrow_located(const std::string& file);

}  // namespace cli
