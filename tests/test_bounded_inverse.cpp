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
#include "underact/control/internal_dynamics.hpp"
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
    for (int j = 0; j < 4; ++j) sum += kWeight[j] * r * (f(c - r * kNode[j]) + f(c + r * kNode[j]));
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
    const double before =
        t >= t0 ? 0.5 * std::exp(-kW * (t - t0)) : 1.0 - 0.5 * std::exp(-kW * (t0 - t));
    const double after =
        t <= t1 ? 0.5 * std::exp(-kW * (t1 - t)) : 1.0 - 0.5 * std::exp(-kW * (t - t1));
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
    std::printf("dt %.3f: |x2 - exact| %.3e m, |F - exact| %.3e N (peak %.3f N)\n", dts[i], e[i].x2,
                e[i].force, e[i].force_peak);
  for (std::size_t i = 1; i < dts.size(); ++i) {
    const double expected = std::pow(dts[i - 1] / dts[i], 2);
    EXPECT_NEAR(e[i - 1].x2 / e[i].x2, expected, 0.1 * expected) << dts[i];
    EXPECT_NEAR(e[i - 1].force / e[i].force, expected, 0.1 * expected) << dts[i];
  }
  // and small: at 1 ms the inputs within 1e-4 of their peak
  EXPECT_LT(e.back().force, 1e-4 * e.back().force_peak);
}

// ---------------------------------------------------------------------------------------------
// The inverted cart-pole with the cart's position as its output (examples/cart_pole_cart_output
// .yaml): with the cart held the bob falls, L theta'' = g theta, so the internal dynamics are
// +-sqrt(g/L) (tests/test_zero_dynamics.cpp derives it) and the causal inverse diverges.

namespace {

constexpr double kG = 9.81, kL = 0.5;

struct Rows final : RowSink {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> values;
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<double>& v, Status) override { values.push_back(v); }
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

scenario::ControlScenario cart_pole() {
  return scenario::load_control_scenario(test::example("cart_pole_cart_output.yaml"));
}

// The largest deviation of the cart from the inverse's over windows of `window` seconds, each
// started from the inverse's state at its start and driven by its inputs, linearly interpolated
// (the plant's RK4 on ten sub-periods per period).
double forward_deviation(const scenario::ControlScenario& s, const BoundedInverse& b, double from,
                         double to, double window) {
  const int ic = s.model->coordinate_index("x_c");
  const auto plant = scenario::closed_loop_problem(s).make_plant(*s.plant_model);
  const long per_window = std::lround(window / b.dt);
  double worst = 0.0;
  Eigen::VectorXd u(1);
  for (long k0 = std::lround((from - b.t[0]) / b.dt); b.t[k0] < to; k0 += per_window) {
    plant->reset(b.q.row(k0).transpose(), b.v.row(k0).transpose(), b.t[k0], true);
    for (long k = k0; k < k0 + per_window && k + 1 < b.t.size(); ++k) {
      for (int j = 0; j < 10; ++j) {
        const double a = (j + 0.5) / 10.0;
        u[0] = (1.0 - a) * b.u(k, 0) + a * b.u(k + 1, 0);
        if (plant->advance_to(u, b.t[k] + (j + 1) * b.dt / 10.0) != Status::Ok) return INFINITY;
      }
      worst = std::max(worst, std::abs(plant->q()[ic] - b.q(k + 1, ic)));
    }
  }
  return worst;
}

}  // namespace

TEST(BoundedInverse, TheCartPoleWithTheCartAsOutputIsNonMinimumPhaseAlongItsTask) {
  const auto s = cart_pole();
  EXPECT_TRUE(s.bounded);  // controller.inverse: auto chose it
  const InternalDynamicsAlong a =
      internal_dynamics_along(*s.model, s.task, s.t_start, s.loop.t_end, 5);
  EXPECT_EQ(a.kind, InternalDynamics::NonMinimumPhase);
  for (const ZeroDynamics& z : a.at) {
    ASSERT_EQ(z.eigenvalues.size(), 2);
    // the rest at every cart position is the same pendulum: +-sqrt(g/L) to round-off
    EXPECT_NEAR(z.growth_rate(), std::sqrt(kG / kL), 1e-9 * std::sqrt(kG / kL));
    EXPECT_NEAR(std::abs(z.eigenvalues[0].real()), std::sqrt(kG / kL), 1e-9 * std::sqrt(kG / kL));
    EXPECT_NEAR(z.eigenvalues[0].real() + z.eigenvalues[1].real(), 0.0, 1e-9);
  }
}

// The bounded inverse's force, fed to the plant, reproduces the cart's motion. The plant is
// unstable (an error grows like exp(sqrt(g/L) t)), so each forward run starts from the
// inverse's state and lasts 0.5 s (growth x9.2 at most); the windows cover the whole motion
// and its pre- and post-actuation. The deviation falls as h^2 (the inverse's central
// differences) and is below 0.1 mm at 10 ms.
TEST(BoundedInverse, TheCartPoleForceReproducesTheCartsMotionOnThePlant) {
  const auto s = cart_pole();
  std::vector<double> dev;
  for (double dt : {0.01, 0.005, 0.0025}) {
    const BoundedInverse b = bounded_inverse(*s.model, s.task, s.t_start, s.loop.t_end, dt);
    // the pre-actuation: the pendulum leans before the cart moves, by about ln(1e3)/sqrt(g/L)
    EXPECT_GT(b.pre_actuation(), 0.3);
    EXPECT_LT(b.pre_actuation(), 1.0);
    EXPECT_GT(b.post_actuation(), 0.3);
    // bounded, at rest at the horizon's ends
    EXPECT_LT(b.u.cwiseAbs().maxCoeff(), 5.0);
    EXPECT_LT(std::abs(b.u(0, 0)), 1e-6);
    EXPECT_LT(std::abs(b.u(b.u.rows() - 1, 0)), 1e-6);
    dev.push_back(forward_deviation(s, b, b.moves_from - 0.5, b.moves_until + 0.5, 0.5));
    std::printf("dt %.4f: the cart's largest deviation on the plant %.3e m\n", dt, dev.back());
  }
  EXPECT_LT(dev[0], 1e-4);
  for (std::size_t i = 1; i < dev.size(); ++i) EXPECT_NEAR(dev[i - 1] / dev[i], 4.0, 0.8);
}

// The closed loop follows the bounded inverse with the LQR gains of the upright rest: the cart
// within 1 mm of its path with the pendulum up, from the plant's start at the horizon's first
// instant to its end. On a plant whose bob is 10 % heavier than the controller's model (the
// feedforward then wrong by the bob's share of the force), pushed 2 mm at the start, the loop
// still holds the pendulum up to the end (the cart's error is then the gains' matter: 3.4 mm
// with the default LQR weights, docs/control.md).
TEST(BoundedInverse, TheCartPoleClosedLoopTracksTheCartWithThePendulumUp) {
  auto s = cart_pole();
  for (const bool off_model : {false, true}) {
    s.initial_offset = Eigen::VectorXd::Zero(s.model->n());
    if (off_model) {
      s.plant_model = std::make_shared<const Model>(s.plant_family.build({{"m_b", 0.22}}));
      s.initial_offset[s.model->coordinate_index("x_b")] = 0.002;
    }
    Rows rows;
    const RunSummary r = scenario::run_simulate(s, &rows).summary;
    ASSERT_EQ(r.status, Status::Ok) << r.reason;
    EXPECT_TRUE(r.bounded.used);
    const int zb = rows.column("q:z_b"), hc = rows.column("h:x_cart"), pc = rows.column("p:x_cart");
    double z_min = INFINITY, e_max = 0.0;
    for (const auto& v : rows.values) {
      z_min = std::min(z_min, v[zb]);
      e_max = std::max(e_max, std::abs(v[hc] - v[pc]));
    }
    std::printf("%s: the cart's largest error %.3e m, the bob at least %.4f m high\n",
                off_model ? "bob 10 % heavier, pushed 2 mm" : "on the model", e_max, z_min);
    if (!off_model) {
      EXPECT_LT(e_max, 1e-3);
    }
    EXPECT_GT(z_min, 0.45);  // upright: within 25 degrees
  }
}

// The causal inverse on the same outputs diverges (what the bounded one is for).
TEST(BoundedInverse, TheCausalInverseOfTheCartPoleDiverges) {
  auto s = cart_pole();
  s.bounded = false;
  const RunSummary r = scenario::run_inverse(s).summary;
  const double bounded_peak = scenario::bounded_inverse(s).u.cwiseAbs().maxCoeff();
  EXPECT_TRUE(r.status != Status::Ok || r.input_abs_max[0] > 5.0 * bounded_peak)
      << name_of(r.status) << " " << r.input_abs_max[0] << " vs " << bounded_peak;
}

// The bounded inverse's error estimate (the same inverse at half the period on the same
// horizon, Richardson's factor 4/3 of a second-order scheme) is its error: at 10 ms the two
// masses' largest estimate of F is within 5 % of its largest error against the closed form.
TEST(BoundedInverse, ItsErrorEstimateIsItsErrorAgainstTheClosedForm) {
  const auto s = scenario::load_control_scenario(test::example("two_mass_nonminimum_phase.yaml"));
  ASSERT_TRUE(s.error_estimate.enabled);
  const RunSummary r = scenario::run_inverse(s).summary;
  ASSERT_EQ(r.status, Status::Ok) << r.reason;
  ASSERT_EQ(r.error_estimate.rows, r.steps + 1);
  const double error = errors_at(s, s.dt).force;
  std::printf("largest estimate of F %.4e N, largest error %.4e N\n",
              r.error_estimate.estimate_max[0], error);
  EXPECT_NEAR(r.error_estimate.estimate_max[0] / error, 1.0, 0.05);
}
