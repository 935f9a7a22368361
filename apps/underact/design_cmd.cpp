// underact design-gains: PD gains from the model (gain_design.hpp), their figures beside the
// scenario's own, and a gains file the scenario can use (`gains: {file: ...}`).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/gain_design.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/stability.hpp"

namespace fs = std::filesystem;
using namespace underact;

namespace {

std::string matrix_yaml(const Eigen::MatrixXd& M) {
  std::ostringstream o;
  o.precision(10);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    o << "  - [";
    for (Eigen::Index j = 0; j < M.cols(); ++j) o << (j ? ", " : "") << M(i, j);
    o << "]\n";
  }
  return o.str();
}

std::string noise_text(const Eigen::VectorXd& v, const Model& m) {
  std::ostringstream o;
  o.precision(3);
  for (int k = 0; k < v.size(); ++k) o << (k ? ", " : "") << m.input_names()[k] << " " << v[k];
  return o.str();
}

void print_figures(const char* label, const GainFigures& f, const Model& m) {
  std::printf("  %-9s spectral radius %.6f (slowest decay %.3f 1/s), LQ cost %.4g\n", label,
              f.spectral_radius, f.decay_rate, f.lq_cost);
  if (f.input_noise_std.size())
    std::printf("            input noise std at rest (N): %s\n",
                noise_text(f.input_noise_std, m).c_str());
  if (f.task_noise_std.size())
    std::printf("            largest input noise std along the task (N): %s\n",
                noise_text(f.task_noise_std, m).c_str());
  std::printf("            trajectory cost %.4g\n", f.trajectory_cost);
  std::printf("            gain margin x%.3f .. x%.3f%s, delay margin %d sample%s\n",
              f.gain_margin_low, f.gain_margin_high, f.gain_margin_high >= 64 ? " (or more)" : "",
              f.delay_margin, f.delay_margin == 1 ? "" : "s");
}

}  // namespace

int cmd_design_gains(const std::string& scenario, const std::string& out_file) {
  try {
    const io::ControlScenario s = io::load_control_scenario(scenario);
    const Model& model = *s.model;
    Task rest = s.task;
    for (int k = 0; k < model.output_count(); ++k)
      rest.outputs[k] = constant(s.stability_outputs[k]);
    Simulator plant(*s.plant_model, s.plant);
    GainDesigner designer(
        model, [&](const Task& t, const Gains& g) { return io::make_solver(s, t, g, s.dt); }, plant,
        rest, s.task, s.gain_configuration, s.gains, s.dt, s.t_start, s.loop.t_end,
        s.initial_offset, s.design);
    const auto [A0, B0] = designer.structure_of(s.gains);
    const GainFigures before = designer.figures(A0, B0, true);
    const bool tty = isatty(2);
    const GainDesign d = designer.design(A0, B0, [&](int stage, int it, double J, double rho) {
      if (tty)
        std::fprintf(stderr, "\r  stage %d, iteration %3d: J = %.6g, rho = %.6f   ", stage, it, J,
                     rho);
    });
    if (tty) std::fprintf(stderr, "\n");
    std::printf("gains designed for '%s' (dt = %g s): K_P = H0 A, K_D = H0 B, A and B %d x %d\n",
                s.name.c_str(), s.dt, model.l(), model.n());
    std::printf(
        "  objective: spectral radius < %g, LQ weights on the outputs and inputs, noise "
        "%g m, %g m/s (weight %g)\n",
        s.design.spectral_radius, s.design.position_noise, s.design.velocity_noise,
        s.design.noise_weight);
    print_figures("scenario", before, model);
    print_figures("designed", d.figures, model);
    std::printf("  %d linearisations of the controller\n", d.evaluations);
    std::ostringstream y;
    y << "# PD gains designed by `underact design-gains " << scenario << "`:\n"
      << "# spectral radius " << d.figures.spectral_radius << " (scenario's "
      << before.spectral_radius << "), slowest decay " << d.figures.decay_rate << " 1/s,\n"
      << "# gain margin x" << d.figures.gain_margin_low << " .. x" << d.figures.gain_margin_high
      << ", delay margin " << d.figures.delay_margin << " samples.\n"
      << "# Use it in a scenario as  controller: {gains: {file: <this file>}}  (K_P, K_D: n x n,\n"
      << "# N/m and N s/m in the coordinates' order; A, B: l x n with K_P = H0 A, K_D = H0 B).\n"
      << "K_P:\n"
      << matrix_yaml(d.gains.K_P) << "K_D:\n"
      << matrix_yaml(d.gains.K_D) << "A:\n"
      << matrix_yaml(d.A) << "B:\n"
      << matrix_yaml(d.B);
    if (out_file.empty()) {
      std::cout << y.str();
    } else {
      if (const auto dir = fs::path(out_file).parent_path(); !dir.empty())
        io::make_output_directory(dir.string());
      io::write_text_file(out_file, y.str());
      std::cout << "wrote " << out_file << "\n";
    }
    return d.figures.spectral_radius < 1.0 ? int(cli::kOk) : int(cli::kRunFailed);
  } catch (const io::OutputError&) {
    throw;
  } catch (const Error& e) {
    throw io::locate_in_file(e, scenario);
  }
}
