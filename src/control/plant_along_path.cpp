#include "underact/control/plant_along_path.hpp"

#include <cmath>

#include "underact/core/error.hpp"
#include "underact/dynamics/analysis.hpp"

namespace underact {

PlantAlongPath linearise_plant_along_path(InverseDynamicsSolver& ff, Simulator& plant, double t0,
                                          double t_end, int every,
                                          const std::function<void(double)>& progress, double eps,
                                          PlantDifferences how) {
  if (every < 1) throw Error("every must be at least 1", "stability.every");
  const Model& model = plant.model();
  const double dt = ff.dt();
  const long steps = std::max(0L, std::lround((t_end - t0) / dt));
  PlantAlongPath out;
  out.t0 = t0;
  ff.initialise(t0);
  Eigen::VectorXd qm(model.n()), vm(model.n());
  for (long k = 0; k <= steps; ++k) {
    if (k > 0) {
      qm = ff.q_desired();
      vm = ff.v_desired();
      if (const Status s = ff.step(qm, vm); s != Status::Ok) {
        out.status = s;
        out.reason = describe_failure(ff, s);
        break;
      }
    }
    if (k % every != 0 && k != steps) continue;
    // the inputs of step k act over [t_k, t_k + dt]: the plant from the desired state there
    SampledLoop L;
    L.dt = dt;
    L.n = model.n();
    L.l = model.l();
    L.d = model.n() - model.m();
    const double t = ff.t();
    L.q_ref = ff.q_desired();
    L.u_ref = ff.u();
    L.N = tangent_basis(model, L.q_ref, t);
    if (const Status ps = linearise_plant(plant, L, ff.v_desired(), t, eps, how);
        ps != Status::Ok) {
      out.status = ps;
      out.reason = std::string("the plant's integration failed (") + name_of(ps) +
                   ") about the motion at t = " + number_text(t) + " s";
      break;
    }
    out.samples.push_back(std::move(L));
    out.steps.push_back(k);
    if (progress) progress(t);
  }
  return out;
}

}  // namespace underact
