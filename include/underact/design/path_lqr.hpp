#pragma once
/// \file design/path_lqr.hpp
/// The LQR along the whole task (docs/control.md, "LQR along the path"): the finite-horizon
/// discrete Riccati recursion, backward in time, on the sampled plant linearised along the
/// nominal motion (control/plant_along_path.hpp), its end the stationary LQR of the last
/// instant; the gains of each instant mapped onto the controller's structure as at rest
/// (lqr.hpp), stored as a GainPath the controller's step reads without allocating.

#include <Eigen/Core>

#include "underact/control/gains.hpp"
#include "underact/control/plant_along_path.hpp"
#include "underact/design/lqr.hpp"

namespace underact {

/// What the recursion found, for the reports.
struct PathLqrReport {
  int instants = 0;
  long steps = 0;  ///< Riccati steps taken (one per sampling period of the horizon)
  /// the largest change of the state feedback between two neighbouring instants, relative to
  /// the larger of the two (in the descriptor coordinates: A, B)
  double largest_relative_change = 0.0;
  double largest_change_t = 0.0;
};

/// The gains along the path for the weights `w` (integral action when w.integral_time > 0)
/// and the prescribed degree of stability rho (the recursion on the plant scaled by 1/rho, as
/// at rest): at step k from the end backward, with the plant of the instant whose interval
/// holds k (held between instants, its coordinates carried to the next instant's at its end),
///   F_k = (R + B^T P_{k+1} B)^-1 B^T P_{k+1} A,   P_k = Q + A^T P_{k+1} (A - B F_k),
/// from P_K the stabilising solution of the last instant's Riccati equation. `A_h` is the
/// model's output matrix. Throws underact::Error (field "design") when the last instant has
/// no stabilising solution or the recursion leaves finite numbers.
GainPath path_lqr(const PlantAlongPath& along, const Eigen::MatrixXd& A_h, const LqrWeights& w,
                  double rho, PathLqrReport* report = nullptr);

/// Gains of a path: scheduled (K_P = K_D = 0 n x n), A, B and K_I its first instant's.
Gains gains_along(const GainPath& path, int n);

}  // namespace underact
