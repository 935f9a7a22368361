// underact feasibility: the feedforward of a scenario's task against its inputs' bounds
// (scenario/feasibility.hpp): where and by how much each is left, and the fastest uniform time
// scaling of the task that keeps every input inside them; a table, feasibility.json, the two
// feedforwards' rows and a plot.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "run_overrides.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/feasibility.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

std::string num(double v, int prec = 4) {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

void print_limits(const scenario::FeasibilityRun& r, const Model& m, double dt) {
  std::printf("  %-10s %-18s %-24s %s\n", "input", "bounds", "least margin (at)",
              "outside: first .. last instant, time outside");
  for (const InputLimitReport& l : r.summary.input_limits) {
    const std::string at = num(l.least_margin) + " at " + num(l.least_margin_t) + " s";
    const std::string outside = l.steps_over == 0
                                    ? "never"
                                    : num(l.first_over_t) + " .. " + num(l.last_over_t) + " s, " +
                                          num(static_cast<double>(l.steps_over) * dt) + " s (" +
                                          std::to_string(l.steps_over) + " steps), worst " +
                                          num(-l.least_margin) + " beyond";
    std::printf("  %-10s %-18s %-24s %s\n", m.input_names()[size_t(l.bound.input)].c_str(),
                cli::bounds_text(l.bound).c_str(), at.c_str(), outside.c_str());
  }
  if (r.summary.status != Status::Ok)
    std::printf("  the feedforward stopped at t = %s s: %s\n", num(r.summary.t_end).c_str(),
                r.summary.reason.c_str());
}

}  // namespace

int cmd_feasibility(const std::string& file, const std::string& out_dir, double speed,
                    const RunOverrides& over) {
  try {
    const scenario::ControlScenario s =
        with_run_overrides(scenario::load_control_scenario(file, cli::budget()), over);
    const Model& m = *s.model;
    scenario::require_limits(s);
    if (!(speed > 0.0)) throw Error("must be positive", "--speed");
    io::make_output_directory(out_dir);
    // the task at the asked speed, its rows kept
    scenario::FeasibilityRun at;
    {
      io::CsvRowSink rows((fs::path(out_dir) / "feedforward.csv").string());
      try {
        at = scenario::feasibility(s, speed, &rows, cli::budget());
      } catch (const BudgetExceeded& e) {
        // the rows are the task's at --speed: the option made them many, not run.t_end
        if (speed < 1.0)
          throw BudgetExceeded(
              Error("at --speed " + num(speed) + ", " + e.description(), "--speed"));
        throw;
      }
      std::cout << "wrote " << rows.path() << " (" << rows.rows() << " rows)\n";
    }
    std::printf(
        "feasibility of '%s': the feedforward of its task at %s x its speed (dt = %g s, "
        "t = %g .. %g s) against its inputs' bounds (units of the inputs)\n",
        s.name.c_str(), num(speed).c_str(), s.dt, s.t_start,
        scenario::time_scaled(s, speed).loop.t_end);
    print_limits(at, m, s.dt);
    std::printf("  %s\n", at.feasible() ? "feasible: every input inside its bounds at every step"
                                        : "NOT feasible");
    // the fastest uniform time scaling
    const bool tty = isatty(2);
    const scenario::TimeScaling ts =
        scenario::fastest_time_scaling(s, cli::budget(), [&](double v, bool ok) {
          if (tty)
            std::fprintf(stderr, "\r  time scaling: x%.4g %s      ", v,
                         ok ? "feasible" : "not feasible");
        });
    if (tty) std::fprintf(stderr, "\n");
    const double duration = s.task_end() - s.t_start;  // the task's, not a governed run's
    if (std::isnan(ts.speed))
      std::printf(
          "no uniform time scaling in [1/16, 16] makes the task feasible (x%s is not): "
          "its bounds are left at rest or at any pace\n",
          num(ts.faster).c_str());
    else if (std::isinf(ts.faster))
      std::printf(
          "the task stays feasible up to 16 x its speed (the fastest tried; %s s instead "
          "of %s s)\n",
          num(duration / ts.speed).c_str(), num(duration).c_str());
    else
      std::printf(
          "fastest uniform time scaling that keeps every input inside its bounds: x%s "
          "(the task in %s s instead of %s s; x%s is not feasible; %d feedforward runs)\n",
          num(ts.speed, 5).c_str(), num(duration / ts.speed).c_str(), num(duration).c_str(),
          num(ts.faster, 5).c_str(), ts.runs);
    std::string fastest_csv;
    if (!std::isnan(ts.speed)) {
      io::CsvRowSink rows((fs::path(out_dir) / "feedforward_fastest.csv").string());
      scenario::feasibility(s, ts.speed, &rows, cli::budget());
      fastest_csv = rows.path();
      std::cout << "wrote " << rows.path() << " (" << rows.rows() << " rows, x" << num(ts.speed, 5)
                << ")\n";
    }
    json j;
    cli::add_record(j, scenario::feasibility_record(s, at, ts));
    const std::string summary = (fs::path(out_dir) / "feasibility.json").string();
    cli::write_json(summary, j);
    cli::run_plot_script("plot_feasibility.py",
                         {summary, (fs::path(out_dir) / "feedforward.csv").string(), fastest_csv});
    return at.feasible() ? int(cli::kOk) : int(cli::kRunFailed);
  } catch (...) {
    cli::rethrow_located(file);
  }
}
