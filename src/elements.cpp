#include "underact/elements.hpp"

#include <cmath>

#include "underact/error.hpp"

namespace underact {

// ---- PointMap ------------------------------------------------------------------------------

// The per-point loops below run over raw components: with at most 3 of them, Eigen's
// runtime-sized expressions cost more in dispatch than in arithmetic (callgrind).
SpatialVector PointMap::position(const VecIn& q) const {
  SpatialVector p = offset;
  double* pp = p.data();
  const Eigen::Index dim = p.size();
  for (const auto& t : terms) {
    const double qi = q[t.index];
    const double* d = t.direction.data();
    for (Eigen::Index k = 0; k < dim; ++k) pp[k] += d[k] * qi;
  }
  return p;
}

SpatialVector PointMap::velocity(const VecIn& v) const {
  SpatialVector w = SpatialVector::Zero(offset.size());
  double* pw = w.data();
  const Eigen::Index dim = w.size();
  for (const auto& t : terms) {
    const double vi = v[t.index];
    const double* d = t.direction.data();
    for (Eigen::Index k = 0; k < dim; ++k) pw[k] += d[k] * vi;
  }
  return w;
}

void PointMap::add_transpose_times(const SpatialVector& f, VecOut out) const {
  const double* pf = f.data();
  const Eigen::Index dim = f.size();
  for (const auto& t : terms) {
    const double* d = t.direction.data();
    double s = 0.0;
    for (Eigen::Index k = 0; k < dim; ++k) s += d[k] * pf[k];
    out[t.index] += s;
  }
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

// K(a, b) += c * dir_a^T W dir_b over all term pairs of the difference map d (W symmetric).
void add_gram(const PointMap& d, const SpatialMatrix& W, double c, MatOut K) {
  const Eigen::Index dim = W.rows();
  for (const auto& ta : d.terms) {
    double wa[3] = {0.0, 0.0, 0.0};  // c W dir_a
    for (Eigen::Index i = 0; i < dim; ++i) {
      double s = 0.0;
      for (Eigen::Index k = 0; k < dim; ++k) s += W(i, k) * ta.direction[k];
      wa[i] = c * s;
    }
    for (const auto& tb : d.terms) {
      double s = 0.0;
      for (Eigen::Index i = 0; i < dim; ++i) s += wa[i] * tb.direction[i];
      K(ta.index, tb.index) += s;
    }
  }
}

// Projector onto the plane normal to the unit vector nu, divided by the length: (I - nu nu^T)/len.
SpatialMatrix normal_projector(const SpatialVector& nu, double len) {
  const int dim = static_cast<int>(nu.size());
  return (SpatialMatrix::Identity(dim, dim) - nu * nu.transpose()) / len;
}

}  // namespace

void ConstraintElement::phi_t(const VecIn&, double, VecOut out) const {
  out.setZero();
}

// ---- DistanceConstraint ---------------------------------------------------------------------

DistanceConstraint::DistanceConstraint(std::string name, const PointMap& pi, const PointMap& pj,
                                       double length)
    : name_(std::move(name)), d_(PointMap::difference(pj, pi)), length_(length) {}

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
  const int dim = static_cast<int>(d_.offset.size());
  add_gram(d_, SpatialMatrix::Identity(dim, dim), 2.0 * lambda[0], K);
}

// ---- RopeConstraint --------------------------------------------------------------------------

RopeConstraint::RopeConstraint(std::string name, const PointMap& pi, const PointMap& pj,
                               int drum_index, double radius, double offset)
    : name_(std::move(name)),
      d_(PointMap::difference(pj, pi)),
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
  add_gram(d_, normal_projector(d / len, len), lambda[0], K);
}

// ---- CableInput ------------------------------------------------------------------------------

CableInput::CableInput(std::string name, const PointMap& pi, const PointMap& pj)
    : name_(std::move(name)), d_(PointMap::difference(pj, pi)) {}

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
  add_gram(d_, normal_projector(d / len, len), -u, K);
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
    : name_(std::move(name)), d_(PointMap::difference(pj, pi)), l_(std::move(length)) {}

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
  add_gram(d_, normal_projector(d / len, len), lambda[0], K);
}

}  // namespace underact
