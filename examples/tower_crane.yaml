# A rotary tower crane, the servo-constraint benchmark of slewing cranes: a jib turning about the
# vertical mast, a trolley running along it, a hoist drum paying out the rope to a point load.
# The load's position is the output; the rope's direction follows from the load's
# acceleration, the trolley from where that line meets the jib, and the three inputs in closed
# form (docs/closed_forms.md, "The rotary tower crane"; tests/test_benchmarks.cpp compares the
# feedforward with it).
#   the jib: a body on the mast's top O, the fixed vertical axis and two unit vectors of its
#   own, u along the jib and w across it (natural coordinates' body turning about a fixed axis);
#   the trolley T a point on the jib's line (a prismatic joint on the turning jib)
#   q = [ux, uy, uz, wx, wy, wz, xT, yT, zT, theta, xL, yL, zL], u = [tau, F_r, tau_d]
name: tower_crane
dimension: 3
parameters:
  J_jib: 50.0     # kg m^2, the jib about the mast
  m_t: 5.0        # kg, the trolley
  J_d: 0.01       # kg m^2, the hoist drum
  r_d: 0.05       # m, its radius
  m_L: 2.0        # kg, the load
  L_rope: 1.0     # m, the rope's length at theta = 0
elements:
  - {kind: anchor, name: O, position: [0, 0, 0]}     # the mast's top, on the slewing axis
  - {kind: vector, name: u, coordinates: [ux, uy, uz], direction: [1, 0, 0]}   # along the jib
  - {kind: vector, name: w, coordinates: [wx, wy, wz], direction: [0, 1, 0]}   # across it
  - kind: rigid_body_3d
    name: jib
    points: [O]
    positions: [[0, 0, 0]]
    vectors: [[0, 0, 1], u, w]           # the mast's axis, fixed; u and w turn about it
    directions: [[0, 0, 1], [1, 0, 0], [0, 1, 0]]
    mass: 10                             # kg, its CG on the axis: its weight moves nothing
    cg: [0, 0, 0]
    inertia: [J_jib/2, J_jib/2, J_jib]   # kg m^2: J_jib about the mast
  - {kind: point, name: T, coordinates: [xT, yT, zT], mass: m_t}
  - {kind: point_on_line, name: rail, point: T, body: jib, origin: [0, 0, 0], direction: [1, 0, 0]}
  - {kind: drum, coordinate: theta, inertia: J_d}
  - {kind: point, name: L, coordinates: [xL, yL, zL], mass: m_L}
  - {kind: rope, name: rope, points: [T, L], drum: theta, radius: r_d, offset: L_rope}
  - {kind: body_torque, name: tau, body: jib, axis: [0, 0, 1]}   # N m, slewing the jib
  - {kind: link_force, name: F_r, points: [O, T]}                 # N, the trolley drive (outwards)
  - {kind: force, name: tau_d, coordinate: theta}                 # N m, the drum (pays out)
outputs:
  x_L: L.x
  y_L: L.y
  z_L: L.z
initial:
  positions: {xT: 1, xL: 1, zL: -1}
task:
  outputs:   # m: the load from (1, 0, -1) to (0, 1.2, -0.7), rest to rest
    x_L: {kind: moves, shape: c6, from: 1.0, moves: [[1, 5, 0.0]]}
    y_L: {kind: moves, shape: c6, from: 0.0, moves: [[1, 5, 1.2]]}
    z_L: {kind: moves, shape: c6, from: -1.0, moves: [[1, 5, -0.7]]}
controller:
  formulation: full
  servo_constraints: projected   # no coordinate chosen to difference (docs/control.md)
  dt: 0.01
  gains: lqr                     # designed along the slew (docs/control.md, "LQR along the path")
plant:
  integrator: rk4
  substeps: 10
run:
  t_end: 7
