# The spatial ACROBOTER of examples/acroboter_spatial.yaml with its swinging unit written on other
# basic elements (the layout test, tests/test_layout.cpp): the same robot. The original header:
# The spatial ACROBOTER (Zelei, Kovacs, Stepan 2011, Section 2; docs/assumptions.md): an RRT climber
# on the ceiling, the cable connector (CC) on the main cable, and the swinging unit (SU), a rigid
# body on three orienting cables with ducted fans. z up, ceiling at z = 0, SI units.
#   q = [xJ, yJ, xE, yE, xC, yC, zC, x1, y1, z1, x2, y2, z2, x3, y3, z3, x4, y4, z4]  (n = 19)
#   constraints: the climber's link A-J, and the six distances that keep P1..P4 rigid  (m = 7)
#   u = [tau1, tau2, F3, T0, T1, T2, T3, F_xi, F_eta, M_zeta]                          (l = 10)
# The geometry and the masses of J, E and the SU's inertia are assumed (docs/assumptions.md).
name: acroboter_spatial_vectors
dimension: 3
gravity: 9.81
parameters:
  L1: 0.4               # m, climber link 1, A-J (assumed)
  m_J: 1.0              # kg, point mass at the elbow J (assumed)
  m_E: 1.0              # kg, point mass at the end effector E, with the main winch (assumed)
  m_CC: 0.5             # kg, cable connector (paper)
  m_SU: 5.0             # kg, swinging unit (paper)
  R: 0.25               # m, radius of the cable outlets P1..P3 about the plate centre O (assumed)
  d: 0.2                # m, tool point P4 below O (assumed)
  h_cg: 0.1             # m, CG below O (assumed)
elements:
  # Climber unit (CU): an RRT robot in the ceiling plane z = 0. Joint 1 at the anchor A, the
  # elbow J on link 1, the telescopic link J-E; the links are massless, J and E carry masses.
  - {kind: anchor, name: A, position: [-0.6, 0, 0]}
  - {kind: plane_point, name: J, coordinates: [xJ, yJ], mass: m_J, origin: [0, 0, 0],
     directions: [[1, 0, 0], [0, 1, 0]]}
  - {kind: plane_point, name: E, coordinates: [xE, yE], mass: m_E, origin: [0, 0, 0],
     directions: [[1, 0, 0], [0, 1, 0]]}
  - {kind: distance, name: L1, points: [A, J], length: L1}
  - {kind: joint_torque, name: tau1, link: [A, J], axis: [0, 0, 1]}        # N m, joint 1
  - {kind: joint_torque, name: tau2, link: [J, E], reaction: [A, J], axis: [0, 0, 1]}  # joint 2
  - {kind: link_force, name: F3, points: [J, E]}                          # N, telescopic drive
  # Cable connector (CC) and the main cable from the end effector's winch.
  - {kind: point, name: C, coordinates: [xC, yC, zC], mass: m_CC}
  - {kind: cable, name: T0, points: [E, C]}                               # N, main cable
  # Swinging unit (SU): body frame origin at the plate centre O, axes e1 (towards P1), e2,
  # n = e1 x e2 the plate's normal (up); P4 the tool point below O.
  # The swinging unit on its plate centre O and three unit vectors along its frame's axes (the
  # coordinates keep the shipped model's names); the cable outlets P1..P3 and the tool point P4
  # are body points at the shipped model's positions.
  - {kind: point, name: Q1, coordinates: [x1, y1, z1]}
  - {kind: vector, name: u1, coordinates: [x2, y2, z2], direction: [1, 0, 0]}
  - {kind: vector, name: u2, coordinates: [x3, y3, z3], direction: [0, 1, 0]}
  - {kind: vector, name: u3, coordinates: [x4, y4, z4], direction: [0, 0, 1]}
  - kind: rigid_body_3d
    name: SU
    points: [Q1]
    positions: [[0, 0, 0]]
    vectors: [u1, u2, u3]
    directions: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    mass: m_SU
    cg: [0, 0, -h_cg]
    inertia: [0.129, 0.129, 0.225]
  - {kind: body_point, name: P1, body: SU, position: [R, 0, 0]}
  - {kind: body_point, name: P2, body: SU, position: [-R/2, R*sqrt(3)/2, 0]}
  - {kind: body_point, name: P3, body: SU, position: [-R/2, -R*sqrt(3)/2, 0]}
  - {kind: body_point, name: P4, body: SU, position: [0, 0, -d]}
  - {kind: body_point, name: O, body: SU, position: [0, 0, 0]}
  - {kind: body_vector, name: n, body: SU, direction: [0, 0, 1]}     # the plate's normal
  - {kind: body_vector, name: e1, body: SU, direction: [1, 0, 0]}
  - {kind: cable, name: T1, points: [C, P1]}                         # N, orienting cables
  - {kind: cable, name: T2, points: [C, P2]}
  - {kind: cable, name: T3, points: [C, P3]}
  # Ducted fans: two forces in the plate's plane at O and a torque about its normal.
  - {kind: body_force, name: F_xi, body: SU, position: [0, 0, 0], direction: [1, 0, 0]}   # N
  - {kind: body_force, name: F_eta, body: SU, position: [0, 0, 0], direction: [0, 1, 0]}  # N
  - {kind: body_torque, name: M_zeta, body: SU, axis: [0, 0, 1]}                        # N m
outputs:                # the fans set (docs/assumptions.md, "with fans"): all linear in q
  x: SU.cg.x
  y: SU.cg.y
  z: SU.cg.z
  n_x: n.x              # tilt: the normal's horizontal components
  n_y: n.y
  yaw: e1.y             # yaw measure e1 . y
  h_cc: zC - SU.cg.z
  xJ: xJ                # resolves the RRT's redundancy
  xE: xE                # the climber, prescribed (e.g. by the closed form)
  yE: yE
initial:                # the nominal configuration: J at 60 degrees, E over the origin
  positions:
    xJ: -0.4
    yJ: 0.4*sqrt(3)/2
    xE: 0
    yE: 0
    zC: -1.0
    x1: 0
    z1: -1.4
    x2: 1
    y3: 1
    z4: 1
