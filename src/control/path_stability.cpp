#include "underact/control/path_stability.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"

namespace underact {

PathStability analyse_stability_along_path(InverseDynamicsSolver& ctrl,
                                           InverseDynamicsSolver& feedforward, Simulator& plant,
                                           double t0, double t_end, int every, int delay,
                                           const std::function<void(double)>& progress,
                                           double eps) {
  if (every < 1) throw Error("every must be at least 1", "stability.every");
  const Model& model = plant.model();
  const double dt = ctrl.dt();
  const long steps = std::lround((t_end - t0) / dt);
  PathStability out;
  feedforward.initialise(t0);
  SampledLoop L;
  L.dt = dt;
  L.n = model.n();
  L.l = model.l();
  L.d = model.n() - model.m();
  const int d = L.d, m = model.m();
  Eigen::MatrixXd J(m, L.n);
  Eigen::VectorXd v_ref;
  Eigen::VectorXd qm(L.n), vm(L.n);
  for (long k = 1; k <= steps; ++k) {
    // the nominal motion: the feedforward, measured at its own desired state
    const ControllerState before = feedforward.state();
    qm = feedforward.q_desired();
    vm = feedforward.v_desired();
    if (const Status s = feedforward.step(qm, vm); s != Status::Ok) {
      out.status = s;
      out.reason = describe_failure(feedforward, s);
      break;
    }
    if (k % every != 0) continue;
    // the controller's step from the same state, measured where the feedforward arrived: the
    // gains' terms vanish and its solution is the feedforward's (its own Newton matrix, with
    // the gains' terms: the feedforward's held one lacks them)
    ControllerState from = before;
    from.newton.forget();
    ctrl.restore(from);
    qm = feedforward.q_desired();
    vm = feedforward.v_desired();
    if (const Status s = ctrl.step(qm, vm); s != Status::Ok) {
      out.status = s;
      out.reason = describe_failure(ctrl, s);
      break;
    }
    const double t = ctrl.t();
    // the controller's step at t_k, linearised in its measurement and the memory it started from
    controller_linearisation(ctrl, L.Cq, L.Cv, L.Cm);
    L.q_ref = ctrl.q_desired();
    L.u_ref = ctrl.u();
    v_ref = ctrl.v_desired();
    L.mem_ref = before.memory;
    L.memory = static_cast<int>(L.mem_ref.size());
    L.N = Eigen::MatrixXd::Identity(L.n, L.n);
    if (m > 0) {
      model.constraint_jacobian(L.q_ref, t, J);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
      L.N = svd.matrixV().rightCols(d);
    }
    // the plant over [t_k, t_k + dt] from the desired state moved in the tangent coordinates of
    // t_k (frozen: the next instant's coordinates differ by O(dt)), under u_k + du
    const bool plant_ok = linearise_plant(plant, L, v_ref, t, eps) == Status::Ok;
    if (!plant_ok) {
      out.status = Status::SlackCable;
      out.reason = "the plant's integration failed about the motion at t = " + number_text(t) +
                   " s (a cable at or below zero tension)";
      break;
    }
    const StabilityResult r = stability_of(L, model, delay);
    out.state_dimension = r.state_dimension;
    out.points.push_back(
        {t, r.spectral_radius, r.growth_rate, r.frequency, describe_mode(r.dominant_mode)});
    if (!(r.spectral_radius <= out.radius_max)) {
      out.radius_max = r.spectral_radius;
      out.radius_max_t = t;
    }
    if (progress) progress(t);
  }
  return out;
}

}  // namespace underact
