#include "underact/studies/closed_form_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "underact/dynamics/simulator.hpp"
#include "underact/studies/closed_form.hpp"

namespace underact {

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

// The jumps of the climber's velocity and acceleration at the path's joins (left and right
// limits).
void corner_jumps(const PathTrajectories& path, const ClosedFormGrid& s, ClosedFormTable& v) {
  int continuity = 0;
  const auto joins = path_corners(path, continuity);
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
    v.single_climber_acceleration_jump_max =
        std::max({v.single_climber_acceleration_jump_max, jump(al.x_cu, ar.x_cu, 2),
                  jump(al.y_cu, ar.y_cu, 2)});
    v.double_climber_velocity_jump_max = std::max(
        {v.double_climber_velocity_jump_max, jump(dl.x_cu, dr.x_cu, 1), jump(dl.y_cu, dr.y_cu, 1)});
    v.double_climber_acceleration_jump_max =
        std::max({v.double_climber_acceleration_jump_max, jump(dl.x_cu, dr.x_cu, 2),
                  jump(dl.y_cu, dr.y_cu, 2)});
  }
  v.corners = joins.size();
  v.path_continuity_at_corners = joins.empty() ? -1 : continuity;
}

}  // namespace

ClosedFormTable closed_form_table(const PathTrajectories& path, const ClosedFormGrid& s,
                                  RowSink* rows) {
  if (rows)
    rows->begin({"t",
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
  ClosedFormTable v;
  double fc_min = 1e300, fc1_min = 1e300, fc2_min = 1e300;
  const long n = std::lround((s.t_end - s.t_start) / s.dt);
  std::vector<double> row;
  for (long k = 0; k <= n; ++k) {
    const double t = s.t_start + k * s.dt;
    const PendulumPath p = path.at(t);
    if (!(std::isfinite(p.x.c[0]) && std::isfinite(p.y.c[0]) && std::isfinite(p.z.c[0]) &&
          std::isfinite(p.h_cc.c[0]))) {
      // a path that is not a number (a closed form's climber used as a path, beyond its end)
      v.status = Status::NonFinite;
      v.reason = "the path is not defined at t = " + fmt(t) + " s (its value is not a number)";
      break;
    }
    SinglePendulumSolution a;
    DoublePendulumSolution d;
    Status st = solve_single_pendulum(p, s.m_su, s.g, a);
    if (st != Status::Ok) v.reason = no_solution("single", st, p, s.g, t);
    if (st == Status::Ok && (st = solve_double_pendulum(p, s.m_su, s.m_cc, s.g, d)) != Status::Ok)
      v.reason = no_solution("double", st, p, s.g, t);
    if (st == Status::Ok &&
        !(std::isfinite(a.x_cu.c[0]) && std::isfinite(a.l.c[0]) && std::isfinite(a.F_c.c[0]) &&
          std::isfinite(d.x_cu.c[0]) && std::isfinite(d.l1.c[0]) && std::isfinite(d.l2.c[0]) &&
          std::isfinite(d.F_c1.c[0]) && std::isfinite(d.F_c2.c[0]))) {
      st = Status::NonFinite;
      v.reason = "the closed forms are not numbers at t = " + fmt(t) + " s";
    }
    if (st != Status::Ok) {
      v.status = st;
      break;
    }
    if (rows) {
      row = {t,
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
             d.F_x.c[0]};
      rows->row(row, Status::Ok);
    }
    v.single_vs_double_x_cu_abs_max =
        std::max(v.single_vs_double_x_cu_abs_max, std::abs(a.x_cu.c[0] - d.x_cu.c[0]));
    v.single_vs_double_y_cu_abs_max =
        std::max(v.single_vs_double_y_cu_abs_max, std::abs(a.y_cu.c[0] - d.y_cu.c[0]));
    fc_min = std::min(fc_min, a.F_c.c[0]);
    fc1_min = std::min(fc1_min, d.F_c1.c[0]);
    fc2_min = std::min(fc2_min, d.F_c2.c[0]);
  }
  v.single_F_c_min = fc_min;
  v.double_F_c1_min = fc1_min;
  v.double_F_c2_min = fc2_min;
  if (v.ok()) corner_jumps(path, s, v);
  return v;
}

DrivenPendulumRun driven_pendulum_run(const PathTrajectories& path, PendulumModel model,
                                      const ClosedFormGrid& s, const DrivenPlant& d,
                                      RowSink* rows) {
  const auto ff = pendulum_feedforward(model, path, s.m_su, s.m_cc, s.g);
  const Model plant = driven_double_pendulum(ff, d.m_cu, d.m_cc, s.m_su, s.g, s.t_start);
  SimulatorSettings st;
  st.substeps = d.substeps;
  Simulator sim(plant, st);
  sim.reset(plant.initial_positions(), plant.initial_velocities(), s.t_start);
  if (rows)
    rows->begin({"t", "p:x", "p:y", "p:z", "q:xs", "q:ys", "q:zs", "deviation", "q:xu", "q:yu",
                 "q:xc", "q:yc", "q:zc", "lambda:cable_1", "lambda:cable_2"});
  Eigen::VectorXd h(3);
  DrivenPendulumRun out;
  out.cable_tension_min = 1e300;
  const long n = std::lround((s.t_end - s.t_start) / s.dt);
  for (long k = 0; k <= n; ++k) {
    if (k > 0) {
      const Status st2 = sim.advance_to(Eigen::VectorXd(0), s.t_start + k * s.dt);
      if (st2 != Status::Ok) {
        out.status = st2;
        out.reason =
            std::string("open-loop plant stopped at t = ") + fmt(sim.t()) + " s: " + name_of(st2);
        break;
      }
    }
    const double t = sim.t();
    plant.output_values(sim.q(), h);
    const Eigen::Vector3d p(path.x->value(t), path.y->value(t), path.z->value(t));
    const double dev = (h - p).norm();
    out.deviation_max = std::max(out.deviation_max, dev);
    out.deviation_end = dev;
    const auto& q = sim.q();
    const auto& lam = sim.lambda();
    out.cable_tension_min = std::min({out.cable_tension_min, lam[3], lam[4]});
    if (rows)
      rows->row({t, p[0], p[1], p[2], h[0], h[1], h[2], dev, q[0], q[1], q[3], q[4], q[5], lam[3],
                 lam[4]},
                Status::Ok);
  }
  return out;
}

Record closed_form_record(const ClosedFormTable& r) {
  Record v;
  v.number("single_vs_double_x_cu_abs_max", r.single_vs_double_x_cu_abs_max);
  v.number("single_vs_double_y_cu_abs_max", r.single_vs_double_y_cu_abs_max);
  v.number("single_F_c_min", r.single_F_c_min);
  v.number("double_F_c1_min", r.double_F_c1_min);
  v.number("double_F_c2_min", r.double_F_c2_min);
  v.integer("corners", static_cast<long>(r.corners));
  if (r.path_continuity_at_corners < 0)
    v.number("path_continuity_at_corners", std::numeric_limits<double>::quiet_NaN());
  else
    v.integer("path_continuity_at_corners", r.path_continuity_at_corners);
  v.number("single_climber_acceleration_jump_max", r.single_climber_acceleration_jump_max);
  v.number("double_climber_velocity_jump_max", r.double_climber_velocity_jump_max);
  v.number("double_climber_acceleration_jump_max", r.double_climber_acceleration_jump_max);
  return v;
}

Record driven_run_record(const DrivenPendulumRun& r) {
  Record v;
  v.number("deviation_max_m", r.deviation_max);
  v.number("deviation_end_m", r.deviation_end);
  v.number("cable_tension_min_N", r.cable_tension_min);
  v.text("status", name_of(r.status));
  if (!r.ok()) v.text("reason", r.reason);
  return v;
}

}  // namespace underact
