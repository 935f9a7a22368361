#include "underact/core/pivoted_lu.hpp"

#include <cmath>
#include <utility>

#include "simd_clones.hpp"  // the update loops also in an AVX2 version, without FMA

namespace underact {

void PivotedLu::resize(Eigen::Index N) {
  lu_ = Eigen::MatrixXd::Zero(N, N);
  perm_ = rows_ = Eigen::VectorXi::Zero(N);
}

UNDERACT_SIMD_CLONES void PivotedLu::compute(const Eigen::MatrixXd& A) {
  const Eigen::Index N = A.rows();
  lu_ = A;
  double* a = lu_.data();  // column-major: a[i + j N] = A(i, j)
  for (Eigen::Index i = 0; i < N; ++i) rows_[i] = static_cast<int>(i);
  for (Eigen::Index j = 0; j < N; ++j) {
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
    const double pivot = cj[j];
    if (pivot == 0.0) continue;  // a zero column below the diagonal: nothing to eliminate
    for (Eigen::Index i = j + 1; i < N; ++i) cj[i] /= pivot;
    for (Eigen::Index k = j + 1; k < N; ++k) {
      double* ck = a + k * N;
      const double u = ck[j];
      if (u == 0.0) continue;  // the column would lose exact zeros
      for (Eigen::Index i = j + 1; i < N; ++i) ck[i] -= cj[i] * u;
    }
  }
  for (Eigen::Index k = 0; k < N; ++k) perm_[rows_[k]] = static_cast<int>(k);
}

}  // namespace underact
