// The computed-torque controller: Jacobian (45) against finite differences, convergence of the
// feedforward to the double-pendulum closed form, agreement of the two formulations,
// consistent initialisation, stability of the sampled closed loop.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <random>

#include "fleet.hpp"
#include "helpers.hpp"
#include "underact/control/closed_loop.hpp"
#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"
#include "underact/io/scenario.hpp"
#include "underact/scenario/control_scenario.hpp"
#include "underact/studies/closed_form.hpp"

using namespace underact;

namespace {

// A shipped scenario; "damped_chain" is examples/mass_spring_chain.yaml with its springs damped
// and friction on the first and last masses (velocity-dependent forces in the residual).
scenario::ControlScenario example_scenario(const char* name) {
  if (std::string(name) != "damped_chain")
    return scenario::load_control_scenario(test::example(name));
  std::ifstream in(test::example("mass_spring_chain.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = test::edited(text.str(), "stiffness: k, rest_length: L0}",
                                  "stiffness: k, damping: 0.7, rest_length: L0}");
  yaml = test::edited(yaml, "  - {kind: force, name: F, coordinate: x1}",
                      "  - {kind: friction, name: f1, coordinate: x1, viscous: 0.2, coulomb: 0.4, "
                      "speed: 0.05}\n  - {kind: friction, name: f3, coordinate: x3, coulomb: 0.3, "
                      "speed: 0.1}\n  - {kind: force, name: F, coordinate: x1}");
  EXPECT_FALSE(yaml.empty());
  return scenario::load_control_scenario_text(yaml, test::example("mass_spring_chain.yaml"));
}

// Max |x1^d - x1 of the double-pendulum closed form| of a feedforward run over [0, 12] s.
struct FeedforwardRun {
  double climber_error = 0.0;
  Eigen::MatrixXd u, qd;  // rows: samples at multiples of 0.04 s
  bool ok = true;
};

FeedforwardRun feedforward(const scenario::ControlScenario& s, const std::string& formulation,
                           double dt, ServoConstraints servo = ServoConstraints::Position) {
  scenario::ControlScenario sc = s;
  sc.controller.formulation = parse_name<Formulation>(formulation, "formulation");
  sc.controller.servo_constraints = servo;
  const Gains g = zero_gains(*s.model);
  auto ctrl = scenario::make_controller(sc, s.task, g, dt);
  ctrl->initialise(0.0);
  FeedforwardRun r;
  const int every = static_cast<int>(std::lround(0.04 / dt));
  const long steps = std::lround(12.0 / dt);
  r.u.resize(steps / every + 1, s.model->l());
  r.qd.resize(steps / every + 1, s.model->n());
  const auto& R = s.reference;
  for (long k = 0; k <= steps; ++k) {
    if (k > 0) {
      const Eigen::VectorXd qd = ctrl->q_desired(), vd = ctrl->v_desired();
      if (ctrl->step(qd, vd) != Status::Ok) {
        r.ok = false;
        return r;
      }
    }
    const double t = ctrl->t();
    const PendulumPath p{s.task.outputs[R.x]->expand(t), Taylor::constant(0.0),
                         s.task.outputs[R.z]->expand(t), s.task.outputs[R.h_cc]->expand(t)};
    DoublePendulumSolution d;
    EXPECT_EQ(solve_double_pendulum(p, R.m_su, R.m_cc, R.g, d), Status::Ok);
    r.climber_error =
        std::max(r.climber_error, std::abs(ctrl->q_desired()[R.climber] - d.x_cu.c[0]));
    if (k % every == 0) {
      r.u.row(k / every) = ctrl->u().transpose();
      r.qd.row(k / every) = ctrl->q_desired().transpose();
    }
  }
  return r;
}

void check_jacobian(InverseDynamicsSolver& c, unsigned seed) {
  // Central differences of the residual (44) with step 1e-6 (unknowns of order 1e-2..1e2):
  // truncation ~1e-12 |F'''|, round-off ~1e-16 |F| / 1e-6 ~ 1e-8 for |F| ~ 1e2. Tolerance 1e-6
  // relative to max(1, |J|); a wrong block or sign of (45) shows as an O(1) error.
  std::mt19937 rng(seed);
  const int N = c.unknowns();
  const Eigen::VectorXd z0 = c.z();
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd z =
        z0 +
        test::random_vector(rng, N, 1e-2).cwiseProduct(z0.cwiseAbs() + Eigen::VectorXd::Ones(N));
    Eigen::MatrixXd J(N, N), Jfd(N, N);
    Eigen::VectorXd fp(N), fm(N);
    c.jacobian(z, J);
    const double h = 1e-6;
    for (int j = 0; j < N; ++j) {
      Eigen::VectorXd zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      c.residual(zp, fp);
      c.residual(zm, fm);
      Jfd.col(j) = (fp - fm) / (2 * h);
    }
    const double err = (J - Jfd).cwiseAbs().maxCoeff();
    EXPECT_LT(err, 1e-6 * std::max(1.0, J.cwiseAbs().maxCoeff())) << "trial " << trial;
  }
}

}  // namespace

// The discretisations and servo-constraint treatments a formulation can run with: backward
// Euler as shipped, BDF2 and BDF3 (the full formulation's with the minimal extension, their
// default, and backward Euler's with it too).
struct Variant {
  const char* name;
  DiscretisationKind kind;
  ServoConstraints servo;
  void apply(scenario::ControlScenario& s) const {
    s.controller.discretisation = Discretisation::of(kind);
    s.controller.servo_constraints =
        s.controller.formulation == Formulation::Full ? servo : ServoConstraints::Position;
  }
};
std::vector<Variant> variants(const std::string& formulation) {
  std::vector<Variant> v{
      {"backward_euler", DiscretisationKind::BackwardEuler, ServoConstraints::Position},
      {"bdf2", DiscretisationKind::Bdf2, ServoConstraints::MinimalExtension},
      {"bdf3", DiscretisationKind::Bdf3, ServoConstraints::MinimalExtension}};
  if (formulation == "full") {
    v.push_back({"backward_euler+minimal_extension", DiscretisationKind::BackwardEuler,
                 ServoConstraints::MinimalExtension});
    v.push_back({"backward_euler+full_extension", DiscretisationKind::BackwardEuler,
                 ServoConstraints::FullExtension});
    v.push_back({"bdf2+full_extension", DiscretisationKind::Bdf2, ServoConstraints::FullExtension});
    v.push_back({"backward_euler+projected", DiscretisationKind::BackwardEuler,
                 ServoConstraints::Projected});
    v.push_back({"bdf2+projected", DiscretisationKind::Bdf2, ServoConstraints::Projected});
  }
  return v;
}

// Dense random gains (entries in [-50, 50] N/m, N s/m): every block of (45) is then nonzero,
// the M^-1 K_D rows of (41)-(42) included (the shipped gains leave some exactly zero).
Gains random_gains(int n, unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd K_P = 50.0 * test::random_vector(rng, n * n, 1.0).reshaped(n, n);
  return fixed_gains(K_P, 50.0 * test::random_vector(rng, n * n, 1.0).reshaped(n, n));
}

// The crane with the partitioned formulation: the load coordinates are the outputs themselves.
Task crane_partitioned_task(const scenario::ControlScenario& s) {
  Task t = s.task;
  t.controlled = {s.model->coordinate_index("x_L"), s.model->coordinate_index("z_L")};
  t.C = Eigen::MatrixXd::Identity(2, 2);
  t.c0 = Eigen::VectorXd::Zero(2);
  return t;
}

// The task of a scenario for its formulation: the crane's and the chains' partitioned ones
// control their outputs' coordinates (the shipped files give the full formulation).
Task task_for(const char* file, const scenario::ControlScenario& s) {
  if (s.controller.formulation != Formulation::Partitioned) return s.task;
  if (std::string(file) == "overhead_crane.yaml") return crane_partitioned_task(s);
  if (std::string(file) == "mass_spring_chain.yaml" || std::string(file) == "damped_chain") {
    Task t = s.task;
    t.controlled = {s.model->coordinate_index("x3")};
    t.C = Eigen::MatrixXd::Identity(1, 1);
    t.c0 = Eigen::VectorXd::Zero(1);
    return t;
  }
  return s.task;
}

TEST(InverseDynamics, AnalyticJacobianMatchesFiniteDifferences) {
  // Every shipped control model with every formulation, dense random gains, and several
  // configurations: a few steps from a randomly perturbed measurement, then five random
  // unknowns around each (check_jacobian).
  struct Case {
    const char* file;
    const char* formulation;
  };
  for (const Case& k :
       {Case{"acroboter_planar.yaml", "partitioned"}, Case{"acroboter_planar.yaml", "full"},
        Case{"overhead_crane.yaml", "partitioned"}, Case{"overhead_crane.yaml", "full"},
        Case{"acroboter_spatial_section6.yaml", "full"}, Case{"tower_crane.yaml", "full"},
        Case{"mass_spring_chain.yaml", "partitioned"}, Case{"mass_spring_chain.yaml", "full"},
        Case{"damped_chain", "partitioned"}, Case{"damped_chain", "full"}})
    for (const Variant& v : variants(k.formulation)) {
      scenario::ControlScenario s = example_scenario(k.file);
      s.controller.formulation = parse_name<Formulation>(k.formulation, "formulation");
      v.apply(s);
      const Task task = task_for(k.file, s);
      for (unsigned seed : {1u, 2u, 3u}) {
        SCOPED_TRACE(std::string(k.file) + " " + k.formulation + " " + v.name + " seed " +
                     std::to_string(seed));
        const Gains g = random_gains(s.model->n(), seed);
        auto c = scenario::make_controller(s, task, g, 0.01);
        c->initialise(0.5 * seed);
        std::mt19937 rng(seed);
        const Eigen::VectorXd dq = test::random_vector(rng, s.model->n(), 0.01);
        for (int step = 0; step < 3; ++step) {
          const Eigen::VectorXd q = c->q_desired() + dq, v = c->v_desired();
          c->step(q, v);  // the status does not matter: only the residual's derivative does
        }
        check_jacobian(*c, seed);
      }
    }
}

TEST(InverseDynamics, FeedforwardClimberConvergesToTheDoublePendulumClosedForm) {
  // The feedforward target (docs/assumptions.md): below 2.5e-3 m at dt = 0.01 s, first order in
  // dt.
  const auto s = example_scenario("acroboter_planar.yaml");
  const double dts[] = {0.04, 0.02, 0.01, 0.005};
  double err[4];
  for (int i = 0; i < 4; ++i) {
    const auto r = feedforward(s, "partitioned", dts[i]);
    ASSERT_TRUE(r.ok) << "dt " << dts[i];
    err[i] = r.climber_error;
  }
  std::cout << "[ figures  ] max |x1^d - x1 double closed form|: ";
  for (int i = 0; i < 4; ++i) std::cout << "dt " << dts[i] << ": " << err[i] << "  ";
  std::cout << "\n[ figures  ] ratios " << err[0] / err[1] << " " << err[1] / err[2] << " "
            << err[2] / err[3] << "\n";
  EXPECT_LT(err[2], 2.5e-3);
  for (int i = 0; i < 3; ++i) {
    // first order: halving dt halves the error (ratio 2; accept 1.7 .. 2.3)
    EXPECT_GT(err[i] / err[i + 1], 1.7);
    EXPECT_LT(err[i] / err[i + 1], 2.3);
  }
}

TEST(InverseDynamics, WorksFromDt0002To005) {
  // docs/assumptions.md: the solver works from dt = 2 ms to 50 ms (the Newton matrix's condition
  // grows like dt^-6 at the small end). Working means converging to the closed form at first
  // order over the whole range: the error is C dt with C from the 10 ms run; at 2 ms and 50 ms
  // it must lie within 0.7 .. 1.3 C dt (the higher-order terms: halving dt changes the ratio
  // err/dt by 2 .. 9 % between 40 and 5 ms, FeedforwardClimberConvergesToTheDoublePendulum...).
  const auto s = example_scenario("acroboter_planar.yaml");
  const auto ref = feedforward(s, "partitioned", 0.01);
  ASSERT_TRUE(ref.ok);
  const double C = ref.climber_error / 0.01;
  for (double dt : {0.002, 0.05}) {
    const auto r = feedforward(s, "partitioned", dt);
    ASSERT_TRUE(r.ok) << "dt " << dt;
    std::cout << "[ figures  ] climber error at dt " << dt << ": " << r.climber_error
              << " m = " << r.climber_error / (C * dt) << " C dt\n";
    EXPECT_GT(r.climber_error, 0.7 * C * dt) << "dt " << dt;
    EXPECT_LT(r.climber_error, 1.3 * C * dt) << "dt " << dt;
  }
}

TEST(InverseDynamics, PartitionedAndFullFormulationsAgreeToFirstOrder) {
  // Against the full formulation at position level, which differences the swinging unit's
  // coordinates, the shipped partition (the unit fixed by the task) differs at first order;
  // against the minimal extension, which prescribes the unit's z2, z3, z4 and one of x3, x4
  // from p, p', p'' too and differences only the other's velocity, to far less.
  const auto s = example_scenario("acroboter_planar.yaml");
  double du[2], dq[2], du_me[2], dq_me[2];
  const double dts[] = {0.01, 0.005};
  for (int i = 0; i < 2; ++i) {
    const auto a = feedforward(s, "partitioned", dts[i]);
    const auto b = feedforward(s, "full", dts[i]);
    const auto c = feedforward(s, "full", dts[i], ServoConstraints::MinimalExtension);
    ASSERT_TRUE(a.ok && b.ok && c.ok);
    // Inputs compared from t = 0.12 s on: the position-level start differs by O(dt) in the
    // controller memory, which the second differences turn into a start-up wiggle of a few
    // steps before it dies out.
    const Eigen::Index r0 = 3, rows = a.u.rows() - r0;
    du[i] = (a.u.bottomRows(rows) - b.u.bottomRows(rows)).cwiseAbs().maxCoeff();
    dq[i] = (a.qd - b.qd).cwiseAbs().maxCoeff();
    du_me[i] = (a.u - c.u).cwiseAbs().maxCoeff();
    dq_me[i] = (a.qd - c.qd).cwiseAbs().maxCoeff();
  }
  std::cout << "[ figures  ] partitioned vs full: max |du| " << du[0] << " N, " << du[1]
            << " N; max |dq| " << dq[0] << " m, " << dq[1] << " m (dt 0.01, 0.005); vs the "
            << "minimal extension: " << du_me[0] << " N, " << du_me[1] << " N; " << dq_me[0]
            << " m, " << dq_me[1] << " m\n";
  EXPECT_GT(dq[0] / dq[1], 1.6);  // O(dt)
  EXPECT_GT(du[0] / du[1], 1.6);
  // a hundredth of the first-order difference at 10 ms (measured: 5e-10 m, 1.6e-5 N)
  EXPECT_LT(dq_me[0], 1e-2 * dq[0]);
  EXPECT_LT(du_me[0], 1e-2 * du[0]);
}

TEST(InverseDynamics, ConsistentInitialisationAvoidsTheStartUpSpike) {
  // A naive start, the controller's memory at H0 at rest while the task starts at
  // x^d(0) = -0.239 m, against the consistent quasi-static start.
  const auto s = example_scenario("acroboter_planar.yaml");
  const Gains g = zero_gains(*s.model);
  PartitionedInverseDynamics c(*s.model, s.task, g, 0.01, s.controller.newton);
  c.initialise(0.0);
  const ControllerState start = c.state();
  double fl_good = 0.0, fl_naive = 0.0;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd qd = c.q_desired(), vd = c.v_desired();
    ASSERT_EQ(c.step(qd, vd), Status::Ok);
    fl_good = std::max(fl_good, std::abs(c.u()[0]));
  }
  const Eigen::VectorXd mem_naive = Eigen::VectorXd::Zero(4);  // [x1, x2] at H0, at rest
  ControllerState naive = start;  // the same start, its memory replaced (zero gains: the
  naive.memory = mem_naive;       // measurement plays no part)
  naive.z.head(4) = mem_naive;
  c.restore(naive);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd qd = c.q_desired(), vd = c.v_desired();
    const Status st = c.step(qd, vd);  // a slack cable is reported, the forces still shown
    fl_naive = std::max(fl_naive, std::abs(c.u()[0]));
    if (st != Status::Ok && st != Status::SlackCable) break;
  }
  std::cout << "[ figures  ] max |F_L| over the first 0.2 s: consistent start " << fl_good
            << " N, naive start " << fl_naive << " N\n";
  EXPECT_LT(fl_good, 10.0);
  EXPECT_GT(fl_naive, 100.0);
}

TEST(InverseDynamics, ConsistentStartInTheMiddleOfAMotion) {
  // Started at t0 while the outputs accelerate, the start must use p''(t0) and must leave the
  // scheme's own memory: its inputs then agree with those of a run started at 0 and carried to
  // t0. A start that ignored p'' would be off by the inertia forces (m p'', newtons here) at
  // any h; the quasi-static start alone, consistent with the motion but not with the scheme,
  // was off by O(h) (0.11 N with backward Euler, 0.029 N with BDF2 at 10 ms on the planar
  // ACROBOTER). The settled start (settling steps before t0) must be off by less than 1e-2 N:
  // a tenth of the scheme's own error at 10 ms (0.09 N on F_L), so that what remains is the
  // round-off of the carried run (3e-3 N for the partitioned BDF2 at 5 ms, whatever the number
  // of settling steps), not the start.
  struct Case {
    const char* file;
    const char* formulation;
    double t0;
  };
  for (const Case& k :
       {Case{"acroboter_planar.yaml", "partitioned", 5.8},
        Case{"acroboter_planar.yaml", "full", 5.8}, Case{"overhead_crane.yaml", "partitioned", 1.5},
        Case{"overhead_crane.yaml", "full", 1.5}})
    for (DiscretisationKind kind : {DiscretisationKind::BackwardEuler, DiscretisationKind::Bdf2}) {
      scenario::ControlScenario s = example_scenario(k.file);
      s.controller.formulation = parse_name<Formulation>(k.formulation, "formulation");
      s.controller.discretisation = Discretisation::of(kind);
      if (s.controller.formulation == Formulation::Full)
        s.controller.servo_constraints =
            default_servo_constraints(s.controller.newton.linear_solver);
      const Task task = std::string(k.file) == "overhead_crane.yaml" &&
                                s.controller.formulation == Formulation::Partitioned
                            ? crane_partitioned_task(s)
                            : s.task;
      const Gains g = zero_gains(*s.model);
      double diff[2];
      const double hs[] = {0.01, 0.005};
      for (int i = 0; i < 2; ++i) {
        auto run = scenario::make_controller(s, task, g, hs[i]);
        run->initialise(0.0);
        for (long j = 0; j < std::lround(k.t0 / hs[i]); ++j) {
          const Eigen::VectorXd q = run->q_desired(), v = run->v_desired();
          ASSERT_EQ(run->step(q, v), Status::Ok);
        }
        ASSERT_NEAR(run->t(), k.t0, 1e-9);
        auto start = scenario::make_controller(s, task, g, hs[i]);
        start->initialise(k.t0);
        diff[i] = (run->u() - start->u()).cwiseAbs().maxCoeff();
      }
      std::cout << "[ figures  ] " << k.file << " " << k.formulation << " "
                << s.controller.discretisation.name() << ": start at t0 = " << k.t0
                << " s vs a run carried there: max |du| " << diff[0] << " N (h 0.01), " << diff[1]
                << " N (h 0.005)\n";
      for (int i = 0; i < 2; ++i)
        EXPECT_LT(diff[i], 1e-2) << k.file << " " << k.formulation << " "
                                 << s.controller.discretisation.name() << " h " << hs[i];
    }
}

TEST(Stability, DefaultGainsStablePaperGainsUnstableInTheTilt) {
  auto rho = [](const char* file, StabilityResult& r) {
    const auto s = example_scenario(file);
    const Task rest = scenario::resting_task(s);
    auto c = scenario::make_controller(s, rest, s.gains, s.dt);
    Simulator plant(*s.plant_model, s.plant);
    r = analyse_stability(*c, plant, s.dt, 0.0);
    return r.spectral_radius;
  };
  StabilityResult a, b;
  const double r_default = rho("acroboter_planar.yaml", a);
  const double r_paper = rho("acroboter_planar_paper_gains.yaml", b);
  std::cout << "[ figures  ] spectral radius: default gains " << r_default << ", paper gains "
            << r_paper << " (dominant: " << describe_mode(b.dominant_mode) << ")\n";
  EXPECT_LT(r_default, 1.0);
  EXPECT_GT(r_paper, 1.05);
  // the paper gains' dominant mode is the swinging unit's tilt: z3 and z4 in antiphase
  ASSERT_GE(b.dominant_mode.size(), 2u);
  const auto& m0 = b.dominant_mode[0];
  const auto& m1 = b.dominant_mode[1];
  EXPECT_TRUE((m0.coordinate == "z3" && m1.coordinate == "z4") ||
              (m0.coordinate == "z4" && m1.coordinate == "z3"));
  EXPECT_NEAR(m1.magnitude, 1.0, 1e-3);
  EXPECT_NEAR(std::abs(m1.phase_deg), 180.0, 1.0);
}

TEST(InverseDynamics, CraneFullFormulationFollowsTheSinglePendulumClosedForm) {
  // The crane's load hangs from the trolley on one rope: the trolley position and the rope
  // tension of the full formulation against (13) and (17). Its minimal extension (the default)
  // takes the load's acceleration p'' itself, and (13) and (17) are algebraic in p and p'', so
  // every step meets them but for Newton's error left, at both periods: checked within the step
  // tolerance (1e-6 relative: of max(1, |x|) for the trolley, of the largest tension for the
  // rope); measured 1e-13 m and 1e-12 N. (They were once checked to converge at first order in
  // dt, before the extension: since, their ratio is the ratio of two round-off errors.)
  const auto s = example_scenario("overhead_crane.yaml");
  ASSERT_EQ(s.controller.formulation, Formulation::Full);
  double ex[2], ef[2], x_max = 0.0, F_max = 0.0;
  const double dts[] = {0.01, 0.005};
  for (int i = 0; i < 2; ++i) {
    auto c = scenario::make_controller(s, s.task, s.gains, dts[i]);
    c->initialise(0.0);
    ex[i] = ef[i] = 0.0;
    const long steps = std::lround(6.0 / dts[i]);
    for (long k = 0; k < steps; ++k) {
      const Eigen::VectorXd qd = c->q_desired(), vd = c->v_desired();
      ASSERT_EQ(c->step(qd, vd), Status::Ok) << "t " << c->t();
      const double t = c->t();
      const PendulumPath p{s.task.outputs[0]->expand(t), Taylor::constant(0.0),
                           s.task.outputs[1]->expand(t), Taylor::constant(1.0)};
      SinglePendulumSolution a;
      ASSERT_EQ(solve_single_pendulum(p, 2.0, 9.81, a), Status::Ok);
      ex[i] = std::max(ex[i], std::abs(c->q_desired()[0] - a.x_cu.c[0]));
      ef[i] = std::max(ef[i], std::abs(c->lambda()[0] - a.F_c.c[0]));
      x_max = std::max(x_max, std::abs(a.x_cu.c[0]));
      F_max = std::max(F_max, std::abs(a.F_c.c[0]));
    }
  }
  std::cout << "[ figures  ] crane (full formulation): trolley vs (13) " << ex[0] << " m, " << ex[1]
            << " m; rope tension vs (17) " << ef[0] << " N, " << ef[1] << " N (dt 0.01, 0.005)\n";
  const double tol = s.controller.newton.step_tolerance;
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(ex[i], tol * std::max(1.0, x_max)) << "dt " << dts[i];
    EXPECT_LT(ef[i], tol * F_max) << "dt " << dts[i];
  }
}

TEST(ClosedLoop, MeasurementNoiseAndOneSampleDelayForRobustnessStudies) {
  // The default scenario with 0.1 mm / 1 mm/s Gaussian measurement noise and a one-sample
  // delay still tracks (last-second errors below 1 mm), and a seed makes it reproducible.
  auto run = [](unsigned seed, int delay, double& err) {
    auto s = example_scenario("acroboter_planar.yaml");
    s.loop.position_noise = 1e-4;
    s.loop.velocity_noise = 1e-3;
    s.loop.seed = seed;
    s.loop.delay_samples = delay;
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    c->initialise(0.0);
    Simulator plant(*s.plant_model, s.plant);
    plant.reset(c->q_desired() + s.initial_offset, c->v_desired(), 0.0, true);
    err = 0.0;
    double last_x = 0.0;
    const auto out =
        run_closed_loop(*c, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& x) {
          if (x.t >= 11.0 - 1e-9) err = std::max(err, (x.h - x.p).cwiseAbs().maxCoeff());
          last_x = x.q[0];
        });
    EXPECT_EQ(out.status, Status::Ok) << out.reason;
    return last_x;
  };
  double e1, e2, e3;
  const double a = run(3, 1, e1), b = run(3, 1, e2), c = run(4, 0, e3);
  EXPECT_EQ(a, b);  // same seed, same run
  EXPECT_NE(a, c);
  EXPECT_LT(e1, 1e-3);
  EXPECT_LT(e3, 1e-3);
  std::cout << "[ figures  ] noise 0.1 mm, 1 mm/s: last-second max output error " << e3
            << " m; with one-sample delay " << e1 << " m\n";
}

TEST(InverseDynamics, ReusedNewtonMatrixGivesTheFullNewtonInputsWithFewerFactorisations) {
  // The default closed-loop run, once with full Newton (a new Newton matrix every iteration)
  // and once with the Newton matrix kept across iterations and steps. Both stop on the same
  // tests (scaled residual 1e-10 and an error left in z of 1e-6 relative: after full Newton's
  // last update d the error is O(d^2); after simplified updates their estimate theta/(1-theta)
  // d), so each step's solution differs by at most about 1e-6 * max(1, |z|) < 6e-5 N for
  // |u| < 60 N; the stable loop (spectral radius 0.995) carries such differences along without
  // growth beyond that order. A broken reuse (a stale matrix accepted without convergence,
  // a wrong scale) shows as differences of mN and more.
  struct Run {
    std::vector<Eigen::VectorXd> u;
    long jacobians = 0, iterations = 0, steps = 0;
  };
  auto run = [](bool reuse) {
    auto s = example_scenario("acroboter_planar.yaml");
    s.controller.newton.reuse_jacobian = reuse;
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    c->initialise(0.0);
    Simulator plant(*s.plant_model, s.plant);
    plant.reset(c->q_desired() + s.initial_offset, c->v_desired(), 0.0, true);
    Run r;
    const auto out =
        run_closed_loop(*c, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& x) {
          r.u.push_back(x.u);
          if (x.t > 0.0) {
            r.jacobians += c->report().jacobians;
            r.iterations += c->report().iterations;
            ++r.steps;
          }
        });
    EXPECT_EQ(out.status, Status::Ok) << out.reason;
    return r;
  };
  const Run full = run(false), reuse = run(true);
  ASSERT_EQ(full.u.size(), reuse.u.size());
  double du = 0.0;
  for (size_t k = 0; k < full.u.size(); ++k)
    du = std::max(du, (full.u[k] - reuse.u[k]).cwiseAbs().maxCoeff());
  EXPECT_LT(du, 6e-5);
  // Full Newton factorises once per update; reuse at most once every few steps.
  EXPECT_EQ(full.jacobians, full.iterations);
  EXPECT_LT(reuse.jacobians * 4, reuse.steps);
  std::cout << "[ figures  ] reuse vs full Newton over 12 s: max |du| " << du << " N; Newton "
            << "matrices per step " << double(reuse.jacobians) / reuse.steps << " vs "
            << double(full.jacobians) / full.steps << ", iterations per step "
            << double(reuse.iterations) / reuse.steps << " vs "
            << double(full.iterations) / full.steps << "\n";
}

TEST(InverseDynamics, NewtonSettingsAreValidated) {
  // each rule of NewtonSettings::validate() on its own, with the field it names (the settings'
  // own), and that field as a controller's (its `newton`) and a scenario's
  struct Rule {
    std::function<void(NewtonSettings&)> set;
    const char* field;
  };
  const Rule rules[] = {
      {[](NewtonSettings& s) { s.max_iterations = 0; }, "max_iterations"},
      {[](NewtonSettings& s) { s.tolerance = 0.0; }, "tolerance"},
      {[](NewtonSettings& s) { s.tolerance = NAN; }, "tolerance"},
      {[](NewtonSettings& s) { s.step_tolerance = -1e-6; }, "step_tolerance"},
      {[](NewtonSettings& s) { s.svd_rcond = -1.0; }, "svd_rcond"},
      {[](NewtonSettings& s) { s.svd_truncation = NAN; }, "svd_truncation"},
      {[](NewtonSettings& s) {
         s.linear_solver = LinearSolver::Sparse;
         s.finite_difference_jacobian = true;
       },
       "linear_solver"},
      {[](NewtonSettings& s) { s.reuse_contraction = 1.0; }, "reuse_contraction"},
      {[](NewtonSettings& s) { s.reuse_contraction = 0.0; }, "reuse_contraction"},
  };
  EXPECT_NO_THROW(NewtonSettings{}.validate());
  const auto sc = example_scenario("acroboter_planar.yaml");
  for (const Rule& r : rules) {
    NewtonSettings s;
    r.set(s);
    try {
      s.validate();
      ADD_FAILURE() << r.field << ": accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), r.field) << e.what();
    }
    auto bad = sc;
    bad.controller.newton = s;
    if (s.linear_solver == LinearSolver::Sparse) bad.controller.formulation = Formulation::Full;
    try {
      scenario::make_controller(bad, bad.task, bad.gains, bad.dt);
      ADD_FAILURE() << r.field << ": accepted by the controller";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), std::string("controller.newton.") + r.field) << e.what();
    }
  }
  NewtonSettings ok;
  ok.reuse_contraction = 0.5;
  ok.svd_rcond = 0.0;
  EXPECT_NO_THROW(ok.validate());
}

// ---- sparse linear algebra and the fleet of the scaling study ------------------------------

scenario::ControlScenario fleet_scenario(int K, const std::string& formulation,
                                         const std::string& solver) {
  const std::string file = testing::TempDir() + "fleet_" + std::to_string(K) + "_" + formulation +
                           "_" + solver + ".yaml";
  std::ofstream(file) << underact::fleet::scenario_yaml(K, formulation, solver);
  return scenario::load_control_scenario(file);
}

// Inputs of the inverse-dynamics run (the controller fed its own desired state) over [0, T].
std::vector<Eigen::VectorXd> inverse_run(scenario::ControlScenario s, bool reuse, double T) {
  s.controller.newton.reuse_jacobian = reuse;
  auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
  c->initialise(0.0);
  std::vector<Eigen::VectorXd> u{c->u()};
  for (int k = 0; k < static_cast<int>(std::lround(T / s.dt)); ++k) {
    const Eigen::VectorXd q = c->q_desired(), v = c->v_desired();
    EXPECT_EQ(c->step(q, v), Status::Ok) << "step " << k;
    u.push_back(c->u());
  }
  return u;
}

TEST(SparseNewton, AssembledMatrixEqualsTheDenseNewtonMatrix) {
  // The sparse pattern is found by probing; an entry it missed would be absent here while the
  // dense matrix has it. Random unknowns around the initial solution; the two assemblies add
  // the same terms in another order, so they agree to round-off.
  auto sparse_crane = [](DiscretisationKind kind, ServoConstraints servo) {
    auto c = example_scenario("overhead_crane.yaml");
    c.controller.newton.linear_solver = LinearSolver::Sparse;
    c.controller.discretisation = Discretisation::of(kind);
    c.controller.servo_constraints = servo;
    return c;
  };
  for (const auto& s :
       {fleet_scenario(3, "full", "sparse"),
        sparse_crane(DiscretisationKind::BackwardEuler, ServoConstraints::Position),
        sparse_crane(DiscretisationKind::Bdf2, ServoConstraints::MinimalExtension)}) {
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    c->initialise(0.0);
    std::mt19937 rng(7);
    const int N = c->unknowns();
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd z = c->z() + test::random_vector(rng, N, 0.05);
      Eigen::MatrixXd Jd(N, N);
      c->jacobian(z, Jd);
      const Eigen::MatrixXd Js = c->sparse_jacobian_dense(z);
      EXPECT_LE((Jd - Js).cwiseAbs().maxCoeff(), 1e-13 * Jd.cwiseAbs().maxCoeff())
          << s.name << " trial " << trial;
    }
  }
}

TEST(SparseNewton, RejectedWhereItCannotWork) {
  auto s = example_scenario("acroboter_planar.yaml");  // partitioned
  s.controller.newton.linear_solver = LinearSolver::Sparse;
  EXPECT_THROW(scenario::make_controller(s, s.task, s.gains, s.dt), Error);
  s.controller.formulation = Formulation::Full;
  s.controller.newton.finite_difference_jacobian = true;
  EXPECT_THROW(scenario::make_controller(s, s.task, s.gains, s.dt), Error);
}

TEST(Fleet, UnitsAreIndependentAndSparseEqualsDense) {
  // Full Newton in all runs (no reuse). The cable tensions are well conditioned: after the
  // last update (<= 1e-6 relative) their error is O(1e-12) relative, plus LU round-off of about
  // cond * eps * |u| ~ 1e4 * 1e-16 * 60 N; 1e-9 N sits above both. The climber force F_L is the
  // ill-conditioned unknown (docs/control.md): it is resolved only to about the step tolerance,
  // 1e-6 N absolute for |F_L| < 1 N, and two runs that round differently can stop on either
  // side of it; 1e-5 N allows ten times that. Coupled units or a wrong sparse solve show as
  // differences of mN and more.
  const double T = 2.0;
  const auto one = inverse_run(fleet_scenario(1, "full", "dense"), false, T);
  const auto dense = inverse_run(fleet_scenario(2, "full", "dense"), false, T);
  const auto sparse = inverse_run(fleet_scenario(2, "full", "sparse"), false, T);
  ASSERT_EQ(one.size(), dense.size());
  ASSERT_EQ(dense.size(), sparse.size());
  double fl_units = 0.0, cable_units = 0.0, fl_sparse = 0.0, cable_sparse = 0.0;
  for (size_t k = 0; k < dense.size(); ++k)
    for (int r = 0; r < 8; ++r) {
      const bool fl = r % 4 == 0;  // u = [F_L, F1, F2, F3] per unit
      const double ds = std::abs(dense[k][r] - sparse[k][r]);
      (fl ? fl_sparse : cable_sparse) = std::max(fl ? fl_sparse : cable_sparse, ds);
      if (r < 4) {
        const double du = std::abs(one[k][r] - dense[k][r]);
        (fl ? fl_units : cable_units) = std::max(fl ? fl_units : cable_units, du);
      }
    }
  EXPECT_LT(cable_units, 1e-9);
  EXPECT_LT(fl_units, 1e-5);
  EXPECT_LT(cable_sparse, 1e-9);
  EXPECT_LT(fl_sparse, 1e-5);
  std::cout << "[ figures  ] fleet, unit 0 alone vs beside unit 1: max |du| cables " << cable_units
            << " N, F_L " << fl_units << " N; sparse vs dense LU: cables " << cable_sparse
            << " N, F_L " << fl_sparse << " N\n";
}

TEST(InverseDynamics, RoundOffFloorIsAcceptedNotIteratedForever) {
  // A step tolerance of 1e-12 is below what the climber force F_L can be resolved to in double
  // precision, so some steps reach residuals at round-off with full Newton updates that no
  // longer shrink: they are accepted at the round-off floor (flagged) instead of running into
  // the iteration bound, and the inputs stay those of the default tolerance to within the
  // default tolerance's own resolution of F_L (about 1e-6 N; 1e-5 N allowed).
  auto run = [](double step_tol, long& floor_steps) {
    auto s = example_scenario("acroboter_planar.yaml");
    s.controller.newton.step_tolerance = step_tol;
    s.loop.t_end = 0.5;
    auto c = scenario::make_controller(s, s.task, s.gains, s.dt);
    c->initialise(0.0);
    Simulator plant(*s.plant_model, s.plant);
    plant.reset(c->q_desired() + s.initial_offset, c->v_desired(), 0.0, true);
    std::vector<Eigen::VectorXd> u;
    floor_steps = 0;
    const auto out =
        run_closed_loop(*c, plant, s.task, s.dt, s.loop, [&](const ClosedLoopSample& x) {
          u.push_back(x.u);
          if (x.t > 0.0 && c->report().round_off_floor) ++floor_steps;
        });
    EXPECT_EQ(out.status, Status::Ok) << out.reason;
    return u;
  };
  long floor_default = 0, floor_tight = 0;
  const auto a = run(1e-6, floor_default), b = run(1e-12, floor_tight);
  EXPECT_EQ(floor_default, 0);
  EXPECT_GT(floor_tight, 0);
  ASSERT_EQ(a.size(), b.size());
  double du = 0.0;
  for (size_t k = 0; k < a.size(); ++k) du = std::max(du, (a[k] - b[k]).cwiseAbs().maxCoeff());
  EXPECT_LT(du, 1e-5);
  std::cout << "[ figures  ] step tolerance 1e-12: " << floor_tight << " of 50 steps accepted at "
            << "the round-off floor; max |du| against the default 1e-6: " << du << " N\n";
}

TEST(SampledLoop, AnalyticEqualsDifferences) {
  // The controller's linearisation from its Newton matrix and the residual's derivatives
  // against central differences of whole steps (Newton solved to round-off with full Newton):
  // equal to 1e-6 relative to the largest entry, on every shipped model, formulation and
  // discretisation with dense random gains. A wrong derivative block shows as an O(1)
  // difference. The step is 5e-9: the climber force depends on the memory with slopes up to
  // 7e6 N per m/s (BDF2; backward Euler's are (3/2)^k smaller) and strongly nonlinearly, and the
  // differences' truncation error, O(step^2), measured 2.2e4, 2.0e3 and 2.2e2 at steps 1e-6,
  // 3e-7 and 1e-7 against the tolerance 7: at 5e-9 it is ~0.5. Round-off adds
  // ~|u| 1e-16 / 5e-9 ~ 1e-6 N.
  for (const char* file :
       {"acroboter_planar.yaml", "overhead_crane.yaml", "tower_crane.yaml", "damped_chain"})
    for (const char* f : {"partitioned", "full"})
      for (const Variant& v : variants(f)) {
        if (std::string(file) == "tower_crane.yaml" && std::string(f) == "partitioned") continue;
        // The chain at position level (the full formulation's backward Euler default): F is the
        // fourth difference of x3 there, its sensitivity to the memory 1e8 N/m (Cm's largest
        // entry), and whole steps solved at that conditioning carry round-off that central
        // differences of step 5e-9 turn into errors of 6e-5 of it, above the 1e-6 asked (the
        // analytic blocks are checked by AnalyticJacobianMatchesFiniteDifferences there)
        if (std::string(file) == "damped_chain" && std::string(f) == "full" &&
            v.servo == ServoConstraints::Position)
          continue;
        SCOPED_TRACE(std::string(file) + " " + f + " " + v.name);
        scenario::ControlScenario s = example_scenario(file);
        s.controller.formulation = parse_name<Formulation>(f, "formulation");
        v.apply(s);
        Task rest = task_for(file, s);
        for (int k = 0; k < s.model->output_count(); ++k)
          rest.outputs[k] = constant(s.stability_outputs[k]);
        // fixed random gains, and scheduled ones (random A, B: u = w + A e + B e')
        Gains scheduled = zero_gains(*s.model);
        {
          std::mt19937 rng(5);
          const int l = s.model->l(), n = s.model->n();
          scheduled.A = 50.0 * test::random_vector(rng, l * n, 1.0).reshaped(l, n);
          scheduled.B = 50.0 * test::random_vector(rng, l * n, 1.0).reshaped(l, n);
        }
        // and both with integral action (random K_I: u += K_I zeta, zeta advanced by the step)
        Gains fixed_integral = random_gains(s.model->n(), 4), scheduled_integral = scheduled;
        {
          std::mt19937 rng(6);
          const int l = s.model->l(), no = s.model->output_count();
          fixed_integral.K_I = 50.0 * test::random_vector(rng, l * no, 1.0).reshaped(l, no);
          scheduled_integral.K_I = fixed_integral.K_I;
        }
        for (const Gains& g :
             {random_gains(s.model->n(), 4), scheduled, fixed_integral, scheduled_integral}) {
          SCOPED_TRACE(std::string(g.scheduled() ? "scheduled gains" : "fixed gains") +
                       (g.integral() ? " with integral action" : ""));
          auto c = scenario::make_controller(s, rest, g, s.dt);
          Simulator plant(*s.plant_model, s.plant);
          const SampledLoop L =
              linearise_sampled_loop(*c, plant, s.dt, 0.0, 5e-9, LinearisationMethod::Differences);
          SampledLoop A = L;
          relinearise_controller(A, *c, 0.0, LinearisationMethod::Analytic);
          const Eigen::MatrixXd &Cq = A.Cq, &Cv = A.Cv, &Cm = A.Cm;
          const double scale = std::max(
              {L.Cq.cwiseAbs().maxCoeff(), L.Cv.cwiseAbs().maxCoeff(), L.Cm.cwiseAbs().maxCoeff()});
          EXPECT_LT((Cq - L.Cq).cwiseAbs().maxCoeff(), 1e-6 * scale);
          EXPECT_LT((Cv - L.Cv).cwiseAbs().maxCoeff(), 1e-6 * scale);
          EXPECT_LT((Cm - L.Cm).cwiseAbs().maxCoeff(), 1e-6 * scale);
        }
      }
}

TEST(InverseDynamics, SolversOwnTheirTaskAndGains) {
  // `PartitionedInverseDynamics(model, task, gains_from_ktilde(...), dt)` once kept a
  // reference to the temporary gains (a segfault under ASan, garbage otherwise). The solvers
  // copy the task and the gains: built from temporaries, and with the caller's objects changed
  // or destroyed afterwards, they run exactly as a solver whose arguments stayed put.
  const auto s = example_scenario("acroboter_planar.yaml");
  const Model& model = *s.model;
  Eigen::VectorXd P(4), D(4);
  P << 0.25, 10, 10, 10;
  D << 0.2, 1, 0.3, 0.3;
  const Eigen::MatrixXd Kt = Eigen::MatrixXd::Identity(model.l(), model.n());
  const Gains kept = gains_from_ktilde(model, model.initial_positions(), P, D, Kt);
  PartitionedInverseDynamics reference(model, s.task, kept, 0.01);
  PartitionedInverseDynamics from_temporaries(
      model, Task(s.task), gains_from_ktilde(model, model.initial_positions(), P, D, Kt), 0.01);
  Task task = s.task;
  Gains gains = kept;
  FullInverseDynamics full_reference(model, s.task, kept, 0.01);
  FullInverseDynamics full(model, task, gains, 0.01);
  task.outputs[0] = constant(1.0);  // the caller's objects change after construction
  gains.K_P.setConstant(NAN);
  for (InverseDynamicsSolver* c : std::initializer_list<InverseDynamicsSolver*>{
           &reference, &from_temporaries, &full_reference, &full})
    c->initialise(0.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = reference.q_desired() + Eigen::VectorXd::Constant(model.n(), 1e-3);
    const Eigen::VectorXd v = reference.v_desired();
    ASSERT_EQ(reference.step(q, v), Status::Ok);
    ASSERT_EQ(from_temporaries.step(q, v), Status::Ok);
    ASSERT_EQ(full_reference.step(q, v), Status::Ok);
    ASSERT_EQ(full.step(q, v), Status::Ok);
    EXPECT_EQ(reference.u(), from_temporaries.u()) << "step " << k;
    EXPECT_EQ(full_reference.u(), full.u()) << "step " << k;
  }
}
