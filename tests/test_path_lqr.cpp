// The LQR along the path (design/path_lqr.hpp): the backward Riccati recursion against the
// batch least-squares optimum of the same finite-horizon problem, its independence of the
// tangent bases the instants are linearised in, a constant plant giving the stationary LQR at
// every instant; the gains' interpolation; and the robots whose motion turns the plant under
// gains of one rest: the tower crane's 90 degree slew and the quadrotor carrying its load, with
// `gains: lqr` and nothing else.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <random>

#include "helpers.hpp"
#include "rows.hpp"
#include "underact/control/path_stability.hpp"
#include "underact/design/path_lqr.hpp"
#include "underact/io/text_file.hpp"
#include "underact/scenario/control_scenario.hpp"

using namespace underact;

namespace {

constexpr double kRho = 0.99;

// A time-varying plant of d tangent coordinates (n = d, no constraints), l inputs, at
// instants[i] steps; in the tangent basis N_i = R_i of each instant (the identity, or random
// rotations: the same plant in other coordinates).
struct SyntheticPath {
  PlantAlongPath along;
  Eigen::MatrixXd A_h;
  LqrWeights w;
};

Eigen::MatrixXd random_rotation(std::mt19937& rng, int d) {
  const Eigen::MatrixXd X = test::random_vector(rng, d * d, 1.0).reshaped(d, d);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(X).householderQ();
}

SyntheticPath synthetic_path(unsigned seed, const std::vector<long>& steps, bool rotated) {
  const int d = 2, l = 1;
  std::mt19937 rng(seed), turn(seed + 100);
  SyntheticPath p;
  p.along.steps = steps;
  p.along.t0 = 0.5;
  p.A_h = Eigen::MatrixXd::Identity(d, d);
  p.w.outputs = Eigen::VectorXd::Constant(d, 1e2);
  p.w.inputs = Eigen::VectorXd::Constant(l, 1.0);
  for (size_t i = 0; i < steps.size(); ++i) {
    SampledLoop L;
    L.dt = 0.01;
    L.n = L.d = d;
    L.l = l;
    L.q_ref = Eigen::VectorXd::Zero(d);
    L.u_ref = Eigen::VectorXd::Zero(l);
    // an oscillator whose stiffness and input direction change along the path, in the
    // identity basis: x+ = Px x + Pu du
    const double k = 20.0 + 15.0 * std::sin(0.7 * static_cast<double>(i)), h = L.dt;
    Eigen::MatrixXd Px = Eigen::MatrixXd::Identity(2 * d, 2 * d);
    Px.topRightCorner(d, d) = h * Eigen::MatrixXd::Identity(d, d);
    Px.bottomLeftCorner(d, d) = -h * k * Eigen::MatrixXd::Identity(d, d);
    Px(2, 1) += 0.3 * h * k;
    Eigen::MatrixXd Pu(2 * d, l);
    Pu << 0.0, 0.0, h * std::cos(0.3 * static_cast<double>(i)),
        h * std::sin(0.3 * static_cast<double>(i));
    Px += 0.01 * test::random_vector(rng, 4 * d * d, 1.0).reshaped(2 * d, 2 * d);
    const Eigen::MatrixXd R =
        rotated ? random_rotation(turn, d) : Eigen::MatrixXd::Identity(d, d).eval();
    Eigen::MatrixXd Rb = Eigen::MatrixXd::Zero(2 * d, 2 * d);
    Rb.topLeftCorner(d, d) = R;
    Rb.bottomRightCorner(d, d) = R;
    L.N = R;  // x' = R^T x
    L.Px = Rb.transpose() * Px * Rb;
    L.Pu = Rb.transpose() * Pu;
    p.along.samples.push_back(L);
  }
  return p;
}

// The optimum of the finite-horizon problem from instant `from` by batch least squares, in the
// identity basis: min sum_k x_k^T Q x_k + du_k^T R du_k + x_K^T P_K x_K over the stacked
// inputs, x_{k+1} = (A_i x_k + B_i du_k) / rho with the instant i whose interval holds k; its
// first input's feedback -F (du_0 = -F x_0), column by column.
Eigen::MatrixXd batch_first_gain(const SyntheticPath& p, size_t from) {
  const auto& S = p.along.samples;
  const long k0 = p.along.steps[from], K = p.along.steps.back();
  const int nx = static_cast<int>(S[0].Px.rows()), l = S[0].l;
  const long H = K - k0;
  auto instant_of = [&](long k) {
    size_t i = 0;
    while (i + 1 < p.along.steps.size() && p.along.steps[i + 1] <= k) ++i;
    return i;
  };
  std::vector<LqrProblem> pr;
  for (const SampledLoop& L : S) pr.push_back(lqr_problem(L, p.A_h, p.w));
  const LqrProblem& end = pr.back();
  Eigen::MatrixXd PK;
  EXPECT_TRUE(solve_dare(end.A / kRho, end.B / kRho, end.Q, end.R, PK));
  // x_k = Phi_k x0 + G_k U
  const Eigen::Index nu = static_cast<Eigen::Index>(H) * l;
  Eigen::MatrixXd Hess = Eigen::MatrixXd::Zero(nu, nu), lin = Eigen::MatrixXd::Zero(nu, nx);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(nx, nx), G = Eigen::MatrixXd::Zero(nx, nu);
  for (long k = k0; k <= K; ++k) {
    const size_t i = instant_of(std::min(k, K - 1));
    const Eigen::MatrixXd& Q = k == K ? PK : pr[i].Q;
    Hess += G.transpose() * Q * G;
    lin += G.transpose() * Q * Phi;
    if (k == K) break;
    const Eigen::Index col = static_cast<Eigen::Index>(k - k0) * l;
    Hess.block(col, col, l, l) += pr[i].R;
    const Eigen::MatrixXd A = pr[i].A / kRho, B = pr[i].B / kRho;
    G = (A * G).eval();
    G.middleCols(col, l) += B;
    Phi = (A * Phi).eval();
  }
  // U = -Hess^-1 lin x0: the first l rows are -F
  return Hess.ldlt().solve(lin).topRows(l);
}

Eigen::MatrixXd path_gain(const GainPath& g, int i, int n) {
  Eigen::MatrixXd F(g.A.rows(), 2 * n);
  F << g.A.middleCols(i * n, n), g.B.middleCols(i * n, n);
  return F;
}

}  // namespace

// The recursion is the optimum: at the first instant and at one in the middle, its feedback
// equals the first input of the batch least-squares solution of the same horizon, with the
// plant held over instants of one and of three steps. The batch solve's round-off (a Hessian
// of condition about 1e6 here, entries of order 1e2) is well below 1e-7 of the gain.
TEST(PathLqr, TheRecursionIsTheBatchOptimum) {
  for (const std::vector<long>& steps :
       {std::vector<long>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12},
        std::vector<long>{0, 3, 6, 9, 12, 14}}) {
    const SyntheticPath p = synthetic_path(3, steps, false);
    const GainPath g = path_lqr(p.along, p.A_h, p.w, kRho);
    ASSERT_EQ(g.samples(), static_cast<int>(steps.size()));
    for (size_t from : {size_t{0}, steps.size() / 2}) {
      const Eigen::MatrixXd F = batch_first_gain(p, from),
                            Fp = path_gain(g, static_cast<int>(from), 2);
      EXPECT_LT((F - Fp).norm(), 1e-7 * F.norm()) << "instant " << from << "\n" << F << "\n" << Fp;
    }
    // the last instant's is the stationary LQR of its plant
    const LqrProblem e = lqr_problem(p.along.samples.back(), p.A_h, p.w);
    const Eigen::MatrixXd F_end = lqr_feedback(e.A, e.B, e.Q, e.R, kRho);
    EXPECT_LT((F_end - path_gain(g, g.samples() - 1, 2)).norm(), 1e-12 * F_end.norm());
    for (int i = 0; i < g.samples(); ++i)
      EXPECT_DOUBLE_EQ(g.times[i], p.along.t0 + steps[static_cast<size_t>(i)] * 0.01);
  }
}

// The gains in the descriptor coordinates do not depend on the tangent bases: the same plant
// with every instant in a randomly rotated basis gives the same A_i, B_i (the cost to go carried
// between the instants' coordinates, T = N_(i+1)^T N_i). Without the carrying they differ at
// order one.
TEST(PathLqr, TheGainsDoNotDependOnTheTangentBases) {
  const std::vector<long> steps{0, 2, 4, 6, 8, 10, 12, 14, 16};
  const SyntheticPath plain = synthetic_path(5, steps, false);
  const SyntheticPath turned = synthetic_path(5, steps, true);
  const GainPath a = path_lqr(plain.along, plain.A_h, plain.w, kRho);
  const GainPath b = path_lqr(turned.along, turned.A_h, turned.w, kRho);
  EXPECT_LT((a.A - b.A).norm(), 1e-9 * a.A.norm());
  EXPECT_LT((a.B - b.B).norm(), 1e-9 * a.B.norm());
}

// A plant that does not change along the path has the stationary LQR at every instant (the
// recursion started at the Riccati equation's solution stays there, up to its round-off).
TEST(PathLqr, AConstantPlantHasTheStationaryGainEverywhere) {
  SyntheticPath p = synthetic_path(7, {0, 1, 2, 3, 4, 5, 6, 7, 8}, false);
  for (SampledLoop& L : p.along.samples) L = p.along.samples.front();
  const GainPath g = path_lqr(p.along, p.A_h, p.w, kRho);
  const LqrProblem e = lqr_problem(p.along.samples.front(), p.A_h, p.w);
  const Eigen::MatrixXd F = lqr_feedback(e.A, e.B, e.Q, e.R, kRho);
  for (int i = 0; i < g.samples(); ++i)
    EXPECT_LT((F - path_gain(g, i, 2)).norm(), 1e-9 * F.norm()) << i;
}

// Between instants the law interpolates linearly; before the first and after the last it
// holds the end's: the product the step takes equals the interpolated matrix's.
TEST(PathLqr, TheStepInterpolatesBetweenInstants) {
  const SyntheticPath p = synthetic_path(9, {0, 2, 4, 7}, false);
  const Gains g = gains_along(path_lqr(p.along, p.A_h, p.w, kRho), 2);
  ASSERT_TRUE(g.along_path());
  const Eigen::VectorXd x = (Eigen::VectorXd(2) << 0.3, -1.2).finished();
  Eigen::VectorXd out(1), tmp(1);
  Eigen::MatrixXd A, B, K_I;
  for (double t : {0.0, 0.5, 0.51, 0.515, 0.53, 0.545, 0.56, 0.57, 0.9}) {
    out.setZero();
    g.add_product(GainTerm::A, t, x, out, tmp);
    // the expected value from the instants' own blocks
    const Eigen::VectorXd& T = g.path.times;
    int j = 0;
    while (j + 1 < T.size() && T[j + 1] <= t) ++j;
    Eigen::VectorXd expect = g.path.A.middleCols(2 * j, 2) * x;
    if (j + 1 < T.size() && t > T[0]) {
      const double a = (t - T[j]) / (T[j + 1] - T[j]);
      expect = (1 - a) * expect + a * g.path.A.middleCols(2 * (j + 1), 2) * x;
    }
    EXPECT_NEAR(out[0], expect[0], 1e-12 * (1 + std::abs(expect[0]))) << t;
    g.structure_at(t, A, B, K_I);
    EXPECT_NEAR((A * x)[0], out[0], 1e-12 * (1 + std::abs(out[0]))) << t;
  }
}

namespace {
// the largest output error while the outputs move (t in [t0, t1]) and overall
double error_during(const test::Rows& rows, const Model& model, double t0, double t1) {
  double e = 0.0;
  for (size_t r = 0; r < rows.rows.size(); ++r) {
    const double t = rows.at(r, "t");
    if (t < t0 || t > t1) continue;
    for (const std::string& o : model.output_names())
      e = std::max(e, std::abs(rows.at(r, "h:" + o) - rows.at(r, "p:" + o)));
  }
  return e;
}
}  // namespace

// The tower crane slewing its load 90 degrees (examples/tower_crane.yaml: gains: lqr, no
// stability: section): designed along the path, the frozen loop stays inside the unit circle at
// every instant and the load stays within 1 mm of its path during the move (0.11 mm with
// backward Euler as shipped). Designed about the start rest
// and scheduled with H(q^d), the frozen loop leaves the circle once the jib has turned.
TEST(PathLqr, TheTowerCraneSlewHoldsItsPath) {
  const std::string text = io::read_text_file(test::example("tower_crane.yaml"));
  EXPECT_EQ(text.find("\nstability:"), std::string::npos);
  const scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("tower_crane.yaml"));
  ASSERT_TRUE(s.gains.along_path()) << s.gains_design;
  test::Rows rows;
  const RunSummary run = scenario::run_simulate(s, &rows).summary;
  ASSERT_EQ(run.status, Status::Ok) << run.reason;
  const double during = error_during(rows, *s.model, 1.0, 5.0);
  const PathStability along = scenario::stability_along_path(s, 1);
  ASSERT_EQ(along.status, Status::Ok) << along.reason;
  const double radius = along.worst()->spectral_radius;
  std::cout << "[ figures  ] tower crane, LQR along the path: load error during the move " << during
            << " m, largest frozen radius " << radius << " at t = " << along.worst()->t << " s ("
            << along.points.size() << " instants)\n";
  EXPECT_LT(during, 1e-3);
  EXPECT_LT(radius, 1.0);
  EXPECT_EQ(along.points.size(), 700u);
  // the same weights about the start rest, scheduled with H(q^d)
  scenario::ControlScenario rest = s;
  rest.design.along_path = false;
  rest.gain_schedule = GainSchedule::Desired;
  rest.gains = scenario::lqr_gains(rest);
  ASSERT_FALSE(rest.gains.along_path());
  const PathStability before = scenario::stability_along_path(rest, 5);
  ASSERT_EQ(before.status, Status::Ok) << before.reason;
  std::cout << "[ figures  ] tower crane, LQR of the start rest (scheduled): largest frozen radius "
            << before.worst()->spectral_radius << " at t = " << before.worst()->t << " s\n";
  EXPECT_GT(before.worst()->spectral_radius, 1.0);
}

// The quadrotor with a slung load in closed loop with `gains: lqr` and no design: section
// (examples/quadrotor_slung_load_lqr.yaml): each input weighed by its limit (Bryson), the gains
// along the path; the run ends ok with the load within 5 mm, and the first step asks no input
// beyond twice its feedforward peak. The gains of the hover lose Newton as the body tilts.
TEST(PathLqr, TheQuadrotorCarriesItsLoadWithoutADesignSection) {
  const char* file = "quadrotor_slung_load_lqr.yaml";
  EXPECT_EQ(io::read_text_file(test::example(file)).find("\ndesign:"), std::string::npos);
  const scenario::ControlScenario s = scenario::load_control_scenario(test::example(file));
  ASSERT_TRUE(s.gains.along_path()) << s.gains_design;
  const Model& m = *s.model;
  const LqrWeights w = s.design.lqr_weights(m.output_count(), m.l());
  // Bryson from the limits: thrust 15 N, M_x, M_y 0.5 N m, M_z 0.1 N m; outputs 1/(1 mm)^2
  EXPECT_DOUBLE_EQ(w.inputs[m.input_index("thrust")], 1.0 / 225.0);
  EXPECT_DOUBLE_EQ(w.inputs[m.input_index("M_x")], 4.0);
  EXPECT_DOUBLE_EQ(w.inputs[m.input_index("M_z")], 100.0);
  EXPECT_DOUBLE_EQ(w.outputs[0], 1e6);
  test::Rows ff_rows, rows;
  const RunSummary ff = scenario::run_inverse(s, &ff_rows).summary;
  ASSERT_EQ(ff.status, Status::Ok) << ff.reason;
  const RunSummary run = scenario::run_simulate(s, &rows).summary;
  ASSERT_EQ(run.status, Status::Ok) << run.reason;
  const double worst = run.output_error_abs_max.maxCoeff();
  std::cout << "[ figures  ] quadrotor, LQR along the path with Bryson's weights: largest output "
            << "error " << worst << " m\n";
  EXPECT_LT(worst, 5e-3);
  ASSERT_GT(rows.rows.size(), 2u);
  for (int i = 0; i < m.l(); ++i) {
    const std::string col = "u:" + m.input_names()[static_cast<size_t>(i)];
    for (size_t r : {size_t{0}, size_t{1}})
      EXPECT_LE(std::abs(rows.at(r, col)), 2.0 * ff.input_abs_max[i]) << col << " row " << r;
  }
  // the gains of the hover: Newton fails once the body tilts
  scenario::ControlScenario hover = s;
  hover.design.along_path = false;
  hover.gains = scenario::lqr_gains(hover);
  const RunSummary lost = scenario::run_simulate(hover).summary;
  std::cout << "[ figures  ] quadrotor, LQR of the hover: " << name_of(lost.status)
            << " at t = " << lost.t_end << " s\n";
  EXPECT_NE(lost.status, Status::Ok);
}

// Bryson's rule: a weight not given is 1/u_max^2 from the input's limit, else from the
// feedforward's peak over the task (the tower crane has no limits: the peaks of its
// feedforward run, computed apart), outputs 1/tol^2; a weight given per name keeps its value.
TEST(PathLqr, WeightsNotGivenFollowBrysonsRule) {
  scenario::ControlScenario s = scenario::load_control_scenario(test::example("tower_crane.yaml"));
  const Model& m = *s.model;
  const RunSummary ff = scenario::run_inverse(s).summary;
  ASSERT_EQ(ff.status, Status::Ok);
  const LqrWeights w = s.design.lqr_weights(m.output_count(), m.l());
  for (int i = 0; i < m.l(); ++i) {
    EXPECT_NEAR(w.inputs[i], 1.0 / (ff.input_abs_max[i] * ff.input_abs_max[i]), 1e-9 * w.inputs[i])
        << m.input_names()[static_cast<size_t>(i)];
    EXPECT_EQ(s.design.input_scale_source[static_cast<size_t>(i)], "feedforward peak");
  }
  s.design.output_tolerance = 2e-3;
  s.design.lqr_input_weights = Eigen::VectorXd::Constant(m.l(), std::nan(""));
  s.design.lqr_input_weights[1] = 7.0;
  const LqrWeights v = s.design.lqr_weights(m.output_count(), m.l());
  EXPECT_DOUBLE_EQ(v.inputs[1], 7.0);
  EXPECT_DOUBLE_EQ(v.inputs[0], w.inputs[0]);
  EXPECT_DOUBLE_EQ(v.outputs[2], 1.0 / 4e-6);
  EXPECT_NE(scenario::weights_text(s).find("(given)"), std::string::npos);
  EXPECT_NE(scenario::weights_text(s).find("(feedforward peak)"), std::string::npos);
}

// Gains along a path built in code are checked when a controller takes them: a missing column
// or instants out of order are refused, naming the field.
TEST(PathLqr, AMalformedGainPathIsRefused) {
  const scenario::ControlScenario s =
      scenario::load_control_scenario(test::example("tower_crane.yaml"));
  ASSERT_TRUE(s.gains.along_path());
  auto field = [&](const std::function<void(Gains&)>& edit) {
    Gains g = s.gains;
    edit(g);
    try {
      scenario::make_controller(s, s.task, g, s.dt);
    } catch (const Error& e) {
      return e.field();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(field([](Gains&) {}), "accepted");
  EXPECT_EQ(field([](Gains& g) { g.path.A = g.path.A.leftCols(g.path.A.cols() - 1).eval(); }),
            "controller.gains.path");
  EXPECT_EQ(field([](Gains& g) { g.path.times[3] = g.path.times[2]; }),
            "controller.gains.path.times");
}
