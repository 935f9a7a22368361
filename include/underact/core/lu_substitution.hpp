#pragma once
/// \file core/lu_substitution.hpp
/// Substitution with the dense LU of the Newton matrix (PA = LU, Eigen's PartialPivLU storage:
/// L unit lower and U upper in one column-major N x N array, P as a permutation of rows).
#include <Eigen/LU>

namespace underact {

/// A dense LU's storage: PA = LU with L unit lower and U upper in one column-major N x N array
/// and P as the row positions `perm` (x = P b is x[perm[i]] = b[i]): Eigen's PartialPivLU's
/// (factors_of) or PivotedLu's (core/pivoted_lu.hpp).
struct LuFactors {
  const double* LU;
  const int* perm;
  Eigen::Index N;
};
LuFactors factors_of(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu);

/// The functions below on either storage.
void lu_solve(const LuFactors& lu, const Eigen::VectorXd& b, Eigen::VectorXd& x);
void lu_reciprocal_pivots(const LuFactors& lu, Eigen::VectorXd& inverse);
void lu_solve(const LuFactors& lu, const Eigen::VectorXd& inverse, const Eigen::VectorXd& b,
              Eigen::VectorXd& x);
void lu_inverse(const LuFactors& lu, Eigen::MatrixXd& X);

/// x = A^-1 b. Plain loops: at the Newton systems' sizes (tens of unknowns) Eigen's blocked
/// triangular solves spend more on dispatch than on arithmetic. Each element of x undergoes the
/// textbook column-oriented substitution's operations in its order (unit-lower columns
/// 0..N-1, then upper columns N-1..0, x_j divided by its pivot before its column is
/// subtracted): the same result to the bit, however the loops are blocked. x and b must not
/// alias.
void lu_solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& b,
              Eigen::VectorXd& x);

/// The reciprocals of U's pivots, 1 / u_jj (N), for the substitutions below that reuse one
/// factorisation many times.
void lu_reciprocal_pivots(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, Eigen::VectorXd& inverse);

/// x = A^-1 b as lu_solve, but each of U's unknowns multiplied by its pivot's reciprocal (from
/// lu_reciprocal_pivots) instead of divided by the pivot: the divisions leave the chain from
/// one unknown to the next. A product with a rounded reciprocal may differ from the quotient
/// in the last bit, so x is lu_solve's to round-off, not to the bit.
void lu_solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& inverse,
              const Eigen::VectorXd& b, Eigen::VectorXd& x);

/// X = A^-1: lu_solve's operations for the N columns of the identity, pivot by pivot across
/// the columns, so that their independent chains of products and divisions overlap. Each
/// column gets lu_solve's result to the bit.
void lu_inverse(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, Eigen::MatrixXd& X);

/// x = X (-b) for a square column-major X (the held matrix's explicit inverse): each x_i sums
/// X_ij (-b_j) over j = 0..N-1 in that order, starting from zero, as the column-by-column
/// product "x = 0; x += X.col(j) * (-b_j)" does, so the result is that loop's to the bit. Rows
/// are taken four at a time with their sums in registers. x and b must not alias.
void inverse_times_negated(const Eigen::MatrixXd& X, const Eigen::VectorXd& b, Eigen::VectorXd& x);

}  // namespace underact
