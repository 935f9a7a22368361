#pragma once
/// \file control/discretisation.hpp
/// The time discretisation of the inverse dynamics as data: a backward differentiation formula
/// (BDF) of k steps applied to the positions and to the velocities alike,
///   x_{n+1} - sum_{j=1..k} a_j x_{n+1-j} = beta h x'_{n+1},
/// so that backward Euler (40)-(41) is k = 1, a_1 = 1, beta = 1. Both formulations read their
/// difference equations, their memory (the last k values of the positions and velocities) and
/// their start-up from here (docs/control.md, "Discretisation").

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "underact/core/names.hpp"
#include "underact/core/types.hpp"

namespace underact {

enum class DiscretisationKind {
  BackwardEuler,  ///< first order, k = 1 (the paper's (40)-(45)); the default
  Bdf2,           ///< second order, k = 2, A-stable
  Bdf3            ///< third order, k = 3, A(86 deg)-stable
};
template <>
struct NameTable<DiscretisationKind> {
  static constexpr std::pair<DiscretisationKind, const char*> entries[] = {
      {DiscretisationKind::BackwardEuler, "backward_euler"},
      {DiscretisationKind::Bdf2, "bdf2"},
      {DiscretisationKind::Bdf3, "bdf3"}};
};

struct Discretisation {
  DiscretisationKind kind = DiscretisationKind::BackwardEuler;
  int steps = 1;                           ///< k: past values the formula uses
  double beta = 1.0;                       ///< the derivative's weight
  std::array<double, 3> a{1.0, 0.0, 0.0};  ///< a_1 .. a_k (the rest zero)

  /// The coefficients of `kind`.
  static Discretisation of(DiscretisationKind kind);
  /// The scenario name (NameTable<DiscretisationKind>).
  const char* name() const { return name_of(kind); }
  /// The order of accuracy (= k).
  int order() const { return steps; }

  // ---- the memory: k blocks of `block` values, newest first, each [positions, velocities]
  /// out = sum_j a_j (block j-1 of memory).segment(offset, out.size()): the history term of
  /// the difference equations.
  void history(const VecIn& memory, int block, int offset, VecOut out) const;
  /// After a converged step: the blocks shift down by one, `newest` (block values) on top.
  void push(VecOut memory, const VecIn& newest) const;
  /// The memory of a start from positions Q[j] at t0 + (j - centre) h: block i holds the
  /// positions at t0 - i h and the velocities the formula itself gives from them and the k
  /// positions before, (x_{-i} - sum_j a_j x_{-i-j}) / (beta h). Needs centre >= 2k - 1.
  void start(const std::vector<Eigen::VectorXd>& Q, int centre, double h, VecOut memory) const;
  /// How far back a start's positions must reach (>= 2, the consistent start's stencil).
  int start_back() const { return std::max(2, 2 * steps - 1); }
};

}  // namespace underact
