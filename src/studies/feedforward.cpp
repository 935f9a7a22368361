#include "underact/studies/feedforward.hpp"

#include <cmath>
#include <limits>

#include "underact/studies/closed_form.hpp"

namespace underact {

FeedforwardRun run_feedforward(InverseDynamicsSolver& c, double t0, double t_end) {
  FeedforwardRun r;
  c.initialise(t0);
  const long steps = std::lround((t_end - t0) / c.dt());
  const Model& model = c.model();
  r.q.resize(steps + 1, model.n());
  r.v.resize(steps + 1, model.n());
  r.u.resize(steps + 1, model.l());
  r.lambda.resize(steps + 1, model.m());
  Eigen::VectorXd qd(model.n()), vd(model.n());
  for (long k = 0; k <= steps; ++k) {
    if (k > 0) {
      qd = c.q_desired();
      vd = c.v_desired();
      const Status s = c.step(qd, vd);
      if (s != Status::Ok) {
        r.status = s;
        r.q.conservativeResize(k, Eigen::NoChange);
        r.v.conservativeResize(k, Eigen::NoChange);
        r.u.conservativeResize(k, Eigen::NoChange);
        r.lambda.conservativeResize(k, Eigen::NoChange);
        return r;
      }
      if (std::isfinite(c.report().condition))
        r.max_condition = std::max(r.max_condition, c.report().condition);
    }
    r.t.push_back(c.t());
    r.q.row(k) = c.q_desired().transpose();
    r.v.row(k) = c.v_desired().transpose();
    r.u.row(k) = c.u().transpose();
    r.lambda.row(k) = c.lambda().transpose();
  }
  return r;
}

double climber_closed_form_error(const FeedforwardRun& run, const Task& task, int climber, int x,
                                 int z, int h_cc, double m_su, double m_cc, double g) {
  return climber_closed_form_error(run, task, climber, -1, x, -1, z, h_cc, m_su, m_cc, g);
}

double climber_closed_form_error(const FeedforwardRun& run, const Task& task, int climber_x,
                                 int climber_y, int x, int y, int z, int h_cc, double m_su,
                                 double m_cc, double g) {
  double err = 0.0;
  for (size_t k = 0; k < run.t.size(); ++k) {
    const double t = run.t[k];
    DoublePendulumSolution d;
    if (solve_double_pendulum(climber_path(task, x, y, z, h_cc, t), m_su, m_cc, g, d) != Status::Ok)
      return std::numeric_limits<double>::quiet_NaN();
    const auto row = static_cast<Eigen::Index>(k);
    const double ex = run.q(row, climber_x) - d.x_cu.c[0];
    const double ey = climber_y >= 0 ? run.q(row, climber_y) - d.y_cu.c[0] : 0.0;
    err = std::max(err, std::hypot(ex, ey));
  }
  return err;
}

CraneInputError crane_input_error(const FeedforwardRun& run, const Task& task, int x, int z,
                                  const CraneParameters& p, double t_a, double t_b) {
  const Eigen::Index K = static_cast<Eigen::Index>(run.t.size());
  Eigen::MatrixXd exact(K, 2);
  for (Eigen::Index k = 0; k < K; ++k) {
    const double t = run.t[k];
    CraneSolution s;
    if (solve_crane(task.outputs[x]->expand(t), task.outputs[z]->expand(t), p.m_t, p.J, p.r, p.m_L,
                    p.g, s) != Status::Ok) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {nan, nan};
    }
    exact(k, 0) = s.F_t.c[0];
    exact(k, 1) = s.tau.c[0];
  }
  CraneInputError e;
  for (int i = 0; i < 2; ++i)
    e.relative = std::max(e.relative, (run.u.col(i) - exact.col(i)).cwiseAbs().maxCoeff() /
                                          exact.col(i).cwiseAbs().maxCoeff());
  for (Eigen::Index k = 1; k + 1 < K; ++k)
    if (run.t[k] >= t_a && run.t[k] <= t_b)
      e.roughness =
          std::max(e.roughness, std::abs(run.u(k + 1, 0) - 2.0 * run.u(k, 0) + run.u(k - 1, 0)));
  return e;
}

}  // namespace underact
