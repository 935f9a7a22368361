#pragma once
/// \file dynamics/zero_dynamics.hpp
/// The internal dynamics of the servo outputs at a rest (docs/control.md, "Internal dynamics of
/// the servo outputs"): the motions the model may still make while its servo outputs are held
/// where they are, the inputs doing whatever holds them. Linearised about a configuration at
/// rest, they are the zero dynamics of the servo-constraint DAE: flat outputs have none (every
/// coordinate follows from the outputs algebraically), minimum-phase outputs stable ones (the
/// causal inverse converges), non-minimum-phase outputs unstable ones (it diverges).

#include <Eigen/Core>
#include <vector>

#include "underact/model/model.hpp"

namespace underact {

enum class InternalDynamics {
  Flat,             ///< none: the inverse is algebraic
  MinimumPhase,     ///< every eigenvalue in the open left half-plane
  Marginal,         ///< none growing, some on the imaginary axis (undamped or drifting)
  NonMinimumPhase,  ///< some eigenvalue in the right half-plane
};
/// "flat", "minimum phase", "marginal", "non-minimum phase".
const char* internal_dynamics_name(InternalDynamics kind);

struct ZeroDynamics {
  /// n - m - l: the motions the held outputs leave (those the inputs cannot reach, less the
  /// ones fixed algebraically, give the eigenvalues)
  int free_motions = 0;
  /// The finite eigenvalues of the linearised internal dynamics, 1/s.
  Eigen::VectorXcd eigenvalues;
  /// Each eigenvalue's motion in dq (n x eigenvalues, unit largest entry); empty where the
  /// internal dynamics have algebraic parts (a singular mass of the internal motions).
  Eigen::MatrixXcd modes;
  /// The motions that hold the outputs, orthonormal (n x free_motions): dq = motions zeta.
  Eigen::MatrixXd motions;
  /// Each eigenvalue's internal state [zeta; zeta'] (2 free_motions x eigenvalues, scaled as its
  /// mode); empty with the modes.
  Eigen::MatrixXcd mode_states;
  InternalDynamics kind = InternalDynamics::Flat;
  /// The largest real part of the eigenvalues, 1/s (0 when flat).
  double growth_rate() const;
};

/// The zero dynamics about q0 at rest with inputs u0 and multipliers lambda0 (a static
/// equilibrium): with dq = N eta on the constraints' tangent space (linearise), the outputs
/// held (A_h N eta = 0: eta = Z zeta) and the equations the inputs cannot reach (W^T N^T H = 0),
/// W^T (M_r Z zeta'' + C_r Z zeta' + K_r Z zeta) = 0. An eigenvalue with |Re| at most
/// `tolerance` (1/s) is on the axis. Throws underact::Error when the outputs are not l
/// independent ones on the tangent space or the inputs not l independent ones there.
ZeroDynamics zero_dynamics(const Model& model, const VecIn& q0, const VecIn& u0,
                           const VecIn& lambda0, double tolerance = 1e-6);

}  // namespace underact
