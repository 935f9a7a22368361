#include "underact/control/path_stability.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"

namespace underact {

namespace {

// The step to the next instant measured at its own result, so that the gains' terms vanish:
// once from the desired state carried forward, then again from the first step's result.
Status nominal_step(InverseDynamicsSolver& c) {
  const ControllerState before = c.state();
  const Eigen::VectorXd q = c.q_desired() + c.dt() * c.v_desired(), v = c.v_desired();
  if (const Status s = c.step(q, v); s != Status::Ok) return s;
  const Eigen::VectorXd qm = c.q_desired(), vm = c.v_desired();
  c.restore(before);
  return c.step(qm, vm);
}

}  // namespace

PathStability analyse_stability_along_path(InverseDynamicsSolver& ctrl, Simulator& plant, double t0,
                                           double t_end, int every, int delay,
                                           const std::function<void(double)>& progress,
                                           double eps) {
  if (every < 1) throw Error("every must be at least 1", "stability.every");
  const Model& model = plant.model();
  const double dt = ctrl.dt();
  const long steps = std::lround((t_end - t0) / dt);
  PathStability out;
  ctrl.initialise(t0);
  SampledLoop L;
  L.dt = dt;
  L.n = model.n();
  L.l = model.l();
  L.d = model.n() - model.m();
  const int d = L.d, m = model.m();
  Eigen::MatrixXd J(m, L.n);
  Eigen::VectorXd v_ref;
  for (long k = 1; k <= steps; ++k) {
    const ControllerState before = ctrl.state();
    if (const Status s = nominal_step(ctrl); s != Status::Ok) {
      out.status = s;
      out.reason = describe_failure(ctrl, s);
      break;
    }
    if (k % every != 0) continue;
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
