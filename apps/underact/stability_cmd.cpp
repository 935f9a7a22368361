// underact stability: the sampled closed loop linearised about a rest, or along the path.
#include <unistd.h>

#include <algorithm>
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
#include "underact/scenario/control_scenario.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

// About the resting reference: the eigenvalues, the radius, the dominant mode.
int at_rest(const scenario::ControlScenario& s, const std::string& out_dir) {
  {
    const Model& model = *s.model;
    const StabilityResult r = scenario::stability(s);
    std::cout << "sampled closed loop of '" << s.name << "' (dt = " << s.dt << " s, "
              << s.controller.discretisation.name() << "), linearised about the rest at";
    for (int k = 0; k < model.output_count(); ++k)
      std::cout << " " << model.outputs()[k].name << " = " << s.stability_outputs[k];
    std::cout << "\n  state dimension " << r.state_dimension
              << " (plant positions and velocities on the constraint manifold, controller memory"
              << (s.gains.integral() ? ", the integral action's integrated output errors" : "")
              << ")\n";
    std::vector<int> order(r.eigenvalues.size());
    for (int i = 0; i < static_cast<int>(order.size()); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::abs(r.eigenvalues[a]) > std::abs(r.eigenvalues[b]);
    });
    std::cout << "  largest eigenvalues (modulus, growth rate ln|mu|/dt in 1/s):\n";
    for (int i = 0; i < std::min<int>(8, static_cast<int>(order.size())); ++i) {
      const auto mu = r.eigenvalues[order[i]];
      std::printf("    %+.6f %+.6fi   |mu| = %.6f   %+.3f 1/s\n", mu.real(), mu.imag(),
                  std::abs(mu), std::log(std::abs(mu)) / s.dt);
    }
    const bool stable = r.spectral_radius < 1.0;
    std::printf("  spectral radius %.6f: %s\n", r.spectral_radius,
                stable ? "asymptotically stable" : "UNSTABLE");
    std::cout << "  dominant mode (growth " << r.growth_rate << " 1/s, frequency " << r.frequency
              << " rad/s) moves most: " << describe_mode(r.dominant_mode) << "\n";
    if (std::isfinite(r.feedforward_radius))
      std::printf(
          "  (gains scheduled: the desired motion does not read the measurement; the "
          "feedforward's own recursion, which no disturbance reaches, has radius %.6f)\n",
          r.feedforward_radius);
    if (!out_dir.empty()) {
      io::make_output_directory(out_dir);
      json j;
      cli::add_record(j, scenario::stability_record(s, r));
      cli::write_json((fs::path(out_dir) / "stability.json").string(), j);
    }
    return int(cli::kOk);
  }
}

// Along the task: the frozen radius at each instant, the largest and where, the intervals
// above 1; stability_path.csv and its plot, stability_path.json.
int along_path(const scenario::ControlScenario& s, const std::string& out_dir, int every) {
  const bool tty = isatty(2);
  const double span = s.loop.t_end - s.t_start;
  int shown = -1;
  const PathStability r =
      scenario::stability_along_path(s, every, cli::budget(), "--every", [&](double t) {
        const int pct = static_cast<int>(100.0 * (t - s.t_start) / span);
        if (tty && pct != shown) {
          shown = pct;
          std::fprintf(stderr, "\r  along the path: t = %.3f s (%d %%)", t, pct);
        }
      });
  if (tty) std::fprintf(stderr, "\n");
  std::printf(
      "sampled closed loop of '%s' (dt = %g s, %s) linearised along its task at %zu "
      "instants (every %d sampling periods), state dimension %d\n",
      s.name.c_str(), s.dt, s.controller.discretisation.name(), r.points.size(), every,
      r.state_dimension);
  const Record rec = scenario::path_stability_record(s, r, every);
  if (const PathStabilityPoint* worst = r.worst(); !worst) {
    std::printf("  no instant analysed\n");
  } else {
    std::printf("  largest frozen spectral radius %.6f at t = %.4f s: %s\n", worst->spectral_radius,
                worst->t,
                worst->spectral_radius < 1.0 ? "stable along the path" : "UNSTABLE there");
    std::printf("  its dominant mode (growth %.3f 1/s, frequency %.3f rad/s) moves most: %s\n",
                worst->growth_rate, worst->frequency, worst->dominant_mode.c_str());
    if (const Record::Entry* e = rec.find("feedforward_radius_max"))
      std::printf(
          "  (gains scheduled: the desired motion does not read the measurement; the "
          "feedforward's own recursion, which no disturbance reaches, has radius up to %.6f)\n",
          e->value);
    long above = 0;
    for (const auto& p : r.points) above += p.spectral_radius >= 1.0;
    if (above > 0) {
      std::printf("  radius >= 1 at %ld instants, in [from, to] s:", above);
      if (const Record::Entry* e = rec.find("unstable_intervals"))
        for (const auto& iv : e->rows) std::printf(" [%.4f, %.4f]", iv[0], iv[1]);
      std::printf("\n");
    }
  }
  if (r.status != Status::Ok) std::printf("  stopped: %s\n", r.reason.c_str());
  if (!out_dir.empty()) {
    io::make_output_directory(out_dir);
    json j;
    cli::add_record(j, rec);
    cli::write_json((fs::path(out_dir) / "stability_path.json").string(), j);
    io::CsvRowSink rows((fs::path(out_dir) / "stability_path.csv").string(), false);
    rows.begin({"t", "spectral_radius", "growth_rate", "frequency", "feedforward_radius"});
    for (const auto& p : r.points)
      rows.row({p.t, p.spectral_radius, p.growth_rate, p.frequency, p.feedforward_radius},
               Status::Ok);
    std::cout << "wrote " << rows.path() << " (" << rows.rows() << " rows)\n";
    cli::run_plot_script("plot_path_stability.py", {rows.path()});
  }
  return r.status == Status::Ok ? int(cli::kOk) : int(cli::kRunFailed);
}

}  // namespace

int cmd_stability(const std::string& file, const std::string& out_dir,
                  const StabilityOptions& options, const RunOverrides& over) {
  try {
    const scenario::ControlScenario s =
        with_run_overrides(scenario::load_control_scenario(file, cli::budget()), over);
    return options.along_path ? along_path(s, out_dir, options.every) : at_rest(s, out_dir);
  } catch (...) {
    cli::rethrow_located(file);
  }
}
