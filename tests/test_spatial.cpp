// The spatial vocabulary: the rigid body on four basic points, body-fixed points, vectors,
// forces and torques, points moving in a plane, joint torques and link forces. Each element's
// derivatives against finite differences; the mass matrix against the textbook kinetic energy;
// every input's column against the power it must deliver on a rigid motion; a free body's
// energy and angular momentum; and the spatial ACROBOTER's static tensions (docs/assumptions.md).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "derivative_random.hpp"
#include "helpers.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/model/builder.hpp"

using namespace underact;
using test::check_random;
using test::vec;

namespace {

// A body frame that is not the principal one: four basic points, an off-centre CG, a full
// inertia tensor (principal moments 0.05, 0.08, 0.11 kg m^2 turned by a fixed rotation).
struct Body {
  std::vector<Eigen::Vector3d> b{
      {0.3, 0.0, 0.05}, {-0.1, 0.25, 0.0}, {-0.12, -0.2, 0.02}, {0.02, 0.01, -0.3}};
  double m = 2.5;
  Eigen::Vector3d cg{0.04, -0.03, -0.06};
  Eigen::Matrix3d J;
  Body() {
    const Eigen::Matrix3d Q =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    J = Q * Eigen::Vector3d(0.05, 0.08, 0.11).asDiagonal() * Q.transpose();
  }
};

SpatialVector sv(const Eigen::Vector3d& v) {
  return vec({v[0], v[1], v[2]});
}

Eigen::Vector3d e3(const SpatialVector& v) {
  return {v[0], v[1], v[2]};
}

// The body on points P1..P4, optionally hanging from an anchor by a cable, with a body point,
// a body vector, a fan force at an off-centre point and a torque about a skew axis.
Model body_model(double gravity, bool with_inputs) {
  const Body B;
  ModelBuilder mb(3, "body");
  mb.set_gravity(gravity);
  for (int k = 0; k < 4; ++k) {
    const std::string i = std::to_string(k + 1);
    mb.add_point("P" + i, {"x" + i, "y" + i, "z" + i});
    mb.set_initial_position("x" + i, B.b[k][0])
        .set_initial_position("y" + i, B.b[k][1])
        .set_initial_position("z" + i, B.b[k][2] - 1.0);
  }
  RigidBody3DSpec s;
  s.name = "B";
  s.points = {"P1", "P2", "P3", "P4"};
  for (const auto& p : B.b) s.positions.push_back(sv(p));
  s.mass = B.m;
  s.cg = sv(B.cg);
  s.inertia = B.J;
  mb.add_rigid_body_3d(s);
  mb.add_body_point("tip", "B", vec({0.1, 0.2, -0.25}));
  mb.add_body_vector("axis", "B", vec({0.2, -0.4, 1.0}));
  if (with_inputs) {
    mb.add_anchor("A", vec({0.1, 0.2, 0.0}));
    mb.add_cable("hang", "A", "tip");
    mb.add_body_force("fan", "B", vec({0.1, -0.05, 0.02}), vec({1.0, 0.5, -0.2}));
    mb.add_body_torque("spin", "B", vec({0.3, -0.2, 1.0}));
  }
  mb.add_output("ax", "axis.x");
  return mb.build();
}

// The RRT climber of the spatial ACROBOTER with a hanging point mass, plus a joint torque
// about an axis not normal to its link (the projected form).
Model rrt_model() {
  ModelBuilder mb(3, "rrt");
  mb.add_anchor("A", vec({-0.6, 0, 0}));
  mb.add_plane_point("J", {"xJ", "yJ"}, 1.0, vec({0, 0, 0}), vec({1, 0, 0}), vec({0.3, 1, 0}));
  mb.add_plane_point("E", {"xE", "yE"}, 1.0, vec({0, 0, 0}), vec({1, 0, 0}), vec({0, 1, 0}));
  mb.add_point("C", {"xC", "yC", "zC"}, 0.5);
  mb.add_distance("L1", "A", "J", 0.4);
  mb.add_joint_torque("tau1", "A", "J", vec({0, 0, 1}));
  mb.add_joint_torque("tau2", "J", "E", vec({0, 0, 1}), "A", "J");
  mb.add_link_force("F3", "J", "E");
  mb.add_cable("T0", "E", "C");
  mb.add_joint_torque("skew", "E", "C", vec({0.2, 0.1, 1.0}));
  mb.set_initial_position("xJ", -0.4).set_initial_position("yJ", 0.3464);
  mb.set_initial_position("xE", 0.05).set_initial_position("zC", -1.0);
  return mb.build();
}

// A random rotation (from a unit quaternion of normal components).
Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng));
  return q.normalized().toRotationMatrix();
}

// A rigid motion of the body: P_k = r + R b_k, P_k' = v + w x (R b_k).
struct Motion {
  Eigen::Matrix3d R;
  Eigen::Vector3d r, v, w;
};

void place(const Model& model, const Body& B, const Motion& s, Eigen::VectorXd& q,
           Eigen::VectorXd& qd) {
  q = Eigen::VectorXd::Zero(model.n());
  qd = Eigen::VectorXd::Zero(model.n());
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d rb = s.R * B.b[k];
    q.segment<3>(3 * k) = s.r + rb;
    qd.segment<3>(3 * k) = s.v + s.w.cross(rb);
  }
}

// The body's rotation and angular velocity read back from the basic points.
Motion read_motion(const Body& B, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Eigen::Matrix3d W, Bm, Wd;
  for (int k = 0; k < 3; ++k) {
    W.col(k) = q.segment<3>(3 * (k + 1)) - q.segment<3>(0);
    Wd.col(k) = qd.segment<3>(3 * (k + 1)) - qd.segment<3>(0);
    Bm.col(k) = B.b[k + 1] - B.b[0];
  }
  Motion s;
  s.R = W * Bm.inverse();
  // W' = [w]x W, so [w]x = W' W^-1 (skew-symmetric on a rigid motion); read its axial part.
  const Eigen::Matrix3d S = Wd * W.inverse();
  s.w = 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
  s.r = q.segment<3>(0) - s.R * B.b[0];
  s.v = qd.segment<3>(0) - s.w.cross(s.R * B.b[0]);
  return s;
}

}  // namespace

TEST(SpatialDerivatives, RigidBodyBodyForceTorqueCable) {
  check_random(body_model(9.81, true), 21, 25, 0.05);
}

TEST(SpatialDerivatives, PlanePointsJointTorquesLinkForce) {
  check_random(rrt_model(), 22, 25, 0.05);
}

TEST(SpatialDerivatives, SpatialAcroboterModel) {
  check_random(io::load_model_file(test::example("acroboter_spatial.yaml")), 23, 25, 0.05);
}

TEST(SpatialDerivatives, PlanarJointTorque) {
  ModelBuilder mb(2, "arm");
  mb.add_anchor("A", vec({0, 0}));
  mb.add_point("J", {"xJ", "zJ"}, 1.0).add_point("E", {"xE", "zE"}, 2.0);
  mb.add_distance("L1", "A", "J", 0.5);
  mb.add_joint_torque("tau1", "A", "J", SpatialVector(0));
  mb.add_joint_torque("tau2", "J", "E", SpatialVector(0), "A", "J");
  mb.add_link_force("F", "J", "E");
  mb.set_initial_position("xJ", 0.5).set_initial_position("xE", 0.8).set_initial_position("zE",
                                                                                          -0.4);
  check_random(mb.build(), 24, 25, 0.05);
}

// T = 1/2 m |v_G|^2 + 1/2 w^T (R J R^T) w and the power of gravity m g . v_G at random rigid
// motions; the CG point, body point and body vector where the body frame puts them.
TEST(RigidBody3D, KineticEnergyGravityAndBodyPointsMatchTextbookForms) {
  const Body B;
  const Model model = body_model(9.81, false);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Motion s{random_rotation(rng),
                   {U(rng), U(rng), U(rng)},
                   {U(rng), U(rng), U(rng)},
                   {U(rng), U(rng), U(rng)}};
    Eigen::VectorXd q, qd;
    place(model, B, s, q, qd);
    const Eigen::Vector3d vG = s.v + s.w.cross(s.R * B.cg);
    const double T_ref =
        0.5 * B.m * vG.squaredNorm() + 0.5 * s.w.dot(s.R * B.J * s.R.transpose() * s.w);
    const double T = 0.5 * qd.dot(model.mass_matrix() * qd);
    EXPECT_NEAR(T, T_ref, 1e-12 * std::max(1.0, T_ref)) << "trial " << trial;
    const double P_ref = -B.m * 9.81 * vG.z();
    EXPECT_NEAR(model.gravity_force().dot(qd), P_ref, 1e-12 * std::max(1.0, std::abs(P_ref)));
    const Eigen::Vector3d cg = s.r + s.R * B.cg;
    EXPECT_LT((e3(model.point("B.cg")->position(q)) - cg).norm(), 1e-13);
    const Eigen::Vector3d tip = s.r + s.R * Eigen::Vector3d(0.1, 0.2, -0.25);
    EXPECT_LT((e3(model.point("tip")->position(q)) - tip).norm(), 1e-13);
    // the output axis.x is the x component of the rotated unit vector
    Eigen::VectorXd h(1);
    model.output_values(q, h);
    EXPECT_NEAR(h[0], (s.R * Eigen::Vector3d(0.2, -0.4, 1.0).normalized()).x(), 1e-13);
  }
}

// Each input's column H_k times q' is the power of a unit input on a rigid motion: the fan
// force f . v_point, the torque a . w, the cable -t . (v_tip - 0) with t the cable's direction.
TEST(BodyInputs, ColumnsDeliverThePowerOfTheirForceOrTorque) {
  const Body B;
  const Model model = body_model(9.81, true);
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  Eigen::MatrixXd H(model.n(), model.l());
  for (int trial = 0; trial < 20; ++trial) {
    const Motion s{random_rotation(rng),
                   {U(rng), U(rng), U(rng) - 2.0},
                   {U(rng), U(rng), U(rng)},
                   {U(rng), U(rng), U(rng)}};
    Eigen::VectorXd q, qd;
    place(model, B, s, q, qd);
    model.input_matrix(q, H);
    const Eigen::Vector3d tip = s.r + s.R * Eigen::Vector3d(0.1, 0.2, -0.25);
    const Eigen::Vector3d v_tip = s.v + s.w.cross(tip - s.r);
    const Eigen::Vector3d t = (tip - Eigen::Vector3d(0.1, 0.2, 0.0)).normalized();
    EXPECT_NEAR(H.col(0).dot(qd), -t.dot(v_tip), 1e-12);
    const Eigen::Vector3d rf = s.R * Eigen::Vector3d(0.1, -0.05, 0.02);
    const Eigen::Vector3d f = s.R * Eigen::Vector3d(1.0, 0.5, -0.2).normalized();
    EXPECT_NEAR(H.col(1).dot(qd), f.dot(s.v + s.w.cross(rf)), 1e-12);
    const Eigen::Vector3d a = s.R * Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
    EXPECT_NEAR(H.col(2).dot(qd), a.dot(s.w), 1e-12);
  }
}

// The joint torques deliver tau1 th1' + tau2 (th2' - th1') for the links' angles about z, the
// telescopic force F d/dt|E - J|, on random in-plane motions of J and E (off the link
// constraint too: the joint torque's column does not rely on it).
TEST(JointInputs, ColumnsDeliverTheJointPowers) {
  const Model model = rrt_model();
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::MatrixXd H(model.n(), model.l());
  const Eigen::Vector2d A(-0.6, 0.0);
  auto rate = [](const Eigen::Vector2d& d, const Eigen::Vector2d& dd) {
    return (d.x() * dd.y() - d.y() * dd.x()) / d.squaredNorm();  // d/dt atan2(d_y, d_x)
  };
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = model.initial_positions() + test::random_vector(rng, model.n(), 0.1);
    const Eigen::VectorXd qd = test::random_vector(rng, model.n(), 1.0);
    model.input_matrix(q, H);
    // J = (s1, s2 along the plane's orthonormalised directions (1,0,0) and (0.3,1,0)).
    const Eigen::Vector3d u1(1, 0, 0), u2 = Eigen::Vector3d(0, 1, 0);
    const Eigen::Vector3d J3 = q[0] * u1 + q[1] * u2, Jd3 = qd[0] * u1 + qd[1] * u2;
    const Eigen::Vector2d J = J3.head<2>(), Jd = Jd3.head<2>();
    const Eigen::Vector2d E(q[2], q[3]), Ed(qd[2], qd[3]);
    const double th1 = rate(J - A, Jd), th2 = rate(E - J, Ed - Jd);
    EXPECT_NEAR(H.col(0).dot(qd), th1, 1e-12) << "trial " << trial;
    EXPECT_NEAR(H.col(1).dot(qd), th2 - th1, 1e-12);
    EXPECT_NEAR(H.col(2).dot(qd), (E - J).normalized().dot(Ed - Jd), 1e-12);
  }
}

// A free tumbling body under gravity: the energy T + V and the angular momentum about the CG
// stay constant to RK4's error, which falls like h^4 (Baumgarte's terms vanish with the
// constraint drift). Two step sizes measure it.
TEST(RigidBody3D, FreeBodyConservesEnergyAndAngularMomentum) {
  const Body B;
  const Model model = body_model(9.81, false);
  const Motion s0{Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix(),
                  {0.0, 0.0, -1.0},
                  {0.3, -0.2, 1.0},
                  {4.0, -2.0, 6.0}};  // rad/s about no principal axis: the body tumbles
  Eigen::VectorXd q0, v0;
  place(model, B, s0, q0, v0);
  auto momentum = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    const Motion s = read_motion(B, q, qd);
    return Eigen::Vector3d(s.R * B.J * s.R.transpose() * s.w);
  };
  const double E0 = model.energy(q0, v0);
  const Eigen::Vector3d L0 = momentum(q0, v0);
  double drift_E[2], drift_L[2];
  for (int run = 0; run < 2; ++run) {
    SimulatorSettings st;
    st.substeps = run == 0 ? 10 : 20;  // h = 1 ms, then 0.5 ms
    Simulator sim(model, st);
    sim.reset(q0, v0, 0.0, false);
    double dE = 0.0, dL = 0.0;
    for (int k = 0; k < 200; ++k) {  // 2 s in periods of 10 ms
      ASSERT_EQ(sim.advance(Eigen::VectorXd(0), 0.01), Status::Ok);
      dE = std::max(dE, std::abs(model.energy(sim.q(), sim.v()) - E0));
      dL = std::max(dL, (momentum(sim.q(), sim.v()) - L0).norm());
    }
    drift_E[run] = dE;
    drift_L[run] = dL;
  }
  // Fourth order: halving h divides the error by 16; allow 10 for the higher-order terms.
  EXPECT_GT(drift_E[0] / drift_E[1], 10.0) << drift_E[0] << " " << drift_E[1];
  EXPECT_GT(drift_L[0] / drift_L[1], 10.0) << drift_L[0] << " " << drift_L[1];
  EXPECT_LT(drift_E[1], 1e-8 * std::abs(E0));
  EXPECT_LT(drift_L[1], 1e-8 * L0.norm());
  std::printf(
      "free body, 2 s: |dE| %.3g / %.3g J, |dL| %.3g / %.3g N m s (h = 1, 0.5 ms; E0 %.4g,"
      " |L0| %.4g)\n",
      drift_E[0], drift_E[1], drift_L[0], drift_L[1], E0, L0.norm());
}

// The static check of docs/assumptions.md: at the nominal configuration the main cable carries the
// CC and the SU, T0 = (m_CC + m_SU) g, and each orienting cable a third of the SU's weight along
// its slant, T_k = m_SU g L_k / (3 * 0.4) with L_k = sqrt(R^2 + 0.4^2); every other input is 0.
TEST(SpatialAcroboter, StaticTensionsAndOpenLoopModes) {
  const Model model = io::load_model_file(test::example("acroboter_spatial.yaml"));
  EXPECT_EQ(model.n(), 19);
  EXPECT_EQ(model.m(), 7);
  EXPECT_EQ(model.l(), 10);
  const Equilibrium eq = static_equilibrium(model, model.initial_positions());
  EXPECT_LT(eq.residual, 1e-12);
  EXPECT_EQ(eq.rank, model.l() + model.m());
  const double g = 9.81, T0 = (0.5 + 5.0) * g, Tk = 5.0 * g * std::hypot(0.25, 0.4) / (3 * 0.4);
  EXPECT_NEAR(T0, 53.955, 1e-12);
  EXPECT_NEAR(Tk, 19.281, 5e-4);  // the spec's rounding
  for (int i = 0; i < model.l(); ++i) {
    const std::string& name = model.input_names()[i];
    const double ref = name == "T0" ? T0 : (name[0] == 'T' ? Tk : 0.0);
    EXPECT_NEAR(eq.u[i], ref, 1e-9) << name;
  }
  // Open loop with the static inputs held: no growing mode (the CG hangs below the plate);
  // neutral and undamped modes only, the fastest the CC's sway near 19 rad/s.
  const Linearisation lin = linearise(model, model.initial_positions(), eq.u, eq.lambda);
  EXPECT_LT(lin.max_real_part(), 1e-5);
  EXPECT_GT(lin.eigenvalues.imag().maxCoeff(), 18.0);
  EXPECT_LT(lin.eigenvalues.imag().maxCoeff(), 20.0);
  // ... and that mode moves the connector horizontally most
  Eigen::Index fastest;
  lin.eigenvalues.imag().maxCoeff(&fastest);
  Eigen::Index biggest;
  lin.mode_shapes.col(fastest).cwiseAbs().maxCoeff(&biggest);
  const std::string moved = model.coordinate_names()[biggest];
  EXPECT_TRUE(moved == "xC" || moved == "yC") << moved;
}
