#pragma once
/// \file model/taylor.hpp
/// Truncated Taylor arithmetic: exact time derivatives of compositions of elementary
/// functions, up to order 6 (trajectories need them for the closed forms and the controller).

#include <array>
#include <cmath>

namespace underact {

/// Highest derivative order carried.
inline constexpr int kMaxDerivative = 6;

/// The Taylor coefficients c_k = f^(k)(t0)/k!, k = 0..6, of a function about a point t0.
/// Arithmetic on them is exact up to the truncation order (no finite differences).
struct Taylor {
  std::array<double, kMaxDerivative + 1> c{};

  /// A constant.
  static Taylor constant(double v) {
    Taylor r;
    r.c[0] = v;
    return r;
  }
  /// The independent variable t about t0: t0 + 1 * eps.
  static Taylor variable(double t0) {
    Taylor r;
    r.c[0] = t0;
    r.c[1] = 1.0;
    return r;
  }
  /// The k-th derivative k! c_k.
  double derivative(int k) const {
    double f = 1.0;
    for (int i = 2; i <= k; ++i) f *= i;
    return f * c[k];
  }

  Taylor& operator+=(const Taylor& b) {
    for (int k = 0; k <= kMaxDerivative; ++k) c[k] += b.c[k];
    return *this;
  }
  Taylor& operator-=(const Taylor& b) {
    for (int k = 0; k <= kMaxDerivative; ++k) c[k] -= b.c[k];
    return *this;
  }
  Taylor& operator*=(double s) {
    for (double& x : c) x *= s;
    return *this;
  }
};

inline Taylor operator+(Taylor a, const Taylor& b) {
  return a += b;
}
inline Taylor operator-(Taylor a, const Taylor& b) {
  return a -= b;
}
inline Taylor operator-(Taylor a) {
  return a *= -1.0;
}
inline Taylor operator*(Taylor a, double s) {
  return a *= s;
}
inline Taylor operator*(double s, Taylor a) {
  return a *= s;
}
inline Taylor operator+(Taylor a, double s) {
  a.c[0] += s;
  return a;
}
inline Taylor operator-(Taylor a, double s) {
  a.c[0] -= s;
  return a;
}

inline Taylor operator+(double s, Taylor a) {
  return a + s;
}
inline Taylor operator-(double s, const Taylor& a) {
  return -a + s;
}
inline Taylor operator/(Taylor a, double s) {
  return a *= 1.0 / s;
}

/// Cauchy product.
inline Taylor operator*(const Taylor& a, const Taylor& b) {
  Taylor r;
  for (int k = 0; k <= kMaxDerivative; ++k)
    for (int i = 0; i <= k; ++i) r.c[k] += a.c[i] * b.c[k - i];
  return r;
}

/// Series division (b.c[0] must be nonzero).
inline Taylor operator/(const Taylor& a, const Taylor& b) {
  Taylor q;
  for (int k = 0; k <= kMaxDerivative; ++k) {
    double s = a.c[k];
    for (int i = 1; i <= k; ++i) s -= b.c[i] * q.c[k - i];
    q.c[k] = s / b.c[0];
  }
  return q;
}

/// d/d eps of the series (the top coefficient is lost to truncation and set to 0).
inline Taylor differentiate(const Taylor& a) {
  Taylor r;
  for (int k = 0; k < kMaxDerivative; ++k) r.c[k] = (k + 1) * a.c[k + 1];
  return r;
}

/// Integral with constant term `c0`.
inline Taylor integrate(const Taylor& a, double c0) {
  Taylor r;
  r.c[0] = c0;
  for (int k = 1; k <= kMaxDerivative; ++k) r.c[k] = a.c[k - 1] / k;
  return r;
}

/// atan(u): atan(u0) + integral of u'/(1 + u^2).
inline Taylor atan(const Taylor& u) {
  return integrate(differentiate(u) / (Taylor::constant(1.0) + u * u), std::atan(u.c[0]));
}

/// a (x0 + eps), the Cauchy product with the variable about x0 (Horner's rule on a polynomial):
/// operator*'s sums in its order without the products by the variable's zero coefficients,
/// which add exact zeros to a sum that starts at +0. The same coefficients bit for bit (an exact
/// zero may differ in its sign), in O(K) instead of O(K^2) operations.
inline Taylor times_variable(const Taylor& a, double x0) {
  Taylor r;
  r.c[0] = 0.0 + a.c[0] * x0;
  for (int k = 1; k <= kMaxDerivative; ++k) r.c[k] = (0.0 + a.c[k - 1]) + a.c[k] * x0;
  return r;
}

/// atan(u0 + u1 eps), a linear argument: atan's series as above (u' = u1 over 1 + u^2 =
/// b0 + b1 eps + b2 eps^2, then integrated), the division by the quadratic a three-term
/// recurrence. The sums are atan's in its order without the terms of the argument's zero
/// coefficients (each an exact zero), so the coefficients are atan(u)'s bit for bit but for the
/// sign of an exact zero (u0 = 0 or u1 = 0), in O(K) operations instead of O(K^2).
inline Taylor atan_of_linear(double u0, double u1) {
  const double b0 = 1.0 + (0.0 + u0 * u0);
  const double b1 = (0.0 + u0 * u1) + u1 * u0;
  const double b2 = u1 * u1;
  std::array<double, kMaxDerivative> q{};  // u' / (1 + u^2)
  q[0] = u1 / b0;
  for (int k = 1; k < kMaxDerivative; ++k) {
    double s = 0.0 - b1 * q[k - 1];
    if (k >= 2) s -= b2 * q[k - 2];
    q[k] = s / b0;
  }
  Taylor r;
  r.c[0] = std::atan(u0);
  for (int k = 1; k <= kMaxDerivative; ++k) r.c[k] = q[k - 1] / k;
  return r;
}

/// sqrt(u), u0 > 0: s0 = sqrt(u0), s_k = (u_k - sum_{i=1}^{k-1} s_i s_{k-i}) / (2 s0).
inline Taylor sqrt(const Taylor& u) {
  Taylor s;
  s.c[0] = std::sqrt(u.c[0]);
  for (int k = 1; k <= kMaxDerivative; ++k) {
    double v = u.c[k];
    for (int i = 1; i < k; ++i) v -= s.c[i] * s.c[k - i];
    s.c[k] = v / (2.0 * s.c[0]);
  }
  return s;
}

/// f(s(t)) about t from f's coefficients about s0 = s.c[0] and s's about t: the sum of
/// f.c[j] (s - s0)^j by Horner's rule, exact to the truncation order since s - s0 starts at
/// order 1. A path followed at a varying rate (Trajectory::along).
inline Taylor compose(const Taylor& f, const Taylor& s) {
  Taylor d = s;
  d.c[0] = 0.0;
  Taylor r = Taylor::constant(f.c[kMaxDerivative]);
  for (int j = kMaxDerivative - 1; j >= 0; --j) r = r * d + f.c[j];
  return r;
}

}  // namespace underact
