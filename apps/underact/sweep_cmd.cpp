// underact sweep: robustness of the closed loop (sweep.hpp) for the scenario's gains and any
// gains files, on the same draws; a table, runs_<gains>.csv, summary.json and histograms.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/core/parallel.hpp"
#include "underact/design/sweep.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/gains_file.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

std::string num(double v, int prec = 4) {
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

// `--vary NAME=W ...`: the plant parameters to vary and their relative half-widths.
std::vector<std::pair<std::string, double>> varied_parameters(const std::vector<std::string>& vary,
                                                              const scenario::ControlScenario& s) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& v : vary) {
    const size_t eq = v.find('=');
    const std::string name = v.substr(0, eq);
    if (eq == std::string::npos || name.empty())
      throw Error("expected NAME=W (e.g. m_SU=0.2), got '" + v + "'", "--vary");
    char* end = nullptr;
    const std::string w_text = v.substr(eq + 1);
    const double w = std::strtod(w_text.c_str(), &end);
    if (w_text.empty() || *end != '\0' || !(w >= 0.0 && w < 1.0))
      throw Error(
          "the relative error of '" + name + "' must be a number in [0, 1), got '" + w_text + "'",
          "--vary");
    if (!s.plant_family.has(name)) {
      try {
        s.plant_family.nominal(name);  // its message names the parameters there are
      } catch (const Error& e) {
        throw Error(e.description(), "--vary");
      }
    }
    for (const auto& [other, _] : out)
      if (other == name) throw Error("'" + name + "' given twice", "--vary");
    out.emplace_back(name, w);
  }
  return out;
}

}  // namespace

int cmd_sweep(const std::string& file, const std::string& out_dir, int runs, int threads,
              const std::vector<std::string>& gains_files, const std::vector<std::string>& vary,
              bool corners) {
  try {
    scenario::ControlScenario s = scenario::load_control_scenario(file, cli::budget());
    if (!vary.empty()) s.sweep.parameters = varied_parameters(vary, s);
    if (corners) {
      if (runs > 0)
        throw Error("--corners makes the runs (every corner with every delay)", "--runs");
      s.sweep.corners = true;
      s.sweep.runs = s.sweep.corner_runs();
    } else if (!vary.empty() && s.sweep.corners) {
      s.sweep.runs = s.sweep.corner_runs();
    }
    if (runs > 0) s.sweep.runs = runs;
    if (threads > 0) s.sweep.threads = threads;
    const Model& model = *s.model;
    std::vector<scenario::SweepGains> sets{{"scenario", s.gains, {}, {}}};
    for (const std::string& f : gains_files) {
      std::string label = fs::path(f).stem().string();
      for (const auto& g : sets)
        if (g.label == label) {  // two appends: "_" + to_string trips GCC 12's -Wrestrict
          label += '_';
          label += std::to_string(sets.size());
        }
      sets.push_back(
          {label,
           io::load_gains_file(f, model.n(), model.l(), s.gain_schedule, model.output_count()),
           {},
           {}});
    }
    const Sweep sweep = [&] {
      try {
        return scenario::sweep(s, cli::budget(), static_cast<int>(sets.size()));
      } catch (const BudgetExceeded& e) {
        if (runs > 0) throw BudgetExceeded(Error(e.description(), "--runs"));
        throw;
      }
    }();
    const std::vector<SweepSample> samples = sample_sweep(s.sweep);
    io::make_output_directory(out_dir);
    const bool tty = isatty(2);
    const int nthreads = thread_count(s.sweep.threads);
    for (scenario::SweepGains& g : sets) {
      const auto t0 = std::chrono::steady_clock::now();
      g.runs = sweep.run(g.gains, samples, [&](int done) {
        if (tty && (done % 10 == 0 || done == s.sweep.runs))
          std::fprintf(stderr, "\r  %s gains: %d of %d runs", g.label.c_str(), done, s.sweep.runs);
      });
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (tty) std::fprintf(stderr, "\n");
      std::printf("%s gains: %d runs in %.1f s on %d threads\n", g.label.c_str(), s.sweep.runs,
                  secs, nthreads);
      g.statistics = sweep_statistics(g.runs);
      // the first stopped run's reason (the table holds each run's status, not its reason)
      for (size_t i = 0; i < g.runs.size(); ++i)
        if (g.runs[i].status != Status::Ok) {
          std::cerr << "underact: note: " << g.statistics.runs - g.statistics.succeeded
                    << " runs stopped; the first, run " << i << ": " << g.runs[i].reason << "\n";
          break;
        }
      const std::string csv = (fs::path(out_dir) / ("runs_" + g.label + ".csv")).string();
      io::CsvRowSink table(csv);
      sweep_table(s.sweep, samples, g.runs, model, table);
      std::printf("wrote %s (%d rows)\n", csv.c_str(), s.sweep.runs);
    }
    // the table
    const std::vector<std::string> outs = model.output_names();
    std::printf(
        "\nsweep of '%s': %d runs; plant parameter errors %s; noise %g m, %g m/s; delay %s "
        "samples\n",
        s.name.c_str(), s.sweep.runs, describe_parameter_errors(s.sweep).c_str(),
        s.sweep.position_noise, s.sweep.velocity_noise,
        [&] {
          std::string d;
          for (int x : s.sweep.delays) d += (d.empty() ? "" : " or ") + std::to_string(x);
          return d;
        }()
            .c_str());
    std::printf("  %-40s", "median / 95th percentile / max over runs");
    for (const auto& g : sets) std::printf(" %-26s", g.label.c_str());
    std::printf("\n  %-40s", "runs to the end (success rate)");
    for (const auto& g : sets)
      std::printf(" %-26s", (std::to_string(g.statistics.succeeded) + " (" +
                             num(100.0 * g.statistics.succeeded / g.statistics.runs, 4) + " %)")
                                .c_str());
    std::printf("\n");
    auto triple = [](const SweepStatistics::Quantiles& q, double scale) -> std::string {
      if (std::isnan(q.median)) return "- (no sample)";  // a window no run reached
      return num(scale * q.median, 3) + " / " + num(scale * q.p95, 3) + " / " +
             num(scale * q.max, 3);
    };
    for (size_t k = 0; k < outs.size(); ++k) {
      std::printf(
          "  %-40s",
          ("|error| of " + outs[k] + " after " + num(s.sweep.settle_time, 3) + " s, mm").c_str());
      for (const auto& g : sets)
        std::printf(" %-26s", g.statistics.output_error_peak.empty()
                                  ? "-"
                                  : triple(g.statistics.output_error_peak[k], 1e3).c_str());
      std::printf("\n");
    }
    for (int k = 0; k < model.l(); ++k) {
      std::printf("  %-40s", ("peak |" + model.input_names()[k] + "|, N").c_str());
      for (const auto& g : sets)
        std::printf(" %-26s", g.statistics.input_peak.empty()
                                  ? "-"
                                  : triple(g.statistics.input_peak[k], 1).c_str());
      std::printf("\n");
    }
    std::printf("  %-40s", "least tension, N (median / 5th pct / min)");
    for (const auto& g : sets)
      std::printf(" %-26s",
                  g.statistics.succeeded ? triple(g.statistics.tension_min, 1).c_str() : "-");
    if (!s.input_limits.empty()) {
      std::printf("\n  %-40s", "runs with an input outside its limits");
      for (const auto& g : sets)
        std::printf(" %-26s", (std::to_string(g.statistics.outside_limits) + " of " +
                               std::to_string(g.statistics.runs))
                                  .c_str());
    }
    std::printf("\n\n");
    json j;
    cli::add_record(j, scenario::sweep_summary(s, sets));
    cli::write_json((fs::path(out_dir) / "summary.json").string(), j);
    std::vector<std::string> args{(fs::path(out_dir)).string()};
    for (const auto& g : sets) args.push_back(g.label);
    if (cli::run_plot_script("plot_sweep.py", args))
      std::printf("wrote %s\n", (fs::path(out_dir) / "sweep.png").string().c_str());
    return cli::kOk;
  } catch (...) {
    cli::rethrow_located(file);
  }
}
