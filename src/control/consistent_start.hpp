#pragma once
// Private: the consistent start of the inverse-dynamics solvers (docs/control.md,
// "Initialisation"). Both formulations start from quasi-static solutions: the equations of
// motion and the constraints solved for the unknown positions, inputs and multipliers with
// the accelerations given. Here the accelerations come from the solutions themselves.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace underact::detail {

/// One formulation's quasi-static problem.
struct StartProblem {
  /// Solves the quasi-static equations at t with the accelerations `acc` (n), from the start
  /// `w`; returns the solution (throws underact::Error if it does not converge).
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& w, const Eigen::VectorXd& acc)>
      solve;
  /// The positions q (n) of a solution w at t.
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& w)> positions;
  /// Velocity and acceleration estimates (n each) made consistent at t with the positions q:
  /// the prescribed components (controlled coordinates, or the outputs' directions) set from
  /// the task, the rest corrected by the least change that keeps the constraints at velocity
  /// and acceleration level. Returns the accelerations.
  std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& a)>
      consistent;
};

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

/// The least-squares correction dx of minimum norm with A dx = r (zero when A has no rows).
Eigen::VectorXd min_norm_correction(const Eigen::MatrixXd& A, const Eigen::VectorXd& r);

}  // namespace underact::detail
