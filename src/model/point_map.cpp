#include "underact/model/point_map.hpp"

#include <type_traits>

namespace underact {

namespace {
// p += sum_t dir_t x[index_t] and s_t = dir_t . f over the terms, with the dimension fixed at
// compile time so the component loops unroll.
template <int D>
void accumulate(const std::vector<PointTerm>& terms, const double* x, double* p) {
  for (const auto& t : terms) {
    const double xi = x[t.index];
    const double* d = t.direction.data();
    for (int k = 0; k < D; ++k) p[k] += d[k] * xi;
  }
}
template <int D>
void transpose_times(const std::vector<PointTerm>& terms, const double* f, double* out) {
  for (const auto& t : terms) {
    const double* d = t.direction.data();
    double s = 0.0;
    for (int k = 0; k < D; ++k) s += d[k] * f[k];
    out[t.index] += s;
  }
}
// Calls f(std::integral_constant<int, D>) for the dimension D (1, 2 or 3) of a spatial vector.
template <class F>
void with_dimension(Eigen::Index dim, F&& f) {
  if (dim == 2)
    f(std::integral_constant<int, 2>{});
  else if (dim == 3)
    f(std::integral_constant<int, 3>{});
  else
    f(std::integral_constant<int, 1>{});
}
void accumulate(const std::vector<PointTerm>& terms, const VecIn& x, SpatialVector& p) {
  with_dimension(p.size(),
                 [&](auto D) { accumulate<decltype(D)::value>(terms, x.data(), p.data()); });
}
}  // namespace

SpatialVector PointMap::position(const VecIn& q) const {
  SpatialVector p(offset.size());
  position(q.data(), p.data());
  return p;
}

SpatialVector PointMap::velocity(const VecIn& v) const {
  SpatialVector w = SpatialVector::Zero(offset.size());
  accumulate(terms, v, w);
  return w;
}

void PointMap::add_transpose_times(const SpatialVector& f, VecOut out) const {
  add_transpose_times(f.data(), out.data());
}

void PointMap::position(const double* q, double* p) const {
  const Eigen::Index dim = offset.size();
  for (Eigen::Index k = 0; k < dim; ++k) p[k] = offset[k];
  with_dimension(dim, [&](auto D) { accumulate<decltype(D)::value>(terms, q, p); });
}

void PointMap::add_transpose_times(const double* f, double* out) const {
  with_dimension(offset.size(),
                 [&](auto D) { transpose_times<decltype(D)::value>(terms, f, out); });
}

Eigen::MatrixXd PointMap::matrix(int n) const {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(offset.size(), n);
  for (const auto& t : terms) A.col(t.index) += t.direction;
  return A;
}

PointMap PointMap::combination(const std::vector<std::pair<double, const PointMap*>>& parts,
                               int dim) {
  PointMap r;
  r.offset = SpatialVector::Zero(dim);
  for (const auto& [w, p] : parts) {
    r.offset += w * p->offset;
    for (const auto& t : p->terms) {
      bool merged = false;
      for (auto& rt : r.terms) {
        if (rt.index == t.index) {
          rt.direction += w * t.direction;
          merged = true;
          break;
        }
      }
      if (!merged) r.terms.push_back({t.index, w * t.direction});
    }
  }
  std::erase_if(r.terms, [](const PointTerm& t) { return t.direction.isZero(0.0); });
  return r;
}

PointMap PointMap::difference(const PointMap& a, const PointMap& b) {
  PointMap r = combination({{1.0, &a}, {-1.0, &b}}, static_cast<int>(a.offset.size()));
  r.name = a.name + "-" + b.name;
  return r;
}

PointMap PointMap::transformed(const SpatialMatrix& R) const {
  PointMap r = *this;
  r.offset = R * offset;
  for (auto& t : r.terms) t.direction = R * t.direction;
  return r;
}

}  // namespace underact
