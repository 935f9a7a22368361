#pragma once
// Private: the consistent start of the inverse-dynamics solvers (docs/control.md,
// "Initialisation"). Both formulations start from quasi-static solutions: the equations of
// motion and the constraints solved for the unknown positions, inputs and multipliers with
// the accelerations given. Here the accelerations come from the solutions themselves.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "underact/model/model.hpp"

namespace underact {
struct Task;
}

namespace underact::detail {

/// The velocities and accelerations (n each) a quasi-static solution is taken with.
struct Motion {
  Eigen::VectorXd v, a;
};

/// One formulation's quasi-static problem.
struct StartProblem {
  /// Solves the quasi-static equations at t with the velocities and accelerations `motion`
  /// (the velocities enter through the force elements' dampers), from the start `w`; returns
  /// the solution (throws underact::Error if it does not converge).
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& w, const Motion& motion)> solve;
  /// The positions q (n) of a solution w at t.
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& w)> positions;
  /// Velocity and acceleration estimates (n each) made consistent at t with the positions q:
  /// the prescribed components (controlled coordinates, or the outputs' directions) set from
  /// the task, the rest corrected by the least change that keeps the constraints at velocity
  /// and acceleration level. Returns the corrected velocities and accelerations.
  std::function<Motion(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& a)>
      consistent;
};

/// The full formulation's quasi-static problem: w = (q, u, lambda) from the equations of
/// motion with the given velocities and accelerations, phi = 0 and h(q) = p(t) (n + m + l
/// equations and unknowns); the estimates made consistent with [Phi_q; A_h] v = [-phi_t; p'] and
/// [Phi_q; A_h] a = [-gamma; p''] by the least change. `model` and `task` must outlive it.
StartProblem full_start_problem(const Model& model, const Task& task);

/// Quasi-static solutions at t0 + j h, j = -back .. 2 (index `back` is t0; back >= 2), each with
/// accelerations from the second differences of the stencil's own positions (one-sided
/// extrapolations at its ends) made consistent at its own time. In the middle of a motion the
/// uncontrolled coordinates accelerate (a trolley under a swinging load); their positions depend on
/// the accelerations of others only along a chain of bounded depth (the climber on the connector's,
/// the connector on the swinging unit's), so `passes` passes settle the centre to O(h^2).
std::vector<Eigen::VectorXd> start_stencil(const StartProblem& p, double t0, double h,
                                           const Eigen::VectorXd& guess, int back = 2,
                                           int passes = 4);

/// Damped Newton for a square or least-squares system sys(w, F, J) (allocating; used once per
/// start): equilibrated least-squares steps, halved until the scaled residual decreases.
/// Throws underact::Error (field "task") naming `what` if it does not converge.
Eigen::VectorXd solve_start_system(
    Eigen::VectorXd w,
    const std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::MatrixXd&)>& sys,
    const std::string& what);

/// F.head(n) -= Q_e(q, v) and K2 += dQ_e/dq, where the quasi-static equations have
/// - Q_g - H u and their derivative d(H u)/dq: the force elements at the motion's velocities.
void subtract_passive_forces(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                             Eigen::VectorXd& F, Eigen::MatrixXd& K2);

/// The least-squares correction dx of minimum norm with A dx = r (zero when A has no rows).
Eigen::VectorXd min_norm_correction(const Eigen::MatrixXd& A, const Eigen::VectorXd& r);

}  // namespace underact::detail
