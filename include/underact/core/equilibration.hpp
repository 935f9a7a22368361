#pragma once
/// \file core/equilibration.hpp
/// Row and column scaling of a dense square matrix (the Newton matrices before their LU).
#include <Eigen/Core>

namespace underact {

/// rs_i = 1 / max_j |J_ij|, then cs_j = 1 / max_i |rs_i J_ij| (1 for a row or column of
/// zeros), and S = diag(rs) J diag(cs) with each entry rounded as (rs_i J_ij) cs_j. The maxima
/// are exact whatever the order they are taken in, so this is the plain two passes down the
/// columns to the bit; the column maxima run in four chains, and the loops in AVX2 lanes where
/// the processor has them. rs, cs (N) and S (N x N) must be sized; S must not alias J.
void equilibrate(const Eigen::MatrixXd& J, Eigen::VectorXd& rs, Eigen::VectorXd& cs,
                 Eigen::MatrixXd& S);

}  // namespace underact
