#include "underact/stability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "underact/error.hpp"

namespace underact {

StabilityResult analyse_stability(InverseDynamicsSolver& ctrl, Simulator& plant, double dt,
                                  double t0, double eps) {
  const Model& model = plant.model();
  const int n = model.n(), m = model.m();
  // Full Newton for the linearisation: a simplified Newton step leaves an error of
  // O(reuse_contraction * step_tolerance) that central differences would see as signal.
  struct Restore {  // the caller's settings come back however this function leaves
    InverseDynamicsSolver& c;
    NewtonSettings s;
    ~Restore() { c.set_newton_settings(s); }
  } restore{ctrl, ctrl.newton_settings()};
  NewtonSettings full = restore.s;
  full.reuse_jacobian = false;
  ctrl.set_newton_settings(full);
  ctrl.initialise(t0);
  const Eigen::VectorXd q_ref = ctrl.q_desired();
  const Eigen::VectorXd v_ref = Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd mem_ref = ctrl.memory();
  const Eigen::VectorXd z_ref = ctrl.z();
  // Orthonormal basis of the plant's tangent space at the reference.
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n);
  if (m > 0) {
    Eigen::MatrixXd J(m, n);
    model.constraint_jacobian(q_ref, t0, J);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    N = svd.matrixV().rightCols(n - m);
  }
  const int d = n - m, nm = static_cast<int>(mem_ref.size());
  const int D = 2 * d + nm;
  // x = [eta (d), zeta (d), memory (nm)] -> q = q_ref + N eta, v = N zeta.
  auto map = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    Eigen::VectorXd q = q_ref + N * x.head(d), v = N * x.segment(d, d);
    ctrl.set_memory(t0, mem_ref + x.tail(nm), z_ref);
    const Status s = ctrl.step(q, v);
    if (s != Status::Ok && s != Status::SlackCable)
      throw Error(std::string("the controller step failed (") + to_string(s) +
                      ") while linearising the closed loop about the resting reference",
                  "stability");
    // project the perturbed state on the manifold before integrating (first-order exact)
    plant.reset(q, v, t0, true);
    if (const Status ps = plant.advance(ctrl.u(), dt); ps != Status::Ok)
      throw Error(std::string("the plant's integration failed (") + to_string(ps) +
                      ") while linearising the closed loop: check the plant's settings",
                  "plant");
    out.resize(D);
    out.head(d) = N.transpose() * (plant.q() - q_ref);
    out.segment(d, d) = N.transpose() * plant.v();
    out.tail(nm) = ctrl.memory() - mem_ref;
  };
  Eigen::MatrixXd A(D, D);
  Eigen::VectorXd fp, fm, x = Eigen::VectorXd::Zero(D);
  for (int j = 0; j < D; ++j) {
    x.setZero();
    x[j] = eps;
    map(x, fp);
    x[j] = -eps;
    map(x, fm);
    A.col(j) = (fp - fm) / (2 * eps);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  StabilityResult r;
  r.state_dimension = D;
  r.eigenvalues = es.eigenvalues();
  for (int i = 0; i < D; ++i) {
    if (std::abs(r.eigenvalues[i]) > std::abs(r.eigenvalues[r.dominant])) r.dominant = i;
  }
  const std::complex<double> mu = r.eigenvalues[r.dominant];
  r.spectral_radius = std::abs(mu);
  r.growth_rate = std::log(r.spectral_radius) / dt;
  r.frequency = std::abs(std::arg(mu)) / dt;
  const Eigen::VectorXcd shape =
      N.cast<std::complex<double>>() * es.eigenvectors().col(r.dominant).head(d);
  Eigen::Index imax = 0;
  shape.cwiseAbs().maxCoeff(&imax);
  const std::complex<double> ref = shape[imax];
  for (int i = 0; i < n; ++i) {
    const std::complex<double> c = shape[i] / ref;
    r.dominant_mode.push_back(
        {model.coordinate_names()[i], std::abs(c), std::arg(c) * 180.0 / std::numbers::pi});
  }
  std::sort(
      r.dominant_mode.begin(), r.dominant_mode.end(),
      [](const ModeComponent& a, const ModeComponent& b) { return a.magnitude > b.magnitude; });
  // restore the reference
  ctrl.set_memory(t0, mem_ref, z_ref);
  plant.reset(q_ref, v_ref, t0, false);
  return r;
}

std::string describe_mode(const std::vector<ModeComponent>& mode, int count) {
  std::string s;
  char b[96];
  for (int i = 0; i < count && i < static_cast<int>(mode.size()); ++i) {
    if (i == 0)
      std::snprintf(b, sizeof b, "%s (%.2f)", mode[i].coordinate.c_str(), mode[i].magnitude);
    else
      std::snprintf(b, sizeof b, ", %s (%.2f, %+.0f deg)", mode[i].coordinate.c_str(),
                    mode[i].magnitude, mode[i].phase_deg);
    s += b;
  }
  return s;
}

}  // namespace underact
