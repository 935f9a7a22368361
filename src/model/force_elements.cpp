// Passive force elements along a scalar measure: Q_e = f(e, e') grad s (docs/model.md, "Force
// elements"). Every derivative is checked against central differences in tests/test_forces.cpp.
#include "underact/model/force_elements.hpp"

#include <cmath>

namespace underact {
namespace {

double dot(const double* a, const double* b, int dim) {
  double s = 0.0;
  for (int k = 0; k < dim; ++k) s += a[k] * b[k];
  return s;
}

double dot(const SpatialVector& a, const double* b) {
  double s = 0.0;
  for (Eigen::Index k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

// w = A v for a map's linear part (dim components)
void map_rate(const PointMap& m, const VecIn& v, double* w) {
  const int dim = static_cast<int>(m.offset.size());
  for (int k = 0; k < dim; ++k) w[k] = 0.0;
  for (const PointTerm& t : m.terms)
    for (int k = 0; k < dim; ++k) w[k] += t.direction[k] * v[t.index];
}

constexpr double kPi = 3.14159265358979323846;

}  // namespace

// ---- LengthMeasure -----------------------------------------------------------------------------

LengthMeasure::LengthMeasure(const PointMap& pi, const PointMap& pj, int drum, double radius)
    : d_(PointMap::difference(pj, pi)), line_(pi, pj), drum_(drum), radius_(radius) {}

double LengthMeasure::direction(const VecIn& q, double* n) const {
  const int dim = static_cast<int>(d_.offset.size());
  d_.position(q.data(), n);
  const double L = std::sqrt(dot(n, n, dim));
  for (int k = 0; k < dim; ++k) n[k] /= L;
  return L;
}

double LengthMeasure::value(const VecIn& q) const {
  return line_.length(q) - (drum_ >= 0 ? radius_ * q[drum_] : 0.0);
}

double LengthMeasure::rate(const VecIn& q, const VecIn& v) const {
  return line_.gradient_times(q, v) - (drum_ >= 0 ? radius_ * v[drum_] : 0.0);
}

void LengthMeasure::add_gradient(const VecIn& q, double c, VecOut f) const {
  line_.add_along(q, c, f);
  if (drum_ >= 0) f[drum_] -= c * radius_;
}

void LengthMeasure::add_outer(const VecIn& q, double c, MatOut K) const {
  double n[3];
  direction(q, n);
  for (const PointTerm& a : d_.terms) {
    const double ga = dot(a.direction, n);
    for (const PointTerm& b : d_.terms) K(a.index, b.index) += c * ga * dot(b.direction, n);
    if (drum_ >= 0) {
      K(a.index, drum_) -= c * ga * radius_;
      K(drum_, a.index) -= c * ga * radius_;
    }
  }
  if (drum_ >= 0) K(drum_, drum_) += c * radius_ * radius_;
}

void LengthMeasure::add_hessian(const VecIn& q, double c, MatOut K) const {
  line_.add_hessian(q, c, K);  // the drum's term is linear
}

void LengthMeasure::add_rate_outer(const VecIn& q, const VecIn& v, double c, MatOut K) const {
  // d2s/dq2 v = D^T P D v / L, P = I - n n^T: its entries on d's terms
  const int dim = static_cast<int>(d_.offset.size());
  double n[3], w[3], Pw[3];
  const double L = direction(q, n);
  map_rate(d_, v, w);
  const double nw = dot(n, w, dim);
  for (int k = 0; k < dim; ++k) Pw[k] = (w[k] - n[k] * nw) / L;
  for (const PointTerm& a : d_.terms) {
    const double ga = dot(a.direction, n);
    for (const PointTerm& b : d_.terms) K(a.index, b.index) += c * ga * dot(b.direction, Pw);
  }
  if (drum_ >= 0)
    for (const PointTerm& b : d_.terms) K(drum_, b.index) -= c * radius_ * dot(b.direction, Pw);
}

// ---- JointAngleMeasure -------------------------------------------------------------------------

JointAngleMeasure::JointAngleMeasure(const PointMap& link, const PointMap* reaction,
                                     const SpatialMatrix& cross, const SpatialMatrix& projector,
                                     const SpatialVector& e1, const SpatialVector& e2)
    : cross_(cross), projector_(projector), e1_(e1), e2_(e2) {
  links_.push_back({1.0, link});
  if (reaction) links_.push_back({-1.0, *reaction});
}

void JointAngleMeasure::link_terms(const Link& link, const VecIn& q, const VecIn* v, double* g,
                                   double* gw) const {
  const int dim = static_cast<int>(link.d.offset.size());
  double d[3], Pd[3], Kd[3];
  link.d.position(q.data(), d);
  for (int i = 0; i < dim; ++i) {
    Pd[i] = 0.0;
    Kd[i] = 0.0;
    for (int k = 0; k < dim; ++k) {
      Pd[i] += projector_(i, k) * d[k];
      Kd[i] += cross_(i, k) * d[k];
    }
  }
  const double s = dot(d, Pd, dim);
  for (int i = 0; i < dim; ++i) g[i] = Kd[i] / s;
  if (!v) return;
  // (dg/dd) w = K w / s - 2 K d (P d . w) / s^2
  double w[3];
  map_rate(link.d, *v, w);
  const double pw = dot(Pd, w, dim);
  for (int i = 0; i < dim; ++i) {
    double Kw = 0.0;
    for (int k = 0; k < dim; ++k) Kw += cross_(i, k) * w[k];
    gw[i] = Kw / s - 2.0 * Kd[i] * pw / (s * s);
  }
}

double JointAngleMeasure::value(const VecIn& q) const {
  double a = 0.0;
  for (const Link& link : links_) {
    double d[3];
    link.d.position(q.data(), d);
    a += link.sign * std::atan2(dot(e2_, d), dot(e1_, d));
  }
  return a;
}

double JointAngleMeasure::rate(const VecIn& q, const VecIn& v) const {
  double r = 0.0;
  for (const Link& link : links_) {
    double g[3], w[3];
    link_terms(link, q, nullptr, g, nullptr);
    map_rate(link.d, v, w);
    r += link.sign * dot(g, w, static_cast<int>(link.d.offset.size()));
  }
  return r;
}

void JointAngleMeasure::add_gradient(const VecIn& q, double c, VecOut f) const {
  for (const Link& link : links_) {
    double g[3];
    link_terms(link, q, nullptr, g, nullptr);
    const int dim = static_cast<int>(link.d.offset.size());
    for (int k = 0; k < dim; ++k) g[k] *= c * link.sign;
    link.d.add_transpose_times(g, f.data());
  }
}

void JointAngleMeasure::add_outer(const VecIn& q, double c, MatOut K) const {
  for (const Link& a : links_) {
    double ga[3];
    link_terms(a, q, nullptr, ga, nullptr);
    for (const Link& b : links_) {
      double gb[3];
      link_terms(b, q, nullptr, gb, nullptr);
      for (const PointTerm& ta : a.d.terms) {
        const double x = a.sign * dot(ta.direction, ga);
        for (const PointTerm& tb : b.d.terms)
          K(ta.index, tb.index) += c * x * b.sign * dot(tb.direction, gb);
      }
    }
  }
}

void JointAngleMeasure::add_hessian(const VecIn& q, double c, MatOut K) const {
  // d2s/dq2 = sum sign A_d^T (K / s - 2 K d (P d)^T / s^2) A_d
  for (const Link& link : links_) {
    const SpatialVector d = link.d.position(q);
    const SpatialVector Pd = projector_ * d;
    const SpatialVector Kd = cross_ * d;
    const double s = d.dot(Pd), cs = c * link.sign;
    for (const PointTerm& ta : link.d.terms) {
      const SpatialVector row = cross_.transpose() * ta.direction;
      const double a_Kd = ta.direction.dot(Kd);
      for (const PointTerm& tb : link.d.terms)
        K(ta.index, tb.index) +=
            cs * (row.dot(tb.direction) / s - 2.0 * a_Kd * Pd.dot(tb.direction) / (s * s));
    }
  }
}

void JointAngleMeasure::add_rate_outer(const VecIn& q, const VecIn& v, double c, MatOut K) const {
  for (const Link& a : links_) {
    double ga[3];
    link_terms(a, q, nullptr, ga, nullptr);
    for (const Link& b : links_) {
      double gb[3], gw[3];
      link_terms(b, q, &v, gb, gw);
      for (const PointTerm& ta : a.d.terms) {
        const double x = a.sign * dot(ta.direction, ga);
        for (const PointTerm& tb : b.d.terms)
          K(ta.index, tb.index) += c * x * b.sign * dot(tb.direction, gw);
      }
    }
  }
}

// ---- MeasureForce ------------------------------------------------------------------------------

MeasureForce::MeasureForce(std::string name, std::unique_ptr<ScalarMeasure> measure,
                           const ForceLaw& law)
    : name_(std::move(name)), measure_(std::move(measure)), law_(law) {}

double MeasureForce::extension(const VecIn& q) const {
  const double e = measure_->value(q) - law_.rest;
  return measure_->angular() ? std::remainder(e, 2.0 * kPi) : e;
}

MeasureForce::Value MeasureForce::evaluate(double e, double r) const {
  const ForceLaw& w = law_;
  if (w.tension_only) {
    // slack at or below the rest length, and a cable never pushes
    const double T = w.stiffness * e + w.damping * r;
    if (!(e > 0.0) || !(T > 0.0)) return {0.0, 0.0, 0.0};
    return {-T, -w.stiffness, -w.damping};
  }
  double f = w.stiffness * e + w.damping * r, f_r = w.damping;
  if (w.coulomb > 0.0) {
    const double th = std::tanh(r / w.coulomb_speed);
    f += w.coulomb * th;
    f_r += w.coulomb / w.coulomb_speed * (1.0 - th * th);
  }
  return {-f, -w.stiffness, -f_r};
}

void MeasureForce::add_force(const VecIn& q, const VecIn& v, VecOut f) const {
  const Value x = evaluate(extension(q), measure_->rate(q, v));
  if (x.f != 0.0) measure_->add_gradient(q, x.f, f);
}

void MeasureForce::add_derivatives(const VecIn& q, const VecIn& v, MatOut Kq, MatOut Kv) const {
  // Q = f g: dQ/dq = f H + f_e g g^T + f_r g (H v)^T, dQ/dv = f_r g g^T
  const Value x = evaluate(extension(q), measure_->rate(q, v));
  if (x.f != 0.0) measure_->add_hessian(q, x.f, Kq);
  if (x.f_e != 0.0) measure_->add_outer(q, x.f_e, Kq);
  if (x.f_r != 0.0) {
    measure_->add_rate_outer(q, v, x.f_r, Kq);
    measure_->add_outer(q, x.f_r, Kv);
  }
}

double MeasureForce::potential(const VecIn& q) const {
  const double e = extension(q);
  if (law_.tension_only && !(e > 0.0)) return 0.0;
  return 0.5 * law_.stiffness * e * e;
}

double MeasureForce::nonconservative_power(const VecIn& q, const VecIn& v) const {
  // Q . v = f e', dV/dt = k e e' where the spring is engaged
  const double e = extension(q), r = measure_->rate(q, v);
  const Value x = evaluate(e, r);
  const bool engaged = !law_.tension_only || e > 0.0;
  return x.f * r + (engaged ? law_.stiffness * e * r : 0.0);
}

void MeasureForce::add_pattern(const VecIn& q, MatOut Kq, MatOut Kv) const {
  // g g^T and the Hessian at q, with magnitudes: every entry a state could make nonzero
  const Eigen::Index n = Kq.rows();
  Eigen::MatrixXd outer = Eigen::MatrixXd::Zero(n, n), hessian = Eigen::MatrixXd::Zero(n, n);
  measure_->add_outer(q, 1.0, outer);
  measure_->add_hessian(q, 1.0, hessian);
  Kq += outer.cwiseAbs() + hessian.cwiseAbs();
  if (velocity_dependent()) Kv += outer.cwiseAbs();
}

double MeasureForce::force(const VecIn& q, const VecIn& v) const {
  return -evaluate(extension(q), measure_->rate(q, v)).f;
}

}  // namespace underact
