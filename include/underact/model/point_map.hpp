#pragma once
/// \file model/point_map.hpp
/// Affine point maps: in natural coordinates every body-fixed point is an affine function of q.

#include <string>
#include <vector>

#include "underact/core/types.hpp"

namespace underact {

/// One term of a point map: the point moves by `direction * q[index]`.
struct PointTerm {
  int index;                ///< coordinate index in q
  SpatialVector direction;  ///< displacement per unit of q[index] (dimension of the model)
};

/// p(q) = offset + sum_k direction_k q[index_k]  (a point of the model, units m).
/// Anchors have no terms; a point with its own coordinates has one term per axis; a carriage
/// point has one term along its rail; a point fixed on a rigid body mixes its basic points.
struct PointMap {
  std::string name;
  SpatialVector offset;
  std::vector<PointTerm> terms;

  /// Position p(q).
  SpatialVector position(const VecIn& q) const;
  /// Velocity dp/dt = A v for the velocity vector v (n).
  SpatialVector velocity(const VecIn& v) const;
  /// out += A^T f for a spatial force f: the generalized force of f applied at the point.
  void add_transpose_times(const SpatialVector& f, VecOut out) const;
  /// position() into p[0..dim) from the coordinates q[0..n), without a vector object: the same
  /// operations, for the residuals' inner loops.
  void position(const double* q, double* p) const;
  /// add_transpose_times() from f[0..dim) into out[0..n).
  void add_transpose_times(const double* f, double* out) const;
  /// Dense A (dim x n).
  Eigen::MatrixXd matrix(int n) const;

  /// `a - b` as a map (terms on the same coordinate merged, zero terms dropped).
  static PointMap difference(const PointMap& a, const PointMap& b);
  /// `sum_i w_i p_i` as a map.
  static PointMap combination(const std::vector<std::pair<double, const PointMap*>>& parts,
                              int dim);
  /// Apply a dim x dim linear map to every direction and the offset.
  PointMap transformed(const SpatialMatrix& R) const;
};

}  // namespace underact
