#include "underact/core/pivoted_lu.hpp"

#include <cmath>
#include <utility>

#include "simd_clones.hpp"  // the update loops also in an AVX2 version, without FMA

namespace underact {

void PivotedLu::resize(Eigen::Index N) {
  lu_ = Eigen::MatrixXd::Zero(N, N);
  perm_ = rows_ = Eigen::VectorXi::Zero(N);
}

void PivotedLu::compute(const Eigen::MatrixXd& A) {
  start(A);
  eliminate(0, A.rows());
  finish();
}

void PivotedLu::start(const Eigen::MatrixXd& A) {
  lu_ = A;
  counted_ = 0.0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) rows_[i] = static_cast<int>(i);
}

UNDERACT_SIMD_CLONES Eigen::Index PivotedLu::eliminate_column(Eigen::Index j) {
  const Eigen::Index N = lu_.rows();
  double* a = lu_.data();  // column-major: a[i + j N] = A(i, j)
  double* cj = a + j * N;
  Eigen::Index p = j;
  double largest = std::abs(cj[j]);
  for (Eigen::Index i = j + 1; i < N; ++i)
    if (std::abs(cj[i]) > largest) {
      largest = std::abs(cj[i]);
      p = i;
    }
  if (p != j) {
    for (Eigen::Index k = 0; k < N; ++k) std::swap(a[j + k * N], a[p + k * N]);
    std::swap(rows_[j], rows_[p]);
  }
  // the work counted: N for the pivot's search and its row's exchange (strided, one entry of
  // every column), then the entries the elimination updates
  const double pivot = cj[j];
  if (pivot == 0.0) return N;  // a zero column below the diagonal: nothing to eliminate
  for (Eigen::Index i = j + 1; i < N; ++i) cj[i] /= pivot;
  Eigen::Index columns = 1;
  for (Eigen::Index k = j + 1; k < N; ++k) {
    double* ck = a + k * N;
    const double u = ck[j];
    if (u == 0.0) continue;  // the column would lose exact zeros
    for (Eigen::Index i = j + 1; i < N; ++i) ck[i] -= cj[i] * u;
    ++columns;
  }
  return N + columns * (N - j - 1);
}

void PivotedLu::eliminate(Eigen::Index begin, Eigen::Index end) {
  for (Eigen::Index j = begin; j < end; ++j) counted_ += double(eliminate_column(j));
}

Eigen::Index PivotedLu::eliminate_for(Eigen::Index begin, double budget) {
  const Eigen::Index N = lu_.rows();
  double done = 0.0;
  Eigen::Index j = begin;
  while (j < N) {  // at least one column, where one is left
    done += double(eliminate_column(j++));
    if (done >= budget) break;
  }
  counted_ += done;
  return j;
}

void PivotedLu::finish() {
  work_ = counted_;
  for (Eigen::Index k = 0; k < lu_.rows(); ++k) perm_[rows_[k]] = static_cast<int>(k);
}

void PivotedLu::swap(PivotedLu& other) {
  lu_.swap(other.lu_);
  perm_.swap(other.perm_);
  rows_.swap(other.rows_);
  std::swap(work_, other.work_);
  std::swap(counted_, other.counted_);
}

}  // namespace underact
