#pragma once
/// \file studies/closed_form_table.hpp
/// The single and double pendulum closed forms (closed_form.hpp) tabulated along a path of the
/// swinging unit, with the figures that compare them and the jumps of the climber's motion at
/// the path's joins: `underact closed-form`'s table, as a library call.

#include <cstddef>
#include <string>

#include "underact/core/record.hpp"
#include "underact/core/table.hpp"
#include "underact/studies/pendulum.hpp"

namespace underact {

/// The masses, gravity and time grid of a table.
struct ClosedFormGrid {
  double m_su = 5.0, m_cc = 0.5, g = 9.81;       ///< kg, kg, m/s^2
  double t_start = 0.0, t_end = 0.0, dt = 0.01;  ///< s
};

/// What a table found (lengths m, forces N, velocities m/s, accelerations m/s^2).
struct ClosedFormTable {
  Status status = Status::Ok;  ///< why it stopped (no_solution, infeasible_geometry, ...)
  bool ok() const { return status == Status::Ok; }
  std::string reason;  ///< the first instant where a model has no solution, and why
  double single_vs_double_x_cu_abs_max = 0.0, single_vs_double_y_cu_abs_max = 0.0;
  double single_F_c_min = 0.0, double_F_c1_min = 0.0, double_F_c2_min = 0.0;
  std::size_t corners = 0;              ///< joins of the path's pieces
  int path_continuity_at_corners = -1;  ///< the least continuity order there (-1: no joins)
  double single_climber_acceleration_jump_max = 0.0;
  double double_climber_velocity_jump_max = 0.0, double_climber_acceleration_jump_max = 0.0;
};

/// Tabulates both closed forms on the grid; stops at the first instant where either has no
/// solution. Columns: t, p:x, p:y, p:z, p:h_cc, single:x_cu, single:y_cu, single:l, single:F_c,
/// double:x_cc, double:y_cc, double:z_cc, double:x_cu, double:y_cu, double:l1, double:l2,
/// double:F_c1, double:F_c2, the climber's velocities and accelerations (single:vx_cu ...
/// double:ax_cc) and the horizontal climber forces single:F_x, double:F_x.
ClosedFormTable closed_form_table(const PathTrajectories& path, const ClosedFormGrid& grid,
                                  RowSink* rows = nullptr);
/// A table's figures under their names (the closed-form summary's, per path shape).
Record closed_form_record(const ClosedFormTable& table);

/// The Section 7 experiment's open-loop run: a double-pendulum plant whose climber and winches
/// follow one closed form's trajectories (pendulum_feedforward, driven_double_pendulum) from
/// t_start, sampled on the grid; how far the swinging unit strays from the path.
struct DrivenPendulumRun {
  Status status = Status::Ok;  ///< the plant's status where it stopped
  bool ok() const { return status == Status::Ok; }
  std::string reason;              ///< why the plant stopped (empty: it reached t_end)
  double deviation_max = 0.0;      ///< max |SU - path|, m
  double deviation_end = 0.0;      ///< at the last instant, m
  double cable_tension_min = 0.0;  ///< the least tension of the two cables, N
};
/// The plant's masses: the climber's (prescribed: only conditioning) and the connector's, kg.
struct DrivenPlant {
  double m_cu = 1.0, m_cc = 0.5;
  int substeps = 10;  ///< RK4 steps per sampling period
};
/// Columns: t, p:x, p:y, p:z (the path), q:xs, q:ys, q:zs (the swinging unit), deviation, q:xu,
/// q:yu (the climber), q:xc, q:yc, q:zc (the connector), lambda:cable_1, lambda:cable_2.
DrivenPendulumRun driven_pendulum_run(const PathTrajectories& path, PendulumModel feedforward,
                                      const ClosedFormGrid& grid, const DrivenPlant& plant,
                                      RowSink* rows = nullptr);
/// A run's figures under their names: deviation_max_m, deviation_end_m, cable_tension_min_N,
/// and status (the reason) when the plant stopped.
Record driven_run_record(const DrivenPendulumRun& run);

}  // namespace underact
