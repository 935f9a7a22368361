# Overhead crane with a winch-wound rope: the standard servo-constraint benchmark.
# A trolley runs on a rail at z = 0 and carries a winch drum; the rope runs from the trolley to a
# point-mass load, its length being radius x drum angle (a geometric constraint).
# q = [x_t, theta, x_L, z_L]; u = [F_t, tau]; servo outputs: the load position.
# Parameters are ours (a laboratory-scale crane), documented in docs/assumptions.md.
name: crane_sampled
dimension: 2
gravity: 9.81
parameters:
  m_t: 5.0              # kg, trolley
  J_d: 0.01             # kg m^2, drum inertia about its axis
  r_d: 0.05             # m, drum radius
  m_L: 2.0              # kg, load
  l_0: 1.0              # m, initial rope length
elements:
  - {kind: carriage, name: trolley, coordinate: x_t, mass: m_t, origin: [0, 0], direction: [1, 0]}
  - {kind: force, name: F_t, coordinate: x_t}          # trolley drive force, N
  - {kind: drum, coordinate: theta, inertia: J_d}       # drum angle, rad (rope paid out r theta)
  - {kind: force, name: tau, coordinate: theta}         # drum torque, N m
  - {kind: point, name: load, coordinates: [x_L, z_L], mass: m_L}
  - {kind: rope, name: rope, points: [trolley, load], drum: theta, radius: r_d}
outputs:
  x_load: x_L
  z_load: z_L
initial:
  positions: {x_t: 0, theta: l_0/r_d, x_L: 0, z_L: -l_0}

# ---- inverse dynamics with the full formulation (no closed-form q_c needed) ----
# The load moves 1 m in x while being hoisted 0.3 m, both rest-to-rest with six continuous
# derivatives (c6): the trolley follows the single-pendulum closed form (13), which takes the
# load's acceleration, so its force F_t involves the path's fourth derivative. With c6 F_t has
# two continuous derivatives and second-order discretisations converge at order 2; with c4 it
# has a kink where a move starts or ends, and every fixed-step method is first order there
# (docs/control.md, "Discretisation").
#   underact inverse examples/overhead_crane.yaml -o out/crane
task:
  outputs:
    x_load: {kind: sampled, file: crane_plan.csv, column: x_load}   # m, a planner's 50 Hz samples
    z_load: {kind: rest_to_rest, t0: 1.0, t1: 4.0, from: -l_0, to: -l_0 + 0.3, shape: c6}
controller:
  formulation: full
  dt: 0.01
  gains:                         # PD gains of (33) per coordinate, N/m and N s/m
    K_P: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]
    K_D: [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]
run:
  t_end: 6
