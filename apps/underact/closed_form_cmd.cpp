// underact closed-form: the pendulum closed forms along a scenario's path, CSV + summary +
// plots, and optionally the open-loop runs of a position-controlled double-pendulum plant.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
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

// Corners of the path: every axis's breakpoints, with the smallest continuity order there.
std::vector<double> path_corners(const PathTrajectories& p, int& continuity) {
  std::vector<double> b;
  continuity = kMaxDerivative;
  for (const auto& axis : {p.x, p.y, p.z, p.h_cc}) {
    const auto v = axis->breakpoints();
    b.insert(b.end(), v.begin(), v.end());
  }
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  for (double t : b)
    for (const auto& axis : {p.x, p.y, p.z, p.h_cc})
      continuity = std::min(continuity, axis->continuity_at(t));
  return b;
}

struct RunOutcome {
  bool ok = true;
  std::string reason;
};

// Why a pendulum model has no solution at t: the geometry (checked first, as the solvers do)
// or a cable that would have to push.
std::string no_solution(const char* model, Status st, const PendulumPath& p, double g, double t) {
  std::string why;
  if (st == Status::InfeasibleGeometry) {
    if (!(p.z.c[0] < 0.0))
      why = "the swinging unit is not below the ceiling (z = " + fmt(p.z.c[0]) + " m >= 0)";
    else if (!(p.h_cc.c[0] > 0.0))
      why = "the cable connector is not above the swinging unit (h_cc = " + fmt(p.h_cc.c[0]) +
            " m <= 0)";
    else
      why = "the cable connector is not below the ceiling (z + h_cc = " +
            fmt(p.z.c[0] + p.h_cc.c[0]) + " m >= 0)";
    return std::string(model) + " pendulum: an impossible geometry at t = " + fmt(t) + " s: " + why;
  }
  return std::string(model) + " pendulum: a cable would go slack at t = " + fmt(t) +
         " s (required z'' + g = " + fmt(p.z.derivative(2) + g) + " m/s^2; cables only pull)";
}

// The closed-form table of one path variant; fills `v` with its figures.
RunOutcome closed_form_table(const io::ClosedFormScenario& s, const PathTrajectories& path,
                             const std::string& csv, nlohmann::json& v) {
  io::CsvWriter w(csv, {"t",
                        "p:x",
                        "p:y",
                        "p:z",
                        "p:h_cc",
                        "single:x_cu",
                        "single:y_cu",
                        "single:l",
                        "single:F_c",
                        "double:x_cc",
                        "double:y_cc",
                        "double:z_cc",
                        "double:x_cu",
                        "double:y_cu",
                        "double:l1",
                        "double:l2",
                        "double:F_c1",
                        "double:F_c2",
                        "single:vx_cu",
                        "single:vy_cu",
                        "single:ax_cu",
                        "single:ay_cu",
                        "double:vx_cu",
                        "double:vy_cu",
                        "double:ax_cu",
                        "double:ay_cu",
                        "double:vx_cc",
                        "double:ax_cc",
                        "single:F_x",
                        "double:F_x"});
  double diff_x = 0, diff_y = 0, fc_min = 1e300, fc1_min = 1e300, fc2_min = 1e300;
  const long n = std::lround((s.t_end - s.t_start) / s.dt);
  for (long k = 0; k <= n; ++k) {
    const double t = s.t_start + k * s.dt;
    const PendulumPath p = path.at(t);
    SinglePendulumSolution a;
    DoublePendulumSolution d;
    if (const Status st = solve_single_pendulum(p, s.m_su, s.g, a); st != Status::Ok)
      return {false, no_solution("single", st, p, s.g, t)};
    if (const Status st = solve_double_pendulum(p, s.m_su, s.m_cc, s.g, d); st != Status::Ok)
      return {false, no_solution("double", st, p, s.g, t)};
    w.row({t,
           p.x.c[0],
           p.y.c[0],
           p.z.c[0],
           p.h_cc.c[0],
           a.x_cu.c[0],
           a.y_cu.c[0],
           a.l.c[0],
           a.F_c.c[0],
           d.x_cc.c[0],
           d.y_cc.c[0],
           d.z_cc.c[0],
           d.x_cu.c[0],
           d.y_cu.c[0],
           d.l1.c[0],
           d.l2.c[0],
           d.F_c1.c[0],
           d.F_c2.c[0],
           a.x_cu.derivative(1),
           a.y_cu.derivative(1),
           a.x_cu.derivative(2),
           a.y_cu.derivative(2),
           d.x_cu.derivative(1),
           d.y_cu.derivative(1),
           d.x_cu.derivative(2),
           d.y_cu.derivative(2),
           d.x_cc.derivative(1),
           d.x_cc.derivative(2),
           a.F_x.c[0],
           d.F_x.c[0]});
    diff_x = std::max(diff_x, std::abs(a.x_cu.c[0] - d.x_cu.c[0]));
    diff_y = std::max(diff_y, std::abs(a.y_cu.c[0] - d.y_cu.c[0]));
    fc_min = std::min(fc_min, a.F_c.c[0]);
    fc1_min = std::min(fc1_min, d.F_c1.c[0]);
    fc2_min = std::min(fc2_min, d.F_c2.c[0]);
  }
  v["single_vs_double_x_cu_abs_max"] = diff_x;
  v["single_vs_double_y_cu_abs_max"] = diff_y;
  v["single_F_c_min"] = fc_min;
  v["double_F_c1_min"] = fc1_min;
  v["double_F_c2_min"] = fc2_min;

  // Jumps of the climber's velocity and acceleration at the path's joins (left/right limits).
  int continuity = 0;
  const auto joins = path_corners(path, continuity);
  double s_acc = 0, d_vel = 0, d_acc = 0;
  for (double t : joins) {
    SinglePendulumSolution al, ar;
    DoublePendulumSolution dl, dr;
    if (solve_single_pendulum(path.at(t, true), s.m_su, s.g, al) != Status::Ok ||
        solve_single_pendulum(path.at(t, false), s.m_su, s.g, ar) != Status::Ok ||
        solve_double_pendulum(path.at(t, true), s.m_su, s.m_cc, s.g, dl) != Status::Ok ||
        solve_double_pendulum(path.at(t, false), s.m_su, s.m_cc, s.g, dr) != Status::Ok)
      continue;
    auto jump = [](const Taylor& l, const Taylor& r, int k) {
      return std::abs(l.derivative(k) - r.derivative(k));
    };
    s_acc = std::max({s_acc, jump(al.x_cu, ar.x_cu, 2), jump(al.y_cu, ar.y_cu, 2)});
    d_vel = std::max({d_vel, jump(dl.x_cu, dr.x_cu, 1), jump(dl.y_cu, dr.y_cu, 1)});
    d_acc = std::max({d_acc, jump(dl.x_cu, dr.x_cu, 2), jump(dl.y_cu, dr.y_cu, 2)});
  }
  v["corners"] = joins.size();
  v["path_continuity_at_corners"] =
      joins.empty() ? nlohmann::json(nullptr) : nlohmann::json(continuity);
  v["single_climber_acceleration_jump_max"] = s_acc;
  v["double_climber_velocity_jump_max"] = d_vel;
  v["double_climber_acceleration_jump_max"] = d_acc;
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
    RunOutcome r = closed_form_table(s, s.paths[i], csv, v);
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
