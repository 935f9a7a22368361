#include "underact/model/elements.hpp"

#include <cmath>

#include "underact/core/error.hpp"

namespace underact {

void ConstraintElement::phi_t(const VecIn&, double, VecOut out) const {
  out.setZero();
}

void ConstraintElement::residual_terms(const VecIn& q, double t, const VecIn& v, const VecIn& a,
                                       const double* lambda, const ConstraintTerms& out,
                                       VecOut f) const {
  using Rows = Eigen::Map<Eigen::VectorXd>;
  const int k = rows();
  phi(q, t, Rows(out.phi, k));
  jacobian_times(q, t, v, Rows(out.jv, k));
  jacobian_times(q, t, a, Rows(out.ja, k));
  gamma(q, v, t, Rows(out.gamma, k));
  add_jacobian_transpose_times(q, t, Eigen::Map<const Eigen::VectorXd>(lambda, k), f);
}

bool ConstraintElement::add_rate_derivatives(const VecIn&, double, const VecIn&, const VecIn&,
                                             MatOut, MatOut, MatOut) const {
  return false;
}

// ---- DistanceConstraint ---------------------------------------------------------------------

DistanceConstraint::DistanceConstraint(std::string name, const PointMap& pi, const PointMap& pj,
                                       double length)
    : name_(std::move(name)), line_(pi, pj), length_(length) {}

void DistanceConstraint::phi(const VecIn& q, double, VecOut out) const {
  out[0] = line_.squared_length(q) - length_ * length_;
}

void DistanceConstraint::add_jacobian(const VecIn& q, double, MatOut J) const {
  line_.add_squared_gradient(q, J);
}

void DistanceConstraint::add_jacobian_transpose_times(const VecIn& q, double, const VecIn& lambda,
                                                      VecOut f) const {
  line_.add_scaled_difference(q, 2.0 * lambda[0], f);
}

void DistanceConstraint::jacobian_times(const VecIn& q, double, const VecIn& v, VecOut out) const {
  out[0] = line_.squared_gradient_times(q, v);
}

void DistanceConstraint::residual_terms(const VecIn& q, double, const VecIn& v, const VecIn& a,
                                        const double* lambda, const ConstraintTerms& out,
                                        VecOut f) const {
  // one evaluation of d for the five: the expressions of phi, jacobian_times, gamma and
  // add_jacobian_transpose_times above
  double r[4];
  line_.residual_terms(q, v, a, 2.0 * lambda[0], r, f);
  out.phi[0] = r[0] - length_ * length_;
  out.jv[0] = r[1];
  out.ja[0] = r[2];
  out.gamma[0] = 2.0 * r[3];
}

void DistanceConstraint::gamma(const VecIn&, const VecIn& v, double, VecOut out) const {
  out[0] = 2.0 * line_.squared_rate(v);
}

void DistanceConstraint::add_dPhiT_lambda_dq(const VecIn&, double, const VecIn& lambda,
                                             MatOut K) const {
  line_.add_gram(2.0 * lambda[0], K);
}

bool DistanceConstraint::add_rate_derivatives(const VecIn&, double, const VecIn& v, const VecIn& a,
                                              MatOut Vq, MatOut Aq, MatOut Gv) const {
  // Phi_q v = 2 d^T D v with d = D q + d0; gamma = 2 |D v|^2 (docs/control.md, "The rate
  // derivatives in closed form")
  line_.add_rate_gradient(v, 2.0, Vq);
  line_.add_rate_gradient(a, 2.0, Aq);
  line_.add_rate_gradient(v, 4.0, Gv);
  return true;
}

// ---- RopeConstraint --------------------------------------------------------------------------

RopeConstraint::RopeConstraint(std::string name, const PointMap& pi, const PointMap& pj,
                               int drum_index, double radius, double offset)
    : name_(std::move(name)), line_(pi, pj), drum_(drum_index), radius_(radius), offset_(offset) {}

void RopeConstraint::phi(const VecIn& q, double, VecOut out) const {
  out[0] = line_.length(q) - offset_ - radius_ * q[drum_];
}

void RopeConstraint::add_jacobian(const VecIn& q, double, MatOut J) const {
  line_.add_gradient(q, J);
  J(0, drum_) -= radius_;
}

void RopeConstraint::add_jacobian_transpose_times(const VecIn& q, double, const VecIn& lambda,
                                                  VecOut f) const {
  line_.add_along(q, lambda[0], f);
  f[drum_] -= radius_ * lambda[0];
}

void RopeConstraint::jacobian_times(const VecIn& q, double, const VecIn& v, VecOut out) const {
  out[0] = line_.gradient_times(q, v) - radius_ * v[drum_];
}

void RopeConstraint::gamma(const VecIn& q, const VecIn& v, double, VecOut out) const {
  out[0] = line_.curvature_term(q, v);
}

void RopeConstraint::add_dPhiT_lambda_dq(const VecIn& q, double, const VecIn& lambda,
                                         MatOut K) const {
  line_.add_hessian(q, lambda[0], K);
}

bool RopeConstraint::add_rate_derivatives(const VecIn& q, double, const VecIn& v, const VecIn& a,
                                          MatOut Vq, MatOut Aq, MatOut Gv) const {
  line_.add_length_rate_derivatives(q, v, a, Vq, Aq, Gv);
  return true;
}

// ---- CableInput ------------------------------------------------------------------------------

CableInput::CableInput(std::string name, const PointMap& pi, const PointMap& pj)
    : name_(std::move(name)), line_(pi, pj) {}

double CableInput::length(const VecIn& q) const {
  return line_.length(q);
}

void CableInput::column(const VecIn& q, VecOut col) const {
  col.setZero();
  line_.add_direction(q, -1.0, col);
}

void CableInput::add_column_times(const VecIn& q, double u, VecOut f) const {
  line_.add_along(q, -u, f);
}

void CableInput::add_dHu_dq(const VecIn& q, double u, MatOut K) const {
  line_.add_hessian(q, -u, K);
}

// ---- ForceInput ------------------------------------------------------------------------------

ForceInput::ForceInput(std::string name, int index, double scale)
    : name_(std::move(name)), index_(index), scale_(scale) {}

ForceInput::ForceInput(std::string name, const PointMap& p, const SpatialVector& direction)
    : name_(std::move(name)), map_(p), direction_(direction) {}

void ForceInput::column(const VecIn&, VecOut col) const {
  col.setZero();
  if (index_ >= 0) {
    col[index_] = scale_;
  } else {
    map_.add_transpose_times(direction_, col);
  }
}

void ForceInput::add_column_times(const VecIn&, double u, VecOut f) const {
  if (index_ >= 0)
    f[index_] += scale_ * u;  // scale 1: u to the bit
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

void LinearDrive::jacobian_times(const VecIn&, double, const VecIn& v, VecOut out) const {
  double s = 0.0;
  for (const auto& [i, c] : c_) s += c * v[i];
  out[0] = s;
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
    : name_(std::move(name)), line_(pi, pj), l_(std::move(length)) {}

void LengthDrive::phi(const VecIn& q, double t, VecOut out) const {
  out[0] = line_.length(q) - l_->value(t);
}

void LengthDrive::add_jacobian(const VecIn& q, double, MatOut J) const {
  line_.add_gradient(q, J);
}

void LengthDrive::add_jacobian_transpose_times(const VecIn& q, double, const VecIn& lambda,
                                               VecOut f) const {
  line_.add_along(q, lambda[0], f);
}

void LengthDrive::jacobian_times(const VecIn& q, double, const VecIn& v, VecOut out) const {
  out[0] = line_.gradient_times(q, v);
}

void LengthDrive::phi_t(const VecIn&, double t, VecOut out) const {
  out[0] = -l_->derivative(t, 1);
}

void LengthDrive::gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const {
  out[0] = line_.curvature_term(q, v) - l_->derivative(t, 2);
}

void LengthDrive::add_dPhiT_lambda_dq(const VecIn& q, double, const VecIn& lambda, MatOut K) const {
  line_.add_hessian(q, lambda[0], K);
}

bool LengthDrive::add_rate_derivatives(const VecIn& q, double, const VecIn& v, const VecIn& a,
                                       MatOut Vq, MatOut Aq, MatOut Gv) const {
  line_.add_length_rate_derivatives(q, v, a, Vq, Aq, Gv);
  return true;
}

}  // namespace underact
