#include "underact/control/stability.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "underact/control/sampled_loop.hpp"
#include "underact/core/error.hpp"

namespace underact {

StabilityResult stability_of(const SampledLoop& loop, const Model& model, int delay) {
  const Eigen::MatrixXd full = loop.map(delay);
  StabilityResult r;
  r.state_dimension = static_cast<int>(full.rows());
  // Decoupled when the memory's rows do not depend on the measurement (exactly: scheduled gains
  // leave the residual free of it): the state [plant, memory, buffer] then has the memory's
  // block on its own, A = [X, Y; 0, Z] after reordering, whose eigenvalues are X's and Z's.
  // The integral action's states (the memory's last) depend on the measurement: they stay in X.
  const int m0 = 2 * loop.d, mem = loop.memory - loop.integral;
  const bool decoupled = mem > 0 && loop.Cq.middleRows(loop.l, mem).isZero(0.0) &&
                         loop.Cv.middleRows(loop.l, mem).isZero(0.0) &&
                         loop.Cm.block(loop.l, mem, mem, loop.integral).isZero(0.0);
  Eigen::MatrixXd A = full;
  if (decoupled) {
    const int rest = r.state_dimension - mem;
    std::vector<int> keep;
    for (int i = 0; i < r.state_dimension; ++i)
      if (i < m0 || i >= m0 + mem) keep.push_back(i);
    A.resize(rest, rest);
    for (int i = 0; i < rest; ++i)
      for (int j = 0; j < rest; ++j) A(i, j) = full(keep[i], keep[j]);
    const Eigen::MatrixXd Z = full.block(m0, m0, mem, mem);
    r.feedforward_radius =
        Eigen::EigenSolver<Eigen::MatrixXd>(Z, false).eigenvalues().cwiseAbs().maxCoeff();
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  r.eigenvalues = es.eigenvalues();
  for (int i = 0; i < static_cast<int>(A.rows()); ++i)
    if (std::abs(r.eigenvalues[i]) > std::abs(r.eigenvalues[r.dominant])) r.dominant = i;
  const std::complex<double> mu = r.eigenvalues[r.dominant];
  r.spectral_radius = std::abs(mu);
  r.growth_rate = std::log(r.spectral_radius) / loop.dt;
  r.frequency = std::abs(std::arg(mu)) / loop.dt;
  const Eigen::VectorXcd shape =
      loop.N.cast<std::complex<double>>() * es.eigenvectors().col(r.dominant).head(loop.d);
  r.dominant_mode = mode_components(shape, model.coordinate_names());
  return r;
}

StabilityResult analyse_stability(InverseDynamicsSolver& ctrl, Simulator& plant, double dt,
                                  double t0, double eps) {
  return stability_of(linearise_sampled_loop(ctrl, plant, dt, t0, eps), plant.model(), 0);
}

std::vector<ModeComponent> mode_components(const Eigen::VectorXcd& shape,
                                           const std::vector<std::string>& names) {
  Eigen::Index imax = 0;
  shape.cwiseAbs().maxCoeff(&imax);
  const std::complex<double> ref = shape[imax];
  std::vector<ModeComponent> mode;
  for (Eigen::Index i = 0; i < shape.size(); ++i) {
    const std::complex<double> c = ref != 0.0 ? shape[i] / ref : 0.0;
    mode.push_back(
        {names[static_cast<size_t>(i)], std::abs(c), std::arg(c) * 180.0 / std::numbers::pi});
  }
  std::sort(mode.begin(), mode.end(), [](const ModeComponent& a, const ModeComponent& b) {
    return a.magnitude > b.magnitude;
  });
  return mode;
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
