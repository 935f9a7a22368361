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
  SpatialVector difference(const VecIn& q) const;
  /// |d|^2, m^2.
  double squared_length(const VecIn& q) const;
  /// |d'|^2 = |D v|^2, m^2/s^2.
  double squared_rate(const VecIn& v) const;
  /// L = |d|, m.
  double length(const VecIn& q) const;

  /// f += c D^T d / |d| = c (dL/dq)^T: a force c along the line, pulling p_j towards p_i for
  /// c < 0 (n entries).
  void add_along(const VecIn& q, double c, VecOut f) const;
  /// f += D^T (sign d / |d|) for sign = 1 or -1: the unit force along the line (n entries).
  void add_direction(const VecIn& q, double sign, VecOut f) const;
  /// f += c D^T d (n entries): c/2 times the gradient of |d|^2.
  void add_scaled_difference(const VecIn& q, double c, VecOut f) const;
  /// J(row, :) += dL/dq = nu^T D.
  void add_gradient(const VecIn& q, MatOut J, int row = 0) const;
  /// J(row, :) += 2 d^T D = d|d|^2/dq.
  void add_squared_gradient(const VecIn& q, MatOut J, int row = 0) const;
  /// J(row, :) += c (D v)^T D: c/2 times d(d|d|^2/dq v)/dq, which does not depend on q.
  void add_rate_gradient(const VecIn& v, double c, MatOut J, int row = 0) const;
  /// The rate derivatives of L (row 0 of each): Vq += d((dL/dq) v)/dq = x^T D,
  /// Gv += d(curvature_term)/dv = 2 x^T D with x = P D v / L (P = I - nu nu^T), and
  /// Aq += d((dL/dq) a + curvature_term(q, v))/dq (docs/control.md, "The rate derivatives in
  /// closed form").
  void add_length_rate_derivatives(const VecIn& q, const VecIn& v, const VecIn& a, MatOut Vq,
                                   MatOut Aq, MatOut Gv) const;
  /// (d|d|^2/dq) v = 2 d^T D v: the row of add_squared_gradient times v, its entries summed
  /// in the order of their columns, as the product of the assembled row with v sums them.
  double squared_gradient_times(const VecIn& q, const VecIn& v) const;
  /// From one evaluation of d: out = {|d|^2, squared_gradient_times(q, v),
  /// squared_gradient_times(q, a), squared_rate(v)} and f += c D^T d (add_scaled_difference),
  /// each to the bit the separate call's value.
  void residual_terms(const VecIn& q, const VecIn& v, const VecIn& a, double c, double out[4],
                      VecOut f) const;
  /// (dL/dq) v = nu^T D v, m/s for a velocity v.
  double gradient_times(const VecIn& q, const VecIn& v) const;
  /// d2L/dt2 - (dL/dq) q'' = (|d'|^2 - (d' . nu)^2) / L, m/s^2.
  double curvature_term(const VecIn& q, const VecIn& v) const;
  /// K += c d2L/dq2 = c D^T (I - nu nu^T) D / L (n x n).
  void add_hessian(const VecIn& q, double c, MatOut K) const;
  /// K += c D^T D (n x n): c/2 times the Hessian of |d|^2.
  void add_gram(double c, MatOut K) const;

 private:
  // d's terms with their directions padded to three components (zeros beyond the model's
  // dimension), so that every evaluation runs fixed-length loops over plain arrays
  struct Term {
    int index;
    double dir[3];
  };
  void evaluate(const double* q, double* d) const;  // d = D q + d0 (3 components)
  void rate(const double* v, double* w) const;      // w = D v (3 components)
  // dir_t . x for a spatial vector x (3 components)
  static double along(const Term& t, const double* x) {
    return t.dir[0] * x[0] + t.dir[1] * x[1] + t.dir[2] * x[2];
  }

  int dim_;
  double offset_[3];
  std::vector<Term> terms_;
  std::vector<int> by_column_;  // terms_'s positions in increasing order of their coordinate
  std::vector<double> gram_;    // dir_a . dir_b over the term pairs (constant)
};

}  // namespace underact
