// Any plant in the closed loop (dynamics/plant.hpp): a plant written outside the library
// (examples/cpp/own_plant.hpp) drives the loop, the sweep and the design's runs through the
// scenario's plant factory, and wrapping the library's own plant it reproduces them exactly.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "own_plant.hpp"
#include "rows.hpp"
#include "underact/dynamics/hidden_state_plant.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

const std::string kExamples = UNDERACT_EXAMPLES_DIR;

// every row of a run, without the wall-clock column
struct Rows final : RowSink {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<Status> status;
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<double>& v, Status s) override {
    std::vector<double> r;
    for (size_t k = 0; k < v.size(); ++k)
      if (columns[k] != "step_time_us") r.push_back(v[k]);
    rows.push_back(r);
    status.push_back(s);
  }
};

PlantFactory drives(const Eigen::VectorXd& gains, std::atomic<int>* made = nullptr) {
  return [gains, made](const Model& model, const SimulatorSettings& settings) {
    if (made) ++*made;
    return std::make_unique<example::DriveGainPlant>(std::make_unique<Simulator>(model, settings),
                                                     gains);
  };
}

Eigen::VectorXd cables_at(const Model& model, double k) {
  Eigen::VectorXd g = Eigen::VectorXd::Ones(model.l());
  for (int i = 0; i < model.l(); ++i)
    if (model.inputs()[i]->tension_only()) g[i] = k;
  return g;
}

}  // namespace

TEST(OwnPlant, WrappingTheLibrarysPlantReproducesSimulate) {
  for (const char* file : {"acroboter_planar.yaml", "overhead_crane.yaml"}) {
    scenario::ControlScenario s = scenario::load_control_scenario(kExamples + "/" + file);
    Rows library, own;
    const RunSummary a = scenario::run_simulate(s, &library).summary;
    std::atomic<int> made{0};
    s.plant_factory = drives(Eigen::VectorXd::Ones(s.model->l()), &made);
    const RunSummary b = scenario::run_simulate(s, &own).summary;
    EXPECT_EQ(made.load(), 1) << file;  // the run's plant is the factory's
    ASSERT_EQ(a.status, Status::Ok) << file << ": " << a.reason;
    EXPECT_EQ(b.status, a.status) << file;
    EXPECT_EQ(own.columns, library.columns) << file;
    ASSERT_EQ(own.rows.size(), library.rows.size()) << file;
    for (size_t k = 0; k < own.rows.size(); ++k)
      ASSERT_EQ(own.rows[k], library.rows[k]) << file << ", row " << k;  // bit for bit
    EXPECT_EQ(b.output_error_abs_max, a.output_error_abs_max) << file;
    if (!std::isnan(a.cable_tension_min)) {
      EXPECT_EQ(b.cable_tension_min, a.cable_tension_min) << file;
    }
  }
}

TEST(OwnPlant, ItsOwnBehaviourReachesTheRunTheSweepAndTheDesign) {
  scenario::ControlScenario s =
      scenario::load_control_scenario(kExamples + "/acroboter_planar.yaml");
  const RunSummary nominal = scenario::run_simulate(s).summary;
  // winches that deliver 90 % of their command: the unit sags, the loop sees it
  s.plant_factory = drives(cables_at(*s.model, 0.9));
  const RunSummary weak = scenario::run_simulate(s).summary;
  ASSERT_EQ(weak.status, Status::Ok) << weak.reason;
  const int z = 1;  // the output z
  EXPECT_GT(weak.output_error_abs_max_last_1s[z], 10 * nominal.output_error_abs_max_last_1s[z]);

  // the sweep: every draw's plant is the factory's, and with exact drives the runs are the
  // library plant's to the bit
  s.sweep.runs = 4;
  s.sweep.threads = 1;
  s.sweep.parameters.clear();  // the model's parameters: only the drives and the noise differ
  const std::vector<SweepSample> draws = sample_sweep(s.sweep);
  scenario::ControlScenario exact = s;
  std::atomic<int> made{0};
  exact.plant_factory = drives(Eigen::VectorXd::Ones(s.model->l()), &made);
  scenario::ControlScenario library = s;
  library.plant_factory = {};
  const auto a = scenario::sweep(library).run(s.gains, draws);
  const auto b = scenario::sweep(exact).run(s.gains, draws);
  EXPECT_EQ(made.load(), 4);
  for (size_t k = 0; k < draws.size(); ++k) {
    EXPECT_EQ(b[k].status, a[k].status);
    EXPECT_EQ(b[k].output_error_peak, a[k].output_error_peak) << "draw " << k;
    EXPECT_EQ(b[k].tension_min, a[k].tension_min) << "draw " << k;
  }
  const auto c = scenario::sweep(s).run(s.gains, draws);
  for (size_t k = 0; k < draws.size(); ++k)
    EXPECT_GT(c[k].output_error_peak[z], 2 * a[k].output_error_peak[z]) << "draw " << k;

  // the design's runs: the figures of the scenario's gains on the factory's plant
  auto figures_on = [&](scenario::ControlScenario d) {
    d.design.noise_runs = 1;
    d.design.threads = 1;
    const GainDesigner designer = scenario::gain_designer(d);
    const auto [A, B] = designer.structure_of(s.gains);
    return designer.figures(A, B, false);
  };
  const GainFigures on_library = figures_on(library), on_weak = figures_on(s);
  EXPECT_GT(on_weak.output_error_peak[z], 2 * on_library.output_error_peak[z]);
}

TEST(OwnPlant, AFailingPlantStopsTheRunSayingSo) {
  // a plant whose drive refuses inputs of the wrong size: the loop stops with the plant's status
  struct Refusing final : Plant {
    explicit Refusing(const Model& m) : sim(m) {}
    Simulator sim;
    int calls = 0;
    const Model& model() const override { return sim.model(); }
    void reset(const VecIn& q, const VecIn& v, double t, bool p) override { sim.reset(q, v, t, p); }
    Status advance_to(const VecIn& u, double t_next) override {
      return ++calls > 50 ? Status::NonFinite : sim.advance_to(u, t_next);
    }
    const Eigen::VectorXd& q() const override { return sim.q(); }
    const Eigen::VectorXd& v() const override { return sim.v(); }
    double t() const override { return sim.t(); }
  };
  scenario::ControlScenario s =
      scenario::load_control_scenario(kExamples + "/acroboter_planar.yaml");
  s.plant_factory = [](const Model& m, const SimulatorSettings&) {
    return std::make_unique<Refusing>(m);
  };
  Rows rows;
  const RunSummary r = scenario::run_simulate(s, &rows).summary;
  EXPECT_EQ(r.status, Status::NonFinite);
  EXPECT_NE(r.reason.find("plant"), std::string::npos) << r.reason;
  EXPECT_EQ(rows.rows.size(), 52u);  // the start, 50 periods, and the instant it failed
  EXPECT_NEAR(r.t_end, 0.5, 1e-12);
}

// A plant with states the controller does not know of (dynamics/hidden_state_plant.hpp): the
// planar ACROBOTER on stretching ropes paid out by winch drums.
TEST(HiddenStatePlant, TheDrumsStartWhereTheRopesHoldTheirTensions) {
  const scenario::ControlScenario s =
      scenario::load_control_scenario(kExamples + "/acroboter_planar_elastic.yaml");
  ASSERT_EQ(s.plant_model->n(), s.model->n() + 3);  // the three drums
  const ClosedLoopProblem p = scenario::closed_loop_problem(s);
  const std::unique_ptr<Plant> plant = p.make_plant(*s.plant_model);
  ASSERT_EQ(&plant->model(), s.model.get());  // seen through the controller's coordinates
  const auto& inner = dynamic_cast<const HiddenStatePlant&>(*plant).inner();
  const Model& full = inner.model();
  // at H0, at rest: the ropes' tensions the plant file's drums give (its static ones), and the
  // winches pulling with them hold the plant still
  const Eigen::VectorXd q0 = s.model->initial_positions(), v0 = Eigen::VectorXd::Zero(s.model->n());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(full.n());
  plant->reset(q0, v0, 0.0, true);
  Eigen::VectorXd T(3);
  for (int k = 0; k < 3; ++k) T[k] = full.forces()[k]->force(inner.q(), inner.v());
  EXPECT_NEAR(T[0], 5.5 * 9.81, 1e-9);  // (m_CC + m_SU) g
  EXPECT_NEAR(T[1], T[2], 1e-9);
  for (int k = 1; k <= 100; ++k)
    ASSERT_EQ(plant->advance_to(Eigen::Vector4d(0.0, T[0], T[1], T[2]), 0.01 * k), Status::Ok);
  EXPECT_LT((plant->q() - q0).cwiseAbs().maxCoeff(), 1e-9);  // measured 0
  // started 1 cm off (the scenario's offset), the drums pay out so that the ropes keep those
  // tensions at the first instant instead of stretching by the offset
  plant->reset(q0 + s.initial_offset, v0, 0.0, true);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(full.forces()[k]->force(inner.q(), zero), T[k], 1e-8 * T[k]) << "rope " << k;
  EXPECT_LT((plant->q() - (q0 + s.initial_offset)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(HiddenStatePlant, TheRobustControllerMeetsItsTargetsOnStretchingRopes) {
  // docs/control.md, "Elastic cables": on the steel wire ropes of the example the runs that reach
  // the end keep x and z after 3 s within 1 mm at the median (measured 0.553 and 0.074 mm over
  // 500 runs, 77.8 % of which reach the end); here the first 100 of the same draws
  scenario::ControlScenario s =
      scenario::load_control_scenario(kExamples + "/acroboter_planar_elastic.yaml");
  const RunSummary nominal = scenario::run_simulate(s).summary;
  ASSERT_EQ(nominal.status, Status::Ok) << nominal.reason;
  EXPECT_LT(nominal.output_error_abs_max_last_1s.cwiseAbs().maxCoeff(), 1e-3);
  s.sweep.runs = 100;
  const Sweep sw = scenario::sweep(s);
  const std::vector<SweepRun> runs = sw.run(s.gains, sample_sweep(sw.settings()));
  const SweepStatistics st = sweep_statistics(runs);
  EXPECT_GT(st.succeeded, 60);
  const int x = 0, z = 1;                           // the outputs x, z
  EXPECT_LT(st.output_error_peak[x].median, 1e-3);  // after sweep.settle_time (3 s)
  EXPECT_LT(st.output_error_peak[z].median, 1e-3);
}

// A sweep whose plant cannot be built for some draws (its factory throws): those runs fail with
// the factory's reason, and the table keeps every run at its full width (NaN figures), where the
// table's own sink used to blame itself ("CSV row has the wrong number of values").
TEST(OwnPlant, ASweepRunThatThrowsKeepsItsReasonAndItsRow) {
  scenario::ControlScenario s =
      scenario::load_control_scenario(kExamples + "/acroboter_planar_robust.yaml");
  s.loop.t_end = s.t_start + 0.5;
  s.sweep.threads = 1;
  const auto su_mass = [](const Model& m) {
    for (const auto& b : m.bodies())
      if (b.name == "SU") return b.mass;
    return 0.0;
  };
  s.plant_factory = [&](const Model& m,
                        const SimulatorSettings& settings) -> std::unique_ptr<Plant> {
    if (su_mass(m) > 5.0) throw Error("no plant heavier than 5 kg", "plant");
    return std::make_unique<Simulator>(m, settings);
  };
  const Sweep sw = scenario::sweep(s);
  std::vector<SweepSample> draws = sample_sweep(s.sweep);
  draws.resize(6);
  const std::vector<SweepRun> runs = sw.run(s.gains, draws);
  test::Rows table;
  sweep_table(s.sweep, draws, runs, *s.model, table);
  ASSERT_EQ(table.rows.size(), draws.size());
  int thrown = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    const bool heavy = su_mass(*sw.plant_of(draws[i])) > 5.0;
    thrown += heavy;
    EXPECT_EQ(runs[i].status == Status::Ok, !heavy) << i;
    if (heavy) {
      EXPECT_NE(runs[i].reason.find("no plant heavier than 5 kg"), std::string::npos);
      EXPECT_TRUE(std::isnan(table.at(i, "input_peak:F_L")));
    }
  }
  EXPECT_GT(thrown, 0);
  EXPECT_LT(thrown, 6);
}
