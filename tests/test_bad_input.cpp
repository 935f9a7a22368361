// Bad input gives an underact::Error naming the file, the line and the field; nothing crashes
// (the asan preset runs these too).
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "underact/builder.hpp"
#include "underact/error.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/model_yaml.hpp"

using namespace underact;

namespace {

// Loads a bad file and returns the error; fails the test if it loads.
Error load_error(const std::string& file) {
  try {
    io::load_model_file(test::data("bad/" + file));
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << file << " loaded without error";
  return Error("none");
}

Error string_error(const std::string& yaml) {
  try {
    io::load_model_string(yaml, "inline.yaml");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error:\n" << yaml;
  return Error("none");
}

void expect_located(const Error& e, const std::string& file_suffix, int line,
                    const std::string& field, const std::string& words) {
  const std::string what = e.what();
  EXPECT_TRUE(
      e.file().size() >= file_suffix.size() &&
      e.file().compare(e.file().size() - file_suffix.size(), file_suffix.size(), file_suffix) == 0)
      << what;
  EXPECT_EQ(e.line(), line) << what;
  EXPECT_EQ(e.field(), field) << what;
  EXPECT_NE(what.find(words), std::string::npos) << what;
  EXPECT_NE(what.find(":" + std::to_string(line) + ": "), std::string::npos) << what;
}

const char* kHeader = "name: t\ndimension: 2\nelements:\n";

}  // namespace

TEST(BadInput, MalformedYaml) {
  expect_located(load_error("malformed.yaml"), "malformed.yaml", 5, "", "malformed YAML");
}
TEST(BadInput, UnknownElementKind) {
  expect_located(load_error("unknown_kind.yaml"), "unknown_kind.yaml", 9, "elements[1].kind",
                 "unknown element kind 'spring'");
}
TEST(BadInput, MissingField) {
  expect_located(load_error("missing_field.yaml"), "missing_field.yaml", 5,
                 "elements[0].coordinates", "missing required field");
}
TEST(BadInput, MistypedField) {
  expect_located(load_error("mistyped_field.yaml"), "mistyped_field.yaml", 6, "elements[0].mass",
                 "not a number");
}
TEST(BadInput, NegativeMass) {
  expect_located(load_error("negative_mass.yaml"), "negative_mass.yaml", 6, "elements[0].mass",
                 "must not be negative");
}
TEST(BadInput, ZeroLengthLink) {
  expect_located(load_error("zero_length_link.yaml"), "zero_length_link.yaml", 10,
                 "elements[2].length", "must be positive");
}
TEST(BadInput, CableBetweenTheSamePoint) {
  expect_located(load_error("cable_same_point.yaml"), "cable_same_point.yaml", 9,
                 "elements[2].points", "same point 'A'");
}
TEST(BadInput, CableBetweenCoincidentPoints) {
  expect_located(load_error("cable_coincident.yaml"), "cable_coincident.yaml", 7, "elements[2]",
                 "coincide at the initial configuration");
}
TEST(BadInput, MissingFile) {
  const Error e = load_error("does_not_exist.yaml");
  EXPECT_NE(std::string(e.what()).find("cannot open file"), std::string::npos);
}

TEST(BadInput, MoreModelMistakes) {
  // typo in a field name
  expect_located(string_error(std::string(kHeader) +
                              "  - {kind: point, name: A, coordinates: [x, z], mas: 1}\n"),
                 "inline.yaml", 4, "elements[0].mas", "unknown field");
  // wrong dimension of a vector
  expect_located(
      string_error(std::string(kHeader) + "  - {kind: anchor, name: O, position: [0, 0, 0]}\n"),
      "inline.yaml", 4, "elements[0].position", "expected 2 numbers, got 3");
  // unknown point reference
  expect_located(string_error(std::string(kHeader) +
                              "  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"
                              "  - {kind: cable, name: C, points: [A, B]}\n"),
                 "inline.yaml", 5, "elements[1].points[1]", "unknown point 'B'");
  // duplicate coordinate
  expect_located(string_error(std::string(kHeader) +
                              "  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"
                              "  - {kind: point, name: B, coordinates: [x, w], mass: 1}\n"),
                 "inline.yaml", 5, "elements[1].coordinates", "defined twice");
  // bad dimension
  expect_located(string_error("dimension: 4\nelements: []\n"), "inline.yaml", 1, "dimension",
                 "must be 2 or 3");
  // a nonlinear servo output
  expect_located(string_error(std::string(kHeader) +
                              "  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"
                              "outputs:\n  bad: x*z\n"),
                 "inline.yaml", 6, "outputs.bad", "linear in q");
  // unknown parameter in an expression
  expect_located(string_error(std::string(kHeader) +
                              "  - {kind: point, name: A, coordinates: [x, z], mass: 2*m_A}\n"),
                 "inline.yaml", 4, "elements[0].mass", "unknown parameter 'm_A'");
  // a massless point: the constrained mass matrix is singular
  const Error e =
      string_error(std::string(kHeader) + "  - {kind: point, name: A, coordinates: [x, z]}\n");
  EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  EXPECT_EQ(e.file(), "inline.yaml");
  // dependent constraints
  const Error d = string_error(std::string(kHeader) +
                               "  - {kind: anchor, name: O, position: [0, 0]}\n"
                               "  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"
                               "  - {kind: distance, name: a, points: [O, A], length: 1}\n"
                               "  - {kind: distance, name: b, points: [O, A], length: 1}\n"
                               "initial: {positions: {z: -1}}\n");
  EXPECT_NE(std::string(d.what()).find("dependent"), std::string::npos) << d.what();
  // rigid_body_2d in a 3D model
  expect_located(string_error("dimension: 3\nelements:\n"
                              "  - {kind: point, name: A, coordinates: [x, y, z]}\n"
                              "  - {kind: point, name: B, coordinates: [u, v, w]}\n"
                              "  - {kind: rigid_body_2d, name: S, points: [A, B], mass: 1, "
                              "length: 1, cg: [0.5, 0], inertia: 0.1}\n"),
                 "inline.yaml", 5, "elements[2].kind", "planar");
}

TEST(BadInput, InputCsv) {
  const Model model = io::load_model_file(test::example("acroboter_planar.yaml"));
  auto csv_error = [&](const std::string& file) {
    try {
      io::read_input_csv(test::data(file), model);
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << file << " read without error";
    return Error("none");
  };
  expect_located(csv_error("bad/wrong_columns.csv"), "wrong_columns.csv", 1, "F9",
                 "unknown input column");
  expect_located(csv_error("bad/bad_number.csv"), "bad_number.csv", 3, "F2", "not a finite number");
  // the good file reads
  const auto s = io::read_input_csv(test::data("slack_inputs.csv"), model);
  EXPECT_EQ(s.t.size(), 5u);
  EXPECT_EQ(s.u(3, 2), -1.0);
}

TEST(BadInput, BuilderNamesTheArgument) {
  ModelBuilder b(2);
  try {
    b.add_point("A", {"x", "z"}, -2.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "mass");
    EXPECT_TRUE(e.file().empty());
  }
  EXPECT_THROW(b.add_distance("d", "A", "B", 1.0), Error);
  EXPECT_THROW(b.add_carriage("c", "s", 1.0, test::vec({0, 0}), test::vec({0, 0})), Error);
  EXPECT_THROW(ModelBuilder(2).build(), Error);
}

TEST(ModelYaml, DrivingConstraintsFromTheFile) {
  // A position-controlled crane: trolley and rope length prescribed; the load swings freely.
  const Model m = io::load_model_string(
      "dimension: 2\n"
      "elements:\n"
      "  - {kind: carriage, name: T, coordinate: s, mass: 5, origin: [0, 0], direction: [1, 0]}\n"
      "  - {kind: point, name: L, coordinates: [x, z], mass: 2}\n"
      "  - {kind: coordinate_drive, name: trolley, coordinate: s,\n"
      "     trajectory: {kind: rest_to_rest, t0: 0, t1: 2, from: 0, to: 1, shape: c4}}\n"
      "  - {kind: length_drive, name: hoist, points: [T, L], trajectory: {kind: ramp, value: 1, "
      "slope: -0.1}}\n"
      "initial: {positions: {z: -1}}\n",
      "drives.yaml");
  EXPECT_EQ(m.m(), 2);
  EXPECT_EQ(m.dof(), 1);
  Eigen::VectorXd phi(2), q(3);
  q << 1.0, 1.0, -0.8;  // at t = 2 s: trolley at 1, rope 0.8 m
  m.phi(q, 2.0, phi);
  EXPECT_NEAR(phi.norm(), 0.0, 1e-15);
  expect_located(string_error(std::string(kHeader) +
                              "  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"
                              "  - {kind: coordinate_drive, name: d, coordinate: x,\n"
                              "     trajectory: {kind: ramp, value: 1}}\n"),
                 "inline.yaml", 6, "elements[1].trajectory.slope", "missing required field");
}
