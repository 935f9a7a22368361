// underact closed-form: the pendulum closed forms along a scenario's path, CSV + summary +
// plots, and optionally the open-loop runs of a position-controlled double-pendulum plant.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "underact/closed_form_table.hpp"
#include "underact/io/closed_form_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/locate.hpp"
#include "underact/io/text_file.hpp"
#include "underact/pendulum.hpp"
#include "underact/simulator.hpp"

namespace fs = std::filesystem;
using namespace underact;

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct RunOutcome {
  bool ok = true;
  std::string reason;
};

// The closed-form table of one path variant (closed_form_table.hpp) to `csv`; its figures
// into `v`.
RunOutcome write_closed_form_table(const io::ClosedFormScenario& s, const PathTrajectories& path,
                                   const std::string& csv, nlohmann::json& v) {
  io::CsvRowSink rows(csv, false);  // the table has no status column
  const ClosedFormTable r =
      closed_form_table(path, {s.m_su, s.m_cc, s.g, s.t_start, s.t_end, s.dt}, &rows);
  if (!r.ok) return {false, r.reason};
  v["single_vs_double_x_cu_abs_max"] = r.single_vs_double_x_cu_abs_max;
  v["single_vs_double_y_cu_abs_max"] = r.single_vs_double_y_cu_abs_max;
  v["single_F_c_min"] = r.single_F_c_min;
  v["double_F_c1_min"] = r.double_F_c1_min;
  v["double_F_c2_min"] = r.double_F_c2_min;
  v["corners"] = r.corners;
  v["path_continuity_at_corners"] = r.path_continuity_at_corners < 0
                                        ? nlohmann::json(nullptr)
                                        : nlohmann::json(r.path_continuity_at_corners);
  v["single_climber_acceleration_jump_max"] = r.single_climber_acceleration_jump_max;
  v["double_climber_velocity_jump_max"] = r.double_climber_velocity_jump_max;
  v["double_climber_acceleration_jump_max"] = r.double_climber_acceleration_jump_max;
  return {};
}

// Open-loop run of the position-controlled double pendulum plant fed by one closed form.
RunOutcome open_loop_run(const io::ClosedFormScenario& s, const PathTrajectories& path,
                         PendulumModel model, const std::string& csv, nlohmann::json& v) {
  const auto ff = pendulum_feedforward(model, path, s.m_su, s.m_cc, s.g);
  const Model plant =
      driven_double_pendulum(ff, s.plant_m_cu, s.plant_m_cc, s.m_su, s.g, s.t_start);
  SimulatorSettings st;
  st.substeps = s.substeps;
  Simulator sim(plant, st);
  sim.reset(plant.initial_positions(), plant.initial_velocities(), s.t_start);
  io::CsvWriter w(csv, {"t", "p:x", "p:y", "p:z", "q:xs", "q:ys", "q:zs", "deviation", "q:xu",
                        "q:yu", "q:xc", "q:yc", "q:zc", "lambda:cable_1", "lambda:cable_2"});
  Eigen::VectorXd h(3);
  double dev_max = 0.0, dev_end = 0.0, tension_min = 1e300;
  const long n = std::lround((s.t_end - s.t_start) / s.dt);
  RunOutcome out;
  for (long k = 0; k <= n; ++k) {
    if (k > 0) {
      const Status st2 = sim.advance(Eigen::VectorXd(0), s.dt);
      if (st2 != Status::Ok) {
        out = {false, std::string("open-loop plant stopped at t = ") + fmt(sim.t()) +
                          " s: " + to_string(st2)};
        break;
      }
    }
    const double t = sim.t();
    plant.outputs(sim.q(), h);
    const Eigen::Vector3d d(path.x->value(t), path.y->value(t), path.z->value(t));
    const double dev = (h - d).norm();
    dev_max = std::max(dev_max, dev);
    dev_end = dev;
    const auto& q = sim.q();
    const auto& lam = sim.lambda();
    tension_min = std::min({tension_min, lam[3], lam[4]});
    w.row(
        {t, d[0], d[1], d[2], h[0], h[1], h[2], dev, q[0], q[1], q[3], q[4], q[5], lam[3], lam[4]});
  }
  v["deviation_max_m"] = dev_max;
  v["deviation_end_m"] = dev_end;
  v["cable_tension_min_N"] = tension_min;
  if (!out.ok) v["status"] = out.reason;
  return out;
}

}  // namespace

int cmd_closed_form(const std::string& scenario, const std::string& out_dir) {
  const io::ClosedFormScenario s = io::load_closed_form_scenario(scenario);
  try {
    cli::checked_steps(s.t_start, s.t_end, s.dt, "closed_form.time.end", "closed_form.time.step");
  } catch (const Error& e) {
    throw io::locate_in_file(e, scenario);
  }
  io::make_output_directory(out_dir);
  nlohmann::json summary;
  summary["scenario"] = s.name;
  summary["m_su"] = s.m_su;
  summary["m_cc"] = s.m_cc;
  std::string status = "ok";
  for (size_t i = 0; i < s.shapes.size(); ++i) {
    const std::string tag = s.shapes[i].empty() ? "" : "_" + s.shapes[i];
    const std::string key = s.shapes[i].empty() ? "path" : s.shapes[i];
    nlohmann::json v;
    const std::string csv = (fs::path(out_dir) / ("closed_form" + tag + ".csv")).string();
    RunOutcome r = write_closed_form_table(s, s.paths[i], csv, v);
    std::cout << "wrote " << csv << "\n";
    if (!r.ok) {
      status = r.reason;
      summary[key] = v;
      break;
    }
    if (s.open_loop) {
      for (PendulumModel m : s.feedforward) {
        const std::string ff = m == PendulumModel::Single ? "single" : "double";
        const std::string ocsv =
            (fs::path(out_dir) / ("open_loop" + tag + "_" + ff + ".csv")).string();
        nlohmann::json o;
        RunOutcome ro = open_loop_run(s, s.paths[i], m, ocsv, o);
        v["open_loop_feedforward_" + ff] = o;
        std::cout << "wrote " << ocsv << " (max deviation "
                  << fmt(o["deviation_max_m"].get<double>()) << " m)\n";
        if (!ro.ok) status = ro.reason;
      }
    }
    summary[key] = v;
  }
  summary["status"] = status;
  cli::write_json((fs::path(out_dir) / "summary.json").string(), summary);
  cli::run_plot_script("plot_closed_form.py", {out_dir});
  if (status != "ok") {
    std::cerr << "underact: run stopped: " << status << "\n";
    return int(cli::kRunFailed);
  }
  return int(cli::kOk);
}
