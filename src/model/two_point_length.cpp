#include "underact/model/two_point_length.hpp"

namespace underact {

namespace {

// dir_a . dir_b over all term pairs of d (row-major, terms x terms): constant per element.
std::vector<double> term_gram(const PointMap& d) {
  std::vector<double> g;
  for (const auto& ta : d.terms)
    for (const auto& tb : d.terms) g.push_back(ta.direction.dot(tb.direction));
  return g;
}

}  // namespace

TwoPointLength::TwoPointLength(const PointMap& pi, const PointMap& pj)
    : d_(PointMap::difference(pj, pi)), gram_(term_gram(d_)) {}

void TwoPointLength::add_along(const VecIn& q, double c, VecOut f) const {
  const SpatialVector d = d_.position(q);
  d_.add_transpose_times((c / d.norm()) * d, f);
}

void TwoPointLength::add_gradient(const VecIn& q, MatOut J, int row) const {
  const SpatialVector d = d_.position(q);
  const SpatialVector nu = d / d.norm();
  for (const auto& t : d_.terms) J(row, t.index) += nu.dot(t.direction);
}

void TwoPointLength::add_squared_gradient(const VecIn& q, MatOut J, int row) const {
  const SpatialVector d = d_.position(q);
  for (const auto& t : d_.terms) J(row, t.index) += 2.0 * d.dot(t.direction);
}

double TwoPointLength::curvature_term(const VecIn& q, const VecIn& v) const {
  const SpatialVector d = d_.position(q);
  const double len = d.norm();
  const SpatialVector w = d_.velocity(v);
  const double wn = w.dot(d) / len;
  return (w.squaredNorm() - wn * wn) / len;
}

void TwoPointLength::add_gram(double c, MatOut K) const {
  const size_t T = d_.terms.size();
  for (size_t a = 0; a < T; ++a)
    for (size_t b = 0; b < T; ++b) K(d_.terms[a].index, d_.terms[b].index) += c * gram_[a * T + b];
}

void TwoPointLength::add_hessian(const VecIn& q, double c, MatOut K) const {
  const SpatialVector d = d_.position(q);
  const double len = d.norm();
  const SpatialVector nu = d / len;
  const size_t T = d_.terms.size();
  // dir_a . nu; two points with their own coordinates give 4 (2D) or 6 (3D) terms, two points
  // fixed on different planar bodies 8; only maps of more than 16 terms touch the heap
  double s[16];
  double* sp = T <= 16 ? s : nullptr;
  std::vector<double> heap;
  if (!sp) {
    heap.resize(T);
    sp = heap.data();
  }
  for (size_t a = 0; a < T; ++a) sp[a] = d_.terms[a].direction.dot(nu);
  const double f = c / len;
  for (size_t a = 0; a < T; ++a)
    for (size_t b = 0; b < T; ++b)
      K(d_.terms[a].index, d_.terms[b].index) += f * (gram_[a * T + b] - sp[a] * sp[b]);
}

}  // namespace underact
