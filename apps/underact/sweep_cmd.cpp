// underact sweep: robustness of the closed loop (sweep.hpp) for the scenario's gains and any
// gains files, on the same draws; a table, runs_<gains>.csv, summary.json and histograms.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/core/parallel.hpp"
#include "underact/design/sweep.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

struct GainSet {
  std::string label;
  Gains gains;
  std::vector<SweepRun> runs;
  SweepStatistics stats;
};

std::string num(double v, int prec = 4) {
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

void write_runs(const std::string& path, const io::ControlScenario& s,
                const std::vector<SweepSample>& samples, const std::vector<SweepRun>& runs) {
  const Model& m = *s.model;
  std::vector<std::string> h{"run"};
  for (const auto& p : s.sweep.parameters) h.push_back("factor:" + p.first);
  h.insert(h.end(), {"noise_seed", "delay_samples", "ok", "t"});
  for (const auto& o : m.outputs()) h.push_back("error_peak:" + o.name);
  for (const auto& u : m.input_names()) h.push_back("input_peak:" + u);
  h.push_back("tension_min");
  h.push_back("status");
  io::CsvWriter w(path, h);
  std::vector<double> row;
  for (size_t i = 0; i < runs.size(); ++i) {
    const SweepRun& r = runs[i];
    row.assign(1, double(i));
    for (double f : samples[i].factors) row.push_back(f);
    row.insert(row.end(), {double(samples[i].noise_seed), double(samples[i].delay),
                           r.status == Status::Ok ? 1.0 : 0.0, r.t});
    for (Eigen::Index k = 0; k < r.output_error_peak.size(); ++k)
      row.push_back(r.output_error_peak[k]);
    for (Eigen::Index k = 0; k < r.input_peak.size(); ++k) row.push_back(r.input_peak[k]);
    row.push_back(std::isfinite(r.tension_min) ? r.tension_min : std::nan(""));
    w.row(row, name_of(r.status));
  }
}

json quantiles(const SweepStatistics::Quantiles& q, const char* a, const char* b) {
  return {{"median", q.median}, {a, q.p95}, {b, q.max}};
}

}  // namespace

int cmd_sweep(const std::string& scenario, const std::string& out_dir, int runs, int threads,
              const std::vector<std::string>& gains_files) {
  try {
    io::ControlScenario s = io::load_control_scenario(scenario);
    if (runs > 0) s.sweep.runs = runs;
    if (threads > 0) s.sweep.threads = threads;
    s.sweep.validate();
    const Model& model = *s.model;
    std::vector<GainSet> sets{{"scenario", s.gains, {}, {}}};
    for (const std::string& f : gains_files) {
      std::string label = fs::path(f).stem().string();
      for (const auto& g : sets)
        if (g.label == label) {  // two appends: "_" + to_string trips GCC 12's -Wrestrict
          label += '_';
          label += std::to_string(sets.size());
        }
      sets.push_back({label, io::load_gains_file(f, model.n()), {}, {}});
    }
    const std::vector<SweepSample> samples = sample_sweep(s.sweep);
    Sweep sweep(
        [&](const std::vector<double>& factors) { return io::plant_model_with(s, factors); },
        [&](const Task& t, const Gains& g) { return io::make_solver(s, t, g, s.dt); }, s.plant,
        s.task, s.dt, s.t_start, s.loop, s.initial_offset, s.sweep);
    io::make_output_directory(out_dir);
    const bool tty = isatty(2);
    const int nthreads = thread_count(s.sweep.threads);
    for (GainSet& g : sets) {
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
      g.stats = sweep_statistics(g.runs);
      const std::string csv = (fs::path(out_dir) / ("runs_" + g.label + ".csv")).string();
      write_runs(csv, s, samples, g.runs);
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
      std::printf(" %-26s", (std::to_string(g.stats.succeeded) + " (" +
                             num(100.0 * g.stats.succeeded / g.stats.runs, 4) + " %)")
                                .c_str());
    std::printf("\n");
    auto triple = [](const SweepStatistics::Quantiles& q, double scale) {
      return num(scale * q.median, 3) + " / " + num(scale * q.p95, 3) + " / " +
             num(scale * q.max, 3);
    };
    for (size_t k = 0; k < outs.size(); ++k) {
      std::printf(
          "  %-40s",
          ("|error| of " + outs[k] + " after " + num(s.sweep.settle_time, 3) + " s, mm").c_str());
      for (const auto& g : sets)
        std::printf(" %-26s", g.stats.output_error_peak.empty()
                                  ? "-"
                                  : triple(g.stats.output_error_peak[k], 1e3).c_str());
      std::printf("\n");
    }
    for (int k = 0; k < model.l(); ++k) {
      std::printf("  %-40s", ("peak |" + model.input_names()[k] + "|, N").c_str());
      for (const auto& g : sets)
        std::printf(" %-26s",
                    g.stats.input_peak.empty() ? "-" : triple(g.stats.input_peak[k], 1).c_str());
      std::printf("\n");
    }
    std::printf("  %-40s", "least tension, N (median / 5th pct / min)");
    for (const auto& g : sets)
      std::printf(" %-26s", g.stats.succeeded ? triple(g.stats.tension_min, 1).c_str() : "-");
    std::printf("\n\n");
    // summary.json
    json j;
    j["scenario"] = s.name;
    j["runs"] = s.sweep.runs;
    j["seed"] = s.sweep.seed;
    for (const auto& p : s.sweep.parameters) j["parameter_relative_error"][p.first] = p.second;
    j["noise"] = {{"position", s.sweep.position_noise}, {"velocity", s.sweep.velocity_noise}};
    j["delay_samples"] = s.sweep.delays;
    j["settle_time"] = s.sweep.settle_time;
    j["units"] = "SI: m, N; output errors from t_start + settle_time";
    for (const auto& g : sets) {
      json& x = j["gains"][g.label];
      x["succeeded"] = g.stats.succeeded;
      x["success_rate"] = double(g.stats.succeeded) / g.stats.runs;
      for (size_t k = 0; k < g.stats.output_error_peak.size(); ++k)
        x["output_error_peak"][outs[k]] = quantiles(g.stats.output_error_peak[k], "p95", "max");
      for (size_t k = 0; k < g.stats.input_peak.size(); ++k)
        x["input_peak"][model.input_names()[k]] = quantiles(g.stats.input_peak[k], "p95", "max");
      if (g.stats.succeeded) x["tension_min"] = quantiles(g.stats.tension_min, "p5", "min");
      std::map<std::string, int> failures;
      for (const auto& r : g.runs)
        if (r.status != Status::Ok) ++failures[name_of(r.status)];
      x["failures"] = failures;
    }
    cli::write_json((fs::path(out_dir) / "summary.json").string(), j);
    std::vector<std::string> args{(fs::path(out_dir)).string()};
    for (const auto& g : sets) args.push_back(g.label);
    if (cli::run_plot_script("plot_sweep.py", args))
      std::printf("wrote %s\n", (fs::path(out_dir) / "sweep.png").string().c_str());
    return cli::kOk;
  } catch (const io::OutputError&) {
    throw;
  } catch (const Error& e) {
    throw io::locate_in_file(e, scenario);
  }
}
