#pragma once
/// \file core/sparse_rows.hpp
/// A constant matrix kept by its nonzero entries, row by row, for its products with vectors:
/// gains, mass and output matrices of natural-coordinate models are mostly zeros (the planar
/// ACROBOTER's default K_P has 13 nonzeros of 49; a scheduled gain leaves K_P = 0).

#include <vector>

#include "underact/core/types.hpp"

namespace underact {

/// The nonzeros of a matrix in rows (compressed sparse rows). Each product forms a row's sum
/// over its nonzeros in column order and only then adds it: the terms it leaves out are exact
/// zeros, so for finite vectors it gives the value of the coefficient-based dense product
/// (Eigen's lazyProduct), which sums a row's terms in column order from its first term, up to
/// the sign of a zero.
class SparseRows {
 public:
  SparseRows() = default;
  /// The nonzeros of A (entries exactly 0 are left out).
  explicit SparseRows(const Eigen::MatrixXd& A);

  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  /// Number of nonzeros kept.
  Eigen::Index nonzeros() const { return static_cast<Eigen::Index>(value_.size()); }

  /// out = A x.
  void product(const VecIn& x, VecOut out) const { apply<0>(x.data(), out.data()); }
  /// out += A x.
  void add_product(const VecIn& x, VecOut out) const { apply<1>(x.data(), out.data()); }
  /// out -= A x.
  void subtract_product(const VecIn& x, VecOut out) const { apply<-1>(x.data(), out.data()); }

 private:
  template <int Mode>
  void apply(const double* x, double* out) const {
    for (Eigen::Index r = 0; r < rows_; ++r) {
      const int b = start_[r], e = start_[r + 1];
      if (b == e) {
        if (Mode == 0) out[r] = 0.0;
        continue;
      }
      double s = value_[b] * x[column_[b]];
      for (int k = b + 1; k < e; ++k) s += value_[k] * x[column_[k]];
      if (Mode == 0)
        out[r] = s;
      else if (Mode > 0)
        out[r] += s;
      else
        out[r] -= s;
    }
  }

  Eigen::Index rows_ = 0, cols_ = 0;
  std::vector<int> start_{0};  // row r's nonzeros are [start_[r], start_[r + 1])
  std::vector<int> column_;
  std::vector<double> value_;
};

}  // namespace underact
