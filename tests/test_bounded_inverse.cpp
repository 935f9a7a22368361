// The bounded inverse (control/bounded_inverse.hpp; docs/control.md, "The bounded inverse")
// against its closed form on two carts and a spring whose output y = 2 x2 - x1 is not minimum
// phase (docs/closed_forms.md, "Two masses with a non-minimum-phase output"): holding y leaves
// x2'' = w^2 (x2 - g), g = y - L0, w^2 = k / m2, whose only bounded solution is the convolution
// x2 = (w/2) int exp(-w |t - s|) g(s) ds, and then F = (2 m1 w^2 + k)(x2 - g) - m1 y''.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "helpers.hpp"
#include "underact/control/bounded_inverse.hpp"
#include "underact/control/task.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

constexpr double kM1 = 1.0, kM2 = 1.0, kK = 100.0, kL0 = 0.5;
const double kW = std::sqrt(kK / kM2);

// 8-point Gauss-Legendre on [-1, 1] (Abramowitz and Stegun, Table 25.4)
constexpr double kNode[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                             0.9602898564975363};
constexpr double kWeight[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                               0.1012285362903763};

// int_a^b f, composite Gauss-Legendre on `panels` panels
template <class F>
double integrate(F&& f, double a, double b, int panels) {
  double sum = 0.0;
  const double w = (b - a) / panels;
  for (int i = 0; i < panels; ++i) {
    const double c = a + (i + 0.5) * w, r = 0.5 * w;
    for (int j = 0; j < 4; ++j)
      sum += kWeight[j] * r * (f(c - r * kNode[j]) + f(c + r * kNode[j]));
  }
  return sum;
}

// The closed form: x2(t) and F(t) of the task's output y on [t0, t1], at rest outside.
struct ClosedForm {
  const Task& task;
  double t0, t1;
  double y(double t, int k) const {
    Eigen::VectorXd out(1);
    task.desired_outputs(std::min(std::max(t, t0), t1), k, out);
    return (t < t0 || t > t1) && k > 0 ? 0.0 : out[0];
  }
  double x2(double t) const {
    const double g0 = y(t0, 0) - kL0, g1 = y(t1, 0) - kL0;
    // the constant parts: int_{-inf}^{t0} and int_{t1}^{inf} of (w/2) exp(-w |t - s|)
    const double before = t >= t0 ? 0.5 * std::exp(-kW * (t - t0)) : 1.0 - 0.5 * std::exp(-kW * (t0 - t));
    const double after = t <= t1 ? 0.5 * std::exp(-kW * (t1 - t)) : 1.0 - 0.5 * std::exp(-kW * (t - t1));
    auto f = [&](double s) { return 0.5 * kW * std::exp(-kW * std::abs(t - s)) * (y(s, 0) - kL0); };
    double mid = 0.0;
    if (t <= t0 || t >= t1)
      mid = integrate(f, t0, t1, 100);
    else  // the kernel's kink at s = t between panels
      mid = integrate(f, t0, t, 100) + integrate(f, t, t1, 100);
    return g0 * before + g1 * after + mid;
  }
  double force(double t) const {
    const double g = y(t, 0) - kL0;
    return (2.0 * kM1 * kW * kW + kK) * (x2(t) - g) - kM1 * y(t, 2);
  }
};

struct Errors {
  double x2 = 0.0, force = 0.0, force_peak = 0.0;
};

Errors errors_at(const scenario::ControlScenario& s, double dt) {
  const BoundedInverse b = bounded_inverse(*s.model, s.task, s.t_start, s.loop.t_end, dt);
  const ClosedForm cf{s.task, 1.0, 2.0};
  const int i2 = s.model->coordinate_index("x2");
  Errors e;
  // at every 10 ms, an instant of every grid (the closed form's quadrature is the cost)
  const long every = std::lround(0.01 / dt);
  for (Eigen::Index k = 0; k < b.t.size(); k += every) {
    e.x2 = std::max(e.x2, std::abs(b.q(k, i2) - cf.x2(b.t[k])));
    e.force = std::max(e.force, std::abs(b.u(k, 0) - cf.force(b.t[k])));
    e.force_peak = std::max(e.force_peak, std::abs(cf.force(b.t[k])));
  }
  return e;
}

}  // namespace

// The closed form's own check: x2 satisfies x2'' = w^2 (x2 - g) (central differences of the
// quadrature, to their h^2 error) and is at rest far from the motion.
TEST(BoundedInverse, TheTwoMassClosedFormSolvesItsInternalDynamics) {
  const auto s = scenario::load_control_scenario(test::example("two_mass_nonminimum_phase.yaml"));
  const ClosedForm cf{s.task, 1.0, 2.0};
  const double h = 1e-3;
  for (double t : {0.5, 1.2, 1.5, 1.8, 2.5}) {
    const double x2dd = (cf.x2(t + h) - 2.0 * cf.x2(t) + cf.x2(t - h)) / (h * h);
    // the h^2 / 12 x2'''' error: |x2''''| <= w^4 |x2 - g| + ... below 1e4 m/s^4 here
    EXPECT_NEAR(x2dd, kW * kW * (cf.x2(t) - (cf.y(t, 0) - kL0)), 1e-2) << t;
  }
  EXPECT_NEAR(cf.x2(-3.0), 1.0 - kL0, 1e-12);  // y = 1 at rest: x2 = y - L0
  EXPECT_NEAR(cf.x2(6.0), 1.5 - kL0, 1e-12);
}

// The bounded inverse equals the exact non-causal solution to second order (central
// differences): the error at 10, 5, 2 and 1 ms falls as h^2, its ratios 4, 6.25, 4 within 10 %.
TEST(BoundedInverse, EqualsTheTwoMassExactSolutionToSecondOrder) {
  const auto s = scenario::load_control_scenario(test::example("two_mass_nonminimum_phase.yaml"));
  std::vector<double> dts{0.01, 0.005, 0.002, 0.001};
  std::vector<Errors> e;
  for (double dt : dts) e.push_back(errors_at(s, dt));
  for (std::size_t i = 0; i < dts.size(); ++i)
    std::printf("dt %.3f: |x2 - exact| %.3e m, |F - exact| %.3e N (peak %.3f N)\n", dts[i],
                e[i].x2, e[i].force, e[i].force_peak);
  for (std::size_t i = 1; i < dts.size(); ++i) {
    const double expected = std::pow(dts[i - 1] / dts[i], 2);
    EXPECT_NEAR(e[i - 1].x2 / e[i].x2, expected, 0.1 * expected) << dts[i];
    EXPECT_NEAR(e[i - 1].force / e[i].force, expected, 0.1 * expected) << dts[i];
  }
  // and small: at 1 ms the inputs within 1e-4 of their peak
  EXPECT_LT(e.back().force, 1e-4 * e.back().force_peak);
}
