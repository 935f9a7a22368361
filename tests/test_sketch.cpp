// The model as a picture (model/sketch.hpp): the elements the builder records for drawing, and
// the outputs found to be a point's position, on models written here for the purpose and on the
// shipped ones.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "helpers.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/model/sketch.hpp"

using namespace underact;

namespace {

const Record::Entry& entry(const Record& r, const std::string& name) {
  const Record::Entry* e = r.find(name);
  if (!e) throw std::runtime_error("no entry " + name);
  return *e;
}

// A map of the scene at the coordinates q (as the page evaluates it: offset + sum d q).
Eigen::VectorXd evaluate(const PointMap& p, const Eigen::VectorXd& q) {
  return p.position(q);
}

std::vector<std::vector<std::string>> groups(const Model& m) {
  std::vector<std::vector<std::string>> out;
  for (const OutputPoint& p : output_points(m)) out.push_back(p.outputs);
  return out;
}

using Groups = std::vector<std::vector<std::string>>;

// A spatial model with one of every drawn kind: a carriage driven along its rail, a body on four
// points with a body point, a cable, a spring, a distance, a body force, a torque, a point force.
const char* kEveryKind = R"(
name: every_kind
dimension: 3
elements:
  - {kind: anchor, name: A, position: [0, 0, 1]}
  - {kind: carriage, name: K, coordinate: s, mass: 1, origin: [0, 0, 1], direction: [0, 1, 0]}
  - {kind: force, name: F_s, coordinate: s}
  - {kind: point, name: C, coordinates: [xC, yC, zC]}
  - {kind: point, name: X, coordinates: [xX, yX, zX]}
  - {kind: point, name: Y, coordinates: [xY, yY, zY]}
  - {kind: point, name: Z, coordinates: [xZ, yZ, zZ]}
  - {kind: rigid_body_3d, name: B, points: [C, X, Y, Z], positions: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
     mass: 2, cg: [0.1, 0, 0], inertia: [0.1, 0.1, 0.1]}
  - {kind: body_point, name: T, body: B, position: [0.5, 0.5, 0]}
  - {kind: cable, name: c1, points: [K, C]}
  - {kind: spring, name: k1, points: [A, T], stiffness: 10, rest_length: 1}
  - {kind: point, name: L, coordinates: [xL, yL, zL], mass: 0.3}
  - {kind: distance, name: d1, points: [C, L], length: 1}
  - {kind: body_force, name: thrust, body: B, position: [0, 0, 0], direction: [0, 0, 1]}
  - {kind: body_torque, name: M_z, body: B, axis: [0, 0, 1]}
  - {kind: force, name: push, point: L, direction: [2, 0, 0]}
outputs: {zL: L.z, xL: L.x, yL: L.y, mid_x: (xC + xL)/2, s_out: s}
initial:
  positions: {xX: 1, yY: 1, zZ: 1, zL: -1}
)";

}  // namespace

TEST(Sketch, TheBuilderRecordsEveryDrawnElementWithItsPoints) {
  const Model m = io::load_model_string(kEveryKind);
  const ModelSketch& s = m.sketch();
  ASSERT_EQ(s.lines.size(), 3u);
  EXPECT_EQ(s.lines[0].name, "c1");
  EXPECT_EQ(s.lines[0].kind, ElementKind::Cable);
  EXPECT_EQ(s.lines[0].a, "K");
  EXPECT_EQ(s.lines[0].b, "C");
  EXPECT_EQ(s.lines[1].kind, ElementKind::Spring);
  EXPECT_EQ(s.lines[1].b, "T");
  EXPECT_EQ(s.lines[2].kind, ElementKind::Distance);
  ASSERT_EQ(s.bodies.size(), 1u);
  // the basic points, then the body point; the CG is a point of its own
  EXPECT_EQ(s.bodies[0].points, (std::vector<std::string>{"C", "X", "Y", "Z", "T"}));
  ASSERT_EQ(s.bodies[0].frame.size(), 4u);
  const Eigen::VectorXd q0 = m.initial_positions();
  // at the initial pose the body frame is the world's: the CG at (0.1, 0, 0), the axes x, y, z
  EXPECT_LT((evaluate(s.bodies[0].frame[0], q0) - Eigen::Vector3d(0.1, 0, 0)).norm(), 1e-14);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT((evaluate(s.bodies[0].frame[size_t(k) + 1], q0) - Eigen::Vector3d::Unit(k)).norm(),
              1e-14);
  ASSERT_EQ(s.arrows.size(), 4u);
  // the carriage's force along its rail, at the carriage
  EXPECT_EQ(s.arrows[0].input, "F_s");
  EXPECT_LT((evaluate(s.arrows[0].along, q0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((evaluate(s.arrows[0].at, q0) - m.point("K")->position(q0)).norm(), 1e-15);
  // the thrust at C along the body's z; the torque at the CG along its axis; the point force
  // along its (normalised) fixed direction at L
  EXPECT_LT((evaluate(s.arrows[1].at, q0) - m.point("C")->position(q0)).norm(), 1e-14);
  EXPECT_LT((evaluate(s.arrows[1].along, q0) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-14);
  EXPECT_EQ(s.arrows[2].kind, ElementKind::BodyTorque);
  EXPECT_LT((evaluate(s.arrows[2].at, q0) - m.point("B.cg")->position(q0)).norm(), 1e-14);
  EXPECT_LT((evaluate(s.arrows[2].along, q0) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-14);
  EXPECT_LT((evaluate(s.arrows[3].along, q0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((evaluate(s.arrows[3].at, q0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  // a turned body turns its arrows: the body's points moved to a rotation of 90 degrees about z
  Eigen::VectorXd q = q0;
  const auto set = [&](const char* name, double v) { q[m.coordinate_index(name)] = v; };
  set("xX", 0), set("yX", 1), set("xY", -1), set("yY", 0);
  EXPECT_LT((evaluate(s.bodies[0].frame[1], q) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-14);
  EXPECT_LT((evaluate(s.arrows[2].along, q) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-14);
}

TEST(Sketch, OutputsThatMoveWithATranslationAndWeighAlikeAreAPoint) {
  // L.z, L.x, L.y (in that order) are the point L, listed x, y, z; (xC + xL)/2 weighs other
  // points than any y or z output does, and s moves a carriage only: no point
  const Model m = io::load_model_string(kEveryKind);
  EXPECT_EQ(groups(m), (Groups{{"xL", "yL", "zL"}}));
  const Record r = scene_record(m);
  ASSERT_EQ(entry(r, "output_points").records.size(), 1u);
  EXPECT_EQ(entry(entry(r, "output_points").records[0], "name").text, "xL,yL,zL");
}

TEST(Sketch, OutputPointsOfTheShippedModels) {
  // the planar ACROBOTER's (x3 + x4)/2, (z3 + z4)/2; not h_cc, tilt (they do not move with a
  // translation); the spatial one's SU.cg, not the climber's xJ (a point on the ceiling);
  // the quadrotor's load; the mass-spring chain's x3 alone (no z output): none
  EXPECT_EQ(groups(io::load_model_file(test::example("acroboter_planar.yaml"))),
            (Groups{{"x", "z"}}));
  EXPECT_EQ(groups(io::load_model_file(test::example("acroboter_spatial.yaml"))),
            (Groups{{"x", "y", "z"}}));
  EXPECT_EQ(groups(io::load_model_file(test::example("quadrotor_slung_load.yaml"))),
            (Groups{{"x_L", "y_L", "z_L"}}));
  EXPECT_EQ(groups(io::load_model_file(test::example("mass_spring_chain.yaml"))), Groups{});
}

TEST(Sketch, TheSceneListsEveryPointMapWithItsCoordinatesByName) {
  const Model m = io::load_model_file(test::example("acroboter_planar.yaml"));
  const Record r = scene_record(m);
  EXPECT_EQ(entry(r, "dimension").count, 2);
  const auto& points = entry(r, "points").records;
  ASSERT_EQ(points.size(), m.points().size());
  // every point's map, evaluated from its record at the initial positions, is the model's
  const Eigen::VectorXd q0 = m.initial_positions();
  for (size_t k = 0; k < points.size(); ++k) {
    const auto& names = entry(points[k], "coordinates").texts;
    const auto& dirs = entry(points[k], "directions").rows;
    Eigen::VectorXd p =
        Eigen::Map<const Eigen::VectorXd>(entry(points[k], "offset").values.data(), 2);
    for (size_t j = 0; j < names.size(); ++j)
      p += Eigen::Map<const Eigen::VectorXd>(dirs[j].data(), 2) * q0[m.coordinate_index(names[j])];
    EXPECT_LT((p - m.points()[k].position(q0)).norm(), 1e-15) << m.points()[k].name;
  }
  // the cables' tension columns, the carriage's point mass
  const auto& lines = entry(r, "lines").records;
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(entry(lines[0], "column").text, "u:F1");
  EXPECT_TRUE(entry(lines[0], "tension_only").flag);
  EXPECT_EQ(entry(points[0], "name").text, "CU");
  EXPECT_EQ(entry(points[0], "mass").value, 1.0);
}
