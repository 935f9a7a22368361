#pragma once
// Small helpers shared by the tests.
#include <initializer_list>
#include <random>
#include <string>

#include "underact/core/types.hpp"

namespace test {

inline underact::SpatialVector vec(std::initializer_list<double> v) {
  underact::SpatialVector s(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) s[i++] = x;
  return s;
}

inline Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> U(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = U(rng);
  return v;
}

inline std::string example(const std::string& name) {
  return std::string(UNDERACT_EXAMPLES_DIR) + "/" + name;
}
inline std::string data(const std::string& name) {
  return std::string(UNDERACT_TEST_DATA_DIR) + "/" + name;
}

}  // namespace test
