// The force elements (springs, dampers, elastic cables, torsion springs, friction) and the
// winch: every derivative against central differences, the energy budget of models built from
// them, and the textbook figures they must give (a hanging spring's stretch, a torsion
// pendulum's frequency, a slack cable's zero force).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

SpringLaw spring(double k, double c, double rest) {
  SpringLaw s;
  s.stiffness = k;
  s.damping = c;
  s.rest = rest;
  return s;
}

SpringLaw friction(double viscous, double coulomb, double speed) {
  SpringLaw s;
  s.damping = viscous;
  s.coulomb = coulomb;
  s.coulomb_speed = speed;
  return s;
}

// A planar model with every force element: a carriage on a spring with friction, a point on a
// spring below it, a mass on an elastic cable below that, a drum paying out a second elastic
// cable (its winch motor an input), torsion springs and friction at the joints the links make.
// Near its rest (the cables stretched about 0.1 m, 3 N and 2 N) with the winch at 2 N; `slack`:
// the lower cable 0.3 m longer, slack at the initial configuration.
Model planar_forces(bool slack = true) {
  ModelBuilder b(2, "forces");
  b.add_anchor("O", vec({0, 0}));
  b.add_carriage("C", "s", 2.0, vec({0, 0}), vec({1, 0}));
  b.add_point("P", {"xp", "zp"}, 1.0);
  b.add_point("Q", {"xq", "zq"}, 0.5);
  b.add_drum("theta", 0.02);
  b.set_initial_position("s", 0.1).set_initial_position("xp", 0.15);
  b.set_initial_position("zp", -0.7).set_initial_position("xq", 0.05);
  b.set_initial_position("zq", -1.2).set_initial_position("theta", 2.0);
  b.add_coordinate_spring("rail", "s", spring(50, 0.8, 0.118));
  b.add_friction("bearing", "s", friction(0.3, 0.5, 0.2));
  b.add_spring("upper", "C", "P", spring(80, 1.5, 0.545));
  b.add_elastic_cable("lower", "P", "Q", spring(30, 0.5, slack ? 0.81 : 0.41));
  b.add_elastic_cable("hoist", "O", "Q", spring(20, 0.3, 1.001), "theta", 0.05);
  b.add_torsion_spring("hinge", {"C", "P", "", "", SpatialVector(0)}, spring(2.0, 0.1, -1.5));
  b.add_torsion_spring("knee", {"P", "Q", "C", "P", SpatialVector(0)}, spring(1.5, 0.05, 0.2));
  b.add_joint_friction("knee_friction", {"P", "Q", "C", "P", SpatialVector(0)},
                       friction(0.05, 0.1, 0.5));
  b.add_winch("motor", "theta", 0.05);
  b.add_force("push", "s");
  return b.build();
}

// The spatial counterparts: torsion springs about skew axes, a spring between points, near its
// rest (the cable stretched 0.1 m).
Model spatial_forces() {
  ModelBuilder b(3, "forces3");
  b.add_anchor("O", vec({0, 0, 0}));
  b.add_point("P", {"xp", "yp", "zp"}, 1.0);
  b.add_point("Q", {"xq", "yq", "zq"}, 0.5);
  b.set_initial_position("xp", 0.2).set_initial_position("yp", 0.1);
  b.set_initial_position("zp", -0.7).set_initial_position("xq", 0.3);
  b.set_initial_position("yq", -0.2).set_initial_position("zq", -1.3);
  b.add_spring("upper", "O", "P", spring(80, 1.5, 0.575));
  b.add_elastic_cable("lower", "P", "Q", spring(30, 0.5, 0.578));
  b.add_torsion_spring("hinge", {"O", "P", "", "", vec({1.0, 0.0, 0.3})}, spring(2.0, 0.1, 0.4));
  b.add_torsion_spring("knee", {"P", "Q", "O", "P", vec({-0.2, 1.0, 0.1})}, spring(1.5, 0.05, 0.2));
  b.add_joint_friction("knee_friction", {"P", "Q", "O", "P", vec({1, 0.1, 0})},
                       friction(0.05, 0.1, 0.5));
  b.add_coordinate_spring("level", "zq", spring(5.0, 0.2, -1.0));
  return b.build();
}

}  // namespace

TEST(Forces, EveryDerivativeMatchesFiniteDifferences) {
  // dQ_e/dq and dQ_e/dv against central differences (kTol: derivative_random.hpp); the random
  // states stretch some cables and slacken others, whose forces and derivatives are zero
  check_random(planar_forces(), 101);
  check_random(spatial_forces(), 102);
}

TEST(Forces, TheForceIsTheNegativeGradientOfThePotential) {
  // a spring's conservative part: Q_e(q, 0) = -dV/dq (central differences, step 1e-6: error
  // O(1e-12 k) truncation, O(1e-10) round-off)
  for (const Model* m : {new Model(planar_forces(false)), new Model(spatial_forces())}) {
    std::unique_ptr<const Model> own(m);
    std::mt19937 rng(7);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = m->initial_positions() + test::random_vector(rng, m->n(), 0.05);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m->n());
      Eigen::VectorXd Q(m->n()), grad(m->n());
      m->passive_forces(q, zero, Q);
      // friction at rest is zero (tanh(0)), so Q is the springs' alone
      for (int j = 0; j < m->n(); ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += 1e-6;
        qm[j] -= 1e-6;
        double vp = 0, vm = 0;
        for (const auto& f : m->forces()) {
          vp += f->potential(qp);
          vm += f->potential(qm);
        }
        grad[j] = (vp - vm) / 2e-6;
      }
      EXPECT_LT((Q + grad).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, Q.cwiseAbs().maxCoeff()))
          << m->name() << " trial " << trial;
    }
  }
}

TEST(Forces, ASpringHoldsAHangingMassAtItsStaticStretch) {
  // m g = k (L - L0): a 2 kg mass on a 500 N/m spring of rest length 0.3 m hangs 0.3 + 0.03924 m
  // below its anchor; the equilibrium there needs no input, and the simulation stays there.
  ModelBuilder b(2, "hang");
  b.add_anchor("O", vec({0, 0}));
  b.add_point("P", {"x", "z"}, 2.0);
  b.add_spring("s", "O", "P", spring(500, 3, 0.3));
  b.add_force("fx", "x");
  const double L = 0.3 + 2.0 * 9.81 / 500.0;
  b.set_initial_position("z", -L);
  const Model m = b.build();
  const Equilibrium e = static_equilibrium(m, m.initial_positions());
  EXPECT_TRUE(e.holds);
  EXPECT_NEAR(e.u[0], 0.0, 1e-12);
  Simulator sim(m);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(sim.advance(Eigen::VectorXd::Zero(1), 0.01), Status::Ok);
  EXPECT_NEAR(sim.q()[1], -L, 1e-12);
  EXPECT_NEAR(sim.q()[0], 0.0, 1e-12);
  EXPECT_NEAR(m.forces()[0]->force(sim.q(), sim.v()), 2.0 * 9.81, 1e-9);
}

TEST(Forces, ATorsionPendulumOscillatesAtItsTextbookFrequency) {
  // a point mass m on a massless rod of length L hinged at the ground with a torsion spring k
  // about its hanging position: omega^2 = (k + m g L) / (m L^2), damping c: the decay rate
  // c / (2 m L^2). The linearisation's eigenvalues, to round-off.
  const double m = 0.8, L = 0.6, k = 3.0, c = 0.05, g = 9.81;
  ModelBuilder b(2, "torsion");
  b.add_anchor("O", vec({0, 0}));
  b.add_point("P", {"x", "z"}, m);
  b.add_distance("rod", "O", "P", L);
  // the rod hangs at -90 degrees from the x axis (the angle from x towards z)
  b.add_torsion_spring("k", {"O", "P", "", "", SpatialVector(0)},
                       spring(k, c, -std::numbers::pi / 2));
  b.set_initial_position("z", -L);
  const Model model = b.build();
  const RestAnalysis r = analyse_initial_rest(model);
  ASSERT_TRUE(r.equilibrium.holds);
  const double J = m * L * L;
  const double w2 = (k + m * g * L) / J, sigma = c / (2 * J);
  ASSERT_EQ(r.linearisation.eigenvalues.size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(r.linearisation.eigenvalues[i].real(), -sigma, 1e-9);
    EXPECT_NEAR(std::abs(r.linearisation.eigenvalues[i].imag()), std::sqrt(w2 - sigma * sigma),
                1e-9);
  }
}

TEST(Forces, AnElasticCableIsSlackBelowItsRestLengthAndNeverPushes) {
  ModelBuilder b(2, "slack");
  b.add_anchor("O", vec({0, 0}));
  b.add_point("P", {"x", "z"}, 1.0);
  b.add_elastic_cable("c", "O", "P", spring(1000, 10, 1.0));
  b.set_initial_position("z", -0.9);
  const Model m = b.build();
  Eigen::VectorXd q = m.initial_positions(), v = Eigen::VectorXd::Zero(2), Q(2);
  m.passive_forces(q, v, Q);
  EXPECT_EQ(Q.cwiseAbs().maxCoeff(), 0.0);  // shorter than its rest length
  q[1] = -1.01;
  m.passive_forces(q, v, Q);
  EXPECT_NEAR(Q[1], 10.0, 1e-9);  // 1000 N/m x 0.01 m, pulling P up
  v[1] = 2.0;                     // moving up fast: k e + c e' = 10 - 20 < 0: slack, not pushing
  m.passive_forces(q, v, Q);
  EXPECT_EQ(Q.cwiseAbs().maxCoeff(), 0.0);
  // a drum paying out the cable: rest length offset + r theta
  ModelBuilder d(2, "drum");
  d.add_anchor("O", vec({0, 0}));
  d.add_point("P", {"x", "z"}, 1.0);
  d.add_drum("th", 0.01);
  d.add_elastic_cable("c", "O", "P", spring(1000, 0, 0.5), "th", 0.1);
  d.set_initial_position("z", -1.01).set_initial_position("th", 5.0);  // 0.5 + 0.1 * 5 = 1.0
  const Model md = d.build();
  Eigen::VectorXd f(3);
  md.passive_forces(md.initial_positions(), Eigen::VectorXd::Zero(3), f);
  EXPECT_NEAR(f[1], 10.0, 1e-9);
  EXPECT_NEAR(f[2], 0.1 * 10.0, 1e-9);  // the tension turns the drum to pay out more
}

TEST(Forces, TheEnergyBudgetClosesAtTheIntegratorsOrder) {
  // kinetic + potential (gravity and the springs) - the work of the dampers, the friction, the
  // inputs: constant up to RK4's and Simpson's error, fourth order in the step. The cables stay
  // taut (their one-sidedness has a kink that would cost the order).
  const Model m = planar_forces(false);
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(m.n());
  v0[0] = 0.1;
  v0[1] = 0.1;
  v0[2] = -0.05;
  Eigen::VectorXd u(2);
  u << 2.2, 0.5;  // the winch pulls 2.2 N, the carriage is pushed with 0.5 N
  double least = 1e300;
  const double coarse = test::budget_miss(m, m.initial_positions(), v0, u, 2.0, 400, &least);
  const double fine = test::budget_miss(m, m.initial_positions(), v0, u, 2.0, 800);
  EXPECT_GT(least, 0.0) << "a cable went slack";
  EXPECT_LT(fine, 1e-7);
  EXPECT_GT(coarse / fine, 10.0) << coarse << " " << fine;  // 16 for fourth order
  const Model s = spatial_forces();
  Eigen::VectorXd w0 = Eigen::VectorXd::Zero(s.n());
  w0[0] = 0.1;
  w0[4] = -0.1;
  least = 1e300;
  const double sc =
      test::budget_miss(s, s.initial_positions(), w0, Eigen::VectorXd(0), 2.0, 400, &least);
  const double sf = test::budget_miss(s, s.initial_positions(), w0, Eigen::VectorXd(0), 2.0, 800);
  EXPECT_GT(least, 0.0) << "the cable went slack";
  EXPECT_LT(sf, 1e-7);
  EXPECT_GT(sc / sf, 10.0) << sc << " " << sf;
}

TEST(Forces, TheModelFileReadsEveryForceElement) {
  const std::string yaml = R"(
dimension: 2
elements:
  - {kind: anchor, name: O, position: [0, 0]}
  - {kind: carriage, name: C, coordinate: s, mass: 2, origin: [0, 0], direction: [1, 0]}
  - {kind: point, name: P, coordinates: [xp, zp], mass: 1}
  - {kind: drum, coordinate: th, inertia: 0.02}
  - {kind: coordinate_spring, name: rail, coordinate: s, stiffness: 50, damping: 0.8, rest: 0.05}
  - {kind: friction, name: bearing, coordinate: s, viscous: 0.3, coulomb: 0.5, speed: 0.2}
  - {kind: spring, name: upper, points: [C, P], stiffness: 80, damping: 1.5, rest_length: 0.6}
  - {kind: elastic_cable, name: hoist, points: [O, P], stiffness: 200, drum: th, radius: 0.05, offset: 0.6}
  - {kind: torsion_spring, name: hinge, link: [C, P], stiffness: 2, rest_angle: -1.3}
  - {kind: friction, name: hinge_friction, link: [C, P], coulomb: 0.1, speed: 0.5}
  - {kind: winch, name: motor, drum: th, radius: 0.05}
initial:
  positions: {s: 0.1, xp: 0.15, zp: -0.7, th: 2}
)";
  const Model m = io::load_model_string(yaml, "forces.yaml");
  EXPECT_EQ(m.force_names(), (std::vector<std::string>{"rail", "bearing", "upper", "hoist", "hinge",
                                                       "hinge_friction"}));
  EXPECT_EQ(m.input_names(), std::vector<std::string>{"motor"});
  check_random(m, 103);
  // a typo'd or contradictory element is refused at its line, naming the field
  auto refuse = [&](const std::string& from, const std::string& to, const std::string& field) {
    try {
      io::load_model_string(test::edited(yaml, from, to), "forces.yaml");
      ADD_FAILURE() << "accepted: " << to;
    } catch (const Error& e) {
      EXPECT_NE(e.field().find(field), std::string::npos) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  };
  refuse("stiffness: 80", "stiffness: -80", "stiffness");
  refuse("coulomb: 0.5, speed: 0.2", "coulomb: 0.5", "speed");
  refuse("stiffness: 200, drum", "stiffness: 200, rest_length: 1, drum", "elements[7]");
  refuse("drum: th, radius: 0.05}", "drum: s, radius: 0.05}", "drum");
  refuse("rest_length: 0.6}", "rest_length: 0.6, coulomb: 1}", "coulomb");
}
