#include "underact/studies/closed_form.hpp"

#include <limits>
#include <vector>

#include "underact/core/error.hpp"

namespace underact {
namespace {
Taylor dd(const Taylor& a) {
  return differentiate(differentiate(a));
}
Taylor hypot3(const Taylor& a, const Taylor& b, const Taylor& c) {
  return sqrt(a * a + b * b + c * c);
}
}  // namespace

Status solve_single_pendulum(const PendulumPath& p, double m, double g, SinglePendulumSolution& o) {
  // Bob: m r'' = F_c (r_cu - r)/l + m g_vec; the vertical row gives F_c/l = m (z''+g)/(-z).
  if (!(p.z.c[0] < 0.0)) return Status::InfeasibleGeometry;  // at or above the ceiling
  const Taylor zg = dd(p.z) + g;
  if (!(zg.c[0] > 0.0)) return Status::SlackCable;
  const Taylor k = zg / (-p.z);  // F_c / (m l)
  o.x_cu = p.x + dd(p.x) / k;    // (13): x_cu = x - x'' z / (z'' + g)
  o.y_cu = p.y + dd(p.y) / k;    // (14)
  o.l = hypot3(o.x_cu - p.x, o.y_cu - p.y, p.z);
  o.F_c = m * o.l * k;  // (17): F_c = -m l (z'' + g) / z
  o.F_x = m * dd(p.x);  // (15): massless climber, F_x balances the cable's pull
  o.F_y = m * dd(p.y);  // (16)
  return Status::Ok;
}

Status solve_crane(const Taylor& x, const Taylor& z, double m_t, double J, double r, double m_L,
                   double g, CraneSolution& o) {
  SinglePendulumSolution sp;
  const Status st =
      solve_single_pendulum({x, Taylor::constant(0.0), z, Taylor::constant(0.0)}, m_L, g, sp);
  if (st != Status::Ok) return st;
  o.x_t = sp.x_cu;
  o.theta = sp.l / r;
  o.T = sp.F_c;
  // trolley: m_t x_t'' = F_t + T (x - x_t)/l, and the load's horizontal row
  // m_L x'' = T (x_t - x)/l, so F_t = m_t x_t'' + m_L x''
  o.F_t = m_t * dd(o.x_t) + m_L * dd(x);
  // drum: J theta'' = tau + r T (the rope unwinds it)
  o.tau = J * dd(o.theta) - r * o.T;
  return Status::Ok;
}

Status solve_double_pendulum(const PendulumPath& p, double m_su, double m_cc, double g,
                             DoublePendulumSolution& o) {
  // the connector above the swinging unit, both below the ceiling
  if (!(p.h_cc.c[0] > 0.0) || !(p.z.c[0] + p.h_cc.c[0] < 0.0)) return Status::InfeasibleGeometry;
  const Taylor zg = dd(p.z) + g;
  if (!(zg.c[0] > 0.0)) return Status::SlackCable;
  // Lower pendulum (SU hanging from CC at height h above it): F_c2 / l2 = m_su (z''+g)/h.
  const Taylor k2 = zg / p.h_cc;
  o.x_cc = p.x + dd(p.x) / k2;  // (20)
  o.y_cc = p.y + dd(p.y) / k2;  // (21)
  o.z_cc = p.z + p.h_cc;        // (22)
  o.l2 = hypot3(p.x - o.x_cc, p.y - o.y_cc, p.h_cc);
  o.F_c2 = m_su * o.l2 * k2;  // (23)
  // Cable connector: m_cc r_cc'' = F_c1 (r_cu - r_cc)/l1 + F_c2 (r - r_cc)/l2 + m_cc g_vec.
  // Vertical row: F_c1 (-z_cc)/l1 = m_cc (z_cc'' + g) + F_c2 h / l2  =: V  (the weight of CC
  // plus the pull of the lower cable), so F_c1 / l1 = V / (-z_cc).
  const Taylor f2 = o.F_c2 / o.l2;  // F_c2 / l2
  const Taylor V = m_cc * (dd(o.z_cc) + g) + f2 * p.h_cc;
  if (!(V.c[0] > 0.0)) return Status::SlackCable;
  const Taylor k1 = V / (-o.z_cc);  // F_c1 / l1
  // Horizontal rows: x_cu - x_cc = (m_cc x_cc'' - f2 (x - x_cc)) / k1. This is (24) with the
  // denominator's sign corrected: m_cc l2 (z''+h''+g) + F_c2 h (the paper prints "- F_c2 h").
  o.x_cu = o.x_cc + (m_cc * dd(o.x_cc) - f2 * (p.x - o.x_cc)) / k1;
  o.y_cu = o.y_cc + (m_cc * dd(o.y_cc) - f2 * (p.y - o.y_cc)) / k1;  // (25), corrected
  o.l1 = hypot3(o.x_cu - o.x_cc, o.y_cu - o.y_cc, o.z_cc);
  o.F_c1 = k1 * o.l1;  // (26)
  // Massless climber: F_x balances the main cable, = m_su x'' + m_cc x_cc'' (momentum).
  o.F_x = k1 * (o.x_cu - o.x_cc);
  o.F_y = k1 * (o.y_cu - o.y_cc);
  return Status::Ok;
}

Status solve_planar_connector(const Taylor& x, const Taylor& z, const Taylor& h, double a, double b,
                              double c, double m, double g, PlanarConnectorSolution& o) {
  // No rotation: the resultant of the two cable forces, (m x'', m (z''+g)), must pass through
  // the CG; both cables meet at the connector, so the connector lies on that line:
  // x_cc - x = x'' (c + h) / (z'' + g)  ->  (32) xi = a + (c + h) x'' / (z'' + g).
  if (!(h.c[0] > 0.0)) return Status::InfeasibleGeometry;
  const Taylor zg = dd(z) + g;
  if (!(zg.c[0] > 0.0)) return Status::SlackCable;
  const Taylor xdd = dd(x);
  o.xi = a + (h + c) * xdd / zg;
  o.x_cc = x - a + o.xi;
  o.z_cc = z + c + h;
  // Tensions from the two translation rows (27), (28) with the cable directions
  // e1 = (xi, h)/l3 from P3 and e2 = (-(a + b - xi), h)/l4 from P4:
  //   F1 e1 + F2 e2 = m (x'', z'' + g).
  const Taylor d1x = o.xi, d2x = (a + b) - o.xi;
  const Taylor l3 = sqrt(d1x * d1x + h * h), l4 = sqrt(d2x * d2x + h * h);
  // Cramer's rule on [[d1x/l3, -d2x/l4], [h/l3, h/l4]] [F1; F2] = m [x''; z''+g].
  const Taylor det = (d1x + d2x) * h / (l3 * l4);
  o.F1 = m * (xdd * h / l4 + d2x / l4 * zg) / det;
  o.F2 = m * (d1x / l3 * zg - h / l3 * xdd) / det;
  if (!(o.F1.c[0] > 0.0) || !(o.F2.c[0] > 0.0)) return Status::SlackCable;
  return Status::Ok;
}

namespace {

class DoublePendulumClimber final : public Trajectory {
 public:
  DoublePendulumClimber(std::vector<TrajectoryPtr> path, double m_su, double m_cc, double g,
                        int component)
      : path_(std::move(path)), m_su_(m_su), m_cc_(m_cc), g_(g), component_(component) {}
  Taylor expand(double t) const override { return of(t, false); }
  Taylor expand_left(double t) const override { return of(t, true); }
  // the climber balances the governed path's accelerations
  Taylor along(const Taylor& s) const override {
    return of_path(
        {path_[0]->along(s), path_[1]->along(s), path_[2]->along(s), path_[3]->along(s)});
  }
  std::vector<double> breakpoints() const override { return merged_breakpoints(path_); }
  // the climber balances the path's accelerations: rebuilt from the path played at the speed
  TrajectoryPtr rebuilt_at_speed(double speed, double t0) const override {
    std::vector<TrajectoryPtr> path;
    for (const auto& p : path_) path.push_back(time_scaled(p, speed, t0));
    return std::make_shared<DoublePendulumClimber>(std::move(path), m_su_, m_cc_, g_, component_);
  }

 private:
  Taylor of(double t, bool left) const {
    auto e = [&](int i) { return left ? path_[i]->expand_left(t) : path_[i]->expand(t); };
    return of_path({e(0), e(1), e(2), e(3)});
  }
  Taylor of_path(const PendulumPath& path) const {
    DoublePendulumSolution d;
    Taylor r;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (solve_double_pendulum(path, m_su_, m_cc_, g_, d) != Status::Ok) {
      r.c.fill(nan);
      return r;
    }
    r = component_ == 0 ? d.x_cu : d.y_cu;
    for (int k = 3; k <= kMaxDerivative; ++k) r.c[k] = nan;  // not exact beyond order 2
    return r;
  }
  std::vector<TrajectoryPtr> path_;
  double m_su_, m_cc_, g_;
  int component_;
};

}  // namespace

TrajectoryPtr double_pendulum_climber(TrajectoryPtr x, TrajectoryPtr y, TrajectoryPtr z,
                                      TrajectoryPtr h_cc, double m_su, double m_cc, double g,
                                      int component) {
  if (!x || !y || !z || !h_cc) throw Error("missing trajectory", "path");
  if (!(m_su > 0.0) || !(m_cc > 0.0) || !(g > 0.0) || !std::isfinite(m_su) ||
      !std::isfinite(m_cc) || !std::isfinite(g))
    throw Error("the masses and g must be positive and finite", "m_su");
  if (component != 0 && component != 1) throw Error("must be x or y", "component");
  return std::make_shared<DoublePendulumClimber>(
      std::vector<TrajectoryPtr>{std::move(x), std::move(y), std::move(z), std::move(h_cc)}, m_su,
      m_cc, g, component);
}

}  // namespace underact
