#include "underact/core/sparse_rows.hpp"

namespace underact {

SparseRows::SparseRows(const Eigen::MatrixXd& A) : rows_(A.rows()), cols_(A.cols()) {
  start_.assign(1, 0);
  for (Eigen::Index r = 0; r < rows_; ++r) {
    for (Eigen::Index c = 0; c < cols_; ++c) {
      if (A(r, c) == 0.0) continue;
      column_.push_back(static_cast<int>(c));
      value_.push_back(A(r, c));
    }
    start_.push_back(static_cast<int>(value_.size()));
  }
}

}  // namespace underact
