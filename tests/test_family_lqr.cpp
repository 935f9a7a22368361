// The LQR over a family of plants (design/family_lqr.hpp, docs/control.md "Robust LQR over a
// family of plants"): its gradient against differences, one member giving the LQR back, each
// member the loop its plant makes with the controller, every plant of the shipped family held
// inside the bound, and the scenario keys.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "helpers.hpp"
#include "underact/control/controller.hpp"
#include "underact/control/sampled_loop.hpp"
#include "underact/core/error.hpp"
#include "underact/design/family_lqr.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

const char* kRobust = "acroboter_planar_robust.yaml";

double radius(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::MatrixXd random(std::mt19937& rng, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd M(r, c);
  for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = n(rng);
  return M;
}

// a member with a random plant of radius 0.9, weights Q = G G^T + I, R diagonal positive
LqrMember random_member(std::mt19937& rng, int nx, int l, int delay, bool identity_map) {
  LqrMember m;
  m.A = random(rng, nx, nx);
  m.A *= 0.9 / radius(m.A);
  m.B = random(rng, nx, l);
  const Eigen::MatrixXd G = random(rng, nx, nx);
  m.Q = G * G.transpose() + Eigen::MatrixXd::Identity(nx, nx);
  m.R = (Eigen::VectorXd::Random(l).cwiseAbs() + Eigen::VectorXd::Constant(l, 0.5)).asDiagonal();
  m.C = Eigen::MatrixXd::Identity(nx, nx);
  if (!identity_map) m.C += 0.1 * random(rng, nx, nx);
  m.delay = delay;
  return m;
}

}  // namespace

// dJ/dF in closed form (docs/control.md) against central differences, on members with and
// without a delay and with maps C other than the identity. The differences' error: O(h^2 J''')
// truncation and O(eps J / h) round-off, h = 1e-6 |F|: below 1e-6 of the gradient's largest
// entry here.
TEST(FamilyLqr, GradientEqualsDifferences) {
  std::mt19937 rng(7);
  const int nx = 5, l = 2;
  std::vector<LqrMember> members = {random_member(rng, nx, l, 0, true),
                                    random_member(rng, nx, l, 1, false),
                                    random_member(rng, nx, l, 0, false)};
  const Eigen::MatrixXd S0 = Eigen::VectorXd::LinSpaced(nx, 1.0, 2.0).asDiagonal();
  const Eigen::MatrixXd F = 0.05 * random(rng, l, nx);
  const double rho = 0.99;
  Eigen::MatrixXd G;
  const double J = family_lqr_cost(members, S0, rho, F, &G);
  ASSERT_TRUE(std::isfinite(J));
  const double h = 1e-6 * F.cwiseAbs().maxCoeff();
  Eigen::MatrixXd D(l, nx);
  for (int i = 0; i < l; ++i)
    for (int j = 0; j < nx; ++j) {
      Eigen::MatrixXd Fp = F, Fm = F;
      Fp(i, j) += h;
      Fm(i, j) -= h;
      D(i, j) = (family_lqr_cost(members, S0, rho, Fp) - family_lqr_cost(members, S0, rho, Fm)) /
                (2.0 * h);
    }
  EXPECT_LT((G - D).cwiseAbs().maxCoeff(), 1e-6 * G.cwiseAbs().maxCoeff()) << G << "\n\n" << D;
  // an unstable member makes the cost infinite
  members[0].A *= 1.5 / 0.9;
  EXPECT_FALSE(std::isfinite(family_lqr_cost(members, S0, rho, Eigen::MatrixXd::Zero(l, nx))));
}

// For one plant without delay the family's cost is the LQR's, whose minimiser is the Riccati
// equation's gain whatever the initial covariance: the design from a perturbed start returns
// lqr_feedback's gain (to a decrease of 1e-15 per step, the cost's round-off: the cost is
// quadratic in F - F*, so F to about sqrt(1e-15) relative, within 1e-7 of F).
TEST(FamilyLqr, OnePlantGivesTheLqrBack) {
  std::mt19937 rng(3);
  const int nx = 6, l = 2;
  const LqrMember m = random_member(rng, nx, l, 0, true);
  const double rho = 0.95;
  const Eigen::MatrixXd F = lqr_feedback(m.A, m.B, m.Q, m.R, rho);
  const Eigen::MatrixXd F0 = F + 0.02 * F.cwiseAbs().maxCoeff() * random(rng, l, nx);
  ASSERT_LT(radius(m.A - m.B * F0), rho);
  const FamilyLqr d = family_lqr({m}, Eigen::MatrixXd::Identity(nx, nx), rho, F0, 200, 1e-15);
  EXPECT_LT((d.F - F).cwiseAbs().maxCoeff(), 1e-7 * F.cwiseAbs().maxCoeff());
  EXPECT_LE(d.cost, d.cost_start);
  EXPECT_FALSE(d.staged);
}

// A plant whose tangent coordinates are not the model's (another length moves its rest): the
// member's map C reads the controller's law at rest, du = -A dq - B dq' + K_I (iota - h E_p eta)
// with dq = N_p eta, dq' = N_p zeta, from the gains that feedback_structure makes of F. Here
// N_p is the model's basis turned by a random rotation off it (orthonormalised).
TEST(FamilyLqr, TheMapReadsTheControllerInThePlantsCoordinates) {
  const scenario::ControlScenario s = scenario::load_control_scenario(test::example(kRobust));
  const Model& model = *s.model;
  const SampledLoop loop = scenario::resting_plant_loop(s);
  const LqrWeights w = s.design.lqr_weights(model.output_count(), model.l());
  std::mt19937 rng(11);
  // the ACROBOTER's outputs have no component along its constraint's normal, so that
  // E T - E_p = A_h (N N^T - I) N_p vanishes for them: outputs turned off them make the integral
  // block of C count
  const Eigen::MatrixXd Ah =
      model.output_matrix() + 0.1 * random(rng, model.output_count(), model.n());
  const LqrProblem p = lqr_problem(loop, Ah, w);
  ASSERT_TRUE(p.integral);
  SampledLoop other = loop;
  other.N = Eigen::HouseholderQR<Eigen::MatrixXd>(loop.N + 0.05 * random(rng, loop.n, loop.d))
                .householderQ() *
            Eigen::MatrixXd::Identity(loop.n, loop.d);
  const LqrMember m = lqr_member(loop, p, other, Ah, w, 0, "turned");
  const Eigen::MatrixXd F = lqr_feedback(p.A, p.B, p.Q, p.R, 0.99);
  Eigen::MatrixXd A, B, K_I;
  feedback_structure(loop, p, F, A, B, K_I);
  const Eigen::MatrixXd Ep = Ah * other.N;
  Eigen::MatrixXd realised(F.rows(), F.cols());
  realised << A * other.N + s.dt * K_I * Ep, B * other.N, -K_I;
  EXPECT_LT((F * m.C - realised).cwiseAbs().maxCoeff(), 1e-10 * F.cwiseAbs().maxCoeff());
  EXPECT_GT((m.C - Eigen::MatrixXd::Identity(m.C.rows(), m.C.cols())).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT(m.C.bottomLeftCorner(p.outputs, p.d).cwiseAbs().maxCoeff(), 1e-6);
}

// Each member is the loop its plant makes with the controller of the designed gains: the
// plant's sampled plant at its own rest, the controller (the model's, with its memory and
// integral states) linearised at the model's rest, with the delay. For the corners with other
// masses the rest is the model's (the same controlled coordinates), and the member's radius is
// the whole loop's to the linearisation's 1e-6.
TEST(FamilyLqr, EachMemberIsTheLoopOfItsPlant) {
  scenario::ControlScenario s = scenario::load_control_scenario(test::example(kRobust));
  ASSERT_TRUE(s.design.robust);
  s.design.family_parameters = {{"m_SU", 0.2}, {"m_CC", 0.5}};
  const Model& model = *s.model;
  const SampledLoop loop = scenario::resting_plant_loop(s);
  const std::vector<LqrMember> family = scenario::lqr_family(s, loop);
  ASSERT_EQ(family.size(), 18u);  // 3 x 3 plants, delays 0 and 1
  const LqrWeights w = s.design.lqr_weights(model.output_count(), model.l());
  Eigen::MatrixXd A, B, K_I;
  FamilyLqr f;
  lqr_design(loop, model.output_matrix(), w, s.design.spectral_radius, family, A, B, K_I, &f);
  Gains g = gains_of_structure(model, A, B, s.gain_schedule, s.gain_configuration);
  g.K_I = K_I;
  const Task rest = scenario::resting_task(s);
  // m_SU x0.8, m_CC x1.5 (the hardest corner) and m_SU x1.2, m_CC x0.5, each with both delays
  for (const auto& [su, cc, first] : {std::tuple{0.8, 1.5, 12}, std::tuple{1.2, 0.5, 4}}) {
    SCOPED_TRACE(family[static_cast<size_t>(first)].label);
    const auto plant = std::make_shared<Model>(s.plant_family.scaled({{"m_SU", su}, {"m_CC", cc}}));
    auto own = make_controller(*plant, rest, zero_gains(*plant), s.dt, s.controller);
    Simulator sim(*plant, s.plant);
    SampledLoop L = linearise_sampled_loop(*own, sim, s.dt, s.t_start);
    auto c = scenario::make_controller(s, rest, g, s.dt);
    relinearise_controller(L, *c, s.t_start);
    const std::vector<double> r = family_radii(family, f.F);
    for (int delay : {0, 1}) {
      const size_t i = static_cast<size_t>(first + delay);
      ASSERT_EQ(family[i].delay, delay);
      EXPECT_NEAR(r[i], radius(L.map(delay)), 1e-6) << delay;
    }
  }
}

// The shipped robust design: the model's own LQR with the same weights leaves plants of the
// family outside the bound (one over 1: unstable at rest), the family's design holds all 54
// inside it; run on the hardest corner with a one-sample delay, the family's gains track x
// several times better than the model's LQR after the settling time.
TEST(FamilyLqr, HoldsEveryPlantOfTheShippedFamily) {
  const scenario::ControlScenario s = scenario::load_control_scenario(test::example(kRobust));
  const Model& model = *s.model;
  const SampledLoop loop = scenario::resting_plant_loop(s);
  const std::vector<LqrMember> family = scenario::lqr_family(s, loop);
  ASSERT_EQ(family.size(), 54u);
  const LqrWeights w = s.design.lqr_weights(model.output_count(), model.l());
  Eigen::MatrixXd A, B, K_I;
  FamilyLqr f;
  lqr_design(loop, model.output_matrix(), w, s.design.spectral_radius, family, A, B, K_I, &f);
  const double rho = s.design.spectral_radius;
  EXPECT_GT(*std::max_element(f.radii_start.begin(), f.radii_start.end()), 1.0);
  EXPECT_LT(*std::max_element(f.radii.begin(), f.radii.end()), rho);
  EXPECT_TRUE(f.staged);
  // the scenario's gains are this design
  Gains g = gains_of_structure(model, A, B, s.gain_schedule, s.gain_configuration);
  EXPECT_EQ((g.A - s.gains.A).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((K_I - s.gains.K_I).cwiseAbs().maxCoeff(), 0.0);
  // the model's LQR and the family's on the corner m_SU x0.8, m_CC x1.5, delay 1
  scenario::ControlScenario nominal = s;
  nominal.design.robust = false;
  nominal.design.along_path = false;  // the model's LQR at the same rest
  nominal.gains = scenario::lqr_gains(nominal);
  auto corner = [&](scenario::ControlScenario c) {
    c.plant_model = std::make_shared<Model>(c.plant_family.scaled({{"m_SU", 0.8}, {"m_CC", 1.5}}));
    c.loop.delay_samples = 1;
    const RunSummary r = scenario::run_simulate(c).summary;
    EXPECT_EQ(r.status, Status::Ok) << r.reason;
    return r.output_error_abs_max_last_1s[0];
  };
  const double x_family = corner(s), x_model = corner(nominal);
  EXPECT_LT(x_family, 1e-3);
  EXPECT_GT(x_model, 3.0 * x_family);
}

// design.family: its parameters must be the plant's, its delays 0 or 1; design.robust needs
// a family or a sweep; a plant family the bound cannot hold is refused, naming design.robust.
TEST(FamilyLqr, ScenarioKeys) {
  const std::string base = io::read_text_file(test::example(kRobust));
  auto with = [&](const std::string& from, const std::string& to) {
    const std::string t = test::edited(base, from, to);
    EXPECT_FALSE(t.empty()) << from;
    return t;
  };
  auto fails = [&](const std::string& text, const std::string& field) {
    try {
      scenario::load_control_scenario_text(text, "family.yaml");
      ADD_FAILURE() << "accepted; expected " << field;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  fails(with("parameters: {m_SU: 0.2, m_CC: 0.5, L34: 0.05}\n    delay",
             "parameters: {m_XX: 0.2}\n    delay"),
        "design.family.parameters.m_XX");
  fails(with("delay_samples: [0, 1]        # each", "delay_samples: [0, 2]        # each"),
        "design.family.delay_samples[1]");
  fails(with("parameters: {m_SU: 0.2, m_CC: 0.5, L34: 0.05}\n    delay",
             "parameters: {m_SU: 1.5}\n    delay"),
        "design.family.parameters.m_SU");
  // without a family the sweep's parameters are the family (here the same: the same gains)
  const std::string no_family = with(
      "  family:                        # every corner: m_SU x {0.8, 1, 1.2}, m_CC x {0.5, 1, "
      "1.5}, L34 x {0.95, 1, 1.05}\n    parameters: {m_SU: 0.2, m_CC: 0.5, L34: 0.05}\n    "
      "delay_samples: [0, 1]        # each plant with and without a one-sample input delay: "
      "54 loops\n",
      "");
  const auto a = scenario::load_control_scenario_text(no_family, "family.yaml");
  const auto b = scenario::load_control_scenario(test::example(kRobust));
  EXPECT_EQ((a.gains.A - b.gains.A).cwiseAbs().maxCoeff(), 0.0);
  const size_t sweep_at = no_family.find("sweep:");
  ASSERT_NE(sweep_at, std::string::npos);
  fails(no_family.substr(0, sweep_at), "design.robust");
  // a bound no gain meets on every plant (here 0.9 on these slow cable modes)
  fails(with("spectral_radius: 0.99 ", "spectral_radius: 0.9 "), "design.robust");
}
