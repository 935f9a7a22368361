#include "underact/control/constraint_rates.hpp"

#include <algorithm>
#include <cmath>

namespace underact {

void constraint_rate_derivatives(const Model& model, double t, const VecIn& q, const VecIn& y,
                                 const VecIn& a, MatOut Vq, MatOut Aq, MatOut Gy,
                                 ConstraintRateWorkspace& w) {
  // Central differences, the step relative to each coordinate's size: Phi_q is linear in q for
  // the quadratic constraints of natural coordinates (and gamma quadratic in y), so the
  // differences are exact there up to round-off, eps / delta.
  const Eigen::Index n = q.size();
  for (Eigen::Index j = 0; j < n; ++j) {
    const double d = 1e-3 * std::max(1.0, std::abs(q[j]));
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      w.qd = q;
      w.qd[j] += sign * d;
      model.phi_t(w.qd, t, w.pt);
      model.gamma(w.qd, y, t, w.gam);
      model.constraint_jacobian_times(w.qd, t, y, w.vp);
      w.vp += w.pt;
      model.constraint_jacobian_times(w.qd, t, a, w.vm);
      w.vm += w.gam;
      if (side == 0) {
        Vq.col(j) = w.vp;
        Aq.col(j) = w.vm;
      } else {
        Vq.col(j) = (Vq.col(j) - w.vp) / (2 * d);
        Aq.col(j) = (Aq.col(j) - w.vm) / (2 * d);
      }
    }
    const double dy = 1e-3 * std::max(1.0, std::abs(y[j]));
    w.yd = y;
    w.yd[j] += dy;
    model.gamma(q, w.yd, t, w.vp);
    w.yd[j] -= 2 * dy;
    model.gamma(q, w.yd, t, w.vm);
    Gy.col(j) = (w.vp - w.vm) / (2 * dy);
  }
}

}  // namespace underact
