#include "underact/dynamics/analysis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "underact/dynamics/simulator.hpp"

namespace underact {

Equilibrium static_equilibrium(const Model& model, const VecIn& q) {
  const int n = model.n(), m = model.m(), l = model.l();
  Equilibrium e;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(l + m);
  Eigen::MatrixXd B(n, l + m);
  if (l + m > 0) {
    Eigen::MatrixXd H(n, l), J(m, n);
    model.input_matrix(q, H);
    model.constraint_jacobian(q, 0.0, J);
    B << H, -J.transpose();
  }
  // the forces at rest: gravity and the force elements' (springs) at zero velocity
  Eigen::VectorXd Q = model.gravity_force();
  if (model.has_passive_forces()) model.add_passive_forces(q, Eigen::VectorXd::Zero(n), Q);
  if (l + m > 0) {
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(B);
    x = cod.solve(-Q);
    e.rank = static_cast<int>(cod.rank());
  }
  e.u = x.head(l);
  e.lambda = x.tail(m);
  e.residual = (Q + B * x).norm();
  e.slack_input = model.slack_input(e.u);
  e.holds = e.residual <= 1e-9 * std::max(1.0, Q.norm()) && e.slack_input < 0;
  return e;
}

double Linearisation::max_real_part() const {
  return eigenvalues.size() ? eigenvalues[dominant()].real()
                            : std::numeric_limits<double>::quiet_NaN();
}

int Linearisation::dominant() const {
  int k = 0;
  for (int i = 1; i < eigenvalues.size(); ++i)
    if (eigenvalues[i].real() > eigenvalues[k].real()) k = i;
  return k;
}

double Linearisation::growth_rate() const {
  if (!eigenvalues.size()) return std::numeric_limits<double>::quiet_NaN();
  double largest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < eigenvalues.size(); ++i)
    if (!zero_within_round_off[size_t(i)]) largest = std::max(largest, eigenvalues[i].real());
  return std::isinf(largest) ? 0.0 : largest;  // all zero within round-off: 0
}

int Linearisation::round_off_zeros() const {
  return static_cast<int>(
      std::count(zero_within_round_off.begin(), zero_within_round_off.end(), true));
}

std::vector<bool> round_off_zero_eigenvalues(const Eigen::VectorXcd& ev, double scale,
                                             double relative) {
  // groups by modulus (equal to 1e-3 relative, the spread within a split group being far less)
  const int k = static_cast<int>(ev.size());
  std::vector<int> order(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) order[size_t(i)] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::abs(ev[a]) < std::abs(ev[b]); });
  std::vector<bool> zero(static_cast<size_t>(k), false);
  const double delta = relative;
  for (int from = 0; from < k;) {
    const double rho = std::abs(ev[order[size_t(from)]]);
    int to = from + 1;
    while (to < k && std::abs(ev[order[size_t(to)]]) <= rho * (1.0 + 1e-3) + 1e-300) ++to;
    const int p = to - from;
    const double largest = std::abs(ev[order[size_t(to - 1)]]);
    if (largest <= std::pow(delta, 1.0 / p) * scale)
      for (int i = from; i < to; ++i) zero[size_t(order[size_t(i)])] = true;
    from = to;
  }
  return zero;
}

Eigen::MatrixXd tangent_basis(const Model& model, const VecIn& q, double t) {
  const int n = model.n(), m = model.m();
  if (m == 0) return Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd J(m, n);
  model.constraint_jacobian(q, t, J);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(n - m);
}

Linearisation linearise(const Model& model, const VecIn& q0, const VecIn& u0,
                        const VecIn& lambda0) {
  const int n = model.n(), m = model.m();
  Linearisation L;
  L.N = tangent_basis(model, q0, 0.0);
  Eigen::MatrixXd K1(n, n), K2(n, n);
  model.dPhiT_lambda_dq(q0, 0.0, lambda0, K1);
  model.dHu_dq(q0, u0, K2);
  Eigen::MatrixXd K = K1 - K2;
  const int d = n - m;
  L.damping = Eigen::MatrixXd::Zero(d, d);
  if (model.has_passive_forces()) {
    Eigen::MatrixXd Kq(n, n), Kv(n, n);
    model.passive_force_derivatives(q0, Eigen::VectorXd::Zero(n), Kq, Kv);
    K -= Kq;
    L.damping = -(L.N.transpose() * Kv * L.N);
  }
  L.mass = L.N.transpose() * model.mass_matrix() * L.N;
  L.stiffness = L.N.transpose() * K * L.N;
  L.A = Eigen::MatrixXd::Zero(2 * d, 2 * d);
  L.A.topRightCorner(d, d).setIdentity();
  const auto mass_ldlt = L.mass.ldlt();
  L.A.bottomLeftCorner(d, d) = -mass_ldlt.solve(L.stiffness);
  if (model.has_passive_forces()) L.A.bottomRightCorner(d, d) = -mass_ldlt.solve(L.damping);
  Eigen::EigenSolver<Eigen::MatrixXd> es(L.A);
  L.eigenvalues = es.eigenvalues();
  L.zero_within_round_off = round_off_zero_eigenvalues(
      L.eigenvalues, std::max(1.0, L.A.cwiseAbs().colwise().sum().maxCoeff()));
  L.mode_shapes = L.N.cast<std::complex<double>>() * es.eigenvectors().topRows(d);
  return L;
}

RestAnalysis analyse_initial_rest(const Model& model) {
  RestAnalysis r;
  r.q = model.initial_positions();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.n());
  project_onto_constraints(model, 0.0, r.q, v);
  r.equilibrium = static_equilibrium(model, r.q);
  if (r.equilibrium.holds)
    r.linearisation = linearise(model, r.q, r.equilibrium.u, r.equilibrium.lambda);
  return r;
}

}  // namespace underact
