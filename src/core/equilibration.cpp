#include "underact/core/equilibration.hpp"

#include <algorithm>
#include <cmath>

#include "simd_clones.hpp"  // the loops also in an AVX2 version

namespace underact {

UNDERACT_SIMD_CLONES void equilibrate(const Eigen::MatrixXd& J, Eigen::VectorXd& rs,
                                      Eigen::VectorXd& cs, Eigen::MatrixXd& S) {
  const Eigen::Index N = J.rows();
  const double* __restrict Jp = J.data();
  double* __restrict Sp = S.data();
  double* __restrict r = rs.data();
  // the rows' largest magnitudes, down the columns (the storage's order), element by element
  for (Eigen::Index i = 0; i < N; ++i) r[i] = 0.0;
  for (Eigen::Index j = 0; j < N; ++j) {
    const double* Jc = Jp + j * N;
    for (Eigen::Index i = 0; i < N; ++i) r[i] = std::max(r[i], std::abs(Jc[i]));
  }
  for (Eigen::Index i = 0; i < N; ++i) r[i] = r[i] > 0.0 ? 1.0 / r[i] : 1.0;
  for (Eigen::Index j = 0; j < N; ++j) {
    const double* Jc = Jp + j * N;
    double* Sc = Sp + j * N;
    for (Eigen::Index i = 0; i < N; ++i) Sc[i] = r[i] * Jc[i];
    double m[4] = {0.0, 0.0, 0.0, 0.0};  // the column's largest, rows i = k mod 4 in chain k
    Eigen::Index i = 0;
    for (; i + 4 <= N; i += 4)
      for (int k = 0; k < 4; ++k) m[k] = std::max(m[k], std::abs(Sc[i + k]));
    for (; i < N; ++i) m[0] = std::max(m[0], std::abs(Sc[i]));
    const double mx = std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
    const double c = mx > 0.0 ? 1.0 / mx : 1.0;
    cs[j] = c;
    for (Eigen::Index k = 0; k < N; ++k) Sc[k] *= c;
  }
}

}  // namespace underact
