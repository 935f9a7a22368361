#pragma once
/// \file studies/pendulum.hpp
/// The closed forms of closed_form.hpp evaluated along a path given by trajectories, and the
/// position-controlled pendulum plants they feed (Section 7: the climber and the winches of
/// the experiment were a Cartesian robot following the computed trajectories open loop).

#include <string>

#include "underact/model/model.hpp"
#include "underact/model/trajectory.hpp"
#include "underact/studies/closed_form.hpp"

namespace underact {

/// Desired path of the swinging unit (m) and the connector elevation h_cc (m).
struct PathTrajectories {
  TrajectoryPtr x, y, z, h_cc;
  /// Taylor expansions at t; `left` takes the left limits (at joins of piecewise paths).
  PendulumPath at(double t, bool left = false) const;
};

/// Which closed form provides the feedforward.
enum class PendulumModel { Single, Double };
template <>
struct NameTable<PendulumModel> {
  static constexpr std::pair<PendulumModel, const char*> entries[] = {
      {PendulumModel::Single, "single"}, {PendulumModel::Double, "double"}};
};

/// Climber position and cable lengths as trajectories (valid to derivative order 2). For the
/// single pendulum the one cable of length l is split as l1 = l - h_cc (main cable) and
/// l2 = h_cc (lower cable), the connector riding on the line CU-SU.
/// Where the closed form is infeasible (slack cable) they evaluate to NaN.
struct PendulumFeedforward {
  TrajectoryPtr x_cu, y_cu, l1, l2;
};

PendulumFeedforward pendulum_feedforward(PendulumModel model, const PathTrajectories& path,
                                         double m_su, double m_cc, double g);

/// Spatial double pendulum plant with the climber (x_cu, y_cu, z = 0) and both cable lengths
/// prescribed by driving constraints: coordinates [xu, yu, zu, xc, yc, zc, xs, ys, zs] (climber,
/// connector m_cc, swinging unit m_su as a point mass; the climber mass m_cu only conditions
/// the KKT matrix). Initial configuration: hanging at rest below the climber at t0.
Model driven_double_pendulum(const PendulumFeedforward& ff, double m_cu, double m_cc, double m_su,
                             double g, double t0);

/// Spatial single pendulum plant: climber prescribed, cable length l1 + l2 prescribed,
/// coordinates [xu, yu, zu, xs, ys, zs].
Model driven_single_pendulum(const PendulumFeedforward& ff, double m_cu, double m_su, double g,
                             double t0);

}  // namespace underact
