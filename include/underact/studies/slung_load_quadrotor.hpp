#pragma once
/// \file studies/slung_load_quadrotor.hpp
/// The inverse dynamics of a quadrotor carrying a point load on a rigid massless link, in closed
/// form from its flat outputs (the load's position and the body's yaw), derived in
/// docs/closed_forms.md ("A quadrotor with a slung load"): the independent reference that the
/// feedforward of examples/quadrotor_slung_load.yaml is judged against. Frame: z up, gravity
/// -g e3; the thrust along the body's third axis through its centre of mass; the torques about
/// the body's axes.

#include <array>

#include "underact/core/status.hpp"
#include "underact/model/taylor.hpp"

namespace underact {

struct SlungLoadQuadrotor {
  double m_Q = 0.5;                                   ///< body mass, kg
  double m_L = 0.087;                                 ///< load mass, kg
  double length = 1.0;                                ///< link length, m
  std::array<double, 3> J{2.32e-3, 2.32e-3, 4.0e-3};  ///< principal inertia about C, kg m^2
  double g = 9.81;                                    ///< m/s^2
};

/// The state and inputs at one instant. Exact orders: the body's centre C to order 4, its axes
/// to order 2, the tension and the thrust to order 2, the angular velocity to order 1, the
/// torques at order 0 (the load's 6th derivative enters there).
struct SlungLoadSolution {
  std::array<Taylor, 3> C;           ///< the body's centre of mass, m
  std::array<Taylor, 3> b1, b2, b3;  ///< the body's axes in the world frame
  Taylor tension;                    ///< the link's tension, N
  Taylor thrust;                     ///< N
  std::array<double, 3> omega{};     ///< angular velocity in the body frame, rad/s
  std::array<double, 3> M{};         ///< body torques about b1, b2, b3, N m
};

/// Solves for the load's path x_L (each a Taylor expansion about t, exact to order 6) with the
/// body's first axis kept normal to the world's y axis (yaw: b1 . e2 = 0, b1 . e1 > 0).
/// Status::SlackCable where the load would need the link to push (x_L'' + g e3 = 0 or
/// pointing down is refused as the link's direction is then undefined), InfeasibleGeometry
/// where the thrust vanishes or its axis lies along e2 (no yaw then), leaving `out` unspecified.
Status solve_slung_load_quadrotor(const std::array<Taylor, 3>& x_L, const SlungLoadQuadrotor& p,
                                  SlungLoadSolution& out);

}  // namespace underact
