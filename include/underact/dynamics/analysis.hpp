#pragma once
/// \file dynamics/analysis.hpp
/// Static equilibrium and linearisation of a Model about a configuration.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "underact/model/model.hpp"

namespace underact {

/// Inputs and multipliers that hold a configuration at rest.
struct Equilibrium {
  Eigen::VectorXd u;       ///< inputs (l)
  Eigen::VectorXd lambda;  ///< multipliers (m)
  double residual = 0.0;   ///< |Q_g + H u - Phi_q^T lambda| (N); ~0 when the rest is possible
  int rank = 0;            ///< rank of [H, -Phi_q^T]; l + m when (u, lambda) is unique
  /// The cable (tension-only input) the least-squares inputs ask to push, -1 if none.
  int slack_input = -1;
  /// Whether the inputs hold the configuration: the residual at round-off (relative 1e-9 of
  /// |Q_g|) and no cable asked to push. When false, no equilibrium exists there and u, lambda
  /// are only the least-squares fit.
  bool holds = false;
};

/// Solves Q_g + H(q) u - Phi_q(q)^T lambda = 0 for (u, lambda) in the least-squares sense
/// (equation (6) with q'' = 0); a model without inputs and constraints has none to solve for.
/// A residual above round-off, or a cable that would have to push, means that no input holds q
/// at rest (Equilibrium::holds).
Equilibrium static_equilibrium(const Model& model, const VecIn& q);

/// An orthonormal basis of ker Phi_q(q) at t (n x (n - m), from the SVD; the identity without
/// constraints): the tangent coordinates of the constraint manifold at q.
Eigen::MatrixXd tangent_basis(const Model& model, const VecIn& q, double t);

/// Linearisation of (6)-(7) about a configuration q0 at rest with inputs held at u0 and
/// multipliers lambda0: on the constraint manifold, with dq = N eta (N an orthonormal basis of
/// ker Phi_q), N^T M N eta'' + N^T C N eta' + N^T K N eta = 0, K = d(Phi_q^T lambda0)/dq -
/// d(H u0)/dq - dQ_e/dq and C = -dQ_e/dq' (the force elements' stiffness and damping).
struct Linearisation {
  Eigen::MatrixXd N;                         ///< n x (n - m) null-space basis
  Eigen::MatrixXd mass, stiffness, damping;  ///< reduced N^T M N, N^T K N and N^T C N
  Eigen::MatrixXd A;                         ///< first-order state matrix (2(n-m) square)
  Eigen::VectorXcd eigenvalues;              ///< eigenvalues of A (1/s)
  Eigen::MatrixXcd mode_shapes;              ///< n x 2(n-m): each eigenvector mapped back to dq
  /// Per eigenvalue: zero within round-off. A p-fold zero eigenvalue of a defective A (a free
  /// motion: a free-flying body's drift, a tilt that turns its thrust) is computed as p values
  /// of equal modulus delta^(1/p) |A|, delta the relative round-off of A; a group of p
  /// eigenvalues of one modulus rho is taken as zero when rho <= (1e4 eps)^(1/p) |A|_1
  /// (docs/model.md, "Zero eigenvalues split by round-off").
  std::vector<bool> zero_within_round_off;
  /// Largest real part of the eigenvalues (1/s), as computed (NaN without eigenvalues).
  double max_real_part() const;
  /// Index of the eigenvalue with the largest real part.
  int dominant() const;
  /// The largest real part of the eigenvalues that are not zero within round-off (1/s; 0 when
  /// all are, NaN without eigenvalues): positive means exponential growth.
  double growth_rate() const;
  /// How many eigenvalues are zero within round-off.
  int round_off_zeros() const;
};

/// Which of the eigenvalues `ev` are zero within round-off (Linearisation::zero_within_round_off)
/// for a matrix of norm `scale`: each group of p of one modulus rho (equal to 1e-3 relative)
/// with rho <= (relative)^(1/p) scale, relative = 1e4 eps unless given.
std::vector<bool> round_off_zero_eigenvalues(
    const Eigen::VectorXcd& ev, double scale,
    double relative = 1e4 * std::numeric_limits<double>::epsilon());

Linearisation linearise(const Model& model, const VecIn& q0, const VecIn& u0, const VecIn& lambda0);

/// The model's initial configuration projected onto phi = 0, the inputs that hold it at rest,
/// and the open-loop linearisation with them held constant (`underact equilibrium`); without an
/// equilibrium (Equilibrium::holds false) there is no linearisation (no eigenvalues).
struct RestAnalysis {
  Eigen::VectorXd q;  ///< the projected initial positions (n), m
  Equilibrium equilibrium;
  Linearisation linearisation;
};
/// Throws underact::Error if the initial positions cannot be projected onto the constraints.
RestAnalysis analyse_initial_rest(const Model& model);

}  // namespace underact
