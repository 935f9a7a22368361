#pragma once
/// \file studies/feedforward.hpp
/// Feedforward runs and their accuracy against closed forms: the controller stepped with the
/// measurement equal to its own desired state (the PD terms of (33) vanish), every step kept.
/// The convergence studies of the discretisations (docs/control.md, "Discretisation") and
/// their tests measure with these.

#include <Eigen/Core>
#include <vector>

#include "underact/control/inverse_dynamics.hpp"
#include "underact/studies/climber_reference.hpp"
#include "underact/studies/closed_form.hpp"

namespace underact {

struct FeedforwardRun {
  Status status = Status::Ok;  ///< Ok, or the status of the step that failed (the run ends)
  std::vector<double> t;       ///< t0, t0 + h, ...
  /// one row per time: desired positions, velocities, inputs, multipliers
  Eigen::MatrixXd q, v, u, lambda;
  /// the largest condition estimate of the scaled Newton matrix over the steps (pivot ratio of
  /// its LU, InverseDynamicsReport::condition)
  double max_condition = 0.0;
};

/// Initialises `controller` at t0 (throws underact::Error if the start fails) and steps it to
/// t_end.
FeedforwardRun run_feedforward(InverseDynamicsSolver& controller, double t0, double t_end);

/// max over the run of |q_climber - x_cu| with x_cu the double-pendulum closed form (20)-(26)
/// along the task's outputs x, z, h_cc (indices); NaN where the closed form has no solution.
double climber_closed_form_error(const FeedforwardRun& run, const Task& task, int climber, int x,
                                 int z, int h_cc, double m_su, double m_cc, double g);
/// The spatial form: max over the run of the distance in the ceiling plane between the climber
/// (coordinates climber_x, climber_y) and (x_cu, y_cu) along the outputs x, y, z, h_cc.
double climber_closed_form_error(const FeedforwardRun& run, const Task& task, int climber_x,
                                 int climber_y, int x, int y, int z, int h_cc, double m_su,
                                 double m_cc, double g);

/// The overhead crane of examples/overhead_crane.yaml: inputs [F_t, tau], the load's outputs.
struct CraneParameters {
  double m_t = 5.0, J = 0.01, r = 0.05, m_L = 2.0, g = 9.81;
};
struct CraneInputError {
  /// max_k |u_k - u(t_k)| / max_k |u(t_k)|, u the closed form (solve_crane), the larger of F_t's
  /// and tau's
  double relative = 0.0;
  /// the largest second difference |F_t,k+1 - 2 F_t,k + F_t,k-1| within [t_a, t_b], N: a smooth
  /// force gives h^2 |F_t''|, round-off noise shows as itself
  double roughness = 0.0;
};
CraneInputError crane_input_error(const FeedforwardRun& run, const Task& task, int x, int z,
                                  const CraneParameters& p, double t_a, double t_b);

}  // namespace underact
