// Closed forms of Section 4 against physics and against the numerical models: round trips
// through the forward simulator, steady acceleration, and the full planar ACROBOTER model's
// equations of motion.
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/studies/closed_form.hpp"
#include "underact/studies/pendulum.hpp"

using namespace underact;

namespace {
constexpr double g = 9.81;

PathTrajectories test_path() {
  // A spatial rest-to-rest move with a rise. C6: the double pendulum's climber position
  // involves the path's 4th derivative through the connector's acceleration, so its velocity
  // needs the 5th and its acceleration the 6th (a C4 path makes the climber velocity jump).
  return {rest_to_rest(0.3, 2.3, 0.0, 0.3, 6), rest_to_rest(0.3, 2.3, 0.0, -0.2, 6),
          rest_to_rest(0.3, 2.3, -1.2, -1.07, 6), constant(0.5)};
}

// Jump of the climber's k-th derivative across the start of a move of continuity order c.
double climber_jump(PendulumModel model, int c, int k) {
  const PathTrajectories p{rest_to_rest(0.5, 2.0, 0.0, 0.3, c), constant(0.0), constant(-1.2),
                           constant(0.5)};
  const auto ff = pendulum_feedforward(model, p, 2.8, 0.5, g);
  return std::abs(ff.x_cu->expand(0.5).derivative(k) - ff.x_cu->expand_left(0.5).derivative(k));
}

// Forward-simulates a driven plant over [0, 3] s and returns the largest distance between the
// swinging unit (outputs x, y, z) and the desired path.
double round_trip_error(const Model& plant, const PathTrajectories& path) {
  SimulatorSettings s;
  s.integrator = Integrator::DormandPrince45;
  s.rtol = 1e-11;
  s.atol = 1e-13;
  Simulator sim(plant, s);
  sim.reset(plant.initial_positions(), plant.initial_velocities(), 0.0);
  Eigen::VectorXd h(3);
  double err = 0.0;
  for (int k = 0; k < 300; ++k) {
    EXPECT_EQ(sim.advance(Eigen::VectorXd(0), 0.01), Status::Ok);
    plant.output_values(sim.q(), h);
    const double t = sim.t();
    const Eigen::Vector3d d(path.x->value(t), path.y->value(t), path.z->value(t));
    err = std::max(err, (h - d).norm());
  }
  return err;
}

}  // namespace

TEST(ClosedForm, SinglePendulumRoundTrip) {
  // Climber motion and cable length from (13)-(17), prescribed to a simulated pendulum:
  // the bob follows the path to integration tolerance (rtol 1e-11 on ~1 m: below 1e-8 m).
  const auto path = test_path();
  const auto ff = pendulum_feedforward(PendulumModel::Single, path, 2.8, 0.5, g);
  const double err = round_trip_error(driven_single_pendulum(ff, 1.0, 2.8, g, 0.0), path);
  std::cout << "[ figures  ] single pendulum round trip: max path error " << err << " m\n";
  EXPECT_LT(err, 1e-8);
}

TEST(ClosedForm, DoublePendulumRoundTrip) {
  // Climber and both cable lengths from the corrected (20)-(26), prescribed to a simulated
  // double pendulum: the swinging unit follows the path.
  const auto path = test_path();
  const auto ff = pendulum_feedforward(PendulumModel::Double, path, 2.8, 0.5, g);
  const double err = round_trip_error(driven_double_pendulum(ff, 1.0, 0.5, 2.8, g, 0.0), path);
  std::cout << "[ figures  ] double pendulum round trip: max path error " << err << " m\n";
  EXPECT_LT(err, 1e-8);
}

TEST(ClosedForm, PathContinuityNeededForASmoothClimber) {
  // Section 4.1: the single pendulum needs C4 paths for continuous climber accelerations
  // (x_cu = x - x'' z/(z''+g) involves x''''); the double pendulum needs C6.
  EXPECT_GT(climber_jump(PendulumModel::Single, 2, 2), 1e-3);   // C2 path: acceleration jumps
  EXPECT_LT(climber_jump(PendulumModel::Single, 4, 2), 1e-12);  // C4: continuous
  EXPECT_GT(climber_jump(PendulumModel::Double, 4, 1), 1e-4);   // C4: velocity jumps
  EXPECT_GT(climber_jump(PendulumModel::Double, 5, 2), 1e-3);   // C5: acceleration jumps
  EXPECT_LT(climber_jump(PendulumModel::Double, 6, 2), 1e-12);  // C6: continuous
}

TEST(ClosedForm, SteadyHorizontalAccelerationTiltsBothCablesByAtanAOverG) {
  const double a = 1.7, h = 0.5, m_su = 5.0, m_cc = 0.5;
  const Taylor t = Taylor::variable(0.8);
  PendulumPath p{0.5 * a * t * t, Taylor::constant(0.0), Taylor::constant(-1.5),
                 Taylor::constant(h)};
  DoublePendulumSolution d;
  ASSERT_EQ(solve_double_pendulum(p, m_su, m_cc, g, d), Status::Ok);
  const double lower = std::atan2(d.x_cc.c[0] - p.x.c[0], h);
  const double upper = std::atan2(d.x_cu.c[0] - d.x_cc.c[0], -d.z_cc.c[0]);
  EXPECT_NEAR(lower, std::atan(a / g), 1e-14);
  EXPECT_NEAR(upper, std::atan(a / g), 1e-14);
  EXPECT_NEAR(d.F_x.c[0], (m_su + m_cc) * a, 1e-12);  // momentum of the whole chain
  EXPECT_NEAR(d.F_c2.c[0], m_su * std::hypot(a, g), 1e-12);
  EXPECT_NEAR(d.F_c1.c[0], (m_su + m_cc) * std::hypot(a, g), 1e-12);
  // The printed (24) (denominator m_cc l2 (z''+h''+g) - F_c2 h) fails this check.
  const double l2 = d.l2.c[0], F2 = d.F_c2.c[0], xcc = d.x_cc.c[0], x = p.x.c[0];
  const double printed =
      xcc + (F2 * (x - xcc) - m_cc * l2 * a) / (m_cc * l2 * g - F2 * h) * (h + p.z.c[0]);
  EXPECT_GT(std::abs(std::atan2(printed - xcc, -d.z_cc.c[0]) - std::atan(a / g)), 0.1);

  SinglePendulumSolution s;
  ASSERT_EQ(solve_single_pendulum(p, m_su, g, s), Status::Ok);
  EXPECT_NEAR(std::atan2(s.x_cu.c[0] - x, 1.5), std::atan(a / g), 1e-14);
  EXPECT_NEAR(s.F_c.c[0], m_su * std::hypot(a, g), 1e-12);
}

TEST(ClosedForm, SlackCableIsReported) {
  // z'' <= -g: the unit would have to fall faster than gravity.
  const Taylor t = Taylor::variable(0.0);
  PendulumPath p{Taylor::constant(0.0), Taylor::constant(0.0), -1.0 - 6.0 * t * t,
                 Taylor::constant(0.5)};
  SinglePendulumSolution s;
  DoublePendulumSolution d;
  EXPECT_EQ(solve_single_pendulum(p, 2.0, g, s), Status::SlackCable);
  EXPECT_EQ(solve_double_pendulum(p, 2.0, 0.5, g, d), Status::SlackCable);
}

TEST(ClosedForm, CompletePlanarModelSatisfiesTheAcroboterEquationsOfMotion) {
  // The paper's Section 6 path. From the closed forms, the full planar configuration
  // q = [x1, x2, z2, x3, z3, x4, z4] and its second derivative are known exactly; the
  // numerical model must then balance M q'' - Q_g = H u - Phi_q^T lambda with
  // u = [F_L, F1, F2, F3] = [m_CU x1'' + F_x, F_c1, F1(planar), F2(planar)].
  const Model model = io::load_model_file(test::example("acroboter_planar.yaml"));
  const double m_su = 5.0, m_cc = 0.5, m_cu = 1.0, L = 0.5;
  const auto x = atan_step(0.25, 2.5, 6.0);
  const auto z = ramp(-1.5, 0.02);
  const auto hc = constant(0.5);
  double worst_residual = 0.0, worst_u = 0.0, worst_xcc = 0.0;
  for (double t = 0.0; t <= 12.0; t += 0.25) {
    const PendulumPath p{x->expand(t), Taylor::constant(0.0), z->expand(t), hc->expand(t)};
    DoublePendulumSolution d;
    PlanarConnectorSolution c;
    ASSERT_EQ(solve_double_pendulum(p, m_su, m_cc, g, d), Status::Ok);
    ASSERT_EQ(solve_planar_connector(p.x, p.z, p.h_cc, L / 2, L / 2, 0.0, m_su, g, c), Status::Ok);
    // (32) reduces to (20) for c = 0 and a = b
    worst_xcc = std::max(worst_xcc, std::abs(c.x_cc.c[0] - d.x_cc.c[0]));
    const Taylor q_t[7] = {d.x_cu, c.x_cc, c.z_cc, p.x - L / 2, p.z, p.x + L / 2, p.z};
    Eigen::VectorXd q(7), qdd(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = q_t[i].c[0];
      qdd[i] = q_t[i].derivative(2);
    }
    Eigen::VectorXd u(4);
    u << m_cu * d.x_cu.derivative(2) + d.F_x.c[0], d.F_c1.c[0], c.F1.c[0], c.F2.c[0];
    Eigen::MatrixXd H(7, 4), J(1, 7);
    model.input_matrix(q, H);
    model.constraint_jacobian(q, t, J);
    // the bar's multiplier from the least-squares fit of the remaining residual
    const Eigen::VectorXd r0 = model.mass_matrix() * qdd - model.gravity_force() - H * u;
    const double lambda = -(J.row(0).dot(r0)) / J.row(0).squaredNorm();
    const Eigen::VectorXd r = r0 + J.transpose() * lambda;
    worst_residual = std::max(worst_residual, r.cwiseAbs().maxCoeff());
    worst_u = std::max(worst_u, u.cwiseAbs().maxCoeff());
  }
  std::cout << "[ figures  ] planar closed form in the numerical EOM: max residual "
            << worst_residual << " N (inputs up to " << worst_u << " N)\n";
  EXPECT_LT(worst_xcc, 1e-14);
  EXPECT_LT(worst_residual, 1e-11);
}
