// The joints and constraints of natural coordinates: unit vectors, spatial bodies on points
// and vectors, points on lines and planes, constant angles, revolute and prismatic joints.
// Every derivative against central differences; each body layout's mass matrix against the
// textbook kinetic energy; a jib that turns about its mast only; revolute joints as elements
// and as shared points and vectors giving one motion; a slider's textbook acceleration; the
// energy budget of a model built from them; and the model file reading each kind.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "derivative_random.hpp"
#include "energy_budget.hpp"
#include "helpers.hpp"
#include "underact/dynamics/analysis.hpp"
#include "underact/dynamics/simulator.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/model/builder.hpp"

using namespace underact;
using test::check_random;
using test::vec;

namespace {

SpatialVector sv(const Eigen::Vector3d& v) {
  return vec({v[0], v[1], v[2]});
}
Eigen::Vector3d e3(const SpatialVector& v) {
  return {v[0], v[1], v[2]};
}

// The body of test_spatial.cpp: an off-centre CG and a full inertia tensor, and its basic
// elements in four layouts: `points` of its four points b, then 4 - points vectors d.
struct Body {
  std::vector<Eigen::Vector3d> b{
      {0.3, 0.0, 0.05}, {-0.1, 0.25, 0.0}, {-0.12, -0.2, 0.02}, {0.02, 0.01, -0.3}};
  std::vector<Eigen::Vector3d> d{Eigen::Vector3d(0.2, 0.3, 1.0).normalized(),
                                 Eigen::Vector3d(1.0, -0.2, 0.1).normalized(),
                                 Eigen::Vector3d(-0.3, 1.0, 0.2).normalized()};
  double m = 2.5;
  Eigen::Vector3d cg{0.04, -0.03, -0.06};
  Eigen::Matrix3d J;
  Body() {
    const Eigen::Matrix3d Q =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    J = Q * Eigen::Vector3d(0.05, 0.08, 0.11).asDiagonal() * Q.transpose();
  }
};

// The body with `points` basic points (own coordinates) and 4 - points basic vectors (vector
// elements with own coordinates), a body point and a body vector, hanging 1 m below the origin.
Model layout_model(int points) {
  const Body B;
  ModelBuilder mb(3, "layout");
  RigidBody3DSpec s;
  s.name = "B";
  for (int k = 0; k < points; ++k) {
    const std::string i = std::to_string(k + 1);
    mb.add_point("P" + i, {"x" + i, "y" + i, "z" + i});
    mb.set_initial_position("x" + i, B.b[k][0])
        .set_initial_position("y" + i, B.b[k][1])
        .set_initial_position("z" + i, B.b[k][2] - 1.0);
    s.points.push_back("P" + i);
    s.positions.push_back(sv(B.b[k]));
  }
  for (int k = 0; k < 4 - points; ++k) {
    const std::string i = std::to_string(k + 1);
    mb.add_vector("v" + i, {"vx" + i, "vy" + i, "vz" + i}, sv(B.d[k]));
    s.vectors.push_back({"v" + i});
    s.directions.push_back(sv(B.d[k]));
  }
  s.mass = B.m;
  s.cg = sv(B.cg);
  s.inertia = B.J;
  mb.add_rigid_body_3d(s);
  mb.add_body_point("tip", "B", vec({0.1, 0.2, -0.25}));
  mb.add_body_vector("axis", "B", vec({0.2, -0.4, 1.0}));
  mb.add_output("ax", "axis.x");
  return mb.build();
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng));
  return q.normalized().toRotationMatrix();
}

// q and q' of a layout model on the rigid motion (R, r, v, w): points r + R b, vectors R d.
void place(const Body& B, int points, const Eigen::Matrix3d& R, const Eigen::Vector3d& r,
           const Eigen::Vector3d& v, const Eigen::Vector3d& w, Eigen::VectorXd& q,
           Eigen::VectorXd& qd) {
  q.resize(12);
  qd.resize(12);
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d x =
        k < points ? Eigen::Vector3d(R * B.b[k]) : Eigen::Vector3d(R * B.d[k - points]);
    q.segment<3>(3 * k) = k < points ? Eigen::Vector3d(r + x) : x;
    qd.segment<3>(3 * k) = (k < points ? v : Eigen::Vector3d::Zero()) + w.cross(x);
  }
}

}  // namespace

TEST(BodyLayouts, EveryLayoutHasTheTextbookKineticEnergyAndGravity) {
  // four points; three points and a vector; two and two; one point and three vectors: the same
  // body, 1/2 m |v_G|^2 + 1/2 w^T R J R^T w and m g . v_G, its points where its frame puts them
  const Body B;
  for (int points = 1; points <= 4; ++points) {
    const Model model = layout_model(points);
    EXPECT_EQ(model.n(), 12);
    EXPECT_EQ(model.m(), 6) << points << " points";
    std::mt19937 rng(40 + points);
    std::uniform_real_distribution<double> U(-3.0, 3.0);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::Matrix3d R = random_rotation(rng);
      const Eigen::Vector3d r(U(rng), U(rng), U(rng)), v(U(rng), U(rng), U(rng)),
          w(U(rng), U(rng), U(rng));
      Eigen::VectorXd q, qd;
      place(B, points, R, r, v, w, q, qd);
      const Eigen::Vector3d vG = v + w.cross(R * B.cg);
      const double T_ref = 0.5 * B.m * vG.squaredNorm() + 0.5 * w.dot(R * B.J * R.transpose() * w);
      EXPECT_NEAR(0.5 * qd.dot(model.mass_matrix() * qd), T_ref, 1e-12 * std::max(1.0, T_ref))
          << points << " points, trial " << trial;
      EXPECT_NEAR(model.gravity_force().dot(qd), -B.m * 9.81 * vG.z(), 1e-11);
      const Eigen::Vector3d tip = r + R * Eigen::Vector3d(0.1, 0.2, -0.25);
      EXPECT_LT((e3(model.point("tip")->position(q)) - tip).norm(), 1e-13);
      Eigen::VectorXd h(1), phi(6);
      model.output_values(q, h);
      EXPECT_NEAR(h[0], (R * Eigen::Vector3d(0.2, -0.4, 1.0).normalized()).x(), 1e-13);
      model.phi(q, 0.0, phi);
      EXPECT_LT(phi.cwiseAbs().maxCoeff(), 1e-12);  // a rigid placement meets every constraint
    }
    check_random(model, 50 + points, 10, 0.05);
  }
}

namespace {

// A jib: a body on the fixed mast point O and the fixed vertical axis, with two unit vectors of
// its own; inertia 50 kg m^2 about the mast (a flat body: no moment about the axis's normals'
// plane is needed, the axis being fixed).
std::string jib_yaml() {
  return R"(
dimension: 3
elements:
  - {kind: anchor, name: O, position: [0, 0, 0]}
  - {kind: vector, name: u, coordinates: [ux, uy, uz], direction: [1, 0, 0]}
  - {kind: vector, name: w, coordinates: [wx, wy, wz], direction: [0, 1, 0]}
  - {kind: rigid_body_3d, name: jib, points: [O], positions: [[0, 0, 0]],
     vectors: [[0, 0, 1], u, w], directions: [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
     mass: 10, cg: [0, 0, 0], inertia: [25, 25, 50]}
  - {kind: body_torque, name: tau, body: jib, axis: [0, 0, 1]}
  - {kind: body_point, name: tip, body: jib, position: [2, 0, 0]}
)";
}

}  // namespace

TEST(Jib, TurnsAboutItsFixedAxisAtTheTorqueOverItsInertia) {
  const Model m = io::load_model_string(jib_yaml(), "jib.yaml");
  EXPECT_EQ(m.n(), 6);
  EXPECT_EQ(m.dof(), 1);  // u, w unit and normal to each other and to the fixed axis
  check_random(m, 60, 10, 0.05);
  // psi'' = tau / J: 10 N m on 50 kg m^2 for 1 s turns the jib by 0.1 rad
  Simulator sim(m);
  for (int k = 0; k < 100; ++k)
    ASSERT_EQ(sim.advance(Eigen::VectorXd::Constant(1, 10.0), 0.01), Status::Ok);
  const Eigen::Vector3d tip = e3(m.point("tip")->position(sim.q()));
  EXPECT_NEAR(std::atan2(tip.y(), tip.x()), 0.1, 1e-9);
  EXPECT_NEAR(tip.z(), 0.0, 1e-12);
  EXPECT_NEAR(tip.head<2>().norm(), 2.0, 1e-12);
  // a jib on two anchors on its mast (the fixed points' distance is not a constraint: their
  // frame must only agree with where they are)
  const std::string two_anchors = R"(
dimension: 3
elements:
  - {kind: anchor, name: O, position: [0, 0, 0]}
  - {kind: anchor, name: A, position: [0, 0, 1]}
  - {kind: point, name: B, coordinates: [xb, yb, zb]}
  - {kind: point, name: C, coordinates: [xc, yc, zc]}
  - {kind: rigid_body_3d, name: jib, points: [O, A, B, C],
     positions: [[0, 0, 0], [0, 0, 1], [1, 0, 0], [0, 1, 0]],
     mass: 10, cg: [0, 0, 0], inertia: [25, 25, 50]}
initial: {positions: {xb: 1, yc: 1}}
)";
  const Model two = io::load_model_string(two_anchors, "jib2.yaml");
  EXPECT_EQ(two.m(), 5);  // O-A dropped: O, A fixed
  EXPECT_EQ(two.dof(), 1);
  try {
    io::load_model_string(test::edited(two_anchors, "[0, 0, 1], [1, 0, 0]", "[0, 0, 2], [1, 0, 0]"),
                          "jib2.yaml");
    ADD_FAILURE() << "a frame that puts the fixed points elsewhere was accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.description().find("fixed"), std::string::npos) << e.what();
  }
}

namespace {

// A planar double pendulum in space (both links turning about x), its links spatial bodies:
// `joints`: each body on four points of its own, hinged by revolute_joint elements; else the
// natural coordinates' way, the bodies sharing the hinge point and the axis.
Model double_pendulum(bool joints) {
  ModelBuilder mb(3, joints ? "revolute" : "shared");
  mb.add_anchor("O", vec({0, 0, 0}));
  const Eigen::Matrix3d J = Eigen::Vector3d(0.02, 0.03, 0.04).asDiagonal();
  const double a = 0.3;  // the hinge to hinge distance, along -z in both bodies' frames
  if (joints) {
    // body 1: O1 at its hinge, body 2: O2 at its hinge; four points each
    const std::vector<Eigen::Vector3d> b{{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, -a}};
    for (const std::string body : {"1", "2"}) {
      RigidBody3DSpec s;
      s.name = "L" + body;
      for (int k = 0; k < 4; ++k) {
        const std::string p = "P" + body + std::to_string(k);
        mb.add_point(p, {"x" + p, "y" + p, "z" + p});
        const double dz = body == "1" ? 0.0 : -a;
        mb.set_initial_position("x" + p, b[k].x())
            .set_initial_position("y" + p, b[k].y())
            .set_initial_position("z" + p, b[k].z() + dz);
        s.points.push_back(p);
        s.positions.push_back(sv(b[k]));
      }
      s.mass = 1.0;
      s.cg = vec({0.02, 0.01, -0.15});
      s.inertia = J;
      mb.add_rigid_body_3d(s);
      mb.add_body_vector("a" + body, "L" + body, vec({1, 0, 0}));
    }
    mb.add_revolute_joint("hinge1", "P10", "O", {"a1"}, {"", vec({1, 0, 0})});
    mb.add_revolute_joint("hinge2", "P20", "P13", {"a2"}, {"a1"});
  } else {
    // body 1 on O, its tip P (own coordinates), the fixed axis x and a vector w1; body 2 on P,
    // its tip Q, the same axis and a vector w2
    mb.add_point("P", {"xp", "yp", "zp"}).set_initial_position("zp", -a);
    mb.add_point("Q", {"xq", "yq", "zq"}).set_initial_position("zq", -2 * a);
    mb.add_vector("w1", {"w1x", "w1y", "w1z"}, vec({0, 1, 0}));
    mb.add_vector("w2", {"w2x", "w2y", "w2z"}, vec({0, 1, 0}));
    for (const std::string body : {"1", "2"}) {
      RigidBody3DSpec s;
      s.name = "L" + body;
      s.points =
          body == "1" ? std::vector<std::string>{"O", "P"} : std::vector<std::string>{"P", "Q"};
      s.positions = {vec({0, 0, 0}), vec({0, 0, -a})};
      s.vectors = {{"", vec({1, 0, 0})}, {"w" + body}};
      s.directions = {vec({1, 0, 0}), vec({0, 1, 0})};
      s.mass = 1.0;
      s.cg = vec({0.02, 0.01, -0.15});
      s.inertia = J;
      mb.add_rigid_body_3d(s);
    }
  }
  return mb.build();
}

// The second link's CG (its frame's (0.02, 0.01, -0.15)) after `seconds` of free swinging from
// both links turned by 0.4 and -0.3 rad about x.
Eigen::Vector3d swing(const Model& m, double seconds) {
  // place by rotating the initial configuration: link 1 about O, link 2 about its hinge
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d R2 = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::VectorXd q = m.initial_positions();
  const Eigen::Vector3d hinge = R1 * Eigen::Vector3d(0, 0, -0.3);
  for (int i = 0; i < m.n(); i += 3) {
    const std::string c = m.coordinate_names()[i];
    Eigen::Vector3d x = q.segment<3>(i);
    const bool vector = c[0] == 'w';
    const bool second = c.find("P2") != std::string::npos || c == "xq" || c == "w2x";
    if (vector)
      x = (second ? R2 : R1) * x;
    else if (second)
      x = hinge + R2 * (x - Eigen::Vector3d(0, 0, -0.3));
    else
      x = R1 * x;
    q.segment<3>(i) = x;
  }
  SimulatorSettings s;
  s.substeps = 20;
  Simulator sim(m, s);
  sim.reset(q, Eigen::VectorXd::Zero(m.n()), 0.0, true);
  for (int k = 0; k < std::lround(seconds / 0.005); ++k)
    EXPECT_EQ(sim.advance(Eigen::VectorXd::Zero(0), 0.005), Status::Ok);
  return e3(m.point("L2.cg")->position(sim.q()));
}

}  // namespace

TEST(RevoluteJoint, ElementsAndSharedElementsGiveOneMotion) {
  const Model joints = double_pendulum(true), shared = double_pendulum(false);
  EXPECT_EQ(joints.dof(), 2);
  EXPECT_EQ(shared.dof(), 2);
  check_random(joints, 61, 10, 0.05);
  check_random(shared, 62, 10, 0.05);
  const Eigen::Vector3d a = swing(joints, 1.0), b = swing(shared, 1.0);
  // two models of one double pendulum whose coordinates are affine functions of each other: RK4
  // commutes with affine maps, so they agree to round-off and the Baumgarte terms of their
  // different constraint sets, which act on drifts of O(h^5) (measured 1.2e-15 m at 0.25, 0.5
  // and 0.125 ms)
  EXPECT_LT((a - b).norm(), 1e-10) << a.transpose() << " vs " << b.transpose();
  EXPECT_NEAR(a.x(), 0.02, 1e-9);                    // the motion stays in the plane x = const
  EXPECT_GT((a - swing(joints, 0.0)).norm(), 0.05);  // and it did swing
}

TEST(PrismaticJoint, ASliderRunsDownItsRailAtGSinAlpha) {
  // a block on a rail inclined by alpha = 0.5 rad in the x-z plane: it slides at g sin(alpha)
  // without turning
  const double alpha = 0.5;
  const Eigen::Vector3d axis(std::cos(alpha), 0, -std::sin(alpha));
  ModelBuilder mb(3, "slider");
  mb.add_anchor("O", vec({0, 0, 0}));
  const std::vector<Eigen::Vector3d> b{{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
  RigidBody3DSpec s;
  s.name = "block";
  for (int k = 0; k < 4; ++k) {
    const std::string p = "B" + std::to_string(k);
    mb.add_point(p, {"x" + p, "y" + p, "z" + p});
    mb.set_initial_position("x" + p, b[k].x())
        .set_initial_position("y" + p, b[k].y())
        .set_initial_position("z" + p, b[k].z());
    s.points.push_back(p);
    s.positions.push_back(sv(b[k]));
  }
  s.mass = 2.0;
  s.cg = vec({0.02, 0.03, 0.01});
  s.inertia = Eigen::Vector3d(0.01, 0.012, 0.014).asDiagonal();
  mb.add_rigid_body_3d(s);
  mb.add_body_vector("along", "block", sv(axis));
  mb.add_body_vector("across", "block", vec({0, 1, 0}));
  mb.add_prismatic_joint("rail", "B0", "O", {"along"}, {"", sv(axis)}, {"across"},
                         {"", vec({std::sin(alpha), 0, std::cos(alpha)})});
  const Model m = mb.build();
  EXPECT_EQ(m.dof(), 1);
  check_random(m, 63, 10, 0.05);
  Simulator sim(m);
  const double t = 0.5;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(sim.advance(Eigen::VectorXd::Zero(0), 0.01), Status::Ok);
  const Eigen::Vector3d p = e3(m.point("block.cg")->position(sim.q()));
  const Eigen::Vector3d expected =
      Eigen::Vector3d(0.02, 0.03, 0.01) + 0.5 * 9.81 * std::sin(alpha) * t * t * axis;
  EXPECT_LT((p - expected).norm(), 1e-10) << p.transpose();
}

namespace {

// A spatial model of every joint and constraint kind: a body A (a point and three vectors of
// its own) on a revolute joint to the ground, a body B (two points, two vectors) sliding on A
// by a prismatic joint, a point on a plane of B, a point on a line of A, a point on a fixed
// line, a body D on a fixed point whose axis keeps a constant angle to the vertical; springs
// between them.
Model every_joint() {
  const std::string yaml = R"(
dimension: 3
elements:
  - {kind: anchor, name: O, position: [0, 0, 0]}
  - {kind: point, name: PA, coordinates: [xa, ya, za]}
  - {kind: vector, name: u1, coordinates: [u1x, u1y, u1z], direction: [1, 0, 0]}
  - {kind: vector, name: u2, coordinates: [u2x, u2y, u2z], direction: [0, 1, 0]}
  - {kind: vector, name: u3, coordinates: [u3x, u3y, u3z], direction: [0, 0, 1]}
  - {kind: rigid_body_3d, name: A, points: [PA], positions: [[0, 0, 0]], vectors: [u1, u2, u3],
     directions: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], mass: 2, cg: [0.05, 0.02, -0.3],
     inertia: [0.05, 0.06, 0.02]}
  - {kind: body_point, name: A_top, body: A, position: [0, 0, 0.1]}
  - {kind: body_point, name: A_slot, body: A, position: [0.1, 0, -0.4]}
  - {kind: revolute_joint, name: hinge, points: [A_top, O], axes: [u1, [1, 0, 0]]}
  - {kind: point, name: PB, coordinates: [xb, yb, zb]}
  - {kind: point, name: QB, coordinates: [xq, yq, zq]}
  - {kind: vector, name: w1, coordinates: [w1x, w1y, w1z], direction: [1, 0, 0]}
  - {kind: vector, name: w2, coordinates: [w2x, w2y, w2z], direction: [0, 1, 0]}
  - {kind: rigid_body_3d, name: B, points: [PB, QB], positions: [[0, 0, 0], [0, 0, -0.2]],
     vectors: [w1, w2], directions: [[1, 0, 0], [0, 1, 0]], mass: 1, cg: [0, 0.03, -0.1],
     inertia: [0.01, 0.012, 0.005]}
  - {kind: body_vector, name: B_axis, body: B, direction: [0, 0, 1]}
  - {kind: prismatic_joint, name: slide, points: [PB, A_slot], axes: [B_axis, u3],
     references: [w1, u2]}
  - {kind: point, name: R, coordinates: [xr, yr, zr], mass: 0.2}
  - {kind: point_on_plane, name: on_B, point: R, body: B, origin: [0, 0, 0], normal: [1, 0, 1]}
  - {kind: point, name: S, coordinates: [xs, ys, zs], mass: 0.3}
  - {kind: point_on_line, name: on_A, point: S, body: A, origin: [0, 0, -0.2],
     direction: [0, 1, 0]}
  - {kind: point, name: T, coordinates: [xt, yt, zt], mass: 0.1}
  - {kind: point_on_line, name: on_rail, point: T, origin: [0.5, 0, -0.5], direction: [1, 1, 0]}
  - {kind: anchor, name: O2, position: [1, 0, 0]}
  - {kind: vector, name: d1, coordinates: [d1x, d1y, d1z], direction: [1, 0, 0]}
  - {kind: vector, name: d2, coordinates: [d2x, d2y, d2z], direction: [0, 0.8776, -0.4794]}
  - {kind: vector, name: d3, coordinates: [d3x, d3y, d3z], direction: [0, 0.4794, 0.8776]}
  - {kind: rigid_body_3d, name: D, points: [O2], positions: [[0, 0, 0]], vectors: [d1, d2, d3],
     directions: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], mass: 1, cg: [0.1, 0.05, 0.2],
     inertia: [0.02, 0.02, 0.03]}
  - {kind: angle, name: tilt, vectors: [d3, [0, 0, 1]], angle: 0.5}
  - {kind: spring, name: s1, points: [R, S], stiffness: 20, damping: 0.3, rest_length: 0.2}
  - {kind: spring, name: s2, points: [T, S], stiffness: 10, rest_length: 0.5}
  - {kind: torsion_spring, name: k1, link: [O, A_slot], axis: [1, 0, 0], stiffness: 1,
     rest_angle: -1.5}
  - {kind: body_torque, name: spin, body: D, axis: [0, 0, 1]}
initial:
  positions: {za: -0.1, xb: 0.1, zb: -0.4, xq: 0.1, zq: -0.6, xr: 0.25, yr: 0.0, zr: -0.55,
              xs: 0.0, ys: 0.05, zs: -0.3, xt: 0.5, zt: -0.5}
)";
  return io::load_model_string(yaml, "every_joint.yaml");
}

}  // namespace

TEST(Joints, AModelOfEveryJointHasItsDegreesOfFreedomAndDerivatives) {
  const Model m = every_joint();
  // A: 1 (the hinge); B: 1 (the slide); R: 2 (on B's plane); S: 1 (along A's line); T: 1
  // (along the rail); D: 3 - 1 (the tilt) = 2
  EXPECT_EQ(m.dof(), 1 + 1 + 2 + 1 + 1 + 2);
  check_random(m, 64, 10, 0.02);
}

TEST(Joints, TheEnergyBudgetClosesOnAModelOfEveryJoint) {
  const Model m = every_joint();
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(m.n());
  Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.05);
  const double coarse = test::budget_miss(m, m.initial_positions(), v0, u, 1.0, 400);
  const double fine = test::budget_miss(m, m.initial_positions(), v0, u, 1.0, 800);
  // measured 7.6e-10 J at 2.5 ms and 4.8e-11 J at 1.25 ms: ratio 16, RK4's and Simpson's order
  EXPECT_LT(fine, 1e-9);
  EXPECT_GT(coarse / fine, 10.0) << coarse << " " << fine;
}

TEST(Joints, PlanarJointsAndTheirDerivatives) {
  // a slider on a turning link, a link welded at 0.6 rad to another, a hinge to the ground
  const std::string yaml = R"(
dimension: 2
elements:
  - {kind: anchor, name: O, position: [0, 0]}
  - {kind: point, name: A, coordinates: [xa, za], mass: 1}
  - {kind: distance, name: OA, points: [O, A], length: 1}
  - {kind: point, name: S, coordinates: [xs, zs], mass: 0.5}
  - {kind: point_on_line, name: slide, point: S, line: [O, A]}
  - {kind: point, name: B, coordinates: [xb, zb], mass: 0.4}
  - {kind: point, name: C, coordinates: [xc, zc], mass: 0.3}
  - {kind: revolute_joint, name: pin, points: [B, A]}
  - {kind: distance, name: BC, points: [B, C], length: 0.5}
  - {kind: angle, name: weld, vectors: [[B, C], [O, A]], angle: 0.6}
  - {kind: spring, name: s, points: [O, S], stiffness: 30, rest_length: 0.4}
initial:
  positions: {xa: 1, xs: 0.5, xb: 1, xc: 1.4127, zc: 0.2823}
)";
  const Model m = io::load_model_string(yaml, "planar_joints.yaml");
  EXPECT_EQ(m.dof(), 2);  // the link's angle and the slider
  check_random(m, 65, 10, 0.05);
  Simulator sim(m);
  sim.reset(m.initial_positions(), m.initial_velocities(), 0.0, true);  // C's 4 digits projected
  for (int k = 0; k < 30; ++k) ASSERT_EQ(sim.advance(Eigen::VectorXd::Zero(0), 0.01), Status::Ok);
  const Eigen::Vector2d a(sim.q()[0], sim.q()[1]), b(sim.q()[4], sim.q()[5]),
      c(sim.q()[6], sim.q()[7]), s(sim.q()[2], sim.q()[3]);
  const Eigen::Vector2d bc = c - b;
  EXPECT_NEAR(std::atan2(bc.y(), bc.x()) - std::atan2(a.y(), a.x()), 0.6, 1e-9);
  EXPECT_NEAR(a.x() * s.y() - a.y() * s.x(), 0.0, 1e-9);  // S on the line O-A
  EXPECT_LT((a - b).norm(), 1e-9);
  EXPECT_GT(a.y(), -0.99);
  EXPECT_LT(a.y(), -0.05);  // it fell
}

TEST(Joints, TheModelFileRefusesWhatCannotBeAJoint) {
  auto refuse = [](const std::string& yaml, const std::string& field, const std::string& words) {
    try {
      io::load_model_string(yaml, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << yaml;
    } catch (const Error& e) {
      EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
      EXPECT_NE(e.description().find(words), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  };
  const std::string head =
      "dimension: 3\nelements:\n  - {kind: anchor, name: O, position: [0, 0, 0]}\n";
  refuse(head +
             "  - {kind: point, name: P, coordinates: [x, y, z]}\n"
             "  - {kind: revolute_joint, name: j, points: [P, O], axes: [v, [1, 0, 0]]}\n",
         "axes", "unknown vector");
  refuse(head + "  - {kind: vector, name: v, coordinates: [a, b, c], direction: [0, 0, 0]}\n",
         "direction", "zero");
  refuse(head +
             "  - {kind: vector, name: v, coordinates: [a, b, c], direction: [1, 0, 0]}\n"
             "  - {kind: point, name: P, coordinates: [x, y, z]}\n"
             "  - {kind: revolute_joint, name: j, points: [P, O], axes: [[1, 0, 0], v]}\n",
         "axes", "on no rigid body");
  refuse(head +
             "  - {kind: point, name: P, coordinates: [x, y, z]}\n"
             "  - {kind: point_on_line, name: l, point: P, line: [O, P]}\n",
         "line", "origin");
  refuse(head +
             "  - {kind: vector, name: v, coordinates: [a, b, c], direction: [1, 0, 0]}\n"
             "  - {kind: rigid_body_3d, name: B, points: [O], positions: [[0, 0, 0]], "
             "vectors: [v], directions: [[1, 0, 0]], mass: 1, cg: [0, 0, 0], "
             "inertia: [1, 1, 1]}\n",
         "vectors", "4 basic elements");
}
