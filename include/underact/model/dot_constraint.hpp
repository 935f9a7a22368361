#pragma once
/// \file model/dot_constraint.hpp
/// The constraints of natural coordinates as dot products of affine vectors (Garcia de Jalon &
/// Bayo 1994): every point, point difference and body-fixed vector of a model is affine in q,
/// a(q) = A q + a0, so the rigid-body, joint and angle constraints are all of the form
///   phi = a(q) . b(q) - c,
/// with Phi_q = b^T A + a^T B, gamma = 2 (A q') . (B q') and d(Phi_q^T lambda)/dq =
/// lambda (A^T B + B^T A), all exact (docs/model.md, "Joints and constraints"). A unit vector is
/// a = b = v with c = 1, a point on a body-fixed line two rows (p - o) . n_k = 0 with n_k normal
/// to the line, a revolute joint the coincidence of two points (b a constant direction: linear
/// rows) and two rows keeping the axes parallel.

#include <string>
#include <vector>

#include "underact/model/elements.hpp"

namespace underact {

/// One row a . b - c = 0 of a DotConstraint (a and b maps of dimension dim; a map with no terms
/// is a constant vector).
struct DotRow {
  PointMap a, b;
  double value = 0.0;
};

/// Rows a_k(q) . b_k(q) - c_k = 0, scleronomic. Its multipliers have units of a force per unit
/// of the row (N/m for a length squared, N m for a unit vector's dot product).
class DotConstraint final : public ConstraintElement {
 public:
  DotConstraint(std::string name, std::vector<DotRow> rows);
  const std::string& name() const override { return name_; }
  int rows() const override { return static_cast<int>(rows_.size()); }
  void phi(const VecIn& q, double t, VecOut out) const override;
  void add_jacobian(const VecIn& q, double t, MatOut J) const override;
  void add_jacobian_transpose_times(const VecIn& q, double t, const VecIn& lambda,
                                    VecOut f) const override;
  void jacobian_times(const VecIn& q, double t, const VecIn& v, VecOut out) const override;
  void gamma(const VecIn& q, const VecIn& v, double t, VecOut out) const override;
  void add_dPhiT_lambda_dq(const VecIn& q, double t, const VecIn& lambda, MatOut K) const override;
  /// Phi_q = b^T A + a^T B is affine in q and gamma = 2 (A v) . (B v) does not depend on q:
  /// Vq = (B v)^T A + (A v)^T B, Aq = (B a)^T A + (A a)^T B, Gv = 2 Vq.
  bool add_rate_derivatives(const VecIn& q, double t, const VecIn& v, const VecIn& a, MatOut Vq,
                            MatOut Aq, MatOut Gv) const override;

 private:
  std::string name_;
  std::vector<DotRow> rows_;
  int dim_;
};

}  // namespace underact
