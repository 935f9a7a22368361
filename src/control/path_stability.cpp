#include "underact/control/path_stability.hpp"

#include <cmath>

#include "underact/control/sampled_loop.hpp"
#include "underact/control/stability.hpp"
#include "underact/core/error.hpp"
#include "underact/dynamics/analysis.hpp"

namespace underact {

const PathStabilityPoint* PathStability::worst() const {
  const PathStabilityPoint* w = nullptr;
  for (const PathStabilityPoint& p : points)
    if (!w || !(p.spectral_radius <= w->spectral_radius)) w = &p;  // a NaN radius shows
  return w;
}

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
  // whether a step failed; its failure ends the analysis, with its reason kept
  auto failed = [&](InverseDynamicsSolver& c, Status s) {
    if (s == Status::Ok) return false;
    out.status = s;
    out.reason = describe_failure(c, s);
    return true;
  };
  feedforward.initialise(t0);
  SampledLoop L;
  L.dt = dt;
  L.n = model.n();
  L.l = model.l();
  L.d = model.n() - model.m();
  Eigen::VectorXd v_ref, qm(L.n), vm(L.n);
  for (long k = 1; k <= steps; ++k) {
    // the nominal motion: the feedforward, measured at its own desired state
    const ControllerState before = feedforward.state();
    qm = feedforward.q_desired();
    vm = feedforward.v_desired();
    if (failed(feedforward, feedforward.step(qm, vm))) break;
    if (k % every != 0) continue;
    // the controller's step from the same state, measured where the feedforward arrived: the
    // gains' terms vanish and its solution is the feedforward's (its own Newton matrix, with
    // the gains' terms: the feedforward's held one lacks them)
    ControllerState from = before;
    from.newton.forget();
    // the controller's integral action, if any (the feedforward has none): along the nominal
    // motion the outputs meet the task, so the integrated error is zero
    from.integral = Eigen::VectorXd::Zero(ctrl.state().integral.size());
    ctrl.restore(from);
    qm = feedforward.q_desired();
    vm = feedforward.v_desired();
    if (failed(ctrl, ctrl.step(qm, vm))) break;
    const double t = ctrl.t();
    // the controller's step at t_k, linearised in its measurement and the memory it started from
    controller_linearisation(ctrl, L.Cq, L.Cv, L.Cm);
    L.q_ref = ctrl.q_desired();
    L.u_ref = ctrl.u();
    v_ref = ctrl.v_desired();
    L.mem_ref = loop_memory(from);
    L.memory = static_cast<int>(L.mem_ref.size());
    L.integral = static_cast<int>(from.integral.size());
    L.N = tangent_basis(model, L.q_ref, t);
    // the plant over [t_k, t_k + dt] from the desired state moved in the tangent coordinates of
    // t_k (frozen: the next instant's coordinates differ by O(dt)), under u_k + du
    if (const Status ps = linearise_plant(plant, L, v_ref, t, eps); ps != Status::Ok) {
      out.status = ps;
      out.reason = std::string("the plant's integration failed (") + name_of(ps) +
                   ") about the motion at t = " + number_text(t) + " s";
      break;
    }
    const StabilityResult r = stability_of(L, model, delay);
    out.state_dimension = r.state_dimension;
    out.points.push_back({t, r.spectral_radius, r.growth_rate, r.frequency,
                          describe_mode(r.dominant_mode), r.feedforward_radius});
    if (progress) progress(t);
  }
  return out;
}

}  // namespace underact
