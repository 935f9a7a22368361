// Integral action (Gains::K_I, docs/control.md "Integral action"): the LQR of the sampled plant
// augmented with the outputs' integrated errors, realised by the whole loop; the sag of a plant
// heavier than the model removed; the anti-windup bound; the scenario keys and gains files.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>

#include "helpers.hpp"
#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"
#include "underact/design/lqr.hpp"
#include "underact/io/gains_file.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

const char* kRobust = "acroboter_planar_robust.yaml";

double radius(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

scenario::ControlScenario robust() {
  return scenario::load_control_scenario(test::example(kRobust));
}

// the scenario's plant with the swinging unit `factor` times as heavy
scenario::ControlScenario heavier(scenario::ControlScenario s, double factor) {
  s.plant_model = std::make_shared<Model>(s.plant_family.scaled({{"m_SU", factor}}));
  return s;
}

}  // namespace

// The augmented LQR (docs/control.md, "Integral action"), built here from the sampled plant,
// the update iota_k = iota_(k-1) + h (p - A_h q_k) and the weights: its optimal feedback F
// realised by the whole loop (the controller with its memory and integral states, the hold, the
// plant) with the gains mapped as lqr.hpp derives. The gains in the loop give the feedback F
// back at rest, and the loop's radius is that of the augmented plant under F: a wrong mapping of
// F_eta, F_I onto A, K_I moves the eigenvalues by O(h |F_I|).
TEST(IntegralAction, TheAugmentedLqrIsRealisedByTheWholeLoop) {
  for (const char* file : {kRobust, "acroboter_spatial_section6.yaml"}) {
    SCOPED_TRACE(file);
    scenario::ControlScenario s = scenario::load_control_scenario(test::example(file));
    const SampledLoop L = scenario::resting_plant_loop(s);
    LqrWeights w = s.design.lqr_weights(s.model->output_count(), s.model->l());
    w.integral_time = 1.0;
    const int d = L.d, no = s.model->output_count();
    const Eigen::MatrixXd E = s.model->output_matrix() * L.N;
    // the augmented problem: x = [eta, zeta, iota_(k-1)]
    Eigen::MatrixXd Aa = Eigen::MatrixXd::Zero(2 * d + no, 2 * d + no), Ba(2 * d + no, L.l);
    Aa.topLeftCorner(2 * d, 2 * d) = L.Px;
    Aa.block(2 * d, 0, no, d) = -s.dt * E;
    Aa.bottomRightCorner(no, no).setIdentity();
    Ba << L.Pu, Eigen::MatrixXd::Zero(no, L.l);
    const Eigen::MatrixXd Qo =
        E.transpose() * w.outputs.asDiagonal() * E +
        w.regularisation * w.outputs.maxCoeff() * Eigen::MatrixXd::Identity(d, d);
    Eigen::MatrixXd Qa = Eigen::MatrixXd::Zero(2 * d + no, 2 * d + no);
    Qa.topLeftCorner(d, d) = Qo;
    Qa.block(d, d, d, d) = w.rate_time * w.rate_time * Qo;
    Qa.bottomRightCorner(no, no) = (w.outputs / 1.0).asDiagonal();
    const Eigen::MatrixXd F =
        lqr_feedback(Aa, Ba, Qa, Eigen::MatrixXd(w.inputs.asDiagonal()), 0.99);
    const double ideal = radius(Aa - Ba * F);
    EXPECT_LT(ideal, 0.99);
    // the library's mapping; at rest u_k = A e + B e' + K_I (iota_(k-1) - h E eta_k)
    Eigen::MatrixXd A, B, K_I;
    lqr_structure(L, s.model->output_matrix(), w, 0.99, A, B, K_I);
    Eigen::MatrixXd realised(L.l, 2 * d + no);
    realised << A * L.N + s.dt * K_I * E, B * L.N, -K_I;
    EXPECT_LT((realised - F).cwiseAbs().maxCoeff(), 1e-9 * F.cwiseAbs().maxCoeff());
    Gains g = gains_of_structure(*s.model, A, B, s.gain_schedule, s.gain_configuration);
    g.K_I = K_I;
    s.gains = g;
    const StabilityResult st = scenario::stability(s);
    EXPECT_NEAR(st.spectral_radius, ideal, 1e-6);
    // the loop's state has the integral states beside the plant's and the memory
    s.gains.K_I.resize(0, 0);
    EXPECT_EQ(st.state_dimension, scenario::stability(s).state_dimension + no);
  }
}

// A swinging unit 20 % heavier than the model: without the integral gain (the same A, B) the
// unit sags by the weight error over the z stiffness, several mm; with it the sag is gone to the
// noise-free run's round-off-limited tracking, 0.01 mm.
TEST(IntegralAction, RemovesTheSagOfAHeavierUnit) {
  const scenario::ControlScenario s = heavier(robust(), 1.2);
  ASSERT_TRUE(s.gains.integral());
  const int z = 1;
  const RunSummary with = scenario::run_simulate(s).summary;
  scenario::ControlScenario without = s;
  without.gains.K_I.resize(0, 0);
  without.gains.path.K_I.resize(0, 0);  // along the path too
  const RunSummary none = scenario::run_simulate(without).summary;
  ASSERT_EQ(with.status, Status::Ok) << with.reason;
  ASSERT_EQ(none.status, Status::Ok) << none.reason;
  EXPECT_GT(none.output_error_abs_max_last_1s[z], 2e-3);
  EXPECT_LT(with.output_error_abs_max_last_1s[z], 1e-5);
  for (int k = 0; k < s.model->output_count(); ++k)
    EXPECT_LT(with.output_error_abs_max_last_1s[k], 1e-3) << s.model->output_names()[k];
}

// The anti-windup bound: each integrated error stays within it at every step, and a bound below
// what the weight error needs (K_I iota short of the missing force) leaves part of the sag.
TEST(IntegralAction, TheBoundHoldsEachIntegratedError) {
  scenario::ControlScenario s = heavier(robust(), 1.2);
  const double bound = 2e-3;  // m s: K_I iota <= about 3 N on z, the unit lacks 9.8 N
  s.gains.integral_limit = Eigen::VectorXd::Constant(s.model->output_count(), bound);
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  Simulator plant(*s.plant_model, s.plant);
  double largest = 0.0, z_last = 0.0;
  const RunSummary r = run_simulate(*c, plant, s.t_start, s.initial_offset, s.loop);
  ASSERT_EQ(r.status, Status::Ok) << r.reason;
  // step the same controller again and watch its state
  start_closed_loop(*c, plant, s.t_start, s.initial_offset);
  run_closed_loop(*c, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& x) {
    largest = std::max(largest, c->state().integral.cwiseAbs().maxCoeff());
    z_last = x.h[1] - x.p[1];
  });
  EXPECT_LE(largest, bound);
  EXPECT_GE(largest, bound);  // reached: the weight error needs more
  EXPECT_GT(std::abs(z_last), 1e-3);
  EXPECT_GT(r.output_error_abs_max_last_1s[1], 1e-3);
}

// Scenario keys and gains files: controller.integral_limit by output or for all, refused where
// it names no output or is not positive; design.lqr.integral_time; K_I through a gains file.
TEST(IntegralAction, ScenarioKeysAndGainsFiles) {
  const std::string base = io::read_text_file(test::example(kRobust));
  auto with = [&](const std::string& from, const std::string& to) {
    const std::string t = test::edited(base, from, to);
    EXPECT_FALSE(t.empty()) << from;
    return t;
  };
  auto field_of = [&](const std::string& text) {
    try {
      scenario::load_control_scenario_text(text, test::example(kRobust));
    } catch (const Error& e) {
      return e.field();
    }
    return std::string();
  };
  const std::string limit = "integral_limit: 0.05";
  const auto s = scenario::load_control_scenario_text(
      with(limit, "integral_limit: {z: 0.01, tilt: 0.5}"), test::example(kRobust));
  EXPECT_EQ(s.gains.integral_limit[1], 0.01);
  EXPECT_EQ(s.gains.integral_limit[3], 0.5);
  EXPECT_GT(s.gains.integral_limit[0], 1e6);  // x left unbounded
  EXPECT_EQ(field_of(with(limit, "integral_limit: {zz: 0.01}")), "controller.integral_limit.zz");
  EXPECT_EQ(field_of(with(limit, "integral_limit: -1")), "controller.integral_limit");
  EXPECT_EQ(field_of(with("integral_time: 1.0", "integral_time: -1")), "design.lqr.integral_time");
  // no integral time: no integral action
  EXPECT_FALSE(scenario::load_control_scenario_text(with("integral_time: 1.0", "integral_time: 0"),
                                                    test::example(kRobust))
                   .gains.integral());
  // a gains file round trip keeps K_I (to its 10 digits)
  const scenario::ControlScenario r = robust();
  const std::string file = testing::TempDir() + "/integral_gains.yaml";
  {
    std::ofstream o(file);
    o << io::gains_file_text(r.gains, r.gains.A, r.gains.B, "test");
  }
  const Gains back = io::load_gains_file(file, r.model->n(), r.model->l(), GainSchedule::Desired,
                                         r.model->output_count());
  ASSERT_TRUE(back.integral());
  EXPECT_LT((back.K_I - r.gains.K_I).cwiseAbs().maxCoeff(),
            1e-9 * r.gains.K_I.cwiseAbs().maxCoeff());
  // a controller refuses a K_I of the wrong size
  Gains wrong = r.gains;
  wrong.K_I = Eigen::MatrixXd::Ones(2, 2);
  try {
    scenario::make_controller(r, r.task, wrong, r.dt);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.field().find("K_I"), std::string::npos) << e.field();
  }
}

// The spatial Section 6 scenario with integral action, the swinging unit 20 % lighter or
// heavier than the model, no noise: the unit's CG holds its height after 3 s to within 1 mm
// (0.042 mm measured), where the same A, B without K_I let it sag or rise by the weight error
// over the z stiffness (21.4 mm measured).
TEST(IntegralAction, HoldsTheSpatialUnitLighterOrHeavier) {
  scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("acroboter_spatial_section6_robust.yaml"));
  ASSERT_TRUE(s.gains.integral());
  s.sweep.position_noise = s.sweep.velocity_noise = 0.0;
  std::vector<SweepSample> draws(2);
  draws[0].factors = {0.8};
  draws[1].factors = {1.2};
  const int z = 2;
  ASSERT_EQ(s.model->output_names()[z], "z");
  const auto with = scenario::sweep(s).run(s.gains, draws);
  scenario::ControlScenario without = s;
  without.gains.K_I.resize(0, 0);
  without.gains.path.K_I.resize(0, 0);  // along the path too
  const auto none = scenario::sweep(without).run(without.gains, draws);
  for (size_t k = 0; k < draws.size(); ++k) {
    SCOPED_TRACE("m_SU x" + std::to_string(draws[k].factors[0]));
    ASSERT_EQ(with[k].status, Status::Ok) << with[k].reason;
    ASSERT_EQ(none[k].status, Status::Ok) << none[k].reason;
    EXPECT_LT(with[k].output_error_peak[z], 1e-3);
    EXPECT_GT(none[k].output_error_peak[z], 5e-3);
    EXPECT_GT(with[k].tension_min, 5.0);
  }
}
