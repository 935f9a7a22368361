#pragma once
// Small helpers shared by the tests.
#include <bit>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <string>

#include "underact/core/error.hpp"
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

/// Whether a and b have the same shape and every entry the same bits (the sign of a zero
/// included): results "to the bit".
template <class A, class B>
bool same_bits(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (std::bit_cast<std::uint64_t>(double(a(i, j))) !=
          std::bit_cast<std::uint64_t>(double(b(i, j))))
        return false;
  return true;
}

/// The field the underact::Error of a call names ("(none)" when it names none), or "" when the
/// call does not throw.
template <class F>
std::string field_of(F&& f) {
  try {
    f();
  } catch (const underact::Error& e) {
    return e.field().empty() ? "(none)" : e.field();
  }
  return "";
}

inline std::string example(const std::string& name) {
  return std::string(UNDERACT_EXAMPLES_DIR) + "/" + name;
}
inline std::string data(const std::string& name) {
  return std::string(UNDERACT_TEST_DATA_DIR) + "/" + name;
}

/// `text` with its first `from` replaced by `to`; an empty string when `from` is not there (a
/// test then fails on the file that is no longer the one it edits).
inline std::string edited(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) return std::string();
  text.replace(at, from.size(), to);
  return text;
}

}  // namespace test
