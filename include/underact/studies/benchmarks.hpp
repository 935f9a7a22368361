#pragma once
/// \file studies/benchmarks.hpp
/// The closed-form inputs of the servo-constraint literature's benchmarks that ship as examples
/// (docs/closed_forms.md, "The rotary tower crane" and "The mass-spring chain"): the exact
/// inputs along the task's outputs, from the outputs' derivatives alone (both are flat), and
/// a feedforward run's error against them.

#include <Eigen/Core>

#include "underact/control/task.hpp"
#include "underact/model/taylor.hpp"
#include "underact/studies/feedforward.hpp"

namespace underact {

/// examples/tower_crane.yaml: the jib's inertia about the mast (kg m^2), the trolley's mass (kg),
/// the hoist drum's inertia (kg m^2) and radius (m), the load's mass (kg), the rope's length at
/// theta = 0 (m), gravity (m/s^2).
struct TowerCraneParameters {
  double J_jib = 50.0, m_t = 5.0, J_d = 0.01, r_d = 0.05, m_L = 2.0, offset = 1.0, g = 9.81;
};

/// The tower crane's exact inputs and what they follow from, at one time.
struct TowerCraneSolution {
  double tau = 0.0;                             ///< slew torque about the mast, N m
  double F_r = 0.0;                             ///< trolley drive along the jib, N
  double tau_d = 0.0;                           ///< hoist drum torque, N m
  double radius = 0.0, slew = 0.0, rope = 0.0;  ///< the trolley's radius (m), the jib's angle
                                                ///< (rad), the rope's length (m)
  double tension = 0.0;                         ///< N
};

/// The inputs that move the load along (x, y, z)(t) (each a Taylor series about t, m): the rope
/// points along the load's acceleration less gravity, the trolley where that line meets the jib's
/// plane z = 0, and the jib, trolley and drum balanced by the three inputs. Fails
/// (InfeasibleGeometry) where the load is not below the jib's plane or falls faster than g.
Status solve_tower_crane(const Taylor& x, const Taylor& y, const Taylor& z,
                         const TowerCraneParameters& p, TowerCraneSolution& out);

/// examples/mass_spring_chain.yaml: three masses m (kg) on a line, springs k (N/m) of rest length
/// L0 (m) between neighbours, the force on the first, the third's position the output.
struct SpringChainParameters {
  double m = 1.0, k = 100.0, L0 = 0.5;
};

/// The force on the first mass that moves the third along x3(t): F = 3 m x3'' + 4 m e x3''''
/// + m e^2 x3^(6), e = m / k (N).
double spring_chain_force(const Taylor& x3, const SpringChainParameters& p);

/// max_k |u_k,i - u_i(t_k)| / max_k |u_i(t_k)| for each input i of a feedforward run, against the
/// exact inputs `exact` (a row per time of the run, one column per input); NaN where the exact
/// inputs are.
Eigen::VectorXd relative_input_errors(const FeedforwardRun& run, const Eigen::MatrixXd& exact);

/// The exact inputs of the tower crane along `task` (its outputs x_L, y_L, z_L at indices x, y, z)
/// at the run's times, [tau, F_r, tau_d] per row; NaN rows where the closed form fails.
Eigen::MatrixXd tower_crane_inputs(const FeedforwardRun& run, const Task& task, int x, int y, int z,
                                   const TowerCraneParameters& p);
/// The exact force of the chain along `task` (its output x3 at index x3) at the run's times.
Eigen::MatrixXd spring_chain_inputs(const FeedforwardRun& run, const Task& task, int x3,
                                    const SpringChainParameters& p);

}  // namespace underact
