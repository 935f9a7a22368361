// Rest-to-rest moves: the cN shapes (rest_to_rest) summed about their middle, and the paper's
// sixth-degree fit (sixth_degree_fit); declared in model/trajectory.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "require_finite.hpp"
#include "underact/core/error.hpp"
#include "underact/model/trajectory.hpp"

namespace underact {

using detail::require_finite;

namespace {

void require_order(int k) {
  if (k < 1 || k > kMaxRestToRestOrder)
    throw Error("continuity order must be 1..8 (got " + std::to_string(k) + ")", "order");
}

// Held at p0 before t0 and at p1 after t1, a move of its own between.
class HeldMove : public Trajectory {
 public:
  HeldMove(double t0, double t1, double p0, double p1) : t0_(t0), t1_(t1), p0_(p0), p1_(p1) {}
  Taylor expand(double t) const override {
    if (t < t0_) return Taylor::constant(p0_);
    if (t >= t1_) return Taylor::constant(p1_);
    return move(t);
  }
  Taylor expand_left(double t) const override {
    if (t <= t0_) return Taylor::constant(p0_);
    if (t > t1_) return Taylor::constant(p1_);
    return move(t);
  }
  std::vector<double> breakpoints() const override { return {t0_, t1_}; }

 protected:
  virtual Taylor move(double t) const = 0;
  double t0_, t1_, p0_, p1_;
};

// A polynomial in s = (t - t0)/(t1 - t0), by Horner from s = 0 (the paper's sixth-degree fit).
class MonomialMove final : public HeldMove {
 public:
  MonomialMove(double t0, double t1, double p0, double p1, std::vector<double> a)
      : HeldMove(t0, t1, p0, p1), a_(std::move(a)) {}

 private:
  Taylor move(double t) const override {
    const double T = t1_ - t0_;
    Taylor s;
    s.c[0] = (t - t0_) / T;
    s.c[1] = 1.0 / T;
    Taylor r;
    for (auto it = a_.rbegin(); it != a_.rend(); ++it) r = r * s + *it;
    return r * (p1_ - p0_) + p0_;
  }
  std::vector<double> a_;
};

// The rest-to-rest move of continuity order k (rest_to_rest).
class RestToRest final : public HeldMove {
 public:
  RestToRest(double t0, double t1, double p0, double p1, int k)
      : HeldMove(t0, t1, p0, p1), b_(centred_coefficients(k)) {}

 private:
  // x86's 80-bit long double (64-bit mantissa, in hardware); where long double is double, or
  // a 128-bit type done in software (slow for a real-time step), the sum is in double, which
  // the centred form keeps within a few hundred ulp (docs/closed_forms.md)
  using Real =
      std::conditional_t<std::numeric_limits<long double>::digits == 64, long double, double>;
  // sigma(s) = 1/2 + sum_j b_j u^(2j+1) about the middle, u = s - 1/2 (docs/closed_forms.md,
  // "Rest-to-rest moves in round-off"): b_j = lead C(k, j) (-1)^j (1/4)^(k-j) / (2j + 1).
  static std::vector<Real> centred_coefficients(int k) {
    require_order(k);
    Real lead = 1;  // (2k+1)! / (k!)^2
    for (int i = k + 1; i <= 2 * k + 1; ++i) lead *= i;
    for (int i = 2; i <= k; ++i) lead /= i;
    std::vector<Real> b(static_cast<size_t>(k) + 1);
    Real binom = 1;
    for (int j = 0; j <= k; ++j) {
      Real quarter = 1;
      for (int i = j; i < k; ++i) quarter *= Real(0.25);
      b[static_cast<size_t>(j)] = lead * binom * Real(j % 2 ? -1 : 1) * quarter / (2 * j + 1);
      binom = binom * (k - j) / (j + 1);
    }
    return b;
  }
  Taylor move(double t) const override {
    // Monomials in s cancel to the last digits away from s = 0 (sum |a_k| 7.8e4 for c6, 4.4e6 for
    // c8), and the servo constraints' differences amplify that noise like eps / h^k; evaluated
    // from the nearer end, the two sums disagreed where they met. The terms b_j u^(2j+1) add up
    // to at most 16 (c6) and 55 (c8) on the move, and the sum in long double rounds each
    // derivative to within half an ulp of its double.
    constexpr int K = kMaxDerivative;
    const Real T = static_cast<Real>(t1_) - t0_;
    const Real u0 = (static_cast<Real>(t) - t0_) / T - Real(0.5), u1 = 1 / T;
    const Real w[3] = {u0 * u0, 2 * u0 * u1, u1 * u1};  // u^2
    std::array<Real, K + 1> r{};
    for (auto it = b_.rbegin(); it != b_.rend(); ++it) {  // Horner in u^2
      for (int k = K; k >= 0; --k) {
        Real v = r[static_cast<size_t>(k)] * w[0];
        if (k >= 1) v += r[static_cast<size_t>(k - 1)] * w[1];
        if (k >= 2) v += r[static_cast<size_t>(k - 2)] * w[2];
        r[static_cast<size_t>(k)] = v;
      }
      r[0] += *it;
    }
    const Real d = static_cast<Real>(p1_) - p0_;
    Taylor out;
    for (int k = K; k >= 0; --k) {  // p0 + d (1/2 + u r)
      Real v = u0 * r[static_cast<size_t>(k)];
      if (k >= 1) v += u1 * r[static_cast<size_t>(k - 1)];
      out.c[static_cast<size_t>(k)] =
          static_cast<double>(k == 0 ? p0_ + d * (Real(0.5) + v) : d * v);
    }
    return out;
  }
  std::vector<Real> b_;
};

}  // namespace

std::vector<double> rest_to_rest_coefficients(int k) {
  require_order(k);
  // p(s) = (2k+1)!/(k!)^2 * integral_0^s u^k (1-u)^k du: zero derivatives 1..k at both ends,
  // p(1) = 1 (the regularised incomplete beta function). Expanding (1-u)^k gives
  // a_{k+1+j} = (2k+1)!/(k!)^2 * C(k, j) (-1)^j / (k+1+j).
  auto fact = [](int n) {
    double f = 1.0;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
  };
  const double lead = fact(2 * k + 1) / (fact(k) * fact(k));
  std::vector<double> a(2 * k + 2, 0.0);
  for (int j = 0; j <= k; ++j) {
    const double binom = fact(k) / (fact(j) * fact(k - j));
    a[k + 1 + j] = lead * binom * (j % 2 ? -1.0 : 1.0) / (k + 1 + j);
  }
  return a;
}

TrajectoryPtr rest_to_rest(double t0, double t1, double p0, double p1, int order) {
  require_finite(t0, "t0");
  require_finite(t1, "t1");
  require_finite(p0, "from");
  require_finite(p1, "to");
  if (!(t1 > t0)) throw Error("end time must be after the start time", "t1");
  return std::make_shared<RestToRest>(t0, t1, p0, p1, order);
}

TrajectoryPtr sixth_degree_fit(double t0, double t1, double p0, double p1,
                               const std::vector<std::pair<double, double>>& data) {
  require_finite(t0, "t0");
  require_finite(t1, "t1");
  require_finite(p0, "from");
  require_finite(p1, "to");
  if (!(t1 > t0)) throw Error("end time must be after the start time", "t1");
  // Every degree-6 polynomial with the six rest conditions is q5(s) + c s^3 (1-s)^3, q5 the
  // quintic. Least squares over the data: c = sum b_i (f_i - q5_i) / sum b_i^2.
  const std::vector<double> q5 = rest_to_rest_coefficients(2);
  auto poly = [](const std::vector<double>& a, double s) {
    double r = 0.0;
    for (auto it = a.rbegin(); it != a.rend(); ++it) r = r * s + *it;
    return r;
  };
  double num = 0.0, den = 0.0;
  for (const auto& [s, f] : data) {
    require_finite(s, "data");
    require_finite(f, "data");
    const double b = s * s * s * (1 - s) * (1 - s) * (1 - s);
    num += b * (f - poly(q5, s));
    den += b * b;
  }
  const double c = den > 0.0 ? num / den : 0.0;
  // s^3 (1-s)^3 = s^3 - 3 s^4 + 3 s^5 - s^6
  std::vector<double> a = q5;
  a.resize(7, 0.0);
  a[3] += c;
  a[4] -= 3 * c;
  a[5] += 3 * c;
  a[6] -= c;
  return std::make_shared<MonomialMove>(t0, t1, p0, p1, std::move(a));
}

}  // namespace underact
