// Every element's analytic derivatives against central finite differences at seeded random
// configurations, and the rigid body's mass matrix against the textbook kinetic energy.
#include <gtest/gtest.h>

#include <cmath>

#include "derivative_random.hpp"
#include "helpers.hpp"
#include "underact/control/constraint_rates.hpp"
#include "underact/io/model_yaml.hpp"
#include "underact/model/builder.hpp"
#include "underact/model/derivative_check.hpp"

using namespace underact;
using test::check_random;
using test::kStep;
using test::vec;

namespace {

Model chain(int dim) {
  ModelBuilder b(dim, "chain");
  b.add_anchor("O", dim == 2 ? vec({0, 0}) : vec({0, 0, 0}));
  if (dim == 2) {
    b.add_point("A", {"xa", "za"}, 1.0).add_point("B", {"xb", "zb"}, 2.0);
    b.set_initial_position("xa", 0.6).set_initial_position("za", -0.8);
    b.set_initial_position("xb", 1.2).set_initial_position("zb", -1.6);
  } else {
    b.add_point("A", {"xa", "ya", "za"}, 1.0).add_point("B", {"xb", "yb", "zb"}, 2.0);
    b.set_initial_position("xa", 0.6).set_initial_position("ya", 0.3).set_initial_position("za",
                                                                                           -0.8);
    b.set_initial_position("xb", 1.2)
        .set_initial_position("yb", -0.4)
        .set_initial_position("zb", -1.6);
  }
  b.add_distance("OA", "O", "A", 1.0).add_distance("AB", "A", "B", 1.1);
  return b.build();
}

Model crane(int dim) {
  ModelBuilder b(dim, "crane");
  const SpatialVector o = dim == 2 ? vec({0, 0}) : vec({0, 0, 0});
  const SpatialVector d = dim == 2 ? vec({1, 0.2}) : vec({1, 0.5, 0.1});
  b.add_carriage("T", "s", 3.0, o, d);
  b.add_drum("theta", 0.02);
  if (dim == 2) {
    b.add_point("L", {"xl", "zl"}, 2.0).set_initial_position("zl", -1.0);
  } else {
    b.add_point("L", {"xl", "yl", "zl"}, 2.0).set_initial_position("zl", -1.0);
  }
  b.set_initial_position("theta", 18.0);
  b.add_rope("rope", "T", "L", "theta", 0.05, 0.1);
  b.add_force("F", "s").add_force("tau", "theta");
  b.add_cable("aux", "T", "L");
  return b.build();
}

Model body_with_cables() {
  ModelBuilder b(2, "body");
  b.add_anchor("O", vec({0, 0}));
  b.add_point("P2", {"x2", "z2"}, 0.5);
  b.add_point("P3", {"x3", "z3"}).add_point("P4", {"x4", "z4"});
  // cg_eta off the axis, so that the rotation R enters the mass matrix
  b.add_rigid_body_2d({.name = "SU",
                       .point_i = "P3",
                       .point_j = "P4",
                       .mass = 5.0,
                       .cg_xi = 0.2,
                       .cg_eta = 0.07,
                       .inertia = 0.12,
                       .length = 0.5,
                       .constraint = ""});
  b.add_body_point("tip", "SU", 0.6, -0.15);
  b.set_initial_position("z2", -1.0)
      .set_initial_position("x3", -0.25)
      .set_initial_position("z3", -1.5);
  b.set_initial_position("x4", 0.25).set_initial_position("z4", -1.5);
  b.add_cable("F1", "O", "P2").add_cable("F2", "P2", "P3").add_cable("F3", "P2", "tip");
  b.add_point_force("fan", "SU.cg", vec({1, 0.3}));
  return b.build();
}

// Prescribed motion: a driven carriage and a driven rope length, time-dependent.
Model driven(int dim) {
  ModelBuilder b(dim, "driven");
  const SpatialVector o = dim == 2 ? vec({0, 0}) : vec({0, 0, 0});
  const SpatialVector d = dim == 2 ? vec({1, 0}) : vec({1, 0.3, 0});
  b.add_carriage("T", "s", 3.0, o, d);
  if (dim == 2) {
    b.add_point("L", {"xl", "zl"}, 2.0).set_initial_position("zl", -1.0);
  } else {
    b.add_point("L", {"xl", "yl", "zl"}, 2.0).set_initial_position("zl", -1.0);
  }
  b.add_coordinate_drive("drive", "s", atan_step(0.3, 2.0, 0.2));
  b.add_length_drive("winch", "T", "L", sum({constant(1.0), atan_step(0.1, 1.5, 0.5)}));
  return b.build();
}

}  // namespace

TEST(ElementDerivatives, DrivingConstraints2D) {
  check_random(driven(2), 18);
}
TEST(ElementDerivatives, DrivingConstraints3D) {
  check_random(driven(3), 19);
}

TEST(ElementDerivatives, Distance2D) {
  check_random(chain(2), 11);
}
TEST(ElementDerivatives, Distance3D) {
  check_random(chain(3), 12);
}
TEST(ElementDerivatives, RopeCarriageDrumCable2D) {
  check_random(crane(2), 13);
}
TEST(ElementDerivatives, RopeCarriageDrumCable3D) {
  check_random(crane(3), 14);
}
TEST(ElementDerivatives, RigidBody2DBodyPointsCablesPointForce) {
  check_random(body_with_cables(), 15);
}
TEST(ElementDerivatives, EveryConstraintKindHasItsRateDerivativesInClosedForm) {
  // Distances, dot products (rigid bodies, joints), linear drives, ropes and length drives give
  // their rate derivatives in closed form (an element without them would be differenced: a
  // test element below). The values are checked against differences in check_random.
  const auto closed = [](const Model& m) {
    int n = 0;
    const Eigen::VectorXd q = m.initial_positions(), v = Eigen::VectorXd::Ones(m.n());
    for (const auto& c : m.constraints()) {
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(c->rows(), m.n()), B = A, C = A;
      EXPECT_TRUE(c->add_rate_derivatives(q, 0.1, v, v, A, B, C)) << c->name();
      ++n;
    }
    return n;
  };
  EXPECT_GT(closed(driven(3)), 1);  // a linear drive and a length drive
  EXPECT_GT(closed(crane(3)), 0);   // a rope
  EXPECT_GT(closed(chain(3)), 0);   // distances
  EXPECT_GT(closed(io::load_model_file(test::example("acroboter_spatial.yaml"))), 0);
}

TEST(ElementDerivatives, ShippedExampleModels) {
  check_random(io::load_model_file(test::example("acroboter_planar.yaml")), 16, 25, 0.1);
  check_random(io::load_model_file(test::example("overhead_crane.yaml")), 17, 25, 0.1);
  check_random(io::load_model_file(test::example("acroboter_spatial.yaml")), 20, 25, 0.05);
}

// A constraint with a deliberately wrong Jacobian: the checker must flag it (it can fail).
class WrongConstraint final : public ConstraintElement {
 public:
  const std::string& name() const override { return name_; }
  void phi(const VecIn& q, double, VecOut out) const override { out[0] = q[0] * q[0] - 1.0; }
  void add_jacobian(const VecIn& q, double, MatOut J) const override { J(0, 0) += q[0]; }
  void jacobian_times(const VecIn& q, double, const VecIn& v, VecOut out) const override {
    out[0] = q[0] * v[0];
  }
  void add_jacobian_transpose_times(const VecIn& q, double, const VecIn& l,
                                    VecOut f) const override {
    f[0] += q[0] * l[0];
  }
  void gamma(const VecIn&, const VecIn& v, double, VecOut out) const override {
    out[0] = 2.0 * v[0] * v[0];
  }
  void add_dPhiT_lambda_dq(const VecIn&, double, const VecIn& l, MatOut K) const override {
    K(0, 0) += 2.0 * l[0];
  }

 private:
  std::string name_ = "wrong";
};

TEST(ElementDerivatives, CheckerDetectsAWrongJacobian) {
  ModelBuilder b(2, "wrong");
  b.add_point("A", {"x", "z"}, 1.0);
  b.set_initial_position("x", 1.0);
  b.add_constraint(std::make_unique<WrongConstraint>());
  const Model m = b.build();
  Eigen::VectorXd q = m.initial_positions(), v = Eigen::VectorXd::Ones(2),
                  lam = Eigen::VectorXd::Ones(1);
  const auto e = check_derivatives(m, q, v, lam, Eigen::VectorXd(0), 0.0, kStep);
  EXPECT_GT(e.phi_q, 0.5);  // analytic q0 = 1 against the true 2 q0 = 2
}

// A correct constraint without closed-form rate derivatives (the default): its rows are
// differenced. phi = x^4 + z^2 - 1, Phi_q = (4 x^3, 2 z), gamma = 12 x^2 x'^2 + 2 z'^2.
class QuarticConstraint final : public ConstraintElement {
 public:
  const std::string& name() const override { return name_; }
  void phi(const VecIn& q, double, VecOut out) const override {
    out[0] = std::pow(q[0], 4) + q[1] * q[1] - 1.0;
  }
  void add_jacobian(const VecIn& q, double, MatOut J) const override {
    J(0, 0) += 4.0 * std::pow(q[0], 3);
    J(0, 1) += 2.0 * q[1];
  }
  void jacobian_times(const VecIn& q, double, const VecIn& v, VecOut out) const override {
    out[0] = 4.0 * std::pow(q[0], 3) * v[0] + 2.0 * q[1] * v[1];
  }
  void add_jacobian_transpose_times(const VecIn& q, double, const VecIn& l,
                                    VecOut f) const override {
    f[0] += 4.0 * std::pow(q[0], 3) * l[0];
    f[1] += 2.0 * q[1] * l[0];
  }
  void gamma(const VecIn& q, const VecIn& v, double, VecOut out) const override {
    out[0] = 12.0 * q[0] * q[0] * v[0] * v[0] + 2.0 * v[1] * v[1];
  }
  void add_dPhiT_lambda_dq(const VecIn& q, double, const VecIn& l, MatOut K) const override {
    K(0, 0) += 12.0 * q[0] * q[0] * l[0];
    K(1, 1) += 2.0 * l[0];
  }

 private:
  std::string name_ = "quartic";
};

TEST(ElementDerivatives, AnElementWithoutClosedFormRatesIsDifferenced) {
  ModelBuilder b(2, "quartic");
  b.add_point("A", {"x", "z"}, 1.0);
  b.set_initial_position("x", 0.8);
  b.add_constraint(std::make_unique<QuarticConstraint>());
  const Model m = b.build();
  const Eigen::VectorXd q = m.initial_positions(), v = Eigen::VectorXd::Ones(2);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 2), B = A, C = A;
  EXPECT_FALSE(m.constraints()[0]->add_rate_derivatives(q, 0.0, v, v, A, B, C));
  EXPECT_EQ(A.norm() + B.norm() + C.norm(), 0.0);  // and writes nothing
  // d(Phi_q v)/dq = (12 x^2 v_x, 2 v_z) and d(Phi_q a + gamma)/dq adds (24 x v_x^2, 0);
  // d gamma/dv = (24 x^2 v_x, 4 v_z): the library's step (1e-3) leaves O(1e-6) truncation in
  // the quartic's rows, which check_random's tolerance (1e-7) would not admit
  const double x = 0.8;
  Eigen::Vector2d a(0.3, -0.7);
  Eigen::VectorXd qq(2);
  qq << x, 0.4;
  Eigen::MatrixXd Vq(1, 2), Aq(1, 2), Gv(1, 2);
  ConstraintRateWorkspace w;
  w.resize(2, 1);
  constraint_rate_derivatives(m, 0.0, qq, v, a, Vq, Aq, Gv, w);
  EXPECT_NEAR(Vq(0, 0), 12.0 * x * x, 1e-5);
  EXPECT_NEAR(Vq(0, 1), 2.0, 1e-9);
  EXPECT_NEAR(Aq(0, 0), 12.0 * x * x * a[0] + 24.0 * x, 1e-5);
  EXPECT_NEAR(Aq(0, 1), 2.0 * a[1], 1e-9);
  EXPECT_NEAR(Gv(0, 0), 24.0 * x * x, 1e-9);  // gamma is quadratic in v: exact differences
  EXPECT_NEAR(Gv(0, 1), 4.0, 1e-9);
}

// Mass matrix and gravity of the planar rigid body against T = 1/2 m |v_cg|^2 + 1/2 J w^2 and
// the power of gravity m g . v_cg, for random rigid motions of the two basic points.
TEST(RigidBody2D, KineticEnergyAndGravityMatchTextbookForms) {
  const double m = 5.0, L = 0.5, xi = 0.2, eta = 0.07, J = 0.12, g = 9.81;
  ModelBuilder b(2, "bar");
  b.add_point("P3", {"x3", "z3"}).add_point("P4", {"x4", "z4"});
  RigidBody2DSpec s{"SU", "P3", "P4", m, xi, eta, J, L, ""};
  b.add_rigid_body_2d(s);
  b.set_initial_position("x4", L);
  const Model model = b.build();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int k = 0; k < 20; ++k) {
    const double th = U(rng), w = U(rng);
    const Eigen::Vector2d ri(U(rng), U(rng)), vi(U(rng), U(rng));
    const Eigen::Vector2d e(std::cos(th), std::sin(th)), Re(-std::sin(th), std::cos(th));
    Eigen::VectorXd q(4), v(4);
    q << ri, ri + L * e;
    v << vi, vi + L * w * Re;
    const Eigen::Vector2d v_cg = vi + w * (xi * Re - eta * e);
    const double T_ref = 0.5 * m * v_cg.squaredNorm() + 0.5 * J * w * w;
    const double T = 0.5 * v.dot(model.mass_matrix() * v);
    EXPECT_NEAR(T, T_ref, 1e-12 * std::max(1.0, T_ref));
    const double P_ref = m * (-g) * v_cg[1];
    EXPECT_NEAR(model.gravity_force().dot(v), P_ref, 1e-12 * std::max(1.0, std::abs(P_ref)));
    // the body's CG point map places the centre of gravity where the body frame says
    const Eigen::Vector2d r_cg = ri + xi * e + eta * Re;
    EXPECT_LT((Eigen::Vector2d(model.point("SU.cg")->position(q)) - r_cg).norm(), 1e-14);
  }
}

TEST(RigidBody2D, UniformBarHasTheClassicalMassMatrix) {
  // CG at the midpoint, J = m L^2/12: M = m/6 [[2I, I], [I, 2I]] (de Jalon & Bayo 1994).
  ModelBuilder b(2, "bar");
  b.add_point("P3", {"x3", "z3"}).add_point("P4", {"x4", "z4"});
  b.add_rigid_body_2d({"SU", "P3", "P4", 6.0, 0.25, 0.0, 6.0 * 0.25 / 12.0, 0.5, ""});
  b.set_initial_position("x4", 0.5);
  const Model model = b.build();
  Eigen::MatrixXd ref(4, 4);
  ref << 2, 0, 1, 0, 0, 2, 0, 1, 1, 0, 2, 0, 0, 1, 0, 2;
  EXPECT_LT((model.mass_matrix() - ref).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(TwoPointLength, DerivativesAgainstCentralDifferences) {
  // Two points with their own coordinates in 3D, the second also moved along q[6]: the length's
  // gradient, Hessian and curvature term against central differences of the length itself.
  // Step 1e-5: truncation O(h^2) ~ 1e-10 on curvatures of order 1, round-off O(eps/h^2) ~ 1e-6
  // for second differences, hence the tolerances.
  PointMap pi{"i", SpatialVector::Zero(3), {}}, pj{"j", SpatialVector::Zero(3), {}};
  for (int k = 0; k < 3; ++k) {
    SpatialVector e = SpatialVector::Zero(3);
    e[k] = 1.0;
    pi.terms.push_back({k, e});
    pj.terms.push_back({3 + k, e});
  }
  SpatialVector w(3);
  w << 0.3, -0.2, 0.5;
  pj.terms.push_back({6, w});
  const TwoPointLength line(pi, pj);
  Eigen::VectorXd q(7), v(7);
  q << 0.1, -0.4, 0.2, 0.9, 0.3, -1.1, 0.25;
  v << 0.7, -0.1, 0.3, -0.5, 0.2, 0.4, -0.6;
  const double h = 1e-5;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(1, 7), K = Eigen::MatrixXd::Zero(7, 7);
  line.add_gradient(q, J);
  line.add_hessian(q, 1.0, K);
  auto gradient = [&](const Eigen::VectorXd& x) {
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(1, 7);
    line.add_gradient(x, g);
    return Eigen::VectorXd(g.transpose());
  };
  for (int j = 0; j < 7; ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    EXPECT_NEAR(J(0, j), (line.length(qp) - line.length(qm)) / (2 * h), 1e-9) << j;
    const Eigen::VectorXd dK = (gradient(qp) - gradient(qm)) / (2 * h);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(K(i, j), dK[i], 1e-8) << i << ", " << j;
  }
  // d2L/dt2 along q(t) = q + t v, with no acceleration, is the curvature term
  const double d2 =
      (line.length(q + h * v) - 2 * line.length(q) + line.length(q - h * v)) / (h * h);
  EXPECT_NEAR(line.curvature_term(q, v), d2, 1e-5);
  // the force along the line is c times the gradient
  Eigen::VectorXd f = Eigen::VectorXd::Zero(7);
  line.add_along(q, 2.5, f);
  EXPECT_LT((f - 2.5 * J.row(0).transpose()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(TwoPointLength, EvaluationsAgreeWithThePointMapsIn2DAnd3D) {
  // The line keeps d's terms padded to three components; in either dimension its difference,
  // squared length and rate equal the points' maps, and the forces it adds equal the
  // gradients (against central differences: truncation O(h^2) ~ 1e-10 at h = 1e-5).
  for (const int dim : {2, 3}) {
    PointMap pi{"i", SpatialVector::Zero(dim), {}}, pj{"j", SpatialVector::Zero(dim), {}};
    for (int k = 0; k < dim; ++k) {
      SpatialVector e = SpatialVector::Zero(dim);
      e[k] = 1.0;
      pi.terms.push_back({k, e});
      pj.terms.push_back({dim + k, 0.5 * e});
      pi.offset[k] = 0.1 * (k + 1);
    }
    SpatialVector w = SpatialVector::Constant(dim, 0.3);
    w[0] = -0.7;
    pj.terms.push_back({2 * dim, w});
    const int n = 2 * dim + 1;
    const TwoPointLength line(pi, pj);
    Eigen::VectorXd q(n), v(n);
    for (int i = 0; i < n; ++i) {
      q[i] = 0.4 * std::sin(1.0 + i) + (i >= dim ? 0.8 : 0.0);
      v[i] = std::cos(2.0 * i);
    }
    const SpatialVector d = pj.position(q) - pi.position(q);
    const SpatialVector rate = pj.velocity(v) - pi.velocity(v);
    ASSERT_EQ(line.difference(q).size(), dim);
    EXPECT_LT((line.difference(q) - d).cwiseAbs().maxCoeff(), 1e-15) << dim;
    EXPECT_NEAR(line.squared_length(q), d.squaredNorm(), 1e-15) << dim;
    EXPECT_NEAR(line.length(q), d.norm(), 1e-15) << dim;
    EXPECT_NEAR(line.squared_rate(v), rate.squaredNorm(), 1e-14) << dim;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(1, n), J2 = Eigen::MatrixXd::Zero(1, n);
    line.add_gradient(q, J);
    line.add_squared_gradient(q, J2);
    Eigen::VectorXd up = Eigen::VectorXd::Zero(n), down = up, scaled = up;
    line.add_direction(q, 1.0, up);
    line.add_direction(q, -1.0, down);
    line.add_scaled_difference(q, 3.0, scaled);
    const double h = 1e-5;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const double dl = (line.length(qp) - line.length(qm)) / (2 * h);
      const double dl2 = (line.squared_length(qp) - line.squared_length(qm)) / (2 * h);
      EXPECT_NEAR(J(0, j), dl, 1e-9) << dim << ", " << j;
      EXPECT_NEAR(J2(0, j), dl2, 1e-9) << dim << ", " << j;
      EXPECT_NEAR(up[j], dl, 1e-9) << dim << ", " << j;
      EXPECT_NEAR(down[j], -dl, 1e-9) << dim << ", " << j;
      EXPECT_NEAR(scaled[j], 1.5 * dl2, 1e-9) << dim << ", " << j;
    }
  }
}

// Phi_q v of distance constraints without Phi_q, against the product with the assembled
// Phi_q that it replaces in the full extension's residual: the same terms in the same order, so
// equal to the bit (but the sign of an exactly zero sum), which the shipped scenarios' bit-for-bit
// comparison across optimisations relies on.
TEST(ElementDerivatives, DistanceJacobianTimesEqualsTheAssembledProductToTheBit) {
  const Model m = io::load_model_file(test::example("acroboter_spatial.yaml"));
  std::mt19937 rng(21);
  Eigen::MatrixXd Pq(m.m(), m.n());
  Eigen::VectorXd pv(m.m());
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = m.initial_positions() + test::random_vector(rng, m.n(), 0.3);
    const Eigen::VectorXd v = test::random_vector(rng, m.n(), 2.0);
    m.constraint_jacobian(q, 0.0, Pq);
    const Eigen::VectorXd ref = Pq.lazyProduct(v);
    m.constraint_jacobian_times(q, 0.0, v, pv);
    for (Eigen::Index i = 0; i < m.m(); ++i) EXPECT_EQ(pv[i], ref[i]) << "trial " << k;
  }
}

TEST(PointMap, ArrayFormsEqualTheVectorFormsToTheBit) {
  // position(const double*, double*) and add_transpose_times(const double*, double*), used by
  // the torques in every residual (the vector forms call them), against the map's definition
  // p = offset + sum_t dir_t q[index_t] summed term by term in order
  for (const int dim : {2, 3}) {
    PointMap p{"p", SpatialVector::Zero(dim), {}};
    for (int k = 0; k < dim; ++k) p.offset[k] = 0.1 * (k + 1) - 0.25;
    for (int t = 0; t < 5; ++t) {
      SpatialVector e(dim);
      for (int k = 0; k < dim; ++k) e[k] = std::sin(1.0 + 3 * t + k);
      p.terms.push_back({(2 * t + 1) % 7, e});
    }
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = std::cos(0.7 * i) - 0.2;
    SpatialVector x = p.offset;
    for (const auto& t : p.terms)
      for (int k = 0; k < dim; ++k) x[k] += t.direction[k] * q[t.index];
    double a[3];
    p.position(q.data(), a);
    for (int k = 0; k < dim; ++k) EXPECT_EQ(a[k], x[k]) << dim << ", " << k;
    for (int k = 0; k < dim; ++k) EXPECT_EQ(p.position(q)[k], x[k]) << dim << ", " << k;
    const SpatialVector f = SpatialVector::Constant(dim, -1.3) + x;
    Eigen::VectorXd out1 = Eigen::VectorXd::Constant(7, 0.5), out2 = out1, ref = out1;
    p.add_transpose_times(f, out1);
    p.add_transpose_times(f.data(), out2.data());
    for (const auto& t : p.terms) {  // out[index_t] += dir_t . f, the dot from 0
      double s = 0.0;
      for (int k = 0; k < dim; ++k) s += t.direction[k] * f[k];
      ref[t.index] += s;
    }
    for (int i = 0; i < 7; ++i) EXPECT_EQ(out2[i], ref[i]) << dim << ", " << i;
    for (int i = 0; i < 7; ++i) EXPECT_EQ(out1[i], ref[i]) << dim << ", " << i;
    EXPECT_NE(out1, Eigen::VectorXd::Constant(7, 0.5));  // the terms did add something
  }
}
