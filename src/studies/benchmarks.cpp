// The closed-form inputs of the tower crane and the mass-spring chain (docs/closed_forms.md), in
// Taylor arithmetic: each derivative the dynamics need is exact.
#include "underact/studies/benchmarks.hpp"

#include <cmath>
#include <limits>

namespace underact {

Status solve_tower_crane(const Taylor& x, const Taylor& y, const Taylor& z,
                         const TowerCraneParameters& p, TowerCraneSolution& out) {
  // the load's acceleration less gravity: the rope pulls along it, S (T - L)/rho = m_L (a - g)
  const Taylor ax = differentiate(differentiate(x)), ay = differentiate(differentiate(y));
  const Taylor azg = differentiate(differentiate(z)) + p.g;
  if (!(azg.c[0] > 0.0) || !(z.c[0] < 0.0)) return Status::InfeasibleGeometry;
  // the trolley on the jib's plane z = 0: T = L + (-z / (a_z + g)) (a - g)
  const Taylor s = -z / azg;
  const Taylor tx = x + s * ax, ty = y + s * ay;
  const Taylor r2 = tx * tx + ty * ty;
  if (!(r2.c[0] > 0.0)) return Status::InfeasibleGeometry;
  const Taylor r = sqrt(r2);
  // the slewing rate from the trolley's horizontal motion: psi' = (T_x T_y' - T_y T_x') / r^2
  const Taylor w = (tx * differentiate(ty) - ty * differentiate(tx)) / r2;
  const Taylor wd = differentiate(w);
  const Taylor rd = differentiate(r), rdd = differentiate(rd);
  // the rope's length and tension
  const Taylor dx = tx - x, dy = ty - y;
  const Taylor rho = sqrt(dx * dx + dy * dy + z * z);
  const double a_len = std::sqrt(ax.c[0] * ax.c[0] + ay.c[0] * ay.c[0] + azg.c[0] * azg.c[0]);
  // the horizontal force the rope puts on the trolley, m_L a_h (the load's horizontal
  // acceleration needs it), in the jib's radial and tangential directions
  const double er_x = tx.c[0] / r.c[0], er_y = ty.c[0] / r.c[0];
  const double fr = p.m_L * (ax.c[0] * er_x + ay.c[0] * er_y);
  const double fpsi = p.m_L * (-ax.c[0] * er_y + ay.c[0] * er_x);
  // the trolley: m_t (r'' - r psi'^2) = F_r - m_L a_r, m_t (r psi'' + 2 r' psi') = N - m_L a_psi
  const double F_r = p.m_t * (rdd.c[0] - r.c[0] * w.c[0] * w.c[0]) + fr;
  const double N = p.m_t * (r.c[0] * wd.c[0] + 2.0 * rd.c[0] * w.c[0]) + fpsi;
  out.tension = p.m_L * a_len;
  out.F_r = F_r;
  out.tau = p.J_jib * wd.c[0] + r.c[0] * N;  // the jib: J psi'' = tau - r N
  // the drum: J_d theta'' - r_d S = tau_d, theta = (rho - offset) / r_d
  out.tau_d = p.J_d / p.r_d * differentiate(differentiate(rho)).c[0] - p.r_d * out.tension;
  out.radius = r.c[0];
  out.slew = std::atan2(ty.c[0], tx.c[0]);
  out.rope = rho.c[0];
  return Status::Ok;
}

double spring_chain_force(const Taylor& x3, const SpringChainParameters& p) {
  const double e = p.m / p.k;
  return 3.0 * p.m * x3.derivative(2) + 4.0 * p.m * e * x3.derivative(4) +
         p.m * e * e * x3.derivative(6);
}

Eigen::VectorXd relative_input_errors(const FeedforwardRun& run, const Eigen::MatrixXd& exact) {
  const Eigen::Index K = std::min<Eigen::Index>(run.u.rows(), exact.rows());
  Eigen::VectorXd e(exact.cols());
  for (Eigen::Index i = 0; i < exact.cols(); ++i)
    e[i] = (run.u.col(i).head(K) - exact.col(i).head(K)).cwiseAbs().maxCoeff() /
           exact.col(i).head(K).cwiseAbs().maxCoeff();
  return e;
}

Eigen::MatrixXd tower_crane_inputs(const FeedforwardRun& run, const Task& task, int x, int y, int z,
                                   const TowerCraneParameters& p) {
  const Eigen::Index K = static_cast<Eigen::Index>(run.t.size());
  Eigen::MatrixXd u(K, 3);
  for (Eigen::Index k = 0; k < K; ++k) {
    const double t = run.t[static_cast<size_t>(k)];
    TowerCraneSolution s;
    if (solve_tower_crane(task.outputs[x]->expand(t), task.outputs[y]->expand(t),
                          task.outputs[z]->expand(t), p, s) != Status::Ok) {
      u.row(k).setConstant(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    u.row(k) << s.tau, s.F_r, s.tau_d;
  }
  return u;
}

Eigen::MatrixXd spring_chain_inputs(const FeedforwardRun& run, const Task& task, int x3,
                                    const SpringChainParameters& p) {
  const Eigen::Index K = static_cast<Eigen::Index>(run.t.size());
  Eigen::MatrixXd u(K, 1);
  for (Eigen::Index k = 0; k < K; ++k)
    u(k, 0) = spring_chain_force(task.outputs[x3]->expand(run.t[static_cast<size_t>(k)]), p);
  return u;
}

}  // namespace underact
