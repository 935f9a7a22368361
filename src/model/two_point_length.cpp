#include "underact/model/two_point_length.hpp"

#include <algorithm>
#include <cmath>

namespace underact {

TwoPointLength::TwoPointLength(const PointMap& pi, const PointMap& pj) {
  const PointMap d = PointMap::difference(pj, pi);
  dim_ = static_cast<int>(d.offset.size());
  for (int k = 0; k < 3; ++k) offset_[k] = k < dim_ ? d.offset[k] : 0.0;
  for (const PointTerm& t : d.terms) {
    Term e{t.index, {0.0, 0.0, 0.0}};
    for (int k = 0; k < dim_; ++k) e.dir[k] = t.direction[k];
    terms_.push_back(e);
  }
  for (const Term& a : terms_)
    for (const Term& b : terms_) gram_.push_back(along(a, b.dir));
  for (int k = 0; k < static_cast<int>(terms_.size()); ++k) by_column_.push_back(k);
  std::sort(by_column_.begin(), by_column_.end(),
            [&](int a, int b) { return terms_[a].index < terms_[b].index; });
}

inline void TwoPointLength::evaluate(const double* q, double* d) const {
  // sums in locals: d might alias q as far as the compiler knows, which would make it store and
  // reload d at every term
  double d0 = offset_[0], d1 = offset_[1], d2 = offset_[2];
  for (const Term& t : terms_) {
    const double x = q[t.index];
    d0 += t.dir[0] * x;
    d1 += t.dir[1] * x;
    d2 += t.dir[2] * x;
  }
  d[0] = d0;
  d[1] = d1;
  d[2] = d2;
}

inline void TwoPointLength::rate(const double* v, double* w) const {
  double w0 = 0.0, w1 = 0.0, w2 = 0.0;
  for (const Term& t : terms_) {
    const double x = v[t.index];
    w0 += t.dir[0] * x;
    w1 += t.dir[1] * x;
    w2 += t.dir[2] * x;
  }
  w[0] = w0;
  w[1] = w1;
  w[2] = w2;
}

namespace {
double squared(const double* d) {
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}
}  // namespace

SpatialVector TwoPointLength::difference(const VecIn& q) const {
  double d[3];
  evaluate(q.data(), d);
  SpatialVector r(dim_);
  for (int k = 0; k < dim_; ++k) r[k] = d[k];
  return r;
}

double TwoPointLength::squared_length(const VecIn& q) const {
  double d[3];
  evaluate(q.data(), d);
  return squared(d);
}

double TwoPointLength::length(const VecIn& q) const {
  return std::sqrt(squared_length(q));
}

double TwoPointLength::squared_rate(const VecIn& v) const {
  double w[3];
  rate(v.data(), w);
  return squared(w);
}

void TwoPointLength::add_along(const VecIn& q, double c, VecOut f) const {
  double d[3];
  evaluate(q.data(), d);
  const double s = c / std::sqrt(squared(d));
  const double x[3] = {s * d[0], s * d[1], s * d[2]};
  double* out = f.data();
  for (const Term& t : terms_) out[t.index] += along(t, x);
}

void TwoPointLength::add_direction(const VecIn& q, double sign, VecOut f) const {
  double d[3];
  evaluate(q.data(), d);
  const double len = std::sqrt(squared(d));
  const double x[3] = {sign * (d[0] / len), sign * (d[1] / len), sign * (d[2] / len)};
  double* out = f.data();
  for (const Term& t : terms_) out[t.index] += along(t, x);
}

void TwoPointLength::add_scaled_difference(const VecIn& q, double c, VecOut f) const {
  double d[3];
  evaluate(q.data(), d);
  const double x[3] = {c * d[0], c * d[1], c * d[2]};
  double* out = f.data();
  for (const Term& t : terms_) out[t.index] += along(t, x);
}

void TwoPointLength::add_gradient(const VecIn& q, MatOut J, int row) const {
  double d[3];
  evaluate(q.data(), d);
  const double len = std::sqrt(squared(d));
  const double nu[3] = {d[0] / len, d[1] / len, d[2] / len};
  for (const Term& t : terms_) J(row, t.index) += along(t, nu);
}

void TwoPointLength::add_squared_gradient(const VecIn& q, MatOut J, int row) const {
  double d[3];
  evaluate(q.data(), d);
  for (const Term& t : terms_) J(row, t.index) += 2.0 * along(t, d);
}

void TwoPointLength::add_rate_gradient(const VecIn& v, double c, MatOut J, int row) const {
  double w[3];
  rate(v.data(), w);
  for (const Term& t : terms_) J(row, t.index) += c * along(t, w);
}

void TwoPointLength::add_length_rate_derivatives(const VecIn& q, const VecIn& v, const VecIn& a,
                                                 MatOut Vq, MatOut Aq, MatOut Gv) const {
  double d[3], w[3], b[3];
  evaluate(q.data(), d);
  rate(v.data(), w);
  rate(a.data(), b);
  const double L = std::sqrt(squared(d));
  const double nu[3] = {d[0] / L, d[1] / L, d[2] / L};
  const double s = nu[0] * w[0] + nu[1] * w[1] + nu[2] * w[2];   // nu . D v
  const double sb = nu[0] * b[0] + nu[1] * b[1] + nu[2] * b[2];  // nu . D a
  const double c2 = (squared(w) - s * s) / (L * L);              // curvature_term / L
  double x[3], z[3];
  for (int k = 0; k < 3; ++k) {
    x[k] = (w[k] - s * nu[k]) / L;  // P D v / L
    z[k] = (b[k] - sb * nu[k]) / L - (2.0 * s / L) * x[k] - c2 * nu[k];
  }
  for (const Term& t : terms_) {
    const double xv = along(t, x);
    Vq(0, t.index) += xv;
    Gv(0, t.index) += 2.0 * xv;
    Aq(0, t.index) += along(t, z);
  }
}

double TwoPointLength::squared_gradient_times(const VecIn& q, const VecIn& v) const {
  double d[3];
  evaluate(q.data(), d);
  // -0 + x = x for every x, as the row's product starts from its first term; the row's zero
  // entries add nothing (but the sign of an exactly zero sum)
  double s = -0.0;
  for (const int k : by_column_) {
    const Term& t = terms_[k];
    s += (2.0 * along(t, d)) * v[t.index];
  }
  return s;
}

void TwoPointLength::residual_terms(const VecIn& q, const VecIn& v, const VecIn& a, double c,
                                    double out[4], VecOut f) const {
  double d[3], w[3];
  evaluate(q.data(), d);
  out[0] = squared(d);
  double sv = -0.0, sa = -0.0;  // as squared_gradient_times
  for (const int k : by_column_) {
    const Term& t = terms_[k];
    const double g = 2.0 * along(t, d);
    sv += g * v[t.index];
    sa += g * a[t.index];
  }
  out[1] = sv;
  out[2] = sa;
  rate(v.data(), w);  // as squared_rate
  out[3] = squared(w);
  const double x[3] = {c * d[0], c * d[1], c * d[2]};  // as add_scaled_difference
  double* o = f.data();
  for (const Term& t : terms_) o[t.index] += along(t, x);
}

double TwoPointLength::gradient_times(const VecIn& q, const VecIn& v) const {
  double d[3], w[3];
  evaluate(q.data(), d);
  rate(v.data(), w);
  return (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / std::sqrt(squared(d));
}

double TwoPointLength::curvature_term(const VecIn& q, const VecIn& v) const {
  double d[3], w[3];
  evaluate(q.data(), d);
  rate(v.data(), w);
  const double len = std::sqrt(squared(d));
  const double wn = (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / len;
  return (squared(w) - wn * wn) / len;
}

void TwoPointLength::add_gram(double c, MatOut K) const {
  const size_t T = terms_.size();
  for (size_t a = 0; a < T; ++a)
    for (size_t b = 0; b < T; ++b) K(terms_[a].index, terms_[b].index) += c * gram_[a * T + b];
}

void TwoPointLength::add_hessian(const VecIn& q, double c, MatOut K) const {
  double d[3];
  evaluate(q.data(), d);
  const double len = std::sqrt(squared(d));
  const double nu[3] = {d[0] / len, d[1] / len, d[2] / len};
  const size_t T = terms_.size();
  // dir_a . nu; two points with their own coordinates give 4 (2D) or 6 (3D) terms, two points
  // fixed on different planar bodies 8; only maps of more than 16 terms touch the heap
  double s[16];
  double* sp = T <= 16 ? s : nullptr;
  std::vector<double> heap;
  if (!sp) {
    heap.resize(T);
    sp = heap.data();
  }
  for (size_t a = 0; a < T; ++a) sp[a] = along(terms_[a], nu);
  const double f = c / len;
  for (size_t a = 0; a < T; ++a)
    for (size_t b = 0; b < T; ++b)
      K(terms_[a].index, terms_[b].index) += f * (gram_[a * T + b] - sp[a] * sp[b]);
}

}  // namespace underact
