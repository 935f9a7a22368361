// Forward dynamics: conservation, constraint drift, convergence order, projection.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "helpers.hpp"
#include "underact/core/error.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/model/builder.hpp"

using namespace underact;
using test::vec;

namespace {

// Passive double pendulum from two distance constraints, point masses m1, m2, links L1, L2.
Model double_pendulum(double th1, double th2) {
  const double L1 = 1.0, L2 = 0.8;
  ModelBuilder b(2, "double_pendulum");
  b.add_anchor("O", vec({0, 0}));
  b.add_point("P1", {"x1", "z1"}, 1.0).add_point("P2", {"x2", "z2"}, 1.5);
  b.add_distance("L1", "O", "P1", L1).add_distance("L2", "P1", "P2", L2);
  b.set_initial_position("x1", L1 * std::sin(th1)).set_initial_position("z1", -L1 * std::cos(th1));
  b.set_initial_position("x2", L1 * std::sin(th1) + L2 * std::sin(th2));
  b.set_initial_position("z2", -L1 * std::cos(th1) - L2 * std::cos(th2));
  return b.build();
}

}  // namespace

TEST(Simulator, PassiveDoublePendulumConservesEnergyAndConstraints) {
  const Model m = double_pendulum(1.0, 2.0);  // large swings: chaotic motion
  SimulatorSettings s;
  s.integrator = Integrator::DormandPrince45;
  s.rtol = 1e-12;
  s.atol = 1e-14;
  Simulator sim(m, s);
  sim.reset(m.initial_positions(), m.initial_velocities());
  // Energy measured above the hanging rest position q_rest, where V = 0.
  Eigen::VectorXd q_rest(4);
  q_rest << 0, -1.0, 0, -1.8;
  auto energy = [&] { return m.energy(sim.q(), sim.v()) + m.gravity_force().dot(q_rest); };
  const double E0 = energy();
  ASSERT_GT(E0, 10.0);
  double drift = 0.0, violation = 0.0, speed = 0.0;
  Eigen::VectorXd phi(2);
  for (int k = 0; k < 1000; ++k) {  // 10 s in sampling periods of 10 ms
    ASSERT_EQ(sim.advance(Eigen::VectorXd(0), 0.01), Status::Ok) << "at t = " << sim.t();
    drift = std::max(drift, std::abs(energy() - E0) / E0);
    m.phi(sim.q(), sim.t(), phi);
    violation = std::max(violation, phi.cwiseAbs().maxCoeff());
    speed = std::max(speed, sim.v().cwiseAbs().maxCoeff());
  }
  RecordProperty("relative_energy_drift", std::to_string(drift));
  RecordProperty("constraint_violation", std::to_string(violation));
  std::cout << "[ figures  ] double pendulum 10 s: relative energy drift " << drift
            << ", max |phi| " << violation << " m^2\n";
  EXPECT_NEAR(sim.t(), 10.0, 1e-12);
  EXPECT_GT(speed, 3.0);  // it really swung
  EXPECT_LT(drift, 1e-8);
  EXPECT_LT(violation, 1e-10);
}

TEST(Simulator, RK4IsFourthOrder) {
  // Error at t = 2 s against a tight adaptive reference; halving the step must divide the
  // error by about 2^4 = 16 (accept 12..20 for the asymptotic range).
  const Model m = double_pendulum(0.5, 0.9);
  SimulatorSettings ref_s;
  ref_s.integrator = Integrator::DormandPrince45;
  ref_s.rtol = 1e-13;
  ref_s.atol = 1e-15;
  Simulator ref(m, ref_s);
  ref.reset(m.initial_positions(), m.initial_velocities());
  for (int k = 0; k < 100; ++k) ASSERT_EQ(ref.advance(Eigen::VectorXd(0), 0.02), Status::Ok);
  double err[2];
  for (int i = 0; i < 2; ++i) {
    SimulatorSettings s;
    s.substeps = 4 << i;
    Simulator sim(m, s);
    sim.reset(m.initial_positions(), m.initial_velocities());
    for (int k = 0; k < 100; ++k) ASSERT_EQ(sim.advance(Eigen::VectorXd(0), 0.02), Status::Ok);
    err[i] = (sim.q() - ref.q()).cwiseAbs().maxCoeff();
  }
  const double ratio = err[0] / err[1];
  std::cout << "[ figures  ] RK4 error h = 5 ms: " << err[0] << ", h = 2.5 ms: " << err[1]
            << ", ratio " << ratio << "\n";
  EXPECT_GT(ratio, 12.0);
  EXPECT_LT(ratio, 20.0);
}

TEST(Simulator, SmallOscillationPeriodOfASinglePendulum) {
  // Physics check: T = 2 pi sqrt(L/g) for small amplitude (0.01 rad: amplitude correction
  // 1 + th^2/16 ~ 6e-6 relative).
  const double L = 0.7, g = 9.81, th = 0.01;
  ModelBuilder b(2, "pendulum");
  b.add_anchor("O", vec({0, 0})).add_point("P", {"x", "z"}, 2.0).add_distance("rod", "O", "P", L);
  b.set_initial_position("x", L * std::sin(th)).set_initial_position("z", -L * std::cos(th));
  const Model m = b.build();
  SimulatorSettings s;
  s.substeps = 20;
  Simulator sim(m, s);
  sim.reset(m.initial_positions(), m.initial_velocities());
  double prev_x = sim.q()[0], t_cross = -1.0;
  const double dt = 0.001;
  // the first upward zero crossing of x is at 3/4 of the period
  while (sim.t() < 2.0) {
    ASSERT_EQ(sim.advance(Eigen::VectorXd(0), dt), Status::Ok);
    const double x = sim.q()[0];
    if (prev_x < 0.0 && x >= 0.0) {
      t_cross = sim.t() - dt * x / (x - prev_x);
      break;
    }
    prev_x = x;
  }
  const double T = 2.0 * std::numbers::pi * std::sqrt(L / g);
  EXPECT_NEAR(t_cross, 0.75 * T, 1e-4 * T);
}

TEST(Simulator, ProjectionPutsPositionsAndVelocitiesOnTheManifold) {
  const Model m = double_pendulum(0.3, -0.4);
  Eigen::VectorXd q = m.initial_positions(), v(4);
  q += Eigen::Vector4d(0.02, -0.03, 0.01, 0.05);
  v << 0.3, -0.2, 1.0, 0.5;
  const double err = project_onto_constraints(m, 0.0, q, v);
  Eigen::VectorXd phi(2);
  Eigen::MatrixXd J(2, 4);
  m.phi(q, 0.0, phi);
  m.constraint_jacobian(q, 0.0, J);
  EXPECT_LT(err, 1e-13);
  EXPECT_LT(phi.cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((J * v).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((q - m.initial_positions()).norm(), 0.1);
}

TEST(Simulator, RejectsBadSettingsAndNonPositiveTension) {
  ModelBuilder b(2, "hang");
  b.add_anchor("O", vec({0, 0})).add_point("P", {"x", "z"}, 1.0).add_cable("T", "O", "P");
  b.set_initial_position("z", -1.0);
  const Model m = b.build();
  SimulatorSettings bad;
  bad.substeps = 0;
  EXPECT_THROW(Simulator(m, bad), Error);
  Simulator sim(m);
  sim.reset(m.initial_positions(), m.initial_velocities());
  EXPECT_EQ(sim.advance(Eigen::VectorXd::Constant(1, -1.0), 0.01), Status::SlackCable);
  EXPECT_EQ(sim.report().slack_input, 0);
  EXPECT_EQ(sim.t(), 0.0);  // state untouched
  // a tension of exactly 0 is slack too (cables only pull), the smallest positive one is not
  EXPECT_EQ(sim.advance(Eigen::VectorXd::Constant(1, 0.0), 0.01), Status::SlackCable);
  EXPECT_EQ(m.slack_input(Eigen::VectorXd::Constant(1, 0.0)), 0);
  EXPECT_EQ(m.slack_input(Eigen::VectorXd::Constant(1, -0.0)), 0);
  EXPECT_EQ(m.slack_input(Eigen::VectorXd::Constant(1, NAN)), 0);
  EXPECT_EQ(m.slack_input(Eigen::VectorXd::Constant(1, 1e-300)), -1);
  EXPECT_EQ(sim.advance(Eigen::VectorXd::Constant(1, 9.81), 0.01), Status::Ok);
  EXPECT_LT((sim.q() - m.initial_positions()).norm(), 1e-12);  // held exactly by m g
}

// The adaptive integrator's tolerances stop at round-off, and one advance stops at its step
// budget: Baumgarte gains of 1e7 1/s put eigenvalues near -1e7 in the stabilised dynamics, so
// an explicit step must be below about 3e-7 s and the 10 ms period needs some 3e4 of them.
TEST(Simulator, AdaptiveToleranceFloorsAndStepBudget) {
  SimulatorSettings s;
  s.integrator = Integrator::DormandPrince45;
  SimulatorSettings t = s;
  const auto validate = [&t] { t.validate(); };
  t.rtol = limits::kMinRelativeTolerance;
  t.atol = limits::kMinAbsoluteTolerance;
  EXPECT_EQ(test::field_of(validate), "");  // accepted
  t.rtol = std::nextafter(limits::kMinRelativeTolerance, 0.0);
  EXPECT_EQ(test::field_of(validate), "rtol");
  t.rtol = 1e-9;
  t.atol = std::nextafter(limits::kMinAbsoluteTolerance, 0.0);
  EXPECT_EQ(test::field_of(validate), "atol");
  t.atol = 4e-315;  // subnormal
  EXPECT_EQ(test::field_of(validate), "atol");

  const Model m = double_pendulum(1.0, 2.0);
  s.alpha = s.beta = 1e7;
  s.max_steps = 300;
  Simulator sim(m, s);
  sim.reset(m.initial_positions(), m.initial_velocities());
  EXPECT_EQ(sim.advance(Eigen::VectorXd(0), 0.01), Status::StepSizeTooSmall);
  EXPECT_EQ(sim.report().steps + sim.report().rejected, 300);
  EXPECT_EQ(sim.t(), 0.0);  // state untouched
  // the same plant with gains of 10 1/s takes a few steps
  s.alpha = s.beta = 10.0;
  Simulator soft(m, s);
  soft.reset(m.initial_positions(), m.initial_velocities());
  EXPECT_EQ(soft.advance(Eigen::VectorXd(0), 0.01), Status::Ok);
  EXPECT_LT(soft.report().steps, 30);
}

TEST(Simulator, BaumgarteStabilisationDecaysAsItsGainsSay) {
  // (51) imposes phi'' + 2 alpha phi' + beta^2 phi = 0 on the constraint residual exactly (the
  // acceleration-level equation is linear in q''). A pendulum started off its constraint, at
  // rest, must follow its solution: for alpha = 3, beta = 5 1/s the roots are -3 +- 4i,
  // phi(t) = e^{-3t} (phi0 cos 4t + 3/4 phi0 sin 4t); for alpha = beta = 10 (critical damping)
  // phi(t) = phi0 (1 + 10 t) e^{-10 t}. RK4 at h = 0.1 ms: local error ~(h omega)^5 / 120 ~ 1e-17
  // per step for omega <= 10 1/s, ~1e-13 over the 10^4 steps with round-off: 1e-11 allowed.
  ModelBuilder b(2, "pendulum");
  b.add_anchor("O", vec({0, 0})).add_point("P", {"x", "z"}, 1.0).add_distance("rod", "O", "P", 1.0);
  b.set_initial_position("x", 0.6).set_initial_position("z", -0.9);  // |P|^2 = 1.17: off by 0.17
  const Model m = b.build();
  struct Gains {
    double alpha, beta;
    std::function<double(double)> phi;  // over phi0
  };
  for (const Gains& g :
       {Gains{
            3.0, 5.0,
            [](double t) { return std::exp(-3 * t) * (std::cos(4 * t) + 0.75 * std::sin(4 * t)); }},
        Gains{10.0, 10.0, [](double t) { return (1 + 10 * t) * std::exp(-10 * t); }}}) {
    SimulatorSettings s;
    s.alpha = g.alpha;
    s.beta = g.beta;
    s.substeps = 100;
    Simulator sim(m, s);
    sim.reset(m.initial_positions(), Eigen::VectorXd::Zero(2), 0.0, false);
    Eigen::VectorXd phi(1);
    m.phi(sim.q(), 0.0, phi);
    const double phi0 = phi[0];
    ASSERT_NEAR(phi0, 0.17, 1e-12);
    double err = 0.0;
    for (int k = 1; k <= 100; ++k) {
      ASSERT_EQ(sim.advance(Eigen::VectorXd(0), 0.01), Status::Ok);
      m.phi(sim.q(), sim.t(), phi);
      err = std::max(err, std::abs(phi[0] / phi0 - g.phi(sim.t())));
    }
    std::cout << "[ figures  ] Baumgarte alpha " << g.alpha << ", beta " << g.beta
              << ": max |phi/phi0 - closed form| over 1 s " << err << "\n";
    EXPECT_LT(err, 1e-11);
  }
}

// With a positive definite mass matrix the simulator solves the constraint forces from the
// Schur complement S = Phi_q M^-1 Phi_q^T (docs/performance.md, "The plant"): the same
// accelerations and multipliers as the (n + m) x (n + m) KKT system of (51), solved here densely
// by full-pivot LU, at states off the constraints (the Baumgarte terms count) and random inputs.
// Tolerance 1e-11 of the solution's size: round-off of eps times the KKT matrix's condition (a
// few hundred here). One constraint (the planar ACROBOTER: S a number) and two (the double
// pendulum: S by Cholesky).
TEST(Simulator, TheSchurComplementSolvesTheKktSystem) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const Model acro = io::load_model_file(test::example("acroboter_planar.yaml"));
  const Model pend = double_pendulum(0.3, -0.5);
  for (const Model* model : {&acro, &pend}) {
    const int n = model->n(), m = model->m(), l = model->l();
    SimulatorSettings settings;
    settings.alpha = 10.0;
    settings.beta = 10.0;
    Simulator sim(*model, settings);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd q = model->initial_positions(), v(n), u(l);
      for (int i = 0; i < n; ++i) {
        q[i] += 0.05 * d(rng);
        v[i] = 0.5 * d(rng);
      }
      for (int k = 0; k < l; ++k) u[k] = 20.0 + 10.0 * d(rng);  // cables pull
      Eigen::VectorXd a(n), lam(m);
      ASSERT_TRUE(sim.accelerations(0.3, q, v, u, a, lam));
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m), Pq(m, n);
      Eigen::VectorXd rhs(n + m), f(n), phi(m), pt(m), gam(m);
      model->constraint_jacobian(q, 0.3, Pq);
      model->phi(q, 0.3, phi);
      model->phi_t(q, 0.3, pt);
      model->gamma(q, v, 0.3, gam);
      model->input_forces(q, u, f);
      K.topLeftCorner(n, n) = model->mass_matrix();
      K.topRightCorner(n, m) = Pq.transpose();
      K.bottomLeftCorner(m, n) = Pq;
      rhs.head(n) = f + model->gravity_force();
      rhs.tail(m) = -(gam + 20.0 * (pt + Pq * v) + 100.0 * phi);
      const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
      const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
      EXPECT_LT((a - x.head(n)).cwiseAbs().maxCoeff(), 1e-11 * scale);
      EXPECT_LT((lam - x.tail(m)).cwiseAbs().maxCoeff(), 1e-11 * scale);
    }
  }
}
