// underact design-gains: PD gains from the model (gain_design.hpp), their figures beside the
// scenario's own, and a gains file the scenario can use (`gains: {file: ...}`).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/control/stability.hpp"
#include "underact/design/gain_design.hpp"
#include "underact/io/gains_file.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

namespace fs = std::filesystem;
using namespace underact;
using nlohmann::json;

namespace {

std::string per_input(const Eigen::VectorXd& v, const std::vector<std::string>& names, int prec) {
  std::ostringstream o;
  o.precision(prec);
  for (int k = 0; k < v.size(); ++k) o << (k ? ", " : "") << names[k] << " " << v[k];
  return o.str();
}

// the figures of the scenario's gains and of the designed ones, side by side
void print_figures(const GainFigures& a, const GainFigures& b, const Model& m, double settle) {
  const std::vector<std::string> outs = m.output_names();
  const auto& ins = m.input_names();
  auto row = [](const char* what, const std::string& x, const std::string& y) {
    std::printf("  %-44s %-26s %s\n", what, x.c_str(), y.c_str());
  };
  auto num = [](double v, int prec = 4) -> std::string {
    if (std::isnan(v)) return "-";  // a figure the runs did not define (an empty window)
    std::ostringstream o;
    o.precision(prec);
    o << v;
    return o.str();
  };
  row("", "scenario's gains", "designed");
  row("spectral radius at rest", num(a.spectral_radius, 6), num(b.spectral_radius, 6));
  row("slowest decay, 1/s", num(a.decay_rate), num(b.decay_rate));
  row("dominant mode", a.dominant_mode, b.dominant_mode);
  row("gain margin (gains x kappa stable for)",
      num(a.gain_margin_low, 3) + " .. " + num(a.gain_margin_high, 3),
      num(b.gain_margin_low, 3) + " .. " + num(b.gain_margin_high, 3));
  row("delay margin, samples", std::to_string(a.delay_margin), std::to_string(b.delay_margin));
  row("J_run from the initial offset", num(a.run_cost), num(b.run_cost));
  row("J_run with noise and delay (mean)", num(a.noise_cost), num(b.noise_cost));
  for (int k = 0; k < m.output_count(); ++k)
    row(("|error| of " + outs[k] + " after " + num(settle, 3) + " s, mm").c_str(),
        num(1e3 * a.output_error_peak[k], 3), num(1e3 * b.output_error_peak[k], 3));
  for (int k = 0; k < m.l(); ++k) {
    row(("range of " + ins[k] + ", N").c_str(),
        num(a.input_min[k], 4) + " .. " + num(a.input_max[k], 4),
        num(b.input_min[k], 4) + " .. " + num(b.input_max[k], 4));
    row(("  with noise: peak |" + ins[k] + "|, rms deviation, N").c_str(),
        num(a.noisy_input_peak[k], 4) + ", " + num(a.noisy_input_rms[k], 3),
        num(b.noisy_input_peak[k], 4) + ", " + num(b.noisy_input_rms[k], 3));
  }
  if (a.input_noise_std.size() && b.input_noise_std.size())
    std::printf("  noise gain at rest (input std, N):\n    scenario's: %s\n    designed:   %s\n",
                per_input(a.input_noise_std, ins, 3).c_str(),
                per_input(b.input_noise_std, ins, 3).c_str());
  if (!a.run_failure.empty()) std::printf("  scenario's gains: %s\n", a.run_failure.c_str());
  if (!b.run_failure.empty()) std::printf("  designed gains: %s\n", b.run_failure.c_str());
}

// The scenario with the command line's overrides applied; an option found wrong is named as
// typed.
scenario::ControlScenario with_overrides(const scenario::ControlScenario& base,
                                         const DesignOverrides& over) {
  scenario::DesignOptions o;
  if (over.method) o.method = parse_name<GainMethod>(*over.method, "--method");
  o.input_weight = over.input_weight;
  o.noise_weight = over.noise_weight;
  o.spectral_radius = over.spectral_radius;
  o.iterations = over.iterations;
  o.robust = over.robust;
  o.start = over.start.has_value();
  try {
    return scenario::with_options(base, o, cli::budget());
  } catch (const Error& e) {
    for (const auto& [field, option] : {std::pair{"input_weight", "--input-weight"},
                                        {"noise_weight", "--noise-weight"},
                                        {"spectral_radius", "--spectral-radius"},
                                        {"iterations", "--iterations"},
                                        {"start", "--start"},
                                        {"robust", "--robust"}})
      if (e.field() == field) throw Error(e.description(), option);
    throw;
  }
}

}  // namespace

int cmd_design_gains(const std::string& file, const std::string& out_file,
                     const DesignOverrides& over) {
  try {
    const scenario::ControlScenario s =
        with_overrides(scenario::load_control_scenario(file, cli::budget()), over);
    const bool lqr = s.design.method == GainMethod::Lqr;
    const bool scheduled = s.gain_schedule == GainSchedule::Desired;
    const Model& model = *s.model;
    Gains start;  // read first: a bad file fails before any work
    if (over.start) start = io::load_gains_file(*over.start, model.n(), model.l(), s.gain_schedule);
    std::string family;
    if (s.design.robust && s.design.noise_runs > 0) {
      SweepSettings w = scenario::design_family(s);
      w.runs = s.design.noise_runs;
      family =
          ", plants of the sweep's draws (parameter errors " + describe_parameter_errors(w) + ")";
      if (!lqr)
        for (const std::string& p : scenario::parameters_the_plant_ignores(s, w.parameters))
          std::cerr << "underact: note: the design's runs keep '" << p
                    << "' at the plant's own value: the plant does not follow the model's (a "
                       "MuJoCo plant's geometry is its XML's, its masses follow "
                       "plant.mujoco.bodies)\n";
    }
    const GainDesigner designer = scenario::gain_designer(s, cli::budget());
    const auto [A0, B0] = designer.structure_of(s.gains);
    const bool tty = isatty(2);
    if (tty) std::fprintf(stderr, "  evaluating the scenario's gains ...");
    const GainFigures before = designer.figures(A0, B0, true, s.gains.K_I);
    // the start: the scenario's gains, or a gains file (a continuation from another design)
    Eigen::MatrixXd As = A0, Bs = B0;
    if (over.start) {
      std::tie(As, Bs) = designer.structure_of(start);
      std::printf("starting from the gains of %s\n", over.start->c_str());
    }
    const auto t_start = std::chrono::steady_clock::now();
    if (tty && lqr) std::fprintf(stderr, "\r  the LQR design and its figures ...      ");
    const GainDesign d =
        lqr ? designer.design_lqr(scenario::lqr_family(s, designer.loop(), cli::budget()))
            : designer.design(As, Bs, [&](int it, double J, double rho) {
                if (tty && it < 0)
                  std::fprintf(stderr, "\r  stabilising first: rho = %.6f   ", rho);
                else if (tty)
                  std::fprintf(stderr, "\r  iteration %3d of at most %d: J = %.6g, rho = %.6f   ",
                               it + 1, s.design.iterations, J, rho);
              });
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (tty) std::fprintf(stderr, "\n");
    std::printf("gains designed for '%s' (dt = %g s): K_P = %s A, K_D = %s B, A and B %d x %d\n",
                s.name.c_str(), s.dt, scheduled ? "H(q^d)" : "H0", scheduled ? "H(q^d)" : "H0",
                model.l(), model.n());
    if (lqr)
      std::printf(
          "  method lqr: the LQR of the sampled plant at rest (the design point: stability.outputs "
          "at t = %g s), outputs weighted by W_y (rates W_y x %g s^2), inputs by W_u, every mode "
          "inside %g\n",
          s.t_start, s.design.rate_time * s.design.rate_time, s.design.spectral_radius);
    std::printf("  weights: %s\n", scenario::weights_text(s).c_str());
    if (lqr && scenario::lqr_along_path(s))
      std::printf(
          "  (a gains file holds one rest's gains; the scenario's own `gains: lqr` is designed "
          "along the whole task instead: docs/control.md, \"LQR along the path\")\n");
    if (lqr && !d.family_labels.empty()) {
      const SweepSettings fam = scenario::design_family(s);
      const auto worst = [](const std::vector<double>& r) {
        return *std::max_element(r.begin(), r.end());
      };
      std::string delays;
      for (int k : fam.delays) delays += (delays.empty() ? "" : ", ") + std::to_string(k);
      std::printf(
          "  over a family of %zu plants (every corner of %s, input delays %s): worst spectral "
          "radius at rest %.6f with the model's LQR, %.6f designed; family cost %.6g -> %.6g "
          "(%d iterations%s)\n",
          d.family_labels.size(), describe_parameter_errors(fam).c_str(), delays.c_str(),
          worst(d.family.radii_start), worst(d.family.radii), d.family.cost_start, d.family.cost,
          d.family.iterations, d.family.staged ? ", the bound approached in stages" : "");
    }
    if (lqr && d.K_I.size() > 0)
      std::printf(
          "  integral action: the outputs' integrated errors weighted by W_y / %g s^2, K_I %d x "
          "%d\n",
          s.design.integral_time * s.design.integral_time, model.l(), model.output_count());
    else
      std::printf(
          "  objective: J_run + %g x J_run(noise %g m, %g m/s, delay %d, %d runs%s), spectral "
          "radius < %g\n",
          s.design.noise_weight, s.design.position_noise, s.design.velocity_noise,
          s.design.delay_samples, s.design.noise_runs, family.c_str(), s.design.spectral_radius);
    print_figures(before, d.figures, model, s.design.settle_time);
    std::printf("  %d gains evaluated in %.1f s on %d threads\n", d.evaluations, secs,
                designer.threads());
    std::ostringstream comment;
    comment << "PD gains designed by `underact design-gains " << file << "`:\n"
            << "spectral radius " << d.figures.spectral_radius << " (scenario's "
            << before.spectral_radius << "), slowest decay " << d.figures.decay_rate << " 1/s,\n"
            << "gain margin x" << d.figures.gain_margin_low << " .. x" << d.figures.gain_margin_high
            << ", delay margin " << d.figures.delay_margin << " samples.\n"
            << "Use it in a scenario as  controller: {gains: {file: <this file>}}  (K_P, K_D: n x "
               "n,\n"
            << "N/m and N s/m in the coordinates' order; A, B: l x n with K_P = H0 A, K_D = H0 B;\n"
            << "with controller.gain_schedule: desired, A and B are read: K_P = H(q^d) A, K_D = "
               "H(q^d) B).";
    Gains written = designer.fixed_gains_of(d.A, d.B);
    written.K_I = d.K_I;
    const std::string text = io::gains_file_text(written, d.A, d.B, comment.str());
    if (out_file.empty()) {
      std::cout << text;
    } else {
      if (const auto dir = fs::path(out_file).parent_path(); !dir.empty())
        io::make_output_directory(dir.string());
      io::write_text_file(out_file, text);
      std::cout << "wrote " << out_file << "\n";
      json j;
      cli::add_record(j, scenario::design_record(s, before, d, secs));
      cli::write_json(fs::path(out_file).replace_extension(".json").string(), j);
    }
    // exit 1 when the designed loop is unstable or one of its runs failed (the file is written)
    return d.figures.spectral_radius < 1.0 && d.figures.run_failure.empty() ? int(cli::kOk)
                                                                            : int(cli::kRunFailed);
  } catch (...) {
    cli::rethrow_located(file);
  }
}
