// Bad input gives an underact::Error naming the file, the line and the field; nothing crashes
// (the asan preset runs these too).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <functional>
#include <tuple>

#include "helpers.hpp"
#include "underact/core/error.hpp"
#include "underact/io/control_scenario.hpp"
#include "underact/io/csv.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/model/builder.hpp"
#include "underact/scenario/control_scenario.hpp"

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
                 "unknown element kind 'bungee'");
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
  // every builder call names its offending argument in field(), and no file (it is not one)
  auto field_of = [](const std::function<void()>& call) {
    try {
      call();
    } catch (const Error& e) {
      EXPECT_TRUE(e.file().empty()) << e.what();
      return e.field();
    }
    return std::string("(no error)");
  };
  ModelBuilder b(2);
  EXPECT_EQ(field_of([&] { b.add_point("A", {"x", "z"}, -2.0); }), "mass");
  b.add_point("A", {"x", "z"}, 1.0);
  EXPECT_EQ(field_of([&] { b.add_distance("d", "A", "B", 1.0); }), "points[1]");
  EXPECT_EQ(field_of([&] { b.add_distance("d", "A", "A", 1.0); }), "points");
  EXPECT_EQ(field_of([&] {
              b.add_carriage("c", "s", 1.0, test::vec({0, 0}), test::vec({0, 0}));
            }),
            "direction");
  EXPECT_EQ(field_of([&] {
              b.add_carriage("c", "s", 1.0, test::vec({0, 0, 0}), test::vec({1, 0}));
            }),
            "origin");
  EXPECT_EQ(field_of([&] { b.add_point("B", {"x", "w"}, 1.0); }), "coordinates");
  EXPECT_EQ(field_of([&] { b.add_drum("theta", 0.0); }), "inertia");
  EXPECT_EQ(field_of([&] { b.set_initial_position("q", 1.0); }), "initial.positions");
  EXPECT_EQ(field_of([&] { b.set_initial_position("x", 1e9); }), "initial.positions.x");
  EXPECT_EQ(field_of([] { ModelBuilder(4); }), "dimension");
  EXPECT_EQ(field_of([] { ModelBuilder(2).build(); }), "elements");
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

// ---- hostile input at the library's interfaces (the CLI cases are in tests/hostile/)

TEST(HostileInput, ExpressionNestingIsBoundedAtTheStatedDepth) {
  auto nested = [](int levels, const std::string& core) {
    return std::string(levels, '(') + core + std::string(levels, ')');
  };
  // 200 levels of parentheses evaluate, 201 are refused, in numbers and in output expressions
  EXPECT_NO_THROW(io::load_model_string(
      "dimension: 2\nparameters: {a: \"" + nested(200, "2") + "\"}\nelements:\n" +
      "  - {kind: point, name: A, coordinates: [x, z], mass: a}\n"));
  const Error e =
      string_error("dimension: 2\nparameters: {a: \"" + nested(201, "2") + "\"}\nelements: []\n");
  expect_located(e, "inline.yaml", 2, "parameters.a", "nested deeper than 200 levels");
  const std::string pt = "  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n";
  EXPECT_NO_THROW(io::load_model_string(std::string(kHeader) + pt + "outputs: {h: \"" +
                                        nested(200, "x") + "\"}\n"));
  expect_located(
      string_error(std::string(kHeader) + pt + "outputs: {h: \"" + nested(201, "x") + "\"}\n"),
      "inline.yaml", 5, "outputs.h", "nested deeper than 200 levels");
  // signs nest too
  expect_located(string_error("dimension: 2\nparameters: {a: \"" + std::string(201, '-') +
                              "1\"}\nelements: []\n"),
                 "inline.yaml", 2, "parameters.a", "nested deeper than 200 levels");
}

TEST(HostileInput, MissingFileMessageNamesThePath) {
  const std::string path = test::data("bad/does_not_exist.yaml");
  try {
    io::load_model_file(path);
    FAIL() << "loaded";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path + ": cannot open file (No such file"),
              std::string::npos)
        << e.what();
  }
}

TEST(HostileInput, InputCsvRejectsNonFiniteNumbers) {
  const Model model = io::load_model_file(test::example("acroboter_planar.yaml"));
  for (const std::string v : {"inf", "-inf", "nan", "NAN", "infinity", "1e400", "-1e999"}) {
    const std::string text = "t,F_L,F1,F2,F3\n0,0,1,1,1\n0.01,0," + v + ",1,1\n";
    try {
      io::read_input_csv_text(text, "u.csv", model);
      ADD_FAILURE() << v << " was accepted";
    } catch (const Error& e) {
      expect_located(e, "u.csv", 3, "F1", "not a finite number: '" + v + "'");
    }
  }
  // and in the time column
  EXPECT_THROW(io::read_input_csv_text("t,F_L,F1,F2,F3\n0,0,1,1,1\ninf,0,1,1,1\n", "u.csv", model),
               Error);
}

TEST(HostileInput, ModelReferencesMustNotFormACycle) {
  const auto dir = std::filesystem::temp_directory_path() / "underact_cycle_test";
  std::filesystem::create_directories(dir);
  io::write_text_file((dir / "a.yaml").string(), "name: a\nmodel: b.yaml\n");
  io::write_text_file((dir / "b.yaml").string(), "name: b\n\nmodel: a.yaml\n");
  try {
    io::load_model_file((dir / "a.yaml").string());
    FAIL() << "loaded";
  } catch (const Error& e) {
    expect_located(e, "b.yaml", 3, "model", "a.yaml -> b.yaml -> a.yaml");
  }
  std::filesystem::remove_all(dir);
}

TEST(HostileInput, ServoOutputsMustBeIndependent) {
  const std::string model = std::string(kHeader) +
                            "  - {kind: point, name: A, coordinates: [x, z], mass: 1}\n"
                            "  - {kind: force, name: f1, coordinate: x}\n"
                            "  - {kind: force, name: f2, coordinate: z}\n";
  EXPECT_NO_THROW(
      check_outputs_independent(io::load_model_string(model + "outputs: {a: x, b: z - x}\n")));
  for (const auto& [outputs, field, words] :
       {std::tuple<std::string, std::string, std::string>{"{a: x, b: 5}", "model.outputs.b",
                                                          "does not depend"},
        {"{a: x, b: 2*x + 1}", "model.outputs.b", "fixed by the constraints and the outputs"}}) {
    try {
      check_outputs_independent(io::load_model_string(model + "outputs: " + outputs + "\n"));
      ADD_FAILURE() << outputs << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
}

TEST(HostileInput, WriteErrorsAreReportedNotIgnored) {
  // /dev/full accepts the open and fails every write: "No space left on device"
  EXPECT_THROW(
      {
        io::CsvWriter w("/dev/full", {"t", "x"});
        for (int k = 0; k < 10000; ++k) w.row({double(k), 1.0});
      },
      io::OutputError);
  EXPECT_THROW(io::write_text_file("/dev/full", std::string(100000, 'x')), io::OutputError);
  EXPECT_THROW(io::make_output_directory("/dev/full"), io::OutputError);
}

TEST(HostileInput, FileReadsAreBoundedAndRegular) {
  // a device, a directory and a FIFO are refused before anything is read (a FIFO without a
  // writer would block an ordinary open forever); a file over the limit is refused by its size
  try {
    io::read_text_file("/dev/zero", 1 << 20);
    FAIL() << "read /dev/zero";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a character device, not a regular file"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(io::read_text_file(UNDERACT_TEST_DATA_DIR), Error);  // a directory
  const auto dir = std::filesystem::temp_directory_path() / "underact_fifo_test";
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "pipe").string();
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    io::read_text_file(fifo);
    FAIL() << "read a FIFO";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("FIFO"), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), fifo);
  }
  EXPECT_THROW(io::write_text_file(fifo, "x"), io::OutputError);
  std::filesystem::remove(fifo);
  const std::string big = (dir / "big.yaml").string();
  io::write_text_file(big, std::string((1 << 20) + 1, 'x'));
  try {
    io::read_text_file(big, 1 << 20);
    FAIL() << "read a file over the limit";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the limit of 1 MiB"), std::string::npos);
  }
  std::filesystem::remove(big);
}

TEST(HostileInput, ControlledCoordinatesThatMissTheOutputsAreCaught) {
  const std::string text = io::read_text_file(test::example("acroboter_planar.yaml"));
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  // wrong at the start: the initialisation refuses it
  {
    const auto s = scenario::load_control_scenario_text(edited("x3: x - L34/2", "x3: x - L34"),
                                                        test::example("bad_map.yaml"));
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    try {
      c->initialise(0.0);
      FAIL() << "initialised";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "task.controlled");
      EXPECT_NE(std::string(e.what()).find("servo output 'x'"), std::string::npos) << e.what();
    }
  }
  // right at the start, wrong once the tilt moves: the step reports OutputMismatch
  {
    std::string t = edited("z3: z + tilt/2", "z3: z + tilt");
    const auto at = t.find("    tilt: 0\n");
    ASSERT_NE(at, std::string::npos);
    t.replace(at, 12, "    tilt: {kind: ramp, value: 0, slope: 0.01}\n");
    const auto s = scenario::load_control_scenario_text(t, test::example("bad_map.yaml"));
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    c->initialise(0.0);
    const Status st = c->step(c->q_desired(), c->v_desired());
    EXPECT_EQ(st, Status::OutputMismatch);
    EXPECT_GE(c->report().unmet_output, 0);
  }
}
