// The substitution loops of lu_substitution.hpp. A step of the simplified Newton solve is
// mostly these loops (three substitutions per step of the spatial robot's 68 unknowns), and
// their time is the latency of the chain from one unknown to the next, not their arithmetic:
// each x_j waits for its column's predecessor to be subtracted (and, in U, for its division).
// Blocking by four columns keeps the four unknowns of a block in registers while each other
// element is updated once per block instead of once per column, which shortens that chain.
#include "underact/core/lu_substitution.hpp"

#include "simd_clones.hpp"  // the loops also in an AVX2 version

namespace underact {

namespace {

// U's pivots: x / u_jj (Reciprocal false) or x * (1 / u_jj) with the reciprocals given
template <bool Reciprocal>
struct Pivots {
  const double* LU;
  const double* inverse;
  Eigen::Index N;
  double divide(double x, Eigen::Index j) const {
    if constexpr (Reciprocal)
      return x * inverse[j];
    else
      return x / LU[j * N + j];
  }
};

template <bool Reciprocal>
[[gnu::always_inline]] inline void substitute(const LuFactors& lu, const double* inverse,
                                              const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const double* LU = lu.LU;  // column-major, N x N
  const int* perm = lu.perm;
  const Eigen::Index N = b.size();
  const Pivots<Reciprocal> pv{LU, inverse, N};
  double* xp = x.data();
  for (Eigen::Index i = 0; i < N; ++i) xp[perm[i]] = b[i];  // x = P b
  // L (unit diagonal), columns j..j+3 at a time: x_j..x_j+3 from the block's own rows, then
  // each later row less its four columns' terms, in column order
  Eigen::Index j = 0;
  for (; j + 4 <= N; j += 4) {
    const double *c0 = LU + j * N, *c1 = c0 + N, *c2 = c1 + N, *c3 = c2 + N;
    const double x0 = xp[j];
    const double x1 = xp[j + 1] - c0[j + 1] * x0;
    const double x2 = (xp[j + 2] - c0[j + 2] * x0) - c1[j + 2] * x1;
    const double x3 = ((xp[j + 3] - c0[j + 3] * x0) - c1[j + 3] * x1) - c2[j + 3] * x2;
    xp[j + 1] = x1;
    xp[j + 2] = x2;
    xp[j + 3] = x3;
    for (Eigen::Index i = j + 4; i < N; ++i)
      xp[i] = (((xp[i] - c0[i] * x0) - c1[i] * x1) - c2[i] * x2) - c3[i] * x3;
  }
  for (; j < N; ++j) {
    const double xj = xp[j];
    const double* col = LU + j * N;
    for (Eigen::Index i = j + 1; i < N; ++i) xp[i] -= col[i] * xj;
  }
  // U, columns j..j-3 at a time (j from N - 1 down): the block's unknowns by their pivots, then
  // each earlier row less their terms, in the same column order
  j = N - 1;
  for (; j >= 3; j -= 4) {
    const double *c0 = LU + j * N, *c1 = c0 - N, *c2 = c1 - N, *c3 = c2 - N;
    const double x0 = pv.divide(xp[j], j);
    const double x1 = pv.divide(xp[j - 1] - c0[j - 1] * x0, j - 1);
    const double x2 = pv.divide((xp[j - 2] - c0[j - 2] * x0) - c1[j - 2] * x1, j - 2);
    const double x3 =
        pv.divide((((xp[j - 3] - c0[j - 3] * x0) - c1[j - 3] * x1) - c2[j - 3] * x2), j - 3);
    xp[j] = x0;
    xp[j - 1] = x1;
    xp[j - 2] = x2;
    xp[j - 3] = x3;
    for (Eigen::Index i = 0; i < j - 3; ++i)
      xp[i] = (((xp[i] - c0[i] * x0) - c1[i] * x1) - c2[i] * x2) - c3[i] * x3;
  }
  for (; j >= 0; --j) {
    const double* col = LU + j * N;
    xp[j] = pv.divide(xp[j], j);
    const double xj = xp[j];
    for (Eigen::Index i = 0; i < j; ++i) xp[i] -= col[i] * xj;
  }
}

}  // namespace

LuFactors factors_of(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  return {lu.matrixLU().data(), lu.permutationP().indices().data(), lu.matrixLU().rows()};
}

UNDERACT_SIMD_CLONES void lu_solve(const LuFactors& lu, const Eigen::VectorXd& b,
                                   Eigen::VectorXd& x) {
  substitute<false>(lu, nullptr, b, x);
}

void lu_reciprocal_pivots(const LuFactors& lu, Eigen::VectorXd& inverse) {
  for (Eigen::Index j = 0; j < lu.N; ++j) inverse[j] = 1.0 / lu.LU[j * lu.N + j];
}

UNDERACT_SIMD_CLONES void lu_solve(const LuFactors& lu, const Eigen::VectorXd& inverse,
                                   const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  substitute<true>(lu, inverse.data(), b, x);
}

UNDERACT_SIMD_CLONES void lu_inverse(const LuFactors& lu, Eigen::MatrixXd& X) {
  const double* LU = lu.LU;  // column-major, N x N
  const int* perm = lu.perm;
  const Eigen::Index N = X.rows();
  X.setZero();
  double* x = X.data();
  for (Eigen::Index c = 0; c < N; ++c) x[c * N + perm[c]] = 1.0;  // X = P I
  for (Eigen::Index j = 0; j + 1 < N; ++j) {                      // L (unit diagonal)
    const double* col = LU + j * N;
    for (Eigen::Index c = 0; c < N; ++c) {
      double* xc = x + c * N;
      const double xj = xc[j];
      for (Eigen::Index i = j + 1; i < N; ++i) xc[i] -= col[i] * xj;
    }
  }
  for (Eigen::Index j = N - 1; j >= 0; --j) {  // U
    const double* col = LU + j * N;
    for (Eigen::Index c = 0; c < N; ++c) {
      double* xc = x + c * N;
      xc[j] /= col[j];
      const double xj = xc[j];
      for (Eigen::Index i = 0; i < j; ++i) xc[i] -= col[i] * xj;
    }
  }
}

UNDERACT_SIMD_CLONES void inverse_times_negated(const Eigen::MatrixXd& X, const Eigen::VectorXd& b,
                                                Eigen::VectorXd& x) {
  const Eigen::Index N = X.rows();
  const double* __restrict A = X.data();
  const double* __restrict bp = b.data();
  double* __restrict xp = x.data();
  Eigen::Index i = 0;
  for (; i + 4 <= N; i += 4) {
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    for (Eigen::Index j = 0; j < N; ++j) {
      const double f = -bp[j];
      const double* col = A + j * N + i;
      for (int k = 0; k < 4; ++k) s[k] += col[k] * f;
    }
    for (int k = 0; k < 4; ++k) xp[i + k] = s[k];
  }
  for (; i < N; ++i) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < N; ++j) s += A[j * N + i] * -bp[j];
    xp[i] = s;
  }
}

void lu_solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& b,
              Eigen::VectorXd& x) {
  lu_solve(factors_of(lu), b, x);
}
void lu_reciprocal_pivots(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu,
                          Eigen::VectorXd& inverse) {
  lu_reciprocal_pivots(factors_of(lu), inverse);
}
void lu_solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::VectorXd& inverse,
              const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  lu_solve(factors_of(lu), inverse, b, x);
}
void lu_inverse(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, Eigen::MatrixXd& X) {
  lu_inverse(factors_of(lu), X);
}

}  // namespace underact
