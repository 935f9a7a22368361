#include "underact/model/elements.hpp"

#include <cmath>
#include <type_traits>

#include "underact/core/error.hpp"

namespace underact {

// ---- PointMap ------------------------------------------------------------------------------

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
  SpatialVector p = offset;
  accumulate(terms, q, p);
  return p;
}

SpatialVector PointMap::velocity(const VecIn& v) const {
  SpatialVector w = SpatialVector::Zero(offset.size());
  accumulate(terms, v, w);
  return w;
}

void PointMap::add_transpose_times(const SpatialVector& f, VecOut out) const {
  with_dimension(f.size(),
                 [&](auto D) { transpose_times<decltype(D)::value>(terms, f.data(), out.data()); });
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

// ---- shared helpers --------------------------------------------------------------------------

namespace {

// dir_a . dir_b over all term pairs of d (row-major, terms x terms): constant per element.
std::vector<double> term_gram(const PointMap& d) {
  std::vector<double> g;
  for (const auto& ta : d.terms)
    for (const auto& tb : d.terms) g.push_back(ta.direction.dot(tb.direction));
  return g;
}

// K(a, b) += c * dir_a^T dir_b over all term pairs of d (W = I).
void add_gram(const PointMap& d, const std::vector<double>& gram, double c, MatOut K) {
  const size_t T = d.terms.size();
  for (size_t a = 0; a < T; ++a)
    for (size_t b = 0; b < T; ++b) K(d.terms[a].index, d.terms[b].index) += c * gram[a * T + b];
}

// K(a, b) += c * dir_a^T (I - nu nu^T) dir_b / len over all term pairs of d: the derivative of
// a unit vector along d, times a force c, with the constant dir_a . dir_b precomputed.
void add_projected_gram(const PointMap& d, const std::vector<double>& gram, const SpatialVector& nu,
                        double len, double c, MatOut K) {
  const size_t T = d.terms.size();
  // dir_a . nu; two points with their own coordinates give 4 (2D) or 6 (3D) terms, two points
  // fixed on different planar bodies 8; only maps of more than 16 terms touch the heap
  double s[16];
  double* sp = T <= 16 ? s : nullptr;
  std::vector<double> heap;
  if (!sp) {
    heap.resize(T);
    sp = heap.data();
  }
  for (size_t a = 0; a < T; ++a) sp[a] = d.terms[a].direction.dot(nu);
  const double f = c / len;
  for (size_t a = 0; a < T; ++a)
    for (size_t b = 0; b < T; ++b)
      K(d.terms[a].index, d.terms[b].index) += f * (gram[a * T + b] - sp[a] * sp[b]);
}

}  // namespace

void ConstraintElement::phi_t(const VecIn&, double, VecOut out) const {
  out.setZero();
}

// ---- DistanceConstraint ---------------------------------------------------------------------

DistanceConstraint::DistanceConstraint(std::string name, const PointMap& pi, const PointMap& pj,
                                       double length)
    : name_(std::move(name)),
      d_(PointMap::difference(pj, pi)),
      gram_(term_gram(d_)),
      length_(length) {}

void DistanceConstraint::phi(const VecIn& q, double, VecOut out) const {
  const SpatialVector d = d_.position(q);
  out[0] = d.squaredNorm() - length_ * length_;
}

void DistanceConstraint::add_jacobian(const VecIn& q, double, MatOut J) const {
  const SpatialVector d = d_.position(q);
  for (const auto& t : d_.terms) J(0, t.index) += 2.0 * d.dot(t.direction);
}

void DistanceConstraint::add_jacobian_transpose_times(const VecIn& q, double, const VecIn& lambda,
                                                      VecOut f) const {
  const SpatialVector d = d_.position(q);
  d_.add_transpose_times((2.0 * lambda[0]) * d, f);
}

void DistanceConstraint::gamma(const VecIn&, const VecIn& v, double, VecOut out) const {
  out[0] = 2.0 * d_.velocity(v).squaredNorm();
}

void DistanceConstraint::add_dPhiT_lambda_dq(const VecIn&, double, const VecIn& lambda,
                                             MatOut K) const {
  add_gram(d_, gram_, 2.0 * lambda[0], K);
}

// ---- RopeConstraint --------------------------------------------------------------------------

RopeConstraint::RopeConstraint(std::string name, const PointMap& pi, const PointMap& pj,
                               int drum_index, double radius, double offset)
    : name_(std::move(name)),
      d_(PointMap::difference(pj, pi)),
      gram_(term_gram(d_)),
      drum_(drum_index),
      radius_(radius),
      offset_(offset) {}

void RopeConstraint::phi(const VecIn& q, double, VecOut out) const {
  out[0] = d_.position(q).norm() - offset_ - radius_ * q[drum_];
}

void RopeConstraint::add_jacobian(const VecIn& q, double, MatOut J) const {
  const SpatialVector d = d_.position(q);
  const SpatialVector nu = d / d.norm();
  for (const auto& t : d_.terms) J(0, t.index) += nu.dot(t.direction);
  J(0, drum_) -= radius_;
}

void RopeConstraint::add_jacobian_transpose_times(const VecIn& q, double, const VecIn& lambda,
                                                  VecOut f) const {
  const SpatialVector d = d_.position(q);
  d_.add_transpose_times((lambda[0] / d.norm()) * d, f);
  f[drum_] -= radius_ * lambda[0];
}

void RopeConstraint::gamma(const VecIn& q, const VecIn& v, double, VecOut out) const {
  const SpatialVector d = d_.position(q);
  const double len = d.norm();
  const SpatialVector w = d_.velocity(v);
  const double wn = w.dot(d) / len;
  out[0] = (w.squaredNorm() - wn * wn) / len;
}

void RopeConstraint::add_dPhiT_lambda_dq(const VecIn& q, double, const VecIn& lambda,
                                         MatOut K) const {
  const SpatialVector d = d_.position(q);
  const double len = d.norm();
  add_projected_gram(d_, gram_, d / len, len, lambda[0], K);
}

// ---- CableInput ------------------------------------------------------------------------------

CableInput::CableInput(std::string name, const PointMap& pi, const PointMap& pj)
    : name_(std::move(name)), d_(PointMap::difference(pj, pi)), gram_(term_gram(d_)) {}

double CableInput::length(const VecIn& q) const {
  return d_.position(q).norm();
}

void CableInput::column(const VecIn& q, VecOut col) const {
  col.setZero();
  const SpatialVector d = d_.position(q);
  d_.add_transpose_times(-d / d.norm(), col);
}

void CableInput::add_column_times(const VecIn& q, double u, VecOut f) const {
  const SpatialVector d = d_.position(q);
  d_.add_transpose_times((-u / d.norm()) * d, f);
}

void CableInput::add_dHu_dq(const VecIn& q, double u, MatOut K) const {
  const SpatialVector d = d_.position(q);
  const double len = d.norm();
  add_projected_gram(d_, gram_, d / len, len, -u, K);
}

// ---- ForceInput ------------------------------------------------------------------------------

ForceInput::ForceInput(std::string name, int index) : name_(std::move(name)), index_(index) {}

ForceInput::ForceInput(std::string name, const PointMap& p, const SpatialVector& direction)
    : name_(std::move(name)), map_(p), direction_(direction) {}

void ForceInput::column(const VecIn&, VecOut col) const {
  col.setZero();
  if (index_ >= 0) {
    col[index_] = 1.0;
  } else {
    map_.add_transpose_times(direction_, col);
  }
}

void ForceInput::add_column_times(const VecIn&, double u, VecOut f) const {
  if (index_ >= 0)
    f[index_] += u;
  else
    map_.add_transpose_times(u * direction_, f);
}

// ---- LinearDrive -----------------------------------------------------------------------------

LinearDrive::LinearDrive(std::string name, std::vector<std::pair<int, double>> coefficients,
                         TrajectoryPtr p)
    : name_(std::move(name)), c_(std::move(coefficients)), p_(std::move(p)) {}

void LinearDrive::phi(const VecIn& q, double t, VecOut out) const {
  double s = -p_->value(t);
  for (const auto& [i, c] : c_) s += c * q[i];
  out[0] = s;
}

void LinearDrive::add_jacobian(const VecIn&, double, MatOut J) const {
  for (const auto& [i, c] : c_) J(0, i) += c;
}

void LinearDrive::add_jacobian_transpose_times(const VecIn&, double, const VecIn& lambda,
                                               VecOut f) const {
  for (const auto& [i, c] : c_) f[i] += c * lambda[0];
}

void LinearDrive::phi_t(const VecIn&, double t, VecOut out) const {
  out[0] = -p_->derivative(t, 1);
}

void LinearDrive::gamma(const VecIn&, const VecIn&, double t, VecOut out) const {
  out[0] = -p_->derivative(t, 2);
}

// ---- LengthDrive -----------------------------------------------------------------------------

LengthDrive::LengthDrive(std::string name, const PointMap& pi, const PointMap& pj,
                         TrajectoryPtr length)
    : name_(std::move(name)),
      d_(PointMap::difference(pj, pi)),
      gram_(term_gram(d_)),
      l_(std::move(length)) {}

void LengthDrive::phi(const VecIn& q, double t, VecOut out) const {
  out[0] = d_.position(q).norm() - l_->value(t);
}

void LengthDrive::add_jacobian(const VecIn& q, double, MatOut J) const {
  const SpatialVector d = d_.position(q);
  const SpatialVector nu = d / d.norm();
  for (const auto& t : d_.terms) J(0, t.index) += nu.dot(t.direction);
}

void LengthDrive::add_jacobian_transpose_times(const VecIn& q, double, const VecIn& lambda,
                                               VecOut f) const {
  const SpatialVector d = d_.position(q);
  d_.add_transpose_times((lambda[0] / d.norm()) * d, f);
}

void LengthDrive::phi_t(const VecIn&, double t, VecOut out) const {
  out[0] = -l_->derivative(t, 1);
}

void LengthDrive::gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const {
  const SpatialVector d = d_.position(q);
  const double len = d.norm();
  const SpatialVector w = d_.velocity(v);
  const double wn = w.dot(d) / len;
  out[0] = (w.squaredNorm() - wn * wn) / len - l_->derivative(t, 2);
}

void LengthDrive::add_dPhiT_lambda_dq(const VecIn& q, double, const VecIn& lambda, MatOut K) const {
  const SpatialVector d = d_.position(q);
  const double len = d.norm();
  add_projected_gram(d_, gram_, d / len, len, lambda[0], K);
}

}  // namespace underact
