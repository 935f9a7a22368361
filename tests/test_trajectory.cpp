// Trajectory primitives: exact derivatives against hand values and against high-order finite
// differences of the next lower derivative; continuity at joins.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "trajectory_fd.hpp"
#include "underact/core/error.hpp"
#include "underact/model/trajectory.hpp"

using namespace underact;

TEST(Trajectory, AtanStepMatchesHandDerivatives) {
  // The paper's x^d = 0.25 (2/pi) atan(2.5 (t - 6)). At t = 6.4, x = r (t - c) = 1:
  // atan = pi/4, atan' = 1/2, atan'' = -2x/(1+x^2)^2 = -1/2, atan''' = (6x^2-2)/(1+x^2)^3 = 1/2.
  const auto p = atan_step(0.25, 2.5, 6.0);
  const double A = 0.25 * 2 / std::numbers::pi, r = 2.5;
  const double t = 6.4;
  EXPECT_NEAR(p->value(t), 0.125, 1e-15);
  EXPECT_NEAR(p->derivative(t, 1), A * r * 0.5, 1e-14);
  EXPECT_NEAR(p->derivative(t, 2), A * r * r * -0.5, 1e-13);
  EXPECT_NEAR(p->derivative(t, 3), A * r * r * r * 0.5, 1e-12);
  // at the centre: odd derivatives of atan at 0 are (-1)^j (2j)!: 1, -2, 24
  EXPECT_NEAR(p->derivative(6.0, 1), A * r, 1e-14);
  EXPECT_NEAR(p->derivative(6.0, 3), A * std::pow(r, 3) * -2.0, 1e-12);
  EXPECT_NEAR(p->derivative(6.0, 5), A * std::pow(r, 5) * 24.0, 1e-10);
  EXPECT_NEAR(p->derivative(6.0, 2), 0.0, 1e-14);
  EXPECT_NEAR(p->derivative(6.0, 6), 0.0, 1e-10);
  test::check_fd(*p, 0.0, 12.0, 1);
}

TEST(Trajectory, PolynomialRampConstant) {
  const auto p = polynomial({1, 2, 3, 4, 5, 6, 7}, 0.5);
  for (int k = 0; k <= 6; ++k) {
    double f = 1;
    for (int i = 2; i <= k; ++i) f *= i;
    EXPECT_DOUBLE_EQ(p->derivative(0.5, k), f * (k + 1));  // k! c_k at t0
  }
  EXPECT_DOUBLE_EQ(p->derivative(3.0, 6), 720.0 * 7);  // 6! * 7 everywhere
  test::check_fd(*polynomial({0.3, -1, 0.5, 0.2, -0.1, 0.05, 0.01, -0.002}), -2.0, 2.0, 2);
  const auto r = ramp(-1.5, 0.02);
  EXPECT_DOUBLE_EQ(r->value(10.0), -1.3);
  EXPECT_DOUBLE_EQ(r->derivative(10.0, 1), 0.02);
  EXPECT_DOUBLE_EQ(r->derivative(10.0, 2), 0.0);
  EXPECT_DOUBLE_EQ(constant(0.5)->value(3.0), 0.5);
  EXPECT_DOUBLE_EQ(constant(0.5)->derivative(3.0, 1), 0.0);
}

TEST(Trajectory, RestToRestCoefficientsAreTheKnownPolynomials) {
  const std::vector<double> c2 = {0, 0, 0, 10, -15, 6};
  const std::vector<double> c4 = {0, 0, 0, 0, 0, 126, -420, 540, -315, 70};
  EXPECT_EQ(rest_to_rest_coefficients(2), c2);
  EXPECT_EQ(rest_to_rest_coefficients(4), c4);
  EXPECT_THROW(rest_to_rest_coefficients(0), Error);
  EXPECT_THROW(rest_to_rest_coefficients(9), Error);  // c1 .. c8
  // c8: p(s) = (17!/(8!)^2) int_0^s u^8 (1 - u)^8 du, its leading coefficient 218790 / 9 times
  // s^9 and its values at the ends 0 and 1
  const std::vector<double> c8 = rest_to_rest_coefficients(8);
  ASSERT_EQ(c8.size(), 18u);
  EXPECT_NEAR(c8[9], 218790.0 / 9.0, 1e-9);
  double one = 0.0;
  for (double a : c8) one += a;
  EXPECT_NEAR(one, 1.0, 1e-9);
}

TEST(Trajectory, RestToRestMoves) {
  for (int k : {1, 2, 3, 4, 5, 6, 7, 8}) {
    const auto p = rest_to_rest(1.0, 3.0, 0.2, -0.1, k);
    EXPECT_DOUBLE_EQ(p->value(0.0), 0.2);
    EXPECT_DOUBLE_EQ(p->value(5.0), -0.1);
    EXPECT_NEAR(p->value(2.0), 0.05, 1e-15);                  // symmetric about the midpoint
    for (int i = 1; i <= std::min(k, kMaxDerivative); ++i) {  // the orders carried
      EXPECT_NEAR(p->derivative(1.0, i), 0.0, 1e-12) << "k " << k << " order " << i;
      EXPECT_NEAR(p->expand_left(3.0).derivative(i), 0.0, 1e-10) << "k " << k << " order " << i;
    }
    if (k < kMaxDerivative) {
      EXPECT_GT(std::abs(p->derivative(1.0, k + 1)), 1e-3);
    }
    test::check_fd(*p, 1.05, 2.95, 3 + k);
  }
  EXPECT_THROW(rest_to_rest(1.0, 1.0, 0, 1, 2), Error);
}

namespace {
// sigma(s) of continuity order k and its Taylor coefficients in t, in quad precision from the
// monomial coefficients a_{k+1+j} = (2k+1)!/(k!)^2 C(k, j) (-1)^j / (k+1+j), summed by Horner
// from s = 0: another representation than the library's, 34 digits.
std::array<__float128, kMaxDerivative + 1> quad_move(int k, double t0, double t1, double t) {
  using Q = __float128;
  Q lead = 1;
  for (int i = k + 1; i <= 2 * k + 1; ++i) lead *= i;
  for (int i = 2; i <= k; ++i) lead /= i;
  std::vector<Q> a(static_cast<size_t>(2 * k + 2), 0);
  Q binom = 1;
  for (int j = 0; j <= k; ++j) {
    a[static_cast<size_t>(k + 1 + j)] = lead * binom * (j % 2 ? -1 : 1) / (k + 1 + j);
    binom = binom * (k - j) / (j + 1);
  }
  const Q T = Q(t1) - Q(t0), s0 = (Q(t) - Q(t0)) / T, s1 = 1 / T;
  std::array<Q, kMaxDerivative + 1> r{};
  for (auto it = a.rbegin(); it != a.rend(); ++it) {
    for (int i = kMaxDerivative; i >= 1; --i)
      r[size_t(i)] = r[size_t(i)] * s0 + r[size_t(i - 1)] * s1;
    r[0] = r[0] * s0 + *it;
  }
  return r;
}
}  // namespace

TEST(Trajectory, RestToRestMovesAreRoundedOnceEverywhere) {
  // Every Taylor coefficient of a move within 4 ulp of that coefficient's largest magnitude over
  // the move: its double rounding (half an ulp) and the long-double sum's own (a few ulp of
  // long double). The servo constraints difference the path's derivatives up to four times, so
  // noise in them reaches a relative-degree-6 input as eps / h^4 (docs/closed_forms.md,
  // "Rest-to-rest moves in round-off"); monomials in s summed in double from either end miss
  // this by up to 10^4 at c8.
  if (std::numeric_limits<long double>::digits != 64)
    GTEST_SKIP() << "the moves are summed in double here (no 80-bit long double)";
  std::mt19937 rng(7);
  for (int k : {2, 4, 6, 8}) {
    const double t0 = 1.0, t1 = 4.0;
    const auto p = rest_to_rest(t0, t1, 0.0, 3.0, k);
    std::array<double, kMaxDerivative + 1> peak{}, worst{};
    std::uniform_real_distribution<double> at(t0, t1);
    for (int i = 0; i < 2000; ++i) {
      const double t = at(rng);
      const Taylor got = p->expand(t);
      const auto exact = quad_move(k, t0, t1, t);
      for (size_t d = 0; d <= size_t(kMaxDerivative); ++d) {
        const double e = 3.0 * double(exact[d]);
        peak[d] = std::max(peak[d], std::abs(e));
        worst[d] = std::max(worst[d], std::abs(got.c[d] - e));
      }
    }
    for (size_t d = 0; d <= size_t(kMaxDerivative); ++d)
      EXPECT_LE(worst[d], 4 * std::numeric_limits<double>::epsilon() * peak[d])
          << "c" << k << " coefficient " << d << ": " << worst[d] / peak[d] << " of its peak";
  }
}

TEST(Trajectory, ContinuityAtJoins) {
  // Two C2 (quintic) moves of different size: C2 at the join, C2 overall.
  Piecewise c2({0.0, 1.0}, {rest_to_rest(0, 1, 0, 1, 2), rest_to_rest(1, 2.5, 1, 3, 2)});
  EXPECT_EQ(c2.continuity_at_join(0), 2);
  // Two C4 (degree 9) moves: C4.
  Piecewise c4({0.0, 1.0}, {rest_to_rest(0, 1, 0, 1, 4), rest_to_rest(1, 2.5, 1, 3, 4)});
  EXPECT_EQ(c4.continuity_at_join(0), 4);
  // A C4 move followed by rest: C4. A jump: -1. A kink: C0. Smooth pieces: C6 (the highest
  // order carried).
  Piecewise rest({0.0, 1.0}, {rest_to_rest(0, 1, 0, 1, 4), constant(1.0)});
  EXPECT_EQ(rest.continuity(), 4);
  Piecewise jump({0.0, 1.0}, {constant(0.0), constant(1.0)});
  EXPECT_EQ(jump.continuity(), -1);
  Piecewise kink({0.0, 1.0}, {ramp(0, 1), ramp(1, -1, 1)});
  EXPECT_EQ(kink.continuity(), 0);
  Piecewise same({0.0, 1.0}, {atan_step(1, 2, 0.5), atan_step(1, 2, 0.5)});
  EXPECT_EQ(same.continuity(), 6);
  // evaluation picks the right piece, and the left limit the left one
  EXPECT_DOUBLE_EQ(kink.value(0.5), 0.5);
  EXPECT_DOUBLE_EQ(kink.value(1.5), 0.5);
  EXPECT_DOUBLE_EQ(kink.expand(1.0).derivative(1), -1.0);
  EXPECT_DOUBLE_EQ(kink.expand_left(1.0).derivative(1), 1.0);
  EXPECT_THROW(Piecewise({1.0, 1.0}, {constant(0), constant(1)}), Error);
}

TEST(Trajectory, SumsAndOffsetsBuildSequences) {
  // x: 0 -> 0.3 on [0, 2], hold, -> 0.1 on [3, 5]: the sum of two rest-to-rest moves.
  const auto x = sum({rest_to_rest(0, 2, 0, 0.3, 4), rest_to_rest(3, 5, 0, -0.2, 4)});
  EXPECT_DOUBLE_EQ(x->value(2.5), 0.3);
  EXPECT_NEAR(x->value(6.0), 0.1, 1e-15);
  test::check_fd(*x, 0.05, 1.95, 20);
  const auto y = affine(atan_step(0.25, 2.5, 6), 2.0, -1.0);
  EXPECT_NEAR(y->value(6.0), -1.0, 1e-15);
  EXPECT_NEAR(y->derivative(6.0, 1), 2.0 * 0.25 * 2 / std::numbers::pi * 2.5, 1e-14);
  test::check_fd(*y, 0.0, 12.0, 21);
}

TEST(Taylor, ArithmeticMatchesKnownSeries) {
  // 1/(1 - t) about 0 has all coefficients 1; sqrt(1 + t)^2 = 1 + t.
  const Taylor t = Taylor::variable(0.0);
  const Taylor g = Taylor::constant(1.0) / (Taylor::constant(1.0) - t);
  for (double c : g.c) EXPECT_DOUBLE_EQ(c, 1.0);
  const Taylor s = sqrt(t + 1.0);
  const Taylor s2 = s * s;
  EXPECT_DOUBLE_EQ(s2.c[0], 1.0);
  EXPECT_DOUBLE_EQ(s2.c[1], 1.0);
  for (int k = 2; k <= kMaxDerivative; ++k) EXPECT_NEAR(s2.c[k], 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.c[2], -1.0 / 8.0);  // sqrt(1+t) = 1 + t/2 - t^2/8 + ...
}

// The O(K) forms for a linear argument leave out only products by the argument's zero
// coefficients, so they must give the general arithmetic's coefficients exactly (== also
// equates the two signs of an exact zero, the one difference they allow). Checked on random
// arguments over the atan step's and the polynomials' ranges, and at u0 = 0, x0 = 0.
TEST(Taylor, LinearArgumentFormsEqualTheGeneralArithmeticBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> big(-60.0, 60.0), rate(-20.0, 20.0), co(-5.0, 5.0);
  auto general_atan = [](double u0, double u1) {
    Taylor u = Taylor::variable(u0);
    u = u * u1;  // u0 u1 + u1 eps: take c[0] apart so that it is u0 exactly
    u.c[0] = u0;
    return atan(u);
  };
  for (int trial = 0; trial < 2000; ++trial) {
    const double u0 = trial == 0 ? 0.0 : big(rng), u1 = rate(rng);
    const Taylor a = atan_of_linear(u0, u1), b = general_atan(u0, u1);
    for (int k = 0; k <= kMaxDerivative; ++k) ASSERT_EQ(a.c[k], b.c[k]) << u0 << " " << u1 << k;
    Taylor p;
    for (double& c : p.c) c = co(rng);
    const double x0 = trial == 0 ? 0.0 : big(rng);
    const Taylor s = times_variable(p, x0), g = p * Taylor::variable(x0);
    for (int k = 0; k <= kMaxDerivative; ++k) ASSERT_EQ(s.c[k], g.c[k]) << x0 << " " << k;
  }
}
