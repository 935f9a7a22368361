#pragma once
// The trajectories' exact derivatives against finite differences (tests/test_trajectory*.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "underact/model/trajectory.hpp"

namespace test {

// Fourth-order central difference of derivative k-1, compared with derivative k, for
// k = 1..6 at seeded random times in [a, b]. Step h = 1e-3: truncation h^4/30 |p^(k+4)| and
// round-off ~ 1e-16 |p^(k-1)| / h; the tolerance 1e-6 relative to max(1, |p^(k)|) covers
// both for the slopes used here (rates <= 2.5 1/s, moves over >= 1 s), and a wrong coefficient
// anywhere shows up as an O(1) relative error.
inline void check_fd(const underact::Trajectory& p, double a, double b, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(a, b);
  const double h = 1e-3;
  for (int trial = 0; trial < 30; ++trial) {
    const double t = U(rng);
    for (int k = 1; k <= underact::kMaxDerivative; ++k) {
      auto f = [&](double s) { return p.derivative(s, k - 1); };
      const double fd = (f(t - 2 * h) - 8 * f(t - h) + 8 * f(t + h) - f(t + 2 * h)) / (12 * h);
      const double an = p.derivative(t, k);
      EXPECT_NEAR(an, fd, 1e-6 * std::max(1.0, std::abs(an))) << "order " << k << " at t = " << t;
    }
  }
}

}  // namespace test
