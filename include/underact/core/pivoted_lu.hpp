#pragma once
/// \file core/pivoted_lu.hpp
/// A right-looking LU with partial pivoting for the mid-sized dense Newton matrices (the
/// spatial robot's 68 unknowns), in the storage the substitutions of core/lu_substitution.hpp
/// read. At these sizes Eigen's blocked LU spends most of its time on the packing and dispatch
/// of its small matrix products; here each pivot's update of the trailing columns is one loop
/// per column, and a column whose entry in the pivot row is an exact zero is left alone (the
/// update would subtract exact zeros: about half of them in the Newton matrices, whose blocks
/// are sparse). No allocation after resize.
#include <Eigen/Core>

#include "underact/core/lu_substitution.hpp"

namespace underact {

class PivotedLu {
 public:
  /// Storage for N x N matrices.
  void resize(Eigen::Index N);
  /// PA = LU of the N x N matrix A, the pivot of each column the first entry of largest
  /// magnitude at or below the diagonal (a zero column leaves a zero pivot, as Eigen's).
  void compute(const Eigen::MatrixXd& A);
  /// compute() in pieces, so that a factorisation can be spread over several calls: start(A),
  /// then eliminate() the columns [begin, end) in order until N, then finish(). The factors are
  /// compute()'s to the bit, however the columns are split.
  void start(const Eigen::MatrixXd& A);
  void eliminate(Eigen::Index begin, Eigen::Index end);
  /// ... or from column `begin` until the work done reaches `budget` (as work() counts it) or
  /// the last column, at least one column where one is left: returns the column it stopped
  /// before.
  Eigen::Index eliminate_for(Eigen::Index begin, double budget);
  void finish();
  /// The work of the last complete factorisation: the entries it updated (divisions and
  /// trailing updates) and N for each column's pivot search and row exchange.
  double work() const { return work_; }
  /// Exchanges the factors with another's (no allocation).
  void swap(PivotedLu& other);
  LuFactors factors() const { return {lu_.data(), perm_.data(), lu_.rows()}; }
  /// L and U in one array, as Eigen's PartialPivLU::matrixLU().
  const Eigen::MatrixXd& matrixLU() const { return lu_; }

 private:
  Eigen::MatrixXd lu_;
  Eigen::VectorXi perm_;               // x = P b is x[perm_[i]] = b[i]
  Eigen::VectorXi rows_;               // the original row at each position during the elimination
  double work_ = 0.0, counted_ = 0.0;  // the last complete factorisation's work; this one's
  // eliminates column j, returns the entries it updated
  Eigen::Index eliminate_column(Eigen::Index j);
};

}  // namespace underact
