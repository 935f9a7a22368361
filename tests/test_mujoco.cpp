// MuJoCo as a plant (dynamics/mujoco_plant.hpp): an independent model of the planar ACROBOTER in
// MuJoCo's minimal coordinates (examples/mujoco/acroboter_planar.xml) against the library's
// plant, open loop, closed loop and at the corners of the mass family; and its errors. Built only
// with libmujoco-dev.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "helpers.hpp"
#include "underact/core/error.hpp"
#include "underact/dynamics/mujoco_plant.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

scenario::ControlScenario mujoco_scenario() {
  return scenario::load_control_scenario(test::example("acroboter_planar_mujoco.yaml"));
}

// The same scenario on the library's plant (RK4, the same substeps).
scenario::ControlScenario library_scenario() {
  scenario::ControlScenario s = mujoco_scenario();
  s.plant_factory = {};
  s.plant.integrator = Integrator::RK4;
  return s;
}

struct Rows final : RowSink {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<double>& v, Status) override { rows.push_back(v); }
};

}  // namespace

// The feedforward's inputs replayed open loop for 1 s on both plants, at nominal masses and at
// two corners (the MuJoCo bodies' masses set from the plant model): the states agree to 1e-10 m.
// Both integrate the same motion by RK4 with 1 ms steps in different coordinates; their
// truncation errors differ by O(h^4) times the motion's fifth derivatives, about 1e-13 m over
// the second (measured 9e-14 .. 6e-13), and the open loop (a pendulum) amplifies them little
// within 1 s.
TEST(MujocoPlant, OpenLoopReplayAgreesWithTheLibrarysPlant) {
  const scenario::ControlScenario s = mujoco_scenario();
  for (const std::vector<double>& f : {std::vector<double>{1.0, 1.0}, {0.8, 1.5}, {1.2, 0.5}}) {
    SCOPED_TRACE("m_SU x" + std::to_string(f[0]) + ", m_CC x" + std::to_string(f[1]));
    const auto model = scenario::plant_model_with(s, f);
    const auto mj = s.plant_factory(*model, s.plant);
    Simulator lib(*model, s.plant);
    auto ff = scenario::make_controller(s, s.task, zero_gains(*s.model), s.dt);
    ff->initialise(0.0);
    lib.reset(ff->q_desired(), ff->v_desired(), 0.0, true);
    mj->reset(ff->q_desired(), ff->v_desired(), 0.0, true);
    EXPECT_LT((lib.q() - mj->q()).cwiseAbs().maxCoeff(), 1e-12);
    double worst = 0.0;
    for (int k = 1; k <= 100; ++k) {
      ASSERT_EQ(lib.advance_to(ff->u(), k * s.dt), Status::Ok);
      ASSERT_EQ(mj->advance_to(ff->u(), k * s.dt), Status::Ok);
      EXPECT_EQ(mj->t(), k * s.dt);
      ASSERT_EQ(ff->step(ff->q_desired(), ff->v_desired()), Status::Ok);
      worst = std::max(worst, (lib.q() - mj->q()).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-10);
  }
}

// The robust controller's 12 s closed loop on MuJoCo and on the library's plant, row by row:
// positions within 1e-10 m, inputs within 1e-8 N (measured 2.3e-13 m, 8.0e-12 N).
TEST(MujocoPlant, ClosedLoopAgreesWithTheLibrarysPlant) {
  Rows a, b;
  const RunSummary lib = scenario::run_simulate(library_scenario(), &a).summary;
  const RunSummary mj = scenario::run_simulate(mujoco_scenario(), &b).summary;
  ASSERT_EQ(lib.status, Status::Ok) << lib.reason;
  ASSERT_EQ(mj.status, Status::Ok) << mj.reason;
  ASSERT_EQ(a.rows.size(), b.rows.size());
  double dq = 0.0, du = 0.0;
  for (size_t k = 0; k < a.rows.size(); ++k)
    for (size_t j = 0; j < a.columns.size(); ++j) {
      const double d = std::abs(a.rows[k][j] - b.rows[k][j]);
      if (a.columns[j].rfind("q:", 0) == 0) dq = std::max(dq, d);
      if (a.columns[j].rfind("u:", 0) == 0) du = std::max(du, d);
    }
  EXPECT_LT(dq, 1e-10);
  EXPECT_LT(du, 1e-8);
}

// The nine corners m_SU x {0.8, 1, 1.2}, m_CC x {0.5, 1, 1.5}, each with delay 0 and 1 and the
// sweep's noise: every run reaches the end on MuJoCo with the cables above 5 N and the unit's
// height within 1 mm, and each run's figures are the library plant's to 1e-9. Over the 18 runs
// the robust controller's targets hold: x and z errors after 3 s at most 1 mm at the median and
// 3 mm at the 95th percentile (the 18th of 18: the largest), peak |F_L| at most 60 N at the
// median.
TEST(MujocoPlant, TheNineCornersRunAsOnTheLibrarysPlant) {
  const scenario::ControlScenario s = mujoco_scenario(), l = library_scenario();
  ASSERT_TRUE(s.sweep.corners);
  const std::vector<SweepSample> draws = sample_sweep(s.sweep);
  ASSERT_EQ(draws.size(), 18u);
  const auto a = scenario::sweep(s).run(s.gains, draws);
  const auto b = scenario::sweep(l).run(l.gains, draws);
  for (size_t k = 0; k < draws.size(); ++k) {
    SCOPED_TRACE("corner " + std::to_string(k));
    ASSERT_EQ(a[k].status, Status::Ok) << a[k].reason;
    EXPECT_GT(a[k].tension_min, 5.0);
    EXPECT_LT(a[k].output_error_peak[1], 1e-3);  // z
    EXPECT_LT((a[k].output_error_peak - b[k].output_error_peak).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(a[k].tension_min, b[k].tension_min, 1e-9);
  }
  const auto median_and_largest = [&](auto figure) {
    std::vector<double> v;
    for (const auto& r : a) v.push_back(figure(r));
    std::sort(v.begin(), v.end());
    return std::pair{0.5 * (v[8] + v[9]), v.back()};
  };
  for (int output : {0, 1}) {  // x, z
    const auto [median, largest] =
        median_and_largest([&](const auto& r) { return r.output_error_peak[output]; });
    EXPECT_LE(median, 1e-3) << output;
    EXPECT_LE(largest, 3e-3) << output;
  }
  EXPECT_LE(median_and_largest([](const auto& r) { return r.input_peak[0]; }).first, 60.0);
}

// A missing site or actuator is reported at its line; a plant model whose geometry the MuJoCo
// model does not have (a longer plate) is refused when the plant is set to a state.
TEST(MujocoPlant, MappingErrorsNameTheFieldAndTheGeometryIsChecked) {
  const std::string file = test::example("acroboter_planar_mujoco.yaml");
  const std::string text = io::read_text_file(file);
  auto error_of = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    try {
      scenario::load_control_scenario_text(t, file);
    } catch (const Error& e) {
      return std::pair<std::string, int>(e.field(), e.line());
    }
    return std::pair<std::string, int>("", 0);
  };
  const auto site = error_of("P3: P3,", "P3: P9,");
  EXPECT_EQ(site.first, "plant.mujoco.points.P3");
  EXPECT_GT(site.second, 0);
  EXPECT_EQ(error_of("F2: F2,", "F2: F7,").first, "plant.mujoco.inputs.F2");
  EXPECT_EQ(error_of("SU: [P3, P4]", "SX: [P3, P4]").first, "plant.mujoco.bodies.SX");
  EXPECT_EQ(error_of("file: mujoco/acroboter_planar.xml", "file: mujoco/none.xml").first,
            "plant.mujoco.file");
  const scenario::ControlScenario s = mujoco_scenario();
  scenario::ControlScenario wide = s;
  wide.sweep.parameters = {{"L34", 0.05}};
  const auto longer = scenario::plant_model_with(wide, {1.05});
  const auto mj = s.plant_factory(*longer, s.plant);
  try {
    mj->reset(longer->initial_positions(), Eigen::VectorXd::Zero(longer->n()), 0.0, true);
    ADD_FAILURE() << "a plate 5 % longer than the MuJoCo model's was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("geometry"), std::string::npos) << e.what();
  }
}

namespace {

// The double pendulum of tests/data/mujoco/springs.xml in natural coordinates, with torsion
// springs and dampers at its joints and a spring-damper tendon.
Model spring_pendulum() {
  return io::load_model_string(R"(
dimension: 2
elements:
  - {kind: anchor, name: O, position: [0, 0]}
  - {kind: anchor, name: O2, position: [0.5, 0]}
  - {kind: point, name: P1, coordinates: [x1, z1], mass: 1}
  - {kind: point, name: P2, coordinates: [x2, z2], mass: 0.5}
  - {kind: distance, name: L1, points: [O, P1], length: 0.5}
  - {kind: distance, name: L2, points: [P1, P2], length: 0.4}
  - {kind: joint_torque, name: tau1, link: [O, P1]}
  - {kind: torsion_spring, name: k1, link: [O, P1], stiffness: 2, damping: 0.1, rest_angle: -1.37}
  - {kind: torsion_spring, name: k2, link: [P1, P2], reaction: [O, P1], stiffness: 1,
     damping: 0.05, rest_angle: 0.1}
  - {kind: spring, name: s, points: [O2, P2], stiffness: 30, damping: 0.2, rest_length: 0.9}
initial:
  positions: {z1: -0.5, z2: -0.9}
)",
                               "springs.yaml");
}

}  // namespace

// The force elements carried onto MuJoCo's joints and tendon (plant.mujoco.forces): 1 s from a
// swung-out start under a constant torque, both plants RK4 at 1 ms, agree to 1e-9 m (measured
// 3.9e-11 m over a motion of 0.35 m: their truncation errors differ by O(h^4) in different
// coordinates; the links' 1e-12 kg m^2 of rotary inertia MuJoCo needs are 4e-12 of the motion's).
TEST(MujocoPlant, SpringsDampersAndTendonsAgreeWithTheLibrarysPlant) {
  const Model m = spring_pendulum();
  MujocoPlantSpec spec;
  spec.file = test::data("mujoco/springs.xml");
  spec.points = {{"P1", "P1"}, {"P2", "P2"}};
  spec.inputs = {{"tau1", "tau1"}};
  spec.forces = {{"k1", "j1"}, {"k2", "j2"}, {"s", "s"}};
  SimulatorSettings settings;
  const auto mj = mujoco_plant_factory(spec)(m, settings);
  Simulator lib(m, settings);
  // swung out: the first link at -60 degrees from x, the second 30 degrees further
  const double a1 = -std::acos(-1.0) / 3, a2 = a1 + 0.5;
  Eigen::VectorXd q(4), v = Eigen::VectorXd::Zero(4);
  q << 0.5 * std::cos(a1), 0.5 * std::sin(a1), 0.5 * std::cos(a1) + 0.4 * std::cos(a2),
      0.5 * std::sin(a1) + 0.4 * std::sin(a2);
  lib.reset(q, v, 0.0, true);
  mj->reset(q, v, 0.0, true);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.3);
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    ASSERT_EQ(lib.advance_to(u, 0.01 * k), Status::Ok);
    ASSERT_EQ(mj->advance_to(u, 0.01 * k), Status::Ok);
    worst = std::max(worst, (lib.q() - mj->q()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT((lib.q() - q).cwiseAbs().maxCoeff(), 0.05);  // it moved
  // an elastic cable, a missing joint, a joint that is not one for one are refused by name
  auto refused = [&](std::vector<std::pair<std::string, std::string>> forces, const char* words) {
    MujocoPlantSpec bad = spec;
    bad.forces = forces;
    try {
      mujoco_plant_factory(bad)(m, settings)->reset(q, v, 0.0, true);
      ADD_FAILURE() << "accepted: " << words;
    } catch (const Error& e) {
      EXPECT_NE(e.what() + std::string(), std::string()) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_EQ(e.field().rfind("plant.mujoco.forces.", 0), 0u) << e.what();
    }
  };
  refused({{"k1", "nowhere"}}, "no joint or tendon");
  refused({{"nothing", "j1"}}, "not a force element");
  refused({{"s", "j2"}}, "one for one");
}
