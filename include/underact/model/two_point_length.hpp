#pragma once
/// \file model/two_point_length.hpp
/// The kinematics of two points' distance, shared by the elements that act along a line between
/// two points: distance constraints, winch ropes, length drives, cables and link forces.
/// In natural coordinates the difference d = p_j - p_i = D q + d0 is affine in q, so its length
/// L = |d| has the gradient dL/dq = nu^T D (nu = d / L, the unit vector from p_i to p_j) and the
/// Hessian d2L/dq2 = D^T (I - nu nu^T) D / L; D^T D is constant (docs/model.md, "Cables").

#include <vector>

#include "underact/model/point_map.hpp"

namespace underact {

/// d = p_j - p_i as an affine map of q, with its constant term Gram matrix D^T D.
class TwoPointLength {
 public:
  TwoPointLength(const PointMap& pi, const PointMap& pj);

  /// d = p_j - p_i (dim), m.
  SpatialVector difference(const VecIn& q) const { return d_.position(q); }
  /// d' = D v (dim), m/s.
  SpatialVector rate(const VecIn& v) const { return d_.velocity(v); }
  /// L = |d|, m.
  double length(const VecIn& q) const { return d_.position(q).norm(); }

  /// f += c D^T d / |d| = c (dL/dq)^T: a force c along the line, pulling p_j towards p_i for
  /// c < 0 (n entries).
  void add_along(const VecIn& q, double c, VecOut f) const;
  /// f += D^T x for a spatial vector x.
  void add_transpose_times(const SpatialVector& x, VecOut f) const { d_.add_transpose_times(x, f); }
  /// J(row, :) += dL/dq = nu^T D.
  void add_gradient(const VecIn& q, MatOut J, int row = 0) const;
  /// J(row, :) += 2 d^T D = d|d|^2/dq.
  void add_squared_gradient(const VecIn& q, MatOut J, int row = 0) const;
  /// d2L/dt2 - (dL/dq) q'' = (|d'|^2 - (d' . nu)^2) / L, m/s^2.
  double curvature_term(const VecIn& q, const VecIn& v) const;
  /// K += c d2L/dq2 = c D^T (I - nu nu^T) D / L (n x n).
  void add_hessian(const VecIn& q, double c, MatOut K) const;
  /// K += c D^T D (n x n): c/2 times the Hessian of |d|^2.
  void add_gram(double c, MatOut K) const;

 private:
  PointMap d_;                // p_j - p_i
  std::vector<double> gram_;  // dir_a . dir_b over the term pairs of d_ (constant)
};

}  // namespace underact
