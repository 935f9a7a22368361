#pragma once
// Private: the trajectories' check of a finite argument (model/trajectory.cpp and the kinds
// built on it).
#include <cmath>

#include "underact/core/error.hpp"

namespace underact::detail {

inline void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) throw Error("must be finite", field);
}

}  // namespace underact::detail
