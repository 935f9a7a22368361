#include "underact/control/constraint_rates.hpp"

#include <algorithm>
#include <cmath>

namespace underact {

namespace {

// One element's rows by central differences, the step relative to each coordinate's size: the
// element's own phi_t, gamma and Phi_q products at q +- d e_j (and gamma at v +- dv e_j), as the
// model's rows of them are.
void difference_rows(const ConstraintElement& c, double t, const VecIn& q, const VecIn& y,
                     const VecIn& a, MatOut Vq, MatOut Aq, MatOut Gy, ConstraintRateWorkspace& w) {
  const Eigen::Index n = q.size();
  const int k = c.rows();
  auto pt = w.pt.head(k), gam = w.gam.head(k), vp = w.vp.head(k), vm = w.vm.head(k);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double d = 1e-3 * std::max(1.0, std::abs(q[j]));
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      w.qd = q;
      w.qd[j] += sign * d;
      if (c.rheonomic())
        c.phi_t(w.qd, t, pt);
      else
        pt.setZero();
      c.gamma(w.qd, y, t, gam);
      c.jacobian_times(w.qd, t, y, vp);
      vp += pt;
      c.jacobian_times(w.qd, t, a, vm);
      vm += gam;
      if (side == 0) {
        Vq.col(j) = vp;
        Aq.col(j) = vm;
      } else {
        Vq.col(j) = (Vq.col(j) - vp) / (2 * d);
        Aq.col(j) = (Aq.col(j) - vm) / (2 * d);
      }
    }
    const double dy = 1e-3 * std::max(1.0, std::abs(y[j]));
    w.yd = y;
    w.yd[j] += dy;
    c.gamma(q, w.yd, t, vp);
    w.yd[j] -= 2 * dy;
    c.gamma(q, w.yd, t, vm);
    Gy.col(j) = (vp - vm) / (2 * dy);
  }
}

}  // namespace

void constraint_rate_derivatives(const Model& model, double t, const VecIn& q, const VecIn& y,
                                 const VecIn& a, MatOut Vq, MatOut Aq, MatOut Gy,
                                 ConstraintRateWorkspace& w) {
  Vq.setZero();
  Aq.setZero();
  Gy.setZero();
  const auto& elements = model.constraints();
  for (size_t e = 0; e < elements.size(); ++e) {
    const ConstraintElement& c = *elements[e];
    const int r = model.constraint_row(static_cast<int>(e)), k = c.rows();
    if (!c.add_rate_derivatives(q, t, y, a, Vq.middleRows(r, k), Aq.middleRows(r, k),
                                Gy.middleRows(r, k)))
      difference_rows(c, t, q, y, a, Vq.middleRows(r, k), Aq.middleRows(r, k), Gy.middleRows(r, k),
                      w);
  }
}

}  // namespace underact
