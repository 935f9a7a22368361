#pragma once
/// \file studies/closed_form.hpp
/// Closed-form inverse dynamics of the simplified ACROBOTER models (paper Section 4), derived
/// afresh in docs/closed_forms.md (the printed (24) has a sign error). All inputs and outputs
/// are Taylor expansions about one time instant, so the results carry their exact time
/// derivatives: the climber position of the single pendulum is exact to order 4, that of the
/// double pendulum to order 2 (it involves the cable connector's acceleration).
///
/// Frame: z up, the climber unit moves in the ceiling plane z = 0; SU below it (z < 0).

#include "underact/core/status.hpp"
#include "underact/model/taylor.hpp"
#include "underact/model/trajectory.hpp"

namespace underact {

/// Desired path of the swinging unit's centre of gravity (m) and, for the double pendulum, the
/// cable connector's elevation h_CC above it (m), each as a Taylor expansion in time.
struct PendulumPath {
  Taylor x, y, z, h_cc;
};

/// Single pendulum (13)-(17): point mass m_SU hanging from the climber unit on one cable.
struct SinglePendulumSolution {
  Taylor x_cu, y_cu;  ///< climber unit position, m
  Taylor l;           ///< cable length, m
  Taylor F_c;         ///< cable tension, N
  Taylor F_x, F_y;    ///< horizontal forces on the (massless) climber unit, N
};

/// Double pendulum (20)-(26): SU (m_SU) below the cable connector (m_CC) below the climber.
struct DoublePendulumSolution {
  Taylor x_cc, y_cc, z_cc;  ///< cable connector, m
  Taylor x_cu, y_cu;        ///< climber unit, m
  Taylor l1, l2;            ///< main cable (CU-CC) and lower cable (CC-SU) lengths, m
  Taylor F_c1, F_c2;        ///< their tensions, N
  Taylor F_x, F_y;          ///< horizontal forces on the (massless) climber unit, N
};

/// Complete planar model (27)-(32): a horizontal swinging unit of mass m with two orienting
/// cables from the outlet points P3 = (x - a, z + c) and P4 = (x + b, z + c) up to the cable
/// connector at elevation h above the outlets.
struct PlanarConnectorSolution {
  Taylor xi;      ///< connector position measured from P3 along the unit (32), m
  Taylor x_cc;    ///< connector x = x - a + xi, m
  Taylor z_cc;    ///< connector z = z + c + h, m
  Taylor F1, F2;  ///< tensions of the cables at P3 and P4, N
};

/// Overhead crane with a winch (examples/overhead_crane.yaml; docs/closed_forms.md, "The
/// overhead crane"): a trolley of mass m_t on a rail at z = 0 carries a drum (inertia J, radius
/// r) whose angle theta pays out the rope length r theta to a point load m_L; the load follows
/// the path (x, z). The load is a single pendulum hanging from the trolley.
struct CraneSolution {
  Taylor x_t;    ///< trolley position (13), m
  Taylor theta;  ///< drum angle l / r, rad
  Taylor T;      ///< rope tension (17), N (the rope's multiplier)
  Taylor F_t;    ///< trolley force m_t x_t'' + m_L x'', N
  Taylor tau;    ///< drum torque J theta'' - r T, N m
};

/// Solves the crane for a load path (x, z); the single pendulum's statuses.
Status solve_crane(const Taylor& x, const Taylor& z, double m_t, double J, double r, double m_L,
                   double g, CraneSolution& out);

/// Solves the single pendulum for a path (x, y, z); returns Status::InfeasibleGeometry where
/// z >= 0 (the unit at or above the ceiling) and Status::SlackCable where z'' + g <= 0 (the
/// cable cannot pull), leaving `out` unspecified.
Status solve_single_pendulum(const PendulumPath& p, double m_su, double g,
                             SinglePendulumSolution& out);

/// Solves the double pendulum for a path (x, y, z, h_cc); Status::InfeasibleGeometry where
/// h_cc <= 0 or z + h_cc >= 0 (the connector not above the unit, or not below the ceiling),
/// Status::SlackCable where either cable would need a tension <= 0.
Status solve_double_pendulum(const PendulumPath& p, double m_su, double m_cc, double g,
                             DoublePendulumSolution& out);

/// Solves the complete planar model for a path (x, z) with connector elevation h (above the
/// outlets), unit dimensions a, b (> 0) and outlet height c above the CG;
/// Status::InfeasibleGeometry where h <= 0, Status::SlackCable where a tension would be <= 0.
Status solve_planar_connector(const Taylor& x, const Taylor& z, const Taylor& h, double a, double b,
                              double c, double m, double g, PlanarConnectorSolution& out);

/// The climber's position along one axis (`component` 0: x, 1: y) from the double pendulum's
/// closed form (20)-(26) along the swinging unit's path (x, y, z, h_cc) as a trajectory, e.g. the
/// prescribed end effector of the spatial robot with fans. It involves the path's fourth
/// derivative, so it is exact to its second derivative: its Taylor coefficients of order 3 and
/// above are NaN (a consumer that needs them fails loudly), and so is its value where the closed
/// form has no solution. Break points: the path's.
TrajectoryPtr double_pendulum_climber(TrajectoryPtr x, TrajectoryPtr y, TrajectoryPtr z,
                                      TrajectoryPtr h_cc, double m_su, double m_cc, double g,
                                      int component);

}  // namespace underact
