#pragma once
/// \file control/gains.hpp
/// The PD gains of the control law (33): K_P and K_D, and the paper's way of making them from
/// the input matrix at a configuration.

#include "underact/model/model.hpp"

namespace underact {

/// PD gains of (33), n x n each (units N/m and N s/m on position coordinates).
struct Gains {
  Eigen::MatrixXd K_P, K_D;
};

/// K_P = H0 diag(P) Ktilde, K_D = H0 diag(D) Ktilde (the paper, after (51)), H0 the
/// input matrix at the configuration q0. P, D have l entries (a single entry is broadcast),
/// Ktilde is l x n.
Gains gains_from_ktilde(const Model& model, const VecIn& q0, const Eigen::VectorXd& P,
                        const Eigen::VectorXd& D, const Eigen::MatrixXd& Ktilde);

/// Zero gains (n x n): the feedforward alone, where the PD terms of (33) vanish anyway.
Gains zero_gains(const Model& model);

}  // namespace underact
