#pragma once
/// \file core/types.hpp
/// Vector and matrix aliases used throughout underact.

#include <Eigen/Core>
#include <vector>

namespace underact {

/// A spatial vector of the model's dimension (2 for planar models with components x, z;
/// 3 for spatial models with x, y, z). Fixed capacity 3, so it never allocates.
using SpatialVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
/// A small spatial matrix (at most 3x3), never allocating.
using SpatialMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;

/// A spatial vector from a list of numbers (its size is the list's).
inline SpatialVector spatial_vector(const std::vector<double>& v) {
  SpatialVector s(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) s[static_cast<Eigen::Index>(i)] = v[i];
  return s;
}

/// Read-only vector argument.
using VecIn = Eigen::Ref<const Eigen::VectorXd>;
/// Writable vector argument.
using VecOut = Eigen::Ref<Eigen::VectorXd>;
/// Read-only matrix argument.
using MatIn = Eigen::Ref<const Eigen::MatrixXd>;
/// Writable matrix argument.
using MatOut = Eigen::Ref<Eigen::MatrixXd>;

}  // namespace underact
