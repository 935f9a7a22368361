#include "underact/studies/slung_load_quadrotor.hpp"

namespace underact {
namespace {

using Vec = std::array<Taylor, 3>;

Vec add(const Vec& a, const Vec& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec scale(const Vec& a, const Taylor& s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
Taylor dot(const Vec& a, const Vec& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec derivative(const Vec& a) {
  return {differentiate(a[0]), differentiate(a[1]), differentiate(a[2])};
}

}  // namespace

Status solve_slung_load_quadrotor(const Vec& x_L, const SlungLoadQuadrotor& p,
                                  SlungLoadSolution& out) {
  // the load: m_L x_L'' = -m_L g e3 + T n, n the unit vector from the load to C
  Vec f_L = derivative(derivative(x_L));
  f_L[2] = f_L[2] + p.g;
  const Taylor s_L = dot(f_L, f_L);
  if (!(f_L[2].c[0] > 0.0) || !(s_L.c[0] > 0.0)) return Status::SlackCable;
  const Taylor norm_L = sqrt(s_L);
  const Vec n = scale(f_L, Taylor::constant(1.0) / norm_L);
  out.tension = p.m_L * norm_L;
  out.C = add(x_L, scale(n, Taylor::constant(p.length)));
  // the body: m_Q C'' = -m_Q g e3 - T n + f b3
  Vec F = scale(derivative(derivative(out.C)), Taylor::constant(p.m_Q));
  F[2] = F[2] + p.m_Q * p.g;
  F = add(F, scale(n, out.tension));
  const Taylor s_F = dot(F, F);
  if (!(s_F.c[0] > 0.0)) return Status::InfeasibleGeometry;
  out.thrust = sqrt(s_F);
  out.b3 = scale(F, Taylor::constant(1.0) / out.thrust);
  // yaw: b1 normal to b3 and to e2, b1 = (e2 x b3)/|e2 x b3| = (b3_z, 0, -b3_x)/|.|
  const Vec e2b3 = {out.b3[2], Taylor::constant(0.0), -out.b3[0]};
  const Taylor s_1 = dot(e2b3, e2b3);
  if (!(s_1.c[0] > 1e-24)) return Status::InfeasibleGeometry;
  out.b1 = scale(e2b3, Taylor::constant(1.0) / sqrt(s_1));
  out.b2 = cross(out.b3, out.b1);
  // R' = R [omega]x: omega_x = b3 . b2', omega_y = b1 . b3', omega_z = b2 . b1'
  const Vec d1 = derivative(out.b1), d2 = derivative(out.b2), d3 = derivative(out.b3);
  const Taylor w[3] = {dot(out.b3, d2), dot(out.b1, d3), dot(out.b2, d1)};
  // Euler: J omega' + omega x (J omega) = M
  for (int i = 0; i < 3; ++i) out.omega[static_cast<size_t>(i)] = w[i].c[0];
  const double* J = p.J.data();
  const double wx = w[0].c[0], wy = w[1].c[0], wz = w[2].c[0];
  out.M[0] = J[0] * w[0].derivative(1) + (J[2] - J[1]) * wy * wz;
  out.M[1] = J[1] * w[1].derivative(1) + (J[0] - J[2]) * wz * wx;
  out.M[2] = J[2] * w[2].derivative(1) + (J[1] - J[0]) * wx * wy;
  return Status::Ok;
}

}  // namespace underact
